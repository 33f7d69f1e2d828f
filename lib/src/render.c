/* render.c -- a camera's rays through every pixel, in tiles over threads.
 * Each pixel depends only on its own absolute index (jitter streams are
 * seeded per pixel of the whole image), so the image is bit-identical for
 * any thread count, and a region's pixels are those of the whole image.
 * Tiles and bundles sit on a grid of the whole image, clipped to the
 * region, so a region casts the same bundles' rays as the whole image. */
#include "camera.h"
#include "cast.h"
#include "scene.h"
#include "shade.h"
#include "threads.h"

#include <string.h>

#define TILE 16
#define BLOCK 4 /* BLOCK^2 <= DR_BUNDLE_MAX */
#define MAX_SAMPLES 64

typedef struct render_job {
    const durer_scene *s;
    const durer_render_options *opt;
    durer_framebuffer *fb;
    dr_camera_frame frame;
    double tmin, tmax;
    int x0, x1, y0, y1; /* the region */
    int tile_x0, tile_y0, tiles_x; /* its first tile, on the whole image's grid */
    double pixels_done; /* of finished tiles; only tile_done (serialised) writes it */
} render_job;

/* splitmix64: a small, well-mixed generator; one stream per pixel. */
static uint64_t mix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static double uniform01(uint64_t *state) { return (double)(mix64(state) >> 11) * (1.0 / 9007199254740992.0); }

/* The options' t range on a camera ray. */
static void clip_ray(const render_job *j, durer_ray *r)
{
    if (!isnan(j->tmin)) r->tmin = j->tmin;
    r->tmax = j->tmax;
}

static void camera_ray(const render_job *j, double px, double py, durer_ray *r)
{
    dr_camera_frame_ray(&j->frame, px, py, r);
    clip_ray(j, r);
}

static durer_color sample(const render_job *j, const durer_ray *r)
{
    durer_hit h;
    if (durer_cast(j->s, r, &h) == DURER_HIT) return dr_shade(j->s, r, &h, j->opt->shadows);
    return j->s->background;
}

/* The surface buffers (all but colour) at pixel idx: hit h, or a miss. */
static void put_surface(const durer_framebuffer *fb, size_t idx, const durer_hit *h, int hit)
{
    if (fb->depth) fb->depth[idx] = hit ? h->t : INFINITY;
    if (fb->object_id) fb->object_id[idx] = hit ? h->object_id : DURER_INVALID_ID;
    if (fb->normal) {
        fb->normal[3 * idx] = hit ? h->normal.x : 0;
        fb->normal[3 * idx + 1] = hit ? h->normal.y : 0;
        fb->normal[3 * idx + 2] = hit ? h->normal.z : 0;
    }
    if (fb->position) {
        fb->position[3 * idx] = hit ? h->point.x : 0;
        fb->position[3 * idx + 1] = hit ? h->point.y : 0;
        fb->position[3 * idx + 2] = hit ? h->point.z : 0;
    }
}

/* Pixel (x, y)'s colour from its n x n supersamples, jittered or not. */
static durer_color supersampled(const render_job *j, int x, int y)
{
    durer_color c = {0, 0, 0};
    int n = j->opt->samples, a, b;
    size_t absolute = (size_t)y * (size_t)j->fb->width + (size_t)x; /* keys the jitter stream */
    uint64_t state = ((uint64_t)j->opt->seed << 32) ^ (uint64_t)absolute;
    durer_ray r;
    mix64(&state);
    for (b = 0; b < n; b++)
        for (a = 0; a < n; a++) {
            double dx = j->opt->jitter ? uniform01(&state) : 0.5;
            double dy = j->opt->jitter ? uniform01(&state) : 0.5;
            durer_color sc;
            camera_ray(j, x + (a + dx) / n, y + (b + dy) / n, &r);
            sc = sample(j, &r);
            c.r += sc.r;
            c.g += sc.g;
            c.b += sc.b;
        }
    c.r /= (double)n * n;
    c.g /= (double)n * n;
    c.b /= (double)n * n;
    return c;
}

static int max_int(int a, int b) { return a > b ? a : b; }
static int min_int(int a, int b) { return a < b ? a : b; }

/* The pixels of tile `task`: [x0, x1) x [y0, y1), clipped to the region. */
static void tile_rect(const render_job *j, int task, int *x0, int *y0, int *x1, int *y1)
{
    int tx = (j->tile_x0 + task % j->tiles_x) * TILE, ty = (j->tile_y0 + task / j->tiles_x) * TILE;
    *x0 = max_int(tx, j->x0);
    *y0 = max_int(ty, j->y0);
    *x1 = min_int(tx + TILE, j->x1);
    *y1 = min_int(ty + TILE, j->y1);
}

/* The first multiple of BLOCK at or before v (v >= 0). */
static int block_start(int v) { return v - v % BLOCK; }

static void render_tile(void *ctx, int task)
{
    const render_job *j = (const render_job *)ctx;
    const durer_framebuffer *fb = j->fb;
    int x0, y0, x1, y1, x, y, bx, by;
    int centre_only = j->opt->samples == 1 && !j->opt->jitter;
    int surfaces = fb->depth || fb->object_id || fb->normal || fb->position;
    tile_rect(j, task, &x0, &y0, &x1, &y1);
    /* Centre rays in blocks of BLOCK x BLOCK pixels, cast as one bundle. */
    for (by = block_start(y0); by < y1; by += BLOCK)
        for (bx = block_start(x0); bx < x1; bx += BLOCK) {
            durer_ray rays[BLOCK * BLOCK];
            durer_hit hits[BLOCK * BLOCK];
            durer_color colors[BLOCK * BLOCK];
            int results[BLOCK * BLOCK], n = 0;
            int xa = max_int(bx, x0), xb = min_int(bx + BLOCK, x1), k;
            for (y = max_int(by, y0); y < by + BLOCK && y < y1; y++) {
                dr_camera_frame_row(&j->frame, xa, xb - xa, y, rays + n);
                for (k = n; k < n + xb - xa; k++) clip_ray(j, &rays[k]);
                n += xb - xa;
            }
            dr_cast_bundle(j->s, rays, n, hits, results, j->opt->shadows);
            /* one sample per pixel, at its centre: the bundle's hits shaded at once */
            if (fb->color && centre_only) dr_shade_bundle(j->s, rays, hits, results, n, j->opt->shadows, colors);
            n = 0;
            for (y = max_int(by, y0); y < by + BLOCK && y < y1; y++) {
                size_t idx = (size_t)(y - j->y0) * (size_t)(j->x1 - j->x0) + (size_t)(xa - j->x0);
                for (x = xa; x < xb; x++, n++, idx++) {
                    durer_color c;
                    if (surfaces) put_surface(fb, idx, &hits[n], results[n] == DURER_HIT);
                    if (!fb->color) continue;
                    c = centre_only ? colors[n] : supersampled(j, x, y);
                    fb->color[3 * idx] = (float)c.r;
                    fb->color[3 * idx + 1] = (float)c.g;
                    fb->color[3 * idx + 2] = (float)c.b;
                }
            }
        }
}

/* Progress counts pixels, not tiles, so that small edge tiles do not make
 * it jump. */
static void tile_done(void *ctx, int task, int finished, int tasks)
{
    render_job *j = (render_job *)ctx;
    int x0, y0, x1, y1;
    if (!j->opt->progress) return;
    tile_rect(j, task, &x0, &y0, &x1, &y1);
    j->pixels_done += (double)(x1 - x0) * (y1 - y0);
    j->opt->progress(j->opt->progress_user,
                     finished == tasks ? 1.0 : j->pixels_done / ((double)(j->x1 - j->x0) * (j->y1 - j->y0)));
}

/* The options' region, all zero meaning the whole image; -1 if it is
 * empty or leaves the image. */
static int settle_region(render_job *j, const durer_render_options *o, int width, int height)
{
    j->x0 = o->region.x0;
    j->x1 = o->region.x1;
    j->y0 = o->region.y0;
    j->y1 = o->region.y1;
    if (!j->x0 && !j->x1 && !j->y0 && !j->y1) {
        j->x1 = width;
        j->y1 = height;
    }
    if (j->x0 < 0 || j->x0 >= j->x1 || j->x1 > width || j->y0 < 0 || j->y0 >= j->y1 || j->y1 > height) return -1;
    j->tile_x0 = j->x0 / TILE;
    j->tile_y0 = j->y0 / TILE;
    j->tiles_x = (j->x1 + TILE - 1) / TILE - j->tile_x0;
    return 0;
}

durer_status durer_render(const durer_scene *s, const durer_camera *camera, const durer_render_options *options,
                          durer_framebuffer *fb)
{
    render_job j;
    durer_render_options defaults;
    int threads, tiles_y;
    if (!s || !camera || !fb) return DURER_ERROR_INVALID_ARGUMENT;
    if (!s->committed) return DURER_ERROR_NOT_COMMITTED;
    if (!options) {
        durer_render_options_default(&defaults);
        options = &defaults;
    }
    if (fb->width <= 0 || fb->height <= 0 || fb->width > 1 << 20 || fb->height > 1 << 20)
        return DURER_ERROR_INVALID_ARGUMENT;
    if (options->samples < 1 || options->samples > MAX_SAMPLES || options->threads < 0)
        return DURER_ERROR_INVALID_ARGUMENT;
    if (isnan(options->tmax) || (!isnan(options->tmin) && options->tmin > options->tmax))
        return DURER_ERROR_INVALID_ARGUMENT;
    if (settle_region(&j, options, fb->width, fb->height) != 0) return DURER_ERROR_INVALID_ARGUMENT;
    if (dr_camera_frame_init(&j.frame, camera, fb->width, fb->height) != DURER_OK) return DURER_ERROR_INVALID_ARGUMENT;
    j.s = s;
    j.opt = options;
    j.fb = fb;
    j.tmin = options->tmin;
    j.tmax = options->tmax;
    j.pixels_done = 0;
    tiles_y = (j.y1 + TILE - 1) / TILE - j.tile_y0;
    threads = options->threads ? options->threads : dr_online_cores();
    return dr_parallel_for(threads, j.tiles_x * tiles_y, render_tile, tile_done, &j);
}
