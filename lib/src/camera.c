/* camera.c -- which ray each image point gets (see durer_camera in durer.h). */
#include "camera.h"
#include "lanes.h"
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

#ifdef DR_LANES
/* A row's rays four at a time in AVX2 lanes (lanes.h), each lane frame_u's
 * and frame_ray's operations in their order, dr_normalize's common path
 * (sqrt, one 1/l, a product) included, so the scalar bits; a lane whose
 * length is outside (2^-500, 2^500), or NaN, is left to frame_ray, whose
 * dr_normalize scales it first.  The rays made, a multiple of four. */
DR_LANES_TARGET static int frame_row_lanes(const dr_camera_frame *f, int x0, int n, durer_vec3 up_v, durer_ray *rays)
{
    const __m256d two = _mm256_set1_pd(2), one = _mm256_set1_pd(1), step = _mm256_set_pd(3, 2, 1, 0);
    const __m256d inv_w = _mm256_set1_pd(f->inv_w), half_w = _mm256_set1_pd(f->half_w);
    const int perspective = f->kind == DURER_CAMERA_PERSPECTIVE;
    int k, m;
    for (k = 0; k + DR_LANES <= n; k += DR_LANES) {
        /* (x0 + k + m) + 0.5 exactly, as the scalar loop's px */
        __m256d px = _mm256_add_pd(_mm256_set1_pd((x0 + k) + 0.5), step);
        __m256d u = _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(_mm256_mul_pd(two, px), inv_w), one), half_w);
        __m256d sx = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(f->right.x), u), _mm256_set1_pd(up_v.x));
        __m256d sy = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(f->right.y), u), _mm256_set1_pd(up_v.y));
        __m256d sz = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(f->right.z), u), _mm256_set1_pd(up_v.z));
        double x[DR_LANES], y[DR_LANES], z[DR_LANES];
        durer_ray *r = rays + k;
        if (perspective) {
            __m256d dx = _mm256_add_pd(_mm256_set1_pd(f->w.x), sx), dy = _mm256_add_pd(_mm256_set1_pd(f->w.y), sy),
                    dz = _mm256_add_pd(_mm256_set1_pd(f->w.z), sz);
            __m256d l = _mm256_sqrt_pd(
                _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz)));
            __m256d inv = _mm256_div_pd(one, l);
            int common = _mm256_movemask_pd(_mm256_and_pd(_mm256_cmp_pd(l, _mm256_set1_pd(0x1p-500), _CMP_GT_OQ),
                                                          _mm256_cmp_pd(l, _mm256_set1_pd(0x1p500), _CMP_LT_OQ)));
            _mm256_storeu_pd(x, _mm256_mul_pd(dx, inv));
            _mm256_storeu_pd(y, _mm256_mul_pd(dy, inv));
            _mm256_storeu_pd(z, _mm256_mul_pd(dz, inv));
            for (m = 0; m < DR_LANES; m++) {
                if (!(common >> m & 1)) {
                    frame_ray(f, frame_u(f, (x0 + k + m) + 0.5), up_v, &r[m]);
                    continue;
                }
                r[m].origin = f->eye;
                r[m].direction = dr_v3(x[m], y[m], z[m]);
                r[m].tmin = 0;
                r[m].tmax = INFINITY;
            }
        } else {
            _mm256_storeu_pd(x, _mm256_add_pd(_mm256_set1_pd(f->eye.x), sx));
            _mm256_storeu_pd(y, _mm256_add_pd(_mm256_set1_pd(f->eye.y), sy));
            _mm256_storeu_pd(z, _mm256_add_pd(_mm256_set1_pd(f->eye.z), sz));
            for (m = 0; m < DR_LANES; m++) {
                r[m].origin = dr_v3(x[m], y[m], z[m]);
                r[m].direction = f->w;
                r[m].tmin = -INFINITY;
                r[m].tmax = INFINITY;
            }
        }
    }
    return k;
}
#endif

void dr_camera_frame_row(const dr_camera_frame *f, int x0, int n, int y, durer_ray *rays)
{
    durer_vec3 up_v = dr_scale(f->up, frame_v(f, y + 0.5)); /* once for the row */
    int k = 0;
#ifdef DR_LANES
    if (n >= DR_LANES && dr_lanes_here()) k = frame_row_lanes(f, x0, n, up_v, rays);
#endif
    for (; k < n; k++) frame_ray(f, frame_u(f, (x0 + k) + 0.5), up_v, &rays[k]);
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
