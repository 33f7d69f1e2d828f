/* world.c -- many instances under the lecture's two options: Option 2
 * (DURER_TRANSFORM_UNNORMALIZED, the default: one mesh and its structure,
 * each ray mapped into object space) and Option 1
 * (DURER_TRANSFORM_WORLD_SPACE: a world copy of the mesh per instance, no
 * mapping per ray).  4096 instances of the course's bunny_200 (a 64 x 64
 * field, each turned and scaled), 1024, 256 and 64 of it (where the
 * copies begin to fit in cache), and 64 of bunny_40k: commit time,
 * durer_scene_memory, and Mrays/s on one thread for camera rays (coherent)
 * and rays across the field (incoherent); against Embree in the same run,
 * with its own instancing and over flattened copies.  Prints one line per
 * scene and method. */
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct field {
    const char *name;
    const char *obj;
    int side; /* side x side instances */
} field;

/* Instance k of a side x side field: turned about the up axis, scaled by
 * 0.8 .. 1.2, on a grid of pitch `pitch` over the ground (the other two
 * axes). */
static void placement(const bench_mesh *m, int side, int k, double pitch, double *xf)
{
    double a = 2.399963 * k, s = 0.8 + 0.4 * fmod(0.618034 * k, 1.0), c = cos(a) * s, n = sin(a) * s;
    int up = m->up == 2 ? 2 : 1, p = 0, q = up == 2 ? 1 : 2;
    memset(xf, 0, 16 * sizeof *xf);
    xf[4 * up + up] = s;
    xf[4 * p + p] = c;
    xf[4 * p + q] = -n;
    xf[4 * q + p] = n;
    xf[4 * q + q] = c;
    xf[4 * p + 3] = pitch * (k % side - (side - 1) / 2.0);
    xf[4 * q + 3] = pitch * (k / side - (side - 1) / 2.0);
    xf[15] = 1;
}

/* The field's bounds as a mesh of its eight corners, for
 * the workloads' camera and ray makers. */
static void bounds_mesh(const bench_mesh *m, const double *xf, size_t n, bench_mesh *out)
{
    durer_box b = bench_mesh_bounds(m), w;
    size_t k;
    int c;
    w.min.x = w.min.y = w.min.z = INFINITY;
    w.max.x = w.max.y = w.max.z = -INFINITY;
    for (k = 0; k < n; k++)
        for (c = 0; c < 8; c++) {
            const double *x = xf + 16 * k;
            durer_vec3 p, q;
            p.x = c & 1 ? b.max.x : b.min.x;
            p.y = c & 2 ? b.max.y : b.min.y;
            p.z = c & 4 ? b.max.z : b.min.z;
            q.x = x[0] * p.x + x[1] * p.y + x[2] * p.z + x[3];
            q.y = x[4] * p.x + x[5] * p.y + x[6] * p.z + x[7];
            q.z = x[8] * p.x + x[9] * p.y + x[10] * p.z + x[11];
            w.min.x = fmin(w.min.x, q.x), w.min.y = fmin(w.min.y, q.y), w.min.z = fmin(w.min.z, q.z);
            w.max.x = fmax(w.max.x, q.x), w.max.y = fmax(w.max.y, q.y), w.max.z = fmax(w.max.z, q.z);
        }
    memset(out, 0, sizeof *out);
    out->v = (durer_vec3 *)malloc(8 * sizeof *out->v);
    out->nv = out->v ? 8 : 0;
    for (c = 0; c < (int)out->nv; c++) {
        out->v[c].x = c & 1 ? w.max.x : w.min.x;
        out->v[c].y = c & 2 ? w.max.y : w.min.y;
        out->v[c].z = c & 4 ? w.max.z : w.min.z;
    }
    /* one degenerate triangle from the low corner to the high one: the bounds */
    out->idx = (uint32_t *)malloc(3 * sizeof *out->idx);
    if (out->idx) {
        out->idx[0] = 0;
        out->idx[1] = out->idx[2] = 7;
        out->nt = 1;
    }
    out->up = m->up;
}

static durer_scene *build(const bench_mesh *m, const double *xf, size_t n, int method, double *commit_s)
{
    durer_scene *s = durer_scene_create();
    uint32_t g, id;
    size_t k;
    double t0;
    if (!s || durer_scene_set_option(s, DURER_OPTION_TRANSFORM_METHOD, method) != DURER_OK ||
        durer_scene_add_group(s, &g) != DURER_OK ||
        durer_scene_add_mesh(s, g, m->v, m->nv, m->idx, m->nt, DURER_DEFAULT_MATERIAL, &id) != DURER_OK) {
        durer_scene_free(s);
        return NULL;
    }
    for (k = 0; k < n; k++)
        if (durer_scene_add_instance(s, DURER_ROOT_GROUP, g, xf + 16 * k, NULL) != DURER_OK) {
            durer_scene_free(s);
            return NULL;
        }
    t0 = bench_now();
    if (durer_scene_commit(s) != DURER_OK) {
        durer_scene_free(s);
        return NULL;
    }
    *commit_s = bench_now() - t0;
    return s;
}

/* Mrays/s, median of runs, one thread. */
static double speed(bench_range_fn fn, bench_trace_job *j, const bench_rays *rays, int runs, size_t *hits)
{
    double t[8];
    int r;
    j->rays = rays;
    for (r = 0; r < runs; r++) t[r] = bench_parallel(1, rays->n, fn, j, hits);
    return rays->n / bench_stats(t, runs).median / 1e6;
}

static void run_field(const char *dir, const field *f, int quick)
{
    char path[1024];
    bench_mesh m, box;
    bench_rays rays[2];
    double *xf, pitch;
    durer_box b;
    size_t n = (size_t)f->side * f->side, k, hits;
    int method, runs = quick ? 1 : 3, kind;
    double durer_mrays[2][2], durer_commit[2], embree_mrays[2][2], embree_build[2];
    size_t durer_bytes[2], embree_bytes[2];
    static const char *const kinds[2] = {"coherent", "incoherent"};
    snprintf(path, sizeof path, "%s/%s", dir, f->obj);
    if (bench_load_obj(&m, path, f->obj) != 0) {
        printf("skip world %s (%s not found)\n", f->name, path);
        return;
    }
    b = bench_mesh_bounds(&m);
    pitch = 1.3 * fmax(b.max.x - b.min.x, fmax(b.max.y - b.min.y, b.max.z - b.min.z));
    xf = (double *)malloc(16 * n * sizeof *xf);
    if (!xf) return;
    for (k = 0; k < n; k++) placement(&m, f->side, (int)k, pitch, xf + 16 * k);
    bounds_mesh(&m, xf, n, &box);
    if (bench_coherent_rays(&box, quick ? 256 : 512, &rays[0]) != 0 ||
        bench_incoherent_rays(&box, quick ? (size_t)1 << 15 : (size_t)1 << 17, 7, &rays[1]) != 0) {
        printf("world %s: out of memory for the rays\n", f->name);
        return;
    }
    for (method = 0; method < 2; method++) {
        durer_side d;
        bench_trace_job j;
        memset(&d, 0, sizeof d);
        d.scene = build(&m, xf, n, method ? DURER_TRANSFORM_WORLD_SPACE : DURER_TRANSFORM_UNNORMALIZED,
                        &durer_commit[method]);
        if (!d.scene) {
            printf("world %s: durer could not build it\n", f->name);
            return;
        }
        durer_bytes[method] = durer_scene_memory(d.scene);
        j.d = &d;
        for (kind = 0; kind < 2; kind++)
            durer_mrays[method][kind] = speed(bench_trace_durer, &j, &rays[kind], runs, &hits);
        durer_side_free(&d);
    }
    for (method = 0; method < 2; method++) {
        embree_peer *e = embree_build_instances(&m, xf, n, method, &embree_build[method], &embree_bytes[method]);
        bench_trace_job j;
        if (!e) {
            printf("world %s: Embree could not build it\n", f->name);
            return;
        }
        j.e = e;
        for (kind = 0; kind < 2; kind++) {
            embree_set_rays(e, &rays[kind]);
            embree_mrays[method][kind] = speed(bench_trace_embree, &j, &rays[kind], runs, &hits);
        }
        embree_free(e);
    }
    for (method = 0; method < 2; method++) {
        printf("world %s %s instances=%lu triangles=%lu commit=%.1fms memory=%.1fMB", f->name,
               method ? "option1-world" : "option2-object", (unsigned long)n, (unsigned long)(n * m.nt),
               1e3 * durer_commit[method], durer_bytes[method] / 1048576.0);
        for (kind = 0; kind < 2; kind++)
            printf(" %s=%.2fMrays/s (embree instanced x%.2f, flattened x%.2f)", kinds[kind], durer_mrays[method][kind],
                   durer_mrays[method][kind] / embree_mrays[0][kind],
                   durer_mrays[method][kind] / embree_mrays[1][kind]);
        printf("\n");
    }
    for (method = 0; method < 2; method++)
        printf("world %s embree-%s build=%.1fms memory=%.1fMB coherent=%.2fMrays/s incoherent=%.2fMrays/s\n", f->name,
               method ? "flattened" : "instanced", 1e3 * embree_build[method], embree_bytes[method] / 1048576.0,
               embree_mrays[method][0], embree_mrays[method][1]);
    bench_rays_free(&rays[0]);
    bench_rays_free(&rays[1]);
    bench_mesh_free(&box);
    bench_mesh_free(&m);
    free(xf);
}

int bench_world(const char *dir, int quick)
{
    static const field fields[] = {{"bunny_200x4096", "bunny_200.obj", 64},
                                   {"bunny_200x1024", "bunny_200.obj", 32},
                                   {"bunny_200x256", "bunny_200.obj", 16},
                                   {"bunny_200x64", "bunny_200.obj", 8},
                                   {"bunny_40kx64", "bunny_40k.obj", 8}};
    size_t k;
    for (k = 0; k < sizeof fields / sizeof *fields; k++) run_field(dir, &fields[k], quick);
    return 1;
}
