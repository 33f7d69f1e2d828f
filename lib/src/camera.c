/* camera.c -- which ray each image point gets (see durer_camera in durer.h). */
#include "camera.h"
#include "memory.h"
#include "scene.h"
#include "vec.h"

#include <string.h>

#define DR_PI 3.14159265358979323846

/* Why a camera is unusable, or NULL. */
static const char *camera_problem(const durer_camera *c)
{
    durer_vec3 w, r;
    if (c->kind != DURER_CAMERA_PERSPECTIVE && c->kind != DURER_CAMERA_ORTHOGRAPHIC) return "unknown camera kind";
    if (!dr_finite3(c->position) || !dr_finite3(c->direction) || !dr_finite3(c->up)) return "vectors must be finite";
    w = dr_normalize(c->direction);
    if (dr_length(c->direction) == 0 || !dr_finite3(w)) return "direction must be non-zero";
    r = dr_cross(w, dr_normalize(c->up));
    /* |w x up| < 1e-12: up within 1e-12 radians of the view direction, too
     * close to it for the basis (right = w x up) to mean anything */
    if (dr_length(r) < 1e-12) return "up must be non-zero and not parallel to direction";
    if (c->kind == DURER_CAMERA_PERSPECTIVE && !(c->fov_degrees > 0 && c->fov_degrees < 180))
        return "fov_degrees must be in (0, 180)";
    if (c->kind == DURER_CAMERA_ORTHOGRAPHIC && !(c->size > 0 && isfinite(c->size))) return "size must be > 0";
    if (!(c->aspect >= 0 && isfinite(c->aspect))) return "aspect must be >= 0 (0 = from the image)";
    return NULL;
}

durer_status dr_camera_frame_init(dr_camera_frame *f, const durer_camera *c, int width, int height)
{
    double aspect, half_h;
    if (!c || camera_problem(c) || width <= 0 || height <= 0) return DURER_ERROR_INVALID_ARGUMENT;
    aspect = c->aspect > 0 ? c->aspect : (double)width / (double)height;
    f->kind = c->kind;
    f->eye = c->position;
    f->w = dr_normalize(c->direction);
    f->right = dr_normalize(dr_cross(f->w, c->up));
    f->up = dr_cross(f->right, f->w);
    half_h = c->kind == DURER_CAMERA_PERSPECTIVE ? tan(c->fov_degrees * DR_PI / 360.0) : c->size / 2;
    f->half_h = half_h;
    f->half_w = half_h * aspect;
    f->inv_w = 1.0 / width;
    f->inv_h = 1.0 / height;
    return DURER_OK;
}

/* The ray through u right and v up of the centre (up_v = up scaled by v). */
static void frame_ray(const dr_camera_frame *f, double u, durer_vec3 up_v, durer_ray *ray)
{
    if (f->kind == DURER_CAMERA_PERSPECTIVE) {
        ray->origin = f->eye;
        ray->direction = dr_normalize(dr_add(f->w, dr_add(dr_scale(f->right, u), up_v)));
        ray->tmin = 0;
    } else {
        ray->origin = dr_add(f->eye, dr_add(dr_scale(f->right, u), up_v));
        ray->direction = f->w;
        ray->tmin = -INFINITY;
    }
    ray->tmax = INFINITY;
}

static double frame_u(const dr_camera_frame *f, double px) { return (2 * px * f->inv_w - 1) * f->half_w; } /* -half_w at the left edge */
static double frame_v(const dr_camera_frame *f, double py) { return (1 - 2 * py * f->inv_h) * f->half_h; } /* +half_h at the top edge */

void dr_camera_frame_ray(const dr_camera_frame *f, double px, double py, durer_ray *ray)
{
    frame_ray(f, frame_u(f, px), dr_scale(f->up, frame_v(f, py)), ray);
}

void dr_camera_frame_row(const dr_camera_frame *f, int x0, int n, int y, durer_ray *rays)
{
    durer_vec3 up_v = dr_scale(f->up, frame_v(f, y + 0.5)); /* once for the row */
    int k;
    for (k = 0; k < n; k++) frame_ray(f, frame_u(f, (x0 + k) + 0.5), up_v, &rays[k]);
}

durer_status durer_camera_ray(const durer_camera *c, int width, int height, double px, double py, durer_ray *ray)
{
    dr_camera_frame f;
    if (!ray || !isfinite(px) || !isfinite(py)) return DURER_ERROR_INVALID_ARGUMENT;
    if (dr_camera_frame_init(&f, c, width, height) != DURER_OK) return DURER_ERROR_INVALID_ARGUMENT;
    dr_camera_frame_ray(&f, px, py, ray);
    return DURER_OK;
}

durer_status durer_scene_set_camera(durer_scene *s, const durer_camera *c)
{
    const char *why;
    durer_status st = dr_check_mutable(s, "durer_scene_set_camera");
    if (st) return st;
    if (!c) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "durer_scene_set_camera: camera is NULL");
    if ((why = camera_problem(c)) != NULL)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "durer_scene_set_camera: %s", why);
    s->camera = *c;
    s->has_camera = 1;
    return DURER_OK;
}

durer_status durer_scene_get_camera(const durer_scene *s, durer_camera *c)
{
    if (!s || !c || !s->has_camera) return DURER_ERROR_INVALID_ARGUMENT;
    *c = s->camera;
    return DURER_OK;
}
