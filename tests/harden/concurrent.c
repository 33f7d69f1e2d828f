/* concurrent.c -- one committed scene shared by many threads, built with
 * -fsanitize=thread by mk/harden.mk (any data race fails the run).
 *
 *  1. durer_render with 8 threads equals the single-threaded render, bit
 *     for bit (colour with jittered samples and shadows, depth, normal, id).
 *  2. 8 threads cast and occlude the same rays at once; every answer
 *     equals the one the main thread got alone.
 *  3. Both at once: a render with 4 threads while 4 threads cast.
 *
 * Usage: concurrent SCENE.  Prints "concurrent: N passed, N failed". */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "durer.h"

#define W 48
#define H 40
#define RAYS 3000
#define CASTERS 8

static int passed, failed;

static void check(int ok, const char *what)
{
    if (ok) {
        passed++;
    } else {
        failed++;
        printf("FAILED: %s\n", what);
    }
}

typedef struct image {
    float color[W * H * 3];
    double depth[W * H], normal[W * H * 3];
    uint32_t id[W * H];
} image;

static durer_status render(const durer_scene *s, int threads, image *img)
{
    durer_camera cam;
    durer_render_options o;
    durer_framebuffer fb;
    if (durer_scene_get_camera(s, &cam) != DURER_OK) return DURER_ERROR_INVALID_ARGUMENT;
    durer_render_options_default(&o);
    o.threads = threads;
    o.samples = 2;
    o.jitter = 1;
    o.seed = 7;
    o.shadows = 1;
    memset(&fb, 0, sizeof fb);
    fb.width = W;
    fb.height = H;
    fb.color = img->color;
    fb.depth = img->depth;
    fb.normal = img->normal;
    fb.object_id = img->id;
    return durer_render(s, &cam, &o, &fb);
}

static int same_image(const image *a, const image *b)
{
    return memcmp(a->color, b->color, sizeof a->color) == 0 && memcmp(a->depth, b->depth, sizeof a->depth) == 0 &&
           memcmp(a->normal, b->normal, sizeof a->normal) == 0 && memcmp(a->id, b->id, sizeof a->id) == 0;
}

/* ------------------------------------------------------------------ rays */

typedef struct answer {
    int cast, occluded;
    durer_hit hit;
} answer;

static durer_ray rays[RAYS];
static answer expected[RAYS];

/* Rays from points around the scene's bounds toward points inside it. */
static void make_rays(const durer_scene *s)
{
    durer_box b;
    uint64_t state = 12345;
    int k, j;
    durer_scene_bounds(s, &b);
    for (k = 0; k < RAYS; k++) {
        double u[6];
        for (j = 0; j < 6; j++) {
            state = state * 6364136223846793005ull + 1442695040888963407ull;
            u[j] = (double)(state >> 11) / 9007199254740992.0;
        }
        rays[k].origin.x = b.min.x - 2 + u[0] * (b.max.x - b.min.x + 4);
        rays[k].origin.y = b.min.y - 2 + u[1] * (b.max.y - b.min.y + 4);
        rays[k].origin.z = b.min.z - 2 + u[2] * (b.max.z - b.min.z + 4);
        rays[k].direction.x = b.min.x + u[3] * (b.max.x - b.min.x) - rays[k].origin.x;
        rays[k].direction.y = b.min.y + u[4] * (b.max.y - b.min.y) - rays[k].origin.y;
        rays[k].direction.z = b.min.z + u[5] * (b.max.z - b.min.z) - rays[k].origin.z;
        rays[k].tmin = k % 3 == 0 ? -INFINITY : 0;
        rays[k].tmax = k % 5 == 0 ? 0.5 : INFINITY;
    }
}

static void answer_of(const durer_scene *s, int k, answer *a)
{
    memset(a, 0, sizeof *a);
    a->cast = durer_cast(s, &rays[k], &a->hit);
    a->occluded = durer_occluded(s, &rays[k]);
}

static int same_answer(const answer *a, const answer *b)
{
    if (a->cast != b->cast || a->occluded != b->occluded) return 0;
    if (a->cast != DURER_HIT) return 1;
    return a->hit.t == b->hit.t && a->hit.object_id == b->hit.object_id &&
           a->hit.primitive_index == b->hit.primitive_index && a->hit.instance_id == b->hit.instance_id &&
           a->hit.normal.x == b->hit.normal.x && a->hit.normal.y == b->hit.normal.y &&
           a->hit.normal.z == b->hit.normal.z && a->hit.u == b->hit.u && a->hit.v == b->hit.v;
}

typedef struct caster {
    pthread_t thread;
    const durer_scene *s;
    int first; /* each thread starts at its own ray and wraps around */
    int mismatches;
} caster;

static void *cast_all(void *arg)
{
    caster *c = (caster *)arg;
    int i;
    for (i = 0; i < RAYS; i++) {
        int k = (c->first + i) % RAYS;
        answer a;
        answer_of(c->s, k, &a);
        if (!same_answer(&a, &expected[k])) c->mismatches++;
    }
    return NULL;
}

typedef struct renderer {
    pthread_t thread;
    const durer_scene *s;
    image *img;
    durer_status st;
} renderer;

static void *render_thread(void *arg)
{
    renderer *r = (renderer *)arg;
    r->st = render(r->s, 4, r->img);
    return NULL;
}

/* Start n casters, and a renderer if rd; join them; 1 if all agreed. */
static int run_casters(const durer_scene *s, int n, renderer *rd)
{
    caster c[CASTERS];
    int k, started = 0, bad = 0;
    if (rd && pthread_create(&rd->thread, NULL, render_thread, rd) != 0) return 0;
    for (k = 0; k < n; k++) {
        c[k].s = s;
        c[k].first = k * (RAYS / n);
        c[k].mismatches = 0;
        if (pthread_create(&c[k].thread, NULL, cast_all, &c[k]) != 0) break;
        started++;
    }
    for (k = 0; k < started; k++) {
        pthread_join(c[k].thread, NULL);
        bad += c[k].mismatches;
    }
    if (rd) pthread_join(rd->thread, NULL);
    return started == n && bad == 0;
}

int main(int argc, char **argv)
{
    static image one, many, during;
    durer_scene *s;
    renderer rd;
    int k, hits = 0;
    if (argc != 2) {
        fprintf(stderr, "usage: concurrent SCENE\n");
        return 2;
    }
    s = durer_scene_create();
    if (!s || durer_scene_load(s, argv[1]) != DURER_OK || durer_scene_commit(s) != DURER_OK) {
        printf("cannot use %s: %s\n0 passed, 1 failed\n", argv[1], s ? durer_scene_error(s) : "out of memory");
        durer_scene_free(s);
        return 1;
    }

    check(render(s, 1, &one) == DURER_OK, "render with 1 thread");
    check(render(s, 8, &many) == DURER_OK, "render with 8 threads");
    check(same_image(&one, &many), "8 threads render what 1 thread renders");

    make_rays(s);
    for (k = 0; k < RAYS; k++) {
        answer_of(s, k, &expected[k]);
        hits += expected[k].cast == DURER_HIT;
    }
    check(hits > RAYS / 4 && hits < RAYS, "the rays both hit and miss");
    check(run_casters(s, CASTERS, NULL), "8 threads casting agree with 1");

    rd.s = s;
    rd.img = &during;
    rd.st = DURER_ERROR_INVALID_ARGUMENT;
    check(run_casters(s, 4, &rd), "4 threads casting during a render agree with 1");
    check(rd.st == DURER_OK && same_image(&one, &during), "a render during casts is the same image");

    durer_scene_free(s);
    printf("concurrent: %d passed, %d failed\n", passed, failed);
    return failed != 0;
}
