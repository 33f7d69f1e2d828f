/* instances.c -- one model placed many times, as a user of the course's
 * format writes it: 32 x 32 Transforms of bunny_5k.obj, each with its own
 * TriangleMesh statement (the format has no instancing statement).  Load
 * and commit are timed in a child process on one thread, so that its peak
 * resident memory is the scene's alone; then the render at 512 x 512.  And
 * the bytes durer_scene_memory counts for 1, 1024 and 65536 objects drawing
 * one mesh (durer_scene_share_mesh). */
#include "bench.h"

#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#define SIDE 32
#define RES 512

/* The scene file: SIDE x SIDE bunnies in a grid, facing the camera. */
static int write_scene(const char *path, const char *obj)
{
    FILE *f = fopen(path, "w");
    int i, j;
    if (!f) return -1;
    fprintf(f,
            "PerspectiveCamera { center 0 0 40 direction 0 0 -1 up 0 1 0 angle 45 }\n"
            "Lights { numLights 1 DirectionalLight { direction -0.3 -1 -0.5 color 1 1 1 } }\n"
            "Background { color 0.1 0.1 0.1 ambientLight 0.2 0.2 0.2 }\n"
            "Materials { numMaterials 1 PhongMaterial { diffuseColor 0.8 0.7 0.6 } }\n"
            "Group { numObjects %d MaterialIndex 0\n",
            SIDE * SIDE);
    for (i = 0; i < SIDE; i++)
        for (j = 0; j < SIDE; j++)
            fprintf(f, "  Transform { Translate %g %g 0 UniformScale 3 TriangleMesh { obj_file %s } }\n",
                    i - (SIDE - 1) / 2.0, j - (SIDE - 1) / 2.0, obj);
    fprintf(f, "}\n");
    return fclose(f) == 0 ? 0 : -1;
}

typedef struct child_figures {
    double load_s, commit_s, render_s;
    long peak_kb;
    size_t bytes, objects;
    int ok;
} child_figures;

/* In the child: load, commit, peak RSS, render on one thread. */
static void measure(const char *path, child_figures *out)
{
    durer_scene *s = durer_scene_create();
    durer_framebuffer fb;
    durer_render_options opt;
    durer_camera cam;
    struct rusage ru;
    double t0 = bench_now();
    memset(out, 0, sizeof *out);
    if (!s || durer_scene_set_build_threads(s, 1) != DURER_OK || durer_scene_load(s, path) != DURER_OK) return;
    out->load_s = bench_now() - t0;
    t0 = bench_now();
    if (durer_scene_commit(s) != DURER_OK) return;
    out->commit_s = bench_now() - t0;
    getrusage(RUSAGE_SELF, &ru);
    out->peak_kb = ru.ru_maxrss;
    out->bytes = durer_scene_memory(s);
    out->objects = durer_scene_object_count(s);
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = RES;
    fb.color = (float *)malloc(sizeof(float) * 3 * RES * RES);
    durer_render_options_default(&opt);
    opt.threads = 1;
    t0 = bench_now();
    out->ok = fb.color && durer_scene_get_camera(s, &cam) == DURER_OK && durer_render(s, &cam, &opt, &fb) == DURER_OK;
    out->render_s = bench_now() - t0;
    free(fb.color);
    durer_scene_free(s);
}

static int in_child(const char *path, child_figures *out)
{
    int fd[2], status;
    pid_t pid;
    if (pipe(fd) != 0) return -1;
    pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        child_figures f;
        close(fd[0]);
        measure(path, &f);
        _exit(write(fd[1], &f, sizeof f) == (ssize_t)sizeof f ? 0 : 1);
    }
    close(fd[1]);
    status = read(fd[0], out, sizeof *out) == (ssize_t)sizeof *out ? 0 : -1;
    close(fd[0]);
    waitpid(pid, NULL, 0);
    return status == 0 && out->ok ? 0 : -1;
}

/* Bytes held, committed, by n objects drawing one mesh. */
static size_t shared_bytes(const bench_mesh *m, size_t n)
{
    durer_scene *s = durer_scene_create();
    uint32_t first;
    size_t k, bytes = 0;
    if (!s) return 0;
    if (durer_scene_add_mesh(s, DURER_ROOT_GROUP, m->v, m->nv, m->idx, m->nt, DURER_DEFAULT_MATERIAL, &first) ==
        DURER_OK) {
        for (k = 1; k < n; k++)
            if (durer_scene_share_mesh(s, DURER_ROOT_GROUP, first, DURER_DEFAULT_MATERIAL, NULL) != DURER_OK) break;
        if (k == n && durer_scene_commit(s) == DURER_OK) bytes = durer_scene_memory(s);
    }
    durer_scene_free(s);
    return bytes;
}

int bench_instances(const char *dir, const char *work)
{
    static const size_t counts[3] = {1, 1024, 65536};
    char obj[1024], scene[1024], abs_obj[2048], cwd[1024];
    child_figures f[3];
    size_t bytes[3];
    bench_mesh m;
    int k, runs = 3;
    double load[3];
    snprintf(obj, sizeof obj, "%s/bunny_5k.obj", dir);
    snprintf(scene, sizeof scene, "%s/bunnies_1024.txt", work);
    /* the scene file lives in work: name the OBJ absolutely */
    if (obj[0] == '/') snprintf(abs_obj, sizeof abs_obj, "%s", obj);
    else snprintf(abs_obj, sizeof abs_obj, "%s/%s", getcwd(cwd, sizeof cwd) ? cwd : ".", obj);
    if (access(abs_obj, R_OK) != 0 || write_scene(scene, abs_obj) != 0) {
        printf("skip instances (%s not found)\n", obj);
        return 0;
    }
    for (k = 0; k < runs; k++) {
        if (in_child(scene, &f[k]) != 0) {
            printf("instances: durer could not load %s\n", scene);
            return 0;
        }
        load[k] = f[k].load_s + f[k].commit_s;
    }
    {
        bench_stat st = bench_stats(load, runs);
        long peak = f[0].peak_kb;
        for (k = 1; k < runs; k++)
            if (f[k].peak_kb > peak) peak = f[k].peak_kb;
        printf("course bunnies_1024 objects=%lu load+commit=%.1fms (%.1f-%.1f) peak_rss=%.1fMB memory=%.1fMB "
               "render%d=%.1fms (one thread)\n",
               (unsigned long)f[0].objects, 1e3 * st.median, 1e3 * st.min, 1e3 * st.max, peak / 1024.0,
               (double)f[0].bytes / (1024.0 * 1024.0), RES, 1e3 * f[0].render_s);
    }
    if (bench_load_obj(&m, obj, "bunny_5k") != 0) return 1;
    for (k = 0; k < 3; k++) bytes[k] = shared_bytes(&m, counts[k]);
    bench_mesh_free(&m);
    printf("instances bunny_5k memory: 1 object %lu B, 1024 objects %lu B (%.1f B per extra), 65536 objects %lu B "
           "(%.1f B per extra)\n",
           (unsigned long)bytes[0], (unsigned long)bytes[1], (double)(bytes[1] - bytes[0]) / 1023.0,
           (unsigned long)bytes[2], (double)(bytes[2] - bytes[0]) / 65535.0);
    return 1;
}
