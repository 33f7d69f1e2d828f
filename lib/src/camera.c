/* camera.c -- which ray each image point gets (see durer_camera in durer.h). */
#include "camera.h"
#include "lanes.h"
#include "memory.h"
#include "scene.h"
#include "vec.h"

#include <stddef.h>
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
/* The rays' stores below write a ray's doubles in pairs, (origin.z,
 * direction.x) among them: a ray must be its eight doubles in order. */
typedef char dr_ray_is_eight_doubles[sizeof(durer_ray) == 8 * sizeof(double) &&
                                             offsetof(durer_ray, direction) == 3 * sizeof(double)
                                         ? 1
                                         : -1];
/* Lane m's pair of lo (lanes 0 and 2, from an unpacklo) and hi (1 and 3). */
DR_LANES_FN __m128d lane_pair(__m256d lo, __m256d hi, int m)
{
    __m256d v = m & 1 ? hi : lo;
    return m < 2 ? _mm256_castpd256_pd128(v) : _mm256_extractf128_pd(v, 1);
}
/* Ray m of four from its four pairs: two shared, two the lanes' */
DR_LANES_FN void store_ray(durer_ray *r, __m128d origin_xy, __m128d zx, __m128d direction_yz, __m128d t)
{
    _mm_storeu_pd(&r->origin.x, origin_xy);
    _mm_storeu_pd(&r->origin.z, zx); /* origin.z, direction.x */
    _mm_storeu_pd(&r->direction.y, direction_yz);
    _mm_storeu_pd(&r->tmin, t);
}
/* Four rays of a row, pixels x .. x + 3, in AVX2 lanes (lanes.h): each lane
 * frame_u's and frame_ray's operations in their order, dr_normalize's
 * common path (sqrt, one 1/l, a product) included, so the scalar bits.
 * Returns the mask of the lanes made; a perspective lane whose length is
 * outside (2^-500, 2^500), or NaN, is left to frame_ray, whose dr_normalize
 * scales it first. */
DR_LANES_TARGET static int frame_rays4(const dr_camera_frame *f, int x, durer_vec3 up_v, durer_ray *r)
{
    /* (x + m) + 0.5 exactly, as the scalar loop's px */
    __m256d px = _mm256_add_pd(_mm256_set1_pd(x + 0.5), _mm256_set_pd(3, 2, 1, 0));
    __m256d u = _mm256_mul_pd(
        _mm256_sub_pd(_mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(2), px), _mm256_set1_pd(f->inv_w)), _mm256_set1_pd(1)),
        _mm256_set1_pd(f->half_w));
    __m256d sx = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(f->right.x), u), _mm256_set1_pd(up_v.x));
    __m256d sy = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(f->right.y), u), _mm256_set1_pd(up_v.y));
    __m256d sz = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(f->right.z), u), _mm256_set1_pd(up_v.z));
    int made = 15, m;
    if (f->kind == DURER_CAMERA_PERSPECTIVE) {
        __m256d dx = _mm256_add_pd(_mm256_set1_pd(f->w.x), sx), dy = _mm256_add_pd(_mm256_set1_pd(f->w.y), sy),
                dz = _mm256_add_pd(_mm256_set1_pd(f->w.z), sz);
        __m256d l = _mm256_sqrt_pd(
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz)));
        __m256d inv = _mm256_div_pd(_mm256_set1_pd(1), l), eye_z = _mm256_set1_pd(f->eye.z), zx_lo, zx_hi, yz_lo, yz_hi;
        __m128d eye_xy = _mm_set_pd(f->eye.y, f->eye.x), t = _mm_set_pd(INFINITY, 0);
        made = _mm256_movemask_pd(_mm256_and_pd(_mm256_cmp_pd(l, _mm256_set1_pd(0x1p-500), _CMP_GT_OQ),
                                                _mm256_cmp_pd(l, _mm256_set1_pd(0x1p500), _CMP_LT_OQ)));
        dx = _mm256_mul_pd(dx, inv);
        dy = _mm256_mul_pd(dy, inv);
        dz = _mm256_mul_pd(dz, inv);
        zx_lo = _mm256_unpacklo_pd(eye_z, dx);
        zx_hi = _mm256_unpackhi_pd(eye_z, dx);
        yz_lo = _mm256_unpacklo_pd(dy, dz);
        yz_hi = _mm256_unpackhi_pd(dy, dz);
        for (m = 0; m < DR_LANES; m++)
            store_ray(&r[m], eye_xy, lane_pair(zx_lo, zx_hi, m), lane_pair(yz_lo, yz_hi, m), t);
    } else {
        __m256d ox = _mm256_add_pd(_mm256_set1_pd(f->eye.x), sx), oy = _mm256_add_pd(_mm256_set1_pd(f->eye.y), sy),
                oz = _mm256_add_pd(_mm256_set1_pd(f->eye.z), sz), w_x = _mm256_set1_pd(f->w.x);
        __m256d xy_lo = _mm256_unpacklo_pd(ox, oy), xy_hi = _mm256_unpackhi_pd(ox, oy);
        __m256d zx_lo = _mm256_unpacklo_pd(oz, w_x), zx_hi = _mm256_unpackhi_pd(oz, w_x);
        __m128d w_yz = _mm_set_pd(f->w.z, f->w.y), t = _mm_set_pd(INFINITY, -INFINITY);
        for (m = 0; m < DR_LANES; m++)
            store_ray(&r[m], lane_pair(xy_lo, xy_hi, m), lane_pair(zx_lo, zx_hi, m), w_yz, t);
    }
    return made;
}
#endif

void dr_camera_frame_row(const dr_camera_frame *f, int x0, int n, int y, durer_ray *rays)
{
    durer_vec3 up_v = dr_scale(f->up, frame_v(f, y + 0.5)); /* once for the row */
    int k = 0;
#ifdef DR_LANES
    if (n >= DR_LANES && dr_lanes_here())
        for (; k + DR_LANES <= n; k += DR_LANES) {
            int made = frame_rays4(f, x0 + k, up_v, rays + k), m;
            for (m = 0; made != 15 && m < DR_LANES; m++)
                if (!(made >> m & 1)) frame_ray(f, frame_u(f, (x0 + k + m) + 0.5), up_v, &rays[k + m]);
        }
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
