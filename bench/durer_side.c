/* durer_side.c -- the mesh as a durer scene, traced with durer_cast. */
#include "bench.h"

#include <stdlib.h>
#include <string.h>

int durer_side_build(durer_side *d, const bench_mesh *m, int accel, int threads, int quality)
{
    uint32_t id;
    size_t before;
    double t0;
    memset(d, 0, sizeof *d);
    d->scene = durer_scene_create();
    if (!d->scene || durer_scene_set_option(d->scene, DURER_OPTION_ACCEL, accel) != DURER_OK ||
        durer_scene_set_option(d->scene, DURER_OPTION_BVH_QUALITY, quality) != DURER_OK ||
        durer_scene_set_build_threads(d->scene, threads) != DURER_OK ||
        durer_scene_add_mesh(d->scene, DURER_ROOT_GROUP, m->v, m->nv, m->idx, m->nt, DURER_DEFAULT_MATERIAL, &id) !=
            DURER_OK)
        return -1;
    before = durer_scene_memory(d->scene);
    t0 = bench_now();
    if (durer_scene_commit(d->scene) != DURER_OK) return -1;
    d->build_s = bench_now() - t0;
    d->bytes = durer_scene_memory(d->scene) - before;
    return 0;
}

size_t durer_side_trace(const durer_side *d, const bench_rays *rays, size_t begin, size_t end)
{
    durer_hit h;
    size_t k, hits = 0;
    for (k = begin; k < end; k++) hits += durer_cast(d->scene, &rays->r[k], &h) == DURER_HIT;
    return hits;
}

size_t bench_trace_durer(void *job, size_t begin, size_t end)
{
    const bench_trace_job *j = (const bench_trace_job *)job;
    return durer_side_trace(j->d, j->rays, begin, end);
}

double durer_side_render(durer_side *d, const durer_camera *cam, int res, int threads)
{
    durer_render_options opt;
    durer_framebuffer fb;
    double t0;
    memset(&fb, 0, sizeof fb);
    fb.width = fb.height = res;
    fb.depth = (double *)malloc((size_t)res * res * sizeof *fb.depth);
    if (!fb.depth) return -1;
    durer_render_options_default(&opt);
    opt.threads = threads;
    t0 = bench_now();
    if (durer_render(d->scene, cam, &opt, &fb) != DURER_OK) t0 = bench_now() + 1;
    t0 = bench_now() - t0;
    free(fb.depth);
    return t0;
}

/* The caller's buffers exist already: their making and first touch are not the stream's. */
static int stream_buffers(durer_side *d, size_t n)
{
    if (n <= d->cap) return 0;
    free(d->rays);
    free(d->hits);
    free(d->results);
    d->rays = (durer_ray *)calloc(n, sizeof *d->rays);
    d->hits = (durer_hit *)calloc(n, sizeof *d->hits);
    d->results = (int *)calloc(n, sizeof *d->results);
    d->cap = d->rays && d->hits && d->results ? n : 0;
    if (!d->cap) return -1;
    memset(d->rays, 0, n * sizeof *d->rays);
    memset(d->hits, 0, n * sizeof *d->hits);
    memset(d->results, 0, n * sizeof *d->results);
    return 0;
}

double durer_side_stream(durer_side *d, const durer_camera *cam, int res, int threads)
{
    size_t n = (size_t)res * res, k;
    durer_stream_options opt;
    double t0;
    if (stream_buffers(d, n) != 0) return -1;
    durer_stream_options_default(&opt);
    opt.threads = threads;
    t0 = bench_now();
    for (k = 0; k < n; k++)
        durer_camera_ray(cam, res, res, (double)(k % (size_t)res) + 0.5, (double)(k / (size_t)res) + 0.5, &d->rays[k]);
    if (durer_cast_stream(d->scene, d->rays, n, d->hits, d->results, &opt) != DURER_OK) t0 = bench_now() + 1;
    return bench_now() - t0;
}

void durer_side_free(durer_side *d)
{
    free(d->rays);
    free(d->hits);
    free(d->results);
    d->rays = NULL;
    d->hits = NULL;
    d->results = NULL;
    d->cap = 0;
    durer_scene_free(d->scene);
    d->scene = NULL;
}
