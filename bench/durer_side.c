/* durer_side.c -- the mesh as a durer scene, traced with durer_cast. */
#include "bench.h"

#include <stdlib.h>
#include <string.h>

int durer_side_build(durer_side *d, const bench_mesh *m, int accel)
{
    uint32_t id;
    size_t before;
    double t0;
    memset(d, 0, sizeof *d);
    d->scene = durer_scene_create();
    if (!d->scene || durer_scene_set_option(d->scene, DURER_OPTION_ACCEL, accel) != DURER_OK ||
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

double durer_side_render(const durer_side *d, const durer_camera *cam, int res, int threads)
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

void durer_side_free(durer_side *d)
{
    durer_scene_free(d->scene);
    d->scene = NULL;
}
