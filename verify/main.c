/* main.c -- durer-verify SCENE... [options]: each scene rendered by durer and
 * by POV-Ray, one line of figures each, then "N passed, N failed"
 * (options.c has the options and their help).
 *
 * Exit status: 0 every scene ok; 1 usage; 2 input (a scene that cannot be
 * loaded, a wrong thresholds file, a value beyond a limit); 3 output or
 * system (the report, the work folder, POV-Ray); 4 every scene ran and one
 * FAILed.  When several apply the smallest wins (vf_exit_combine): an error
 * means the verdict is incomplete, which matters more than a FAIL. */
#include "verify.h"

#include <stdlib.h>
#include <string.h>

/* The installed binary is built with the installed file's path. */
#ifndef VF_THRESHOLDS_FILE
#define VF_THRESHOLDS_FILE "verify/thresholds.conf"
#endif

/* One row on its way: loaded and started, or failed with a message. */
typedef struct scene_job {
    char name[640]; /* what the line and the report call it */
    long order;     /* the row's place in an unsharded run, for --merge-reports */
    durer_scene *scene;
    vf_run_options opt; /* the run's, with this row's thresholds */
    vf_outcome out;
    int status; /* VF_EXIT_INPUT or _OUTPUT once it cannot go on */
    char err[2048];
    char translation[512]; /* "" or how the file's own reading differs from durer's scene */
    vf_structure file;     /* that reading, which POV-Ray's SDL is written from */
    int have_file;
} scene_job;

typedef struct settings {
    const vf_args *args;
    vf_run_options opt;
    vf_report *report;
} settings;

/* The last `parts` components of path ("a/b/c.txt", 2: "b/c.txt"). */
static const char *path_tail(const char *path, int parts)
{
    const char *p = path + strlen(path);
    while (p > path) {
        if (p[-1] == '/' && --parts == 0) return p;
        p--;
    }
    return path;
}

/* A scene's name: its file name, or as much of its path as tells it apart
 * from the other scenes' (a/sphere.txt, b/sphere.txt). */
static void scene_name(const vf_args *a, int index, char *out, size_t size)
{
    const char *mine = NULL;
    int parts, k, clash = 1;
    for (parts = 1; clash; parts++) {
        mine = path_tail(a->scenes[index], parts);
        clash = 0;
        for (k = 0; k < a->scene_count && !clash; k++)
            clash = k != index && strcmp(path_tail(a->scenes[k], parts), mine) == 0 &&
                    strcmp(a->scenes[k], a->scenes[index]) != 0;
        if (mine == a->scenes[index]) break; /* the whole path */
    }
    snprintf(out, size, "%s%s", mine, a->shadows ? "+shadows" : "");
}

/* The scene file read by verify's own reader against durer's committed
 * scene (structure.c): any difference fails the row as `translation`. */
static void check_translation(scene_job *job, const char *path)
{
    vf_structure durers;
    if (vf_structure_of_file(path, &job->file, job->translation, sizeof job->translation) != 0) return;
    job->have_file = 1;
    if (vf_structure_of_scene(job->scene, &durers, job->translation, sizeof job->translation) == 0) {
        if (vf_structure_compare(&durers, &job->file, job->translation, sizeof job->translation) == 0)
            job->translation[0] = '\0';
        vf_structure_free(&durers);
    }
}

static void start_scene(scene_job *job, const vf_row_plan *row, const settings *set)
{
    const vf_args *a = set->args;
    const char *path = a->scenes[row->scene];
    vf_view view;
    durer_status st;
    long height = a->height;
    char name[512];
    memset(job, 0, sizeof *job);
    scene_name(a, row->scene, name, sizeof name);
    snprintf(job->name, sizeof job->name, "%s%s", name, row->suffix);
    job->order = row->order;
    job->opt = set->opt;
    vf_thresholds_for(&set->opt.thresholds, &row->methods, &job->opt.thresholds);
    job->status = VF_EXIT_INPUT;
    job->scene = durer_scene_create();
    if (!job->scene) {
        snprintf(job->err, sizeof job->err, "out of memory");
        return;
    }
    st = durer_scene_load(job->scene, path);
    if (st == DURER_OK) st = cli_methods_apply(job->scene, &row->methods);
    if (st == DURER_OK) st = durer_scene_commit(job->scene);
    if (st != DURER_OK) {
        const char *msg = durer_scene_error(job->scene);
        /* durer's messages name the file and line already. */
        if (msg[0]) snprintf(job->err, sizeof job->err, "%s", msg);
        else snprintf(job->err, sizeof job->err, "%s: %s", path, durer_status_string(st));
        return;
    }
    check_translation(job, path);
    memset(&view, 0, sizeof view);
    view.scene = job->scene;
    if (job->have_file) view.file = &job->file;
    view.shadows = a->shadows;
    if (durer_scene_get_camera(job->scene, &view.camera) != DURER_OK) {
        snprintf(job->err, sizeof job->err, "%s: the scene has no camera", path);
        return;
    }
    if (height == 0 && vf_height_for(a->width, view.camera.aspect, &height, job->err, sizeof job->err) != 0) return;
    view.width = (int)a->width;
    view.height = (int)height;
    job->status = VF_EXIT_OK;
    if (vf_run_start(&view, &view, &job->opt, &job->out, job->err, sizeof job->err) != 0) job->status = VF_EXIT_OUTPUT;
}

/* Wait for a started scene, print its line; its VF_EXIT_ code. */
static int finish_scene(scene_job *job, const settings *set)
{
    const char *name = job->name;
    const vf_outcome *o = &job->out;
    char line[512], err[1024];
    int status = job->status;
    if (status == VF_EXIT_OK && vf_run_finish(&job->opt, &job->out, job->err, sizeof job->err) != 0)
        status = VF_EXIT_OUTPUT;
    if (status != VF_EXIT_OK) {
        printf("%s error: %s status=FAIL\n", name, job->err);
        if (set->report &&
            vf_report_add(set->report, name, job->order, NULL, NULL, NULL, NULL, job->err, err, sizeof err) != 0) {
            fprintf(stderr, "durer-verify: %s: report: %s\n", name, err);
            status = vf_exit_combine(status, VF_EXIT_OUTPUT);
        }
    } else {
        if (job->translation[0]) vf_result_translation(&job->out.result, job->translation);
        vf_result_line(&o->result, name, line, sizeof line);
        printf("%s\n", line);
        if (set->args->verbose && !o->mapping.lighting_exact)
            fprintf(stderr, "%s: lighting not exact: %s\n", name, o->mapping.why);
        if (set->args->verbose && !o->result.status_ok) fprintf(stderr, "%s: %s\n", name, o->result.why);
        status = o->result.status_ok ? VF_EXIT_OK : VF_EXIT_FAIL;
        if (set->report &&
            vf_report_add(set->report, name, job->order, &o->durer, &o->pov, &o->result, &o->mapping, NULL, err,
                          sizeof err) != 0) {
            fprintf(stderr, "durer-verify: %s: report: %s\n", name, err);
            status = vf_exit_combine(status, VF_EXIT_OUTPUT);
        }
    }
    if (set->opt.keep && o->folder[0]) fprintf(stderr, "%s: kept %s\n", name, o->folder);
    fflush(stdout);
    vf_outcome_free(&job->out, &job->opt);
    durer_scene_free(job->scene);
    if (job->have_file) vf_structure_free(&job->file);
    return status;
}

int main(int argc, char **argv)
{
    settings set;
    vf_args args;
    char err[1024], line[1024];
    int i, passed = 0, head = 0, running = 0, jobs, status, exit_code = VF_EXIT_OK, row_count = 0;
    scene_job *ring;
    vf_row_plan *rows = NULL;
    memset(&set, 0, sizeof set);
    status = vf_parse_args(argc, argv, VF_THRESHOLDS_FILE, &args, err, sizeof err);
    if (status != VF_EXIT_OK || args.help) {
        if (args.help && status == VF_EXIT_OK) vf_print_help(stdout, VF_THRESHOLDS_FILE);
        else fprintf(stderr, "durer-verify: %s (see durer-verify --help)\n", err);
        free(args.scenes);
        return status;
    }
    if (args.merge_out) {
        status = vf_merge_reports(args.merge_out, (const char *const *)args.scenes, args.scene_count, &passed,
                                  &row_count, err, sizeof err);
        if (status != VF_EXIT_OK) fprintf(stderr, "durer-verify: %s\n", err);
        else printf("report: %s/index.html\n%d passed, %d failed\n", args.merge_out, passed, row_count - passed);
        free(args.scenes);
        if (status == VF_EXIT_OK && passed < row_count) status = VF_EXIT_FAIL;
        return status;
    }
    set.args = &args;
    set.opt.povray = args.povray;
    set.opt.work_dir = args.work_dir;
    set.opt.keep = args.keep;
    jobs = (int)args.jobs;
    status = VF_EXIT_INPUT;
    if (vf_thresholds_load(args.thresholds, &set.opt.thresholds, err, sizeof err) != 0) goto fail;
    status = VF_EXIT_OUTPUT;
    if (args.work_dir && vf_make_dirs(args.work_dir, err, sizeof err) != 0) goto fail;
    if (args.report_dir &&
        !(set.report = vf_report_open(args.report_dir, &set.opt.thresholds, args.link_report, err, sizeof err)))
        goto fail;
    ring = calloc((size_t)jobs, sizeof *ring);
    if (ring && vf_plan_rows(&args, &rows, &row_count, err, sizeof err) != 0) {
        free(ring);
        ring = NULL;
    }
    if (!ring) {
        snprintf(err, sizeof err, "out of memory");
        if (set.report) vf_report_close(set.report, line, sizeof line); /* the first error is the one */
        goto fail;
    }
    for (i = 0; i < row_count; i++) {
        /* Up to `jobs` POV-Ray runs at once; lines come out in order. */
        if (running == jobs) {
            status = finish_scene(&ring[head], &set);
            passed += status == VF_EXIT_OK;
            exit_code = vf_exit_combine(exit_code, status);
            head = (head + 1) % jobs;
            running--;
        }
        start_scene(&ring[(head + running) % jobs], &rows[i], &set);
        running++;
    }
    for (; running > 0; running--, head = (head + 1) % jobs) {
        status = finish_scene(&ring[head], &set);
        passed += status == VF_EXIT_OK;
        exit_code = vf_exit_combine(exit_code, status);
    }
    free(ring);
    free(rows);
    if (set.report) {
        if (vf_report_close(set.report, err, sizeof err) != 0) {
            fprintf(stderr, "durer-verify: report: %s\n", err);
            exit_code = vf_exit_combine(exit_code, VF_EXIT_OUTPUT);
        } else {
            printf("report: %s/index.html\n", args.report_dir);
        }
    }
    printf("%d passed, %d failed\n", passed, row_count - passed);
    free(args.scenes);
    if (fflush(stdout) != 0) {
        perror("durer-verify: stdout");
        exit_code = vf_exit_combine(exit_code, VF_EXIT_OUTPUT);
    }
    return exit_code;
fail:
    fprintf(stderr, "durer-verify: %s\n", err);
    free(args.scenes);
    return status;
}
