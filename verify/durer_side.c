/* durer_side.c -- durer's own view of a scene: durer_render for the hit
 * buffers and the image, durer_cast for what the framebuffer does not hold
 * (the instance and the CSG leaf), and single rays for the edge probes. */
#include "verify.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static float clamp01(double v) { return v < 0 ? 0.0f : v > 1 ? 1.0f : (float)v; }

/* The CSG leaf of a hit, or DURER_INVALID_ID when the object is no CSG. */
static uint32_t csg_leaf(const durer_scene *s, const durer_hit *h)
{
    durer_object_info info;
    if (durer_scene_get_object(s, h->object_id, &info) != DURER_OK || info.type != DURER_OBJECT_CSG)
        return DURER_INVALID_ID;
    return h->primitive_index;
}

/* durer's normal as it is (the geometric one, never turned toward the
 * ray), and whether the ray meets the side it points to. */
static void oriented_normal(const durer_vec3 *n, const durer_vec3 *d, double out[3], unsigned char *front)
{
    out[0] = n->x;
    out[1] = n->y;
    out[2] = n->z;
    *front = n->x * d->x + n->y * d->y + n->z * d->z < 0;
}

static void set_miss(vf_image *im, size_t p)
{
    im->ids[p].object = im->ids[p].instance = im->ids[p].leaf = DURER_INVALID_ID;
    memset(im->position + 3 * p, 0, 3 * sizeof(double));
    memset(im->normal + 3 * p, 0, 3 * sizeof(double));
    im->front[p] = 0;
    im->depth[p] = INFINITY;
}

int vf_durer_sample(const vf_view *v, double px, double py, vf_image *out)
{
    durer_ray ray;
    durer_hit hit;
    durer_color c;
    int rc;
    if (durer_camera_ray(&v->camera, v->width, v->height, px, py, &ray) != DURER_OK) return -1;
    rc = durer_cast(v->scene, &ray, &hit);
    if (rc < 0) return -1;
    if (rc == DURER_MISS) {
        set_miss(out, 0);
        c = durer_scene_get_background(v->scene);
    } else {
        out->ids[0].object = hit.object_id;
        out->ids[0].instance = hit.instance_id;
        out->ids[0].leaf = csg_leaf(v->scene, &hit);
        out->position[0] = hit.point.x;
        out->position[1] = hit.point.y;
        out->position[2] = hit.point.z;
        oriented_normal(&hit.normal, &ray.direction, out->normal, out->front);
        out->depth[0] = hit.t;
        if (durer_shade(v->scene, &ray, &hit, v->shadows, &c) != DURER_OK) return -1;
    }
    out->color[0] = clamp01(c.r);
    out->color[1] = clamp01(c.g);
    out->color[2] = clamp01(c.b);
    return 0;
}

int vf_durer_render(const vf_view *v, vf_image *out, char *err, size_t err_size)
{
    size_t n = (size_t)v->width * (size_t)v->height, p;
    durer_framebuffer fb;
    durer_render_options opt;
    uint32_t *object_id = malloc(n * sizeof *object_id);
    durer_status st;
    int i, j;
    if (!object_id || vf_image_alloc(out, v->width, v->height) != 0) {
        free(object_id);
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    memset(&fb, 0, sizeof fb);
    fb.width = v->width;
    fb.height = v->height;
    fb.color = out->color;
    fb.depth = out->depth;
    fb.normal = out->normal;
    fb.position = out->position;
    fb.object_id = object_id;
    durer_render_options_default(&opt);
    opt.shadows = v->shadows;
    st = durer_render(v->scene, &v->camera, &opt, &fb);
    if (st != DURER_OK) {
        free(object_id);
        snprintf(err, err_size, "durer_render: %s", durer_status_string(st));
        return -1;
    }
    for (j = 0; j < v->height; j++)
        for (i = 0; i < v->width; i++) {
            durer_ray ray;
            durer_hit hit;
            p = (size_t)j * (size_t)v->width + (size_t)i;
            out->color[3 * p] = clamp01(out->color[3 * p]);
            out->color[3 * p + 1] = clamp01(out->color[3 * p + 1]);
            out->color[3 * p + 2] = clamp01(out->color[3 * p + 2]);
            if (object_id[p] == DURER_INVALID_ID) {
                set_miss(out, p);
                continue;
            }
            /* The framebuffer's ray is the pixel centre's; cast it again for
             * the instance, the leaf and the side met. */
            durer_camera_ray(&v->camera, v->width, v->height, i + 0.5, j + 0.5, &ray);
            if (durer_cast(v->scene, &ray, &hit) != DURER_HIT || hit.object_id != object_id[p]) {
                free(object_id);
                snprintf(err, err_size, "pixel (%d,%d): durer_cast disagrees with durer_render", i, j);
                return -1;
            }
            out->ids[p].object = object_id[p];
            out->ids[p].instance = hit.instance_id;
            out->ids[p].leaf = csg_leaf(v->scene, &hit);
            oriented_normal(&hit.normal, &ray.direction, out->normal + 3 * p, out->front + p);
        }
    free(object_id);
    return 0;
}

void vf_encoding_from_hits(const vf_image *im, vf_encoding *enc)
{
    size_t n = (size_t)im->width * (size_t)im->height, p;
    double span = 0;
    int a, any = 0;
    for (a = 0; a < 3; a++) {
        enc->lo[a] = INFINITY;
        enc->hi[a] = -INFINITY;
    }
    for (p = 0; p < n; p++) {
        if (im->ids[p].object == DURER_INVALID_ID) continue;
        any = 1;
        for (a = 0; a < 3; a++) {
            double x = im->position[3 * p + a];
            if (x < enc->lo[a]) enc->lo[a] = x;
            if (x > enc->hi[a]) enc->hi[a] = x;
        }
    }
    if (!any)
        for (a = 0; a < 3; a++) {
            enc->lo[a] = -1;
            enc->hi[a] = 1;
        }
    for (a = 0; a < 3; a++)
        if (enc->hi[a] - enc->lo[a] > span) span = enc->hi[a] - enc->lo[a];
    if (span == 0) span = 1;
    /* A margin of 5% of the largest span on every side, so that POV-Ray's
     * hits near the edge of the range stay inside it and do not wrap. */
    for (a = 0; a < 3; a++) {
        enc->lo[a] -= 0.05 * span;
        enc->hi[a] += 0.05 * span;
    }
}
