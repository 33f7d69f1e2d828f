/* stream.c -- durer_cast_stream and durer_occluded_stream: rays in any
 * order, sorted into coherent runs, cast in bundles over threads.
 *
 * Rays are taken in blocks of BLOCK.  Each ray gets a key: its direction's
 * octant, then the Morton code of its origin (quantised in the block's
 * origin bounds) and of its direction (over its largest component); an
 * LSD radix sort, stable, orders the block by key.  Consecutive runs of
 * BUNDLE rays in that order then go to dr_cast_bundle (accel/bundle.c),
 * which gives every ray durer_cast's answer whether or not the run can be
 * one bundle, so the order only changes speed, never an answer. */
#include "cast.h"
#include "threads.h"

#include <math.h>
#include <string.h>

enum {
    BLOCK = 65536,     /* rays sorted together */
    BUNDLE = 16,       /* rays per bundle (<= DR_BUNDLE_MAX) */
    TASK = 64 * BUNDLE /* rays per thread task */
};
#define KEY_BITS 48 /* octant 3, origin 3 x 8, direction 3 x 7 */

void durer_stream_options_default(durer_stream_options *o)
{
    if (o) memset(o, 0, sizeof *o);
}

/* The 10 low bits of v spread to every third bit (Morton's interleave). */
static uint64_t spread3(uint32_t v)
{
    uint64_t x = v & 0x3FFu;
    x = (x | x << 16) & 0x30000FFull;
    x = (x | x << 8) & 0x300F00Full;
    x = (x | x << 4) & 0x30C30C3ull;
    x = (x | x << 2) & 0x9249249ull;
    return x;
}

/* x in [lo, lo + 1 / scale] to 0 .. 2^bits - 1 (anything else clamped). */
static uint32_t quantise(double x, double lo, double scale, int bits)
{
    double q = (x - lo) * scale * (double)(1u << bits);
    uint32_t top = (1u << bits) - 1;
    if (!(q > 0)) return 0; /* and NaN */
    return q >= top ? top : (uint32_t)q;
}

static int finite3(durer_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }

static uint64_t ray_key(const durer_ray *r, const double lo[3], const double scale[3])
{
    durer_vec3 d = r->direction;
    double m = fmax(fabs(d.x), fmax(fabs(d.y), fabs(d.z)));
    uint64_t octant = (uint64_t)(signbit(d.x) != 0) << 2 | (uint64_t)(signbit(d.y) != 0) << 1 | (signbit(d.z) != 0);
    uint64_t origin = 0, dir = 0;
    if (!finite3(r->origin) || !finite3(d) || !(m > 0)) return 0; /* a bad ray: durer_cast says so */
    origin = spread3(quantise(r->origin.x, lo[0], scale[0], 8)) << 2 |
             spread3(quantise(r->origin.y, lo[1], scale[1], 8)) << 1 | spread3(quantise(r->origin.z, lo[2], scale[2], 8));
    dir = spread3(quantise(d.x / m, -1, 0.5, 7)) << 2 | spread3(quantise(d.y / m, -1, 0.5, 7)) << 1 |
          spread3(quantise(d.z / m, -1, 0.5, 7));
    return octant << 45 | origin << 21 | dir;
}

/* The order of rays[0 .. n) by key: order[] (of the two buffers, the one
 * returned). */
static uint32_t *sort_block(const durer_ray *rays, uint32_t n, uint64_t *keys[2], uint32_t *order[2])
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, scale[3];
    uint32_t i;
    int k, pass, from = 0;
    for (i = 0; i < n; i++) {
        const durer_vec3 o = rays[i].origin;
        double c[3];
        if (!finite3(o)) continue;
        c[0] = o.x;
        c[1] = o.y;
        c[2] = o.z;
        for (k = 0; k < 3; k++) {
            lo[k] = c[k] < lo[k] ? c[k] : lo[k];
            hi[k] = c[k] > hi[k] ? c[k] : hi[k];
        }
    }
    for (k = 0; k < 3; k++) scale[k] = hi[k] > lo[k] && isfinite(hi[k] - lo[k]) ? 1 / (hi[k] - lo[k]) : 0;
    for (i = 0; i < n; i++) {
        keys[0][i] = ray_key(&rays[i], lo, scale);
        order[0][i] = i;
    }
    for (pass = 0; pass < KEY_BITS / 8; pass++) {
        uint32_t count[256] = {0}, at = 0;
        int shift = 8 * pass, to = 1 - from, b;
        for (i = 0; i < n; i++) count[keys[from][i] >> shift & 255]++;
        if (count[keys[from][0] >> shift & 255] == n) continue; /* one digit: nothing moves */
        for (b = 0; b < 256; b++) {
            uint32_t c = count[b];
            count[b] = at;
            at += c;
        }
        for (i = 0; i < n; i++) {
            uint32_t j = count[keys[from][i] >> shift & 255]++;
            keys[to][j] = keys[from][i];
            order[to][j] = order[from][i];
        }
        from = to;
    }
    return order[from];
}

typedef struct stream_job {
    const durer_scene *s;
    const durer_ray *rays; /* the block's */
    const uint32_t *order;
    uint32_t n;
    durer_hit *hits; /* NULL: occlusion */
    int *results;
} stream_job;

/* As dr_hit_publish, member by member, so that the caller's padding stays as it was. */
static void copy_hit(durer_hit *to, const durer_hit *from)
{
    to->t = from->t;
    to->object_id = from->object_id;
    to->primitive_index = from->primitive_index;
    to->instance_id = from->instance_id;
    to->material_id = from->material_id;
    to->point = from->point;
    to->normal = from->normal;
    to->u = from->u;
    to->v = from->v;
    to->front_face = from->front_face;
    to->point_error = from->point_error;
}

static void stream_task(void *ctx, int task)
{
    const stream_job *j = (const stream_job *)ctx;
    uint32_t begin = (uint32_t)task * TASK, end = begin + TASK < j->n ? begin + TASK : j->n, b, i;
    for (b = begin; b < end; b += BUNDLE) {
        durer_ray rays[BUNDLE];
        durer_hit hits[BUNDLE];
        int results[BUNDLE], m = (int)(end - b < BUNDLE ? end - b : BUNDLE), k;
        if (!j->hits) {
            for (i = b; i < b + (uint32_t)m; i++) j->results[j->order[i]] = durer_occluded(j->s, &j->rays[j->order[i]]);
            continue;
        }
        for (k = 0; k < m; k++) rays[k] = j->rays[j->order[b + k]];
        dr_cast_bundle(j->s, rays, m, hits, results, 1); /* with point_error, as durer_cast */
        for (k = 0; k < m; k++) {
            uint32_t at = j->order[b + k];
            j->results[at] = results[k];
            if (results[k] == DURER_HIT) copy_hit(&j->hits[at], &hits[k]);
            else if (results[k] == DURER_MISS) j->hits[at].t = INFINITY; /* as durer_cast tells a miss */
        }
    }
}

static durer_status stream(const durer_scene *s, const durer_ray *rays, size_t n, durer_hit *hits, int *results,
                           const durer_stream_options *options)
{
    const durer_allocator *a;
    durer_stream_options defaults;
    uint64_t *keys[2];
    uint32_t *order[2];
    size_t block = n < BLOCK ? n : BLOCK, size, done;
    void *memory;
    int threads;
    if (!s) return DURER_ERROR_INVALID_ARGUMENT;
    if (!s->committed) return DURER_ERROR_NOT_COMMITTED;
    if (!options) {
        durer_stream_options_default(&defaults);
        options = &defaults;
    }
    if (options->threads < 0) return DURER_ERROR_INVALID_ARGUMENT;
    if (n == 0) return DURER_OK;
    if (!rays || !results) return DURER_ERROR_INVALID_ARGUMENT;
    threads = options->threads ? options->threads : dr_online_cores();
    /* The scene is const here: its allocator is called directly, as CSG
     * spans do (shapes/spans.c), and the scene's count is left alone. */
    a = &s->alloc;
    size = block * 2 * (sizeof(uint64_t) + sizeof(uint32_t));
    memory = a->alloc(a->user, size);
    if (!memory) return DURER_ERROR_OUT_OF_MEMORY;
    keys[0] = (uint64_t *)memory;
    keys[1] = keys[0] + block;
    order[0] = (uint32_t *)(keys[1] + block);
    order[1] = order[0] + block;
    for (done = 0; done < n; done += block) {
        stream_job j;
        uint32_t m = (uint32_t)(n - done < block ? n - done : block);
        j.s = s;
        j.rays = rays + done;
        j.order = sort_block(j.rays, m, keys, order);
        j.n = m;
        j.hits = hits ? hits + done : NULL;
        j.results = results + done;
        dr_parallel_for(threads, (int)((m + TASK - 1) / TASK), stream_task, NULL, &j);
    }
    a->free(a->user, memory, size);
    return DURER_OK;
}

durer_status durer_cast_stream(const durer_scene *s, const durer_ray *rays, size_t n, durer_hit *hits, int *results,
                               const durer_stream_options *options)
{
    if (n > 0 && !hits) return DURER_ERROR_INVALID_ARGUMENT;
    return stream(s, rays, n, hits, results, options);
}

durer_status durer_occluded_stream(const durer_scene *s, const durer_ray *rays, size_t n, int *results,
                                   const durer_stream_options *options)
{
    return stream(s, rays, n, NULL, results, options);
}
