/* course.c -- every course scene rendered whole by durer (load, OBJ files,
 * commit, durer_render with colour on one thread) against POV-Ray's own
 * "Trace Time" for the same scene, translated to SDL by durer-verify's
 * translator (verify/translate.c) and rendered as its beauty frame
 * (+KFI7 +KFF7) on one thread.  POV-Ray's figure leaves out its parsing;
 * durer's includes everything. */
#include "bench.h"
#include "verify.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int by_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* The course's scene files, sorted (count in *n; free each and the list). */
static char **scene_files(const char *dir, int *n)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char **names = NULL;
    int cap = 0;
    *n = 0;
    if (!d) return NULL;
    while ((e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (strncmp(e->d_name, "scene", 5) != 0 || len < 4 || strcmp(e->d_name + len - 4, ".txt") != 0) continue;
        if (*n == cap) {
            char **grown = (char **)realloc(names, (size_t)(cap = cap ? 2 * cap : 64) * sizeof *names);
            if (!grown) break;
            names = grown;
        }
        names[(*n)++] = strdup(e->d_name);
    }
    closedir(d);
    if (names) qsort(names, (size_t)*n, sizeof *names, by_name);
    return names;
}

/* Seconds for the whole durer render (scene left in *out), or < 0. */
static double durer_whole(const char *path, int res, durer_scene **out, durer_camera *cam)
{
    durer_framebuffer fb;
    durer_render_options opt;
    double t0 = bench_now();
    durer_scene *s = durer_scene_create();
    int ok;
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = res;
    fb.color = (float *)malloc((size_t)res * res * 3 * sizeof *fb.color);
    durer_render_options_default(&opt);
    opt.threads = 1;
    ok = s && fb.color && durer_scene_set_build_threads(s, 1) == DURER_OK && durer_scene_load(s, path) == DURER_OK &&
         durer_scene_commit(s) == DURER_OK &&
         durer_scene_get_camera(s, cam) == DURER_OK && durer_render(s, cam, &opt, &fb) == DURER_OK;
    t0 = bench_now() - t0;
    free(fb.color);
    *out = s;
    return ok ? t0 : -1;
}

/* POV-Ray's trace time in seconds for the scene, or < 0. */
static double povray_time(const durer_scene *s, const durer_camera *cam, int res, const char *work, const char *name)
{
    char pov[1024], log[1024], err[512];
    vf_view view;
    vf_encoding enc;
    vf_mapping map;
    FILE *f;
    int k;
    snprintf(pov, sizeof pov, "%s/%s.pov", work, name);
    snprintf(log, sizeof log, "%s/%s.povray.log", work, name);
    memset(&view, 0, sizeof view);
    view.scene = s;
    view.camera = *cam;
    view.width = view.height = res;
    for (k = 0; k < 3; k++) { /* the position passes' range: unused by the beauty frame */
        enc.lo[k] = -1;
        enc.hi[k] = 1;
    }
    f = fopen(pov, "w");
    if (!f) return -1;
    if (vf_translate(f, &view, &enc, &map, err, sizeof err) != 0) {
        fclose(f);
        fprintf(stderr, "durer-bench: %s: %s\n", name, err);
        return -1;
    }
    if (fclose(f) != 0) return -1;
    return povray_run(pov, log, "+KFI7 +KFF7", res);
}

int bench_course(const char *dir, const char *work, int res, int runs, FILE *csv)
{
    int n, i, k, measured = 0;
    char **names = scene_files(dir, &n);
    double worst = -1;
    if (!names) return 0;
    for (i = 0; i < n; i++) {
        char path[1024], name[256];
        double v[16], pt = -1, rays = (double)res * res;
        durer_camera cam;
        bench_stat ds;
        int ok = 1;
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        snprintf(name, sizeof name, "%.*s", (int)(strlen(names[i]) - 4), names[i]);
        for (k = 0; k <= runs && ok; k++) { /* one warm-up */
            durer_scene *s;
            double t = durer_whole(path, res, &s, &cam);
            ok = t > 0;
            if (k > 0) v[k - 1] = t;
            if (k < runs) durer_scene_free(s);
            else if (ok) {
                pt = povray_time(s, &cam, res, work, name);
                durer_scene_free(s);
            } else durer_scene_free(s);
        }
        if (!ok) {
            printf("course %s: durer could not render it\n", name);
            continue;
        }
        ds = bench_stats(v, runs);
        if (pt <= 0) {
            printf("course %s durer=%.2fms povray=not measured\n", name, 1e3 * ds.median);
            continue;
        }
        printf("course %s res=%d durer=%.2fms (%.2f-%.2f) povray=%.2fms ratio=%.1f\n", name, res, 1e3 * ds.median,
               1e3 * ds.min, 1e3 * ds.max, 1e3 * pt, pt / ds.median);
        /* Mrays/s as the other rows (pixels over the whole durer time) */
        fprintf(csv, "course_%s,0,course,1,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,0,0,0,0,0,1\n", name,
                rays / ds.median / 1e6, rays / ds.max / 1e6, rays / ds.min / 1e6, rays / pt / 1e6, rays / pt / 1e6,
                rays / pt / 1e6, pt / ds.median);
        fflush(csv);
        if (worst < 0 || pt / ds.median < worst) worst = pt / ds.median;
        measured++;
    }
    for (i = 0; i < n; i++) free(names[i]);
    free(names);
    if (measured) printf("course scenes: %d measured, the lowest durer/POV-Ray speed-up %.1fx\n", measured, worst);
    return measured;
}
