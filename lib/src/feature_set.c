/* feature_set.c -- what a build without some features answers (lib/features.mk,
 * feature_set.h): each left-out feature's public calls stay, and return
 * DURER_ERROR_UNSUPPORTED with a message where there is a scene to hold
 * one, so that a program written for the whole library links and learns
 * at run time what this build lacks.  The option values a build lacks are
 * refused here too. */
#include "accel/accel.h"
#include "memory.h"
#include "scene.h"
#include "shapes/float_kernels.h"
#include "shapes/shape.h"

int dr_feature_option_built(int option, int value)
{
    switch (option) {
    case DURER_OPTION_ACCEL: return dr_accel_built(value);
    case DURER_OPTION_PRECISION: return DURER_FEATURE_FLOAT || value == DURER_PRECISION_DOUBLE;
    default: return DURER_FEATURE_METHODS || value == 0; /* each method option's default is 0 */
    }
}

#define LEFT_OUT(s, call, what) \
    dr_error(s, DURER_ERROR_UNSUPPORTED, "%s: %s left out of this build (lib/features.mk)", call, what)

#if !DURER_FEATURE_METHODS
durer_status durer_scene_world_stats(const durer_scene *s, durer_world_stats *out)
{
    (void)out;
    if (!s) return DURER_ERROR_UNSUPPORTED;
    return LEFT_OUT((durer_scene *)s, "durer_scene_world_stats", "the world-space transform method is");
}
#endif

/* A left-out primitive's call answers before looking at its arguments. */
#define LEFT_OUT_CALL(s, call, what) ((s) ? LEFT_OUT(s, call, what) : DURER_ERROR_UNSUPPORTED)

#if !DURER_FEATURE_SPHERE
durer_status durer_scene_add_sphere(durer_scene *s, uint32_t group, durer_vec3 center, double radius, uint32_t material,
                                    uint32_t *id)
{
    (void)group, (void)center, (void)radius, (void)material, (void)id;
    return LEFT_OUT_CALL(s, "durer_scene_add_sphere", "spheres are");
}
#endif

#if !DURER_FEATURE_PLANE
durer_status durer_scene_add_plane(durer_scene *s, uint32_t group, durer_vec3 normal, double offset, uint32_t material,
                                   uint32_t *id)
{
    (void)group, (void)normal, (void)offset, (void)material, (void)id;
    return LEFT_OUT_CALL(s, "durer_scene_add_plane", "planes are");
}
#endif

#if !DURER_FEATURE_BOX
durer_status durer_scene_add_box(durer_scene *s, uint32_t group, durer_vec3 lo, durer_vec3 hi, uint32_t material,
                                 uint32_t *id)
{
    (void)group, (void)lo, (void)hi, (void)material, (void)id;
    return LEFT_OUT_CALL(s, "durer_scene_add_box", "boxes are");
}
#endif

#if !DURER_FEATURE_POLYGON
durer_status durer_scene_add_polygon(durer_scene *s, uint32_t group, const durer_vec3 *v, size_t n, uint32_t material,
                                     uint32_t *id)
{
    (void)group, (void)v, (void)n, (void)material, (void)id;
    return LEFT_OUT_CALL(s, "durer_scene_add_polygon", "polygons are");
}
#endif

#if !DURER_FEATURE_CSG
durer_status durer_scene_add_csg(durer_scene *s, uint32_t group, durer_csg_op op, uint32_t children, uint32_t *id)
{
    (void)group, (void)op, (void)children, (void)id;
    return LEFT_OUT_CALL(s, "durer_scene_add_csg", "CSG is");
}
/* No CSG object can exist, so commit never finishes one. */
durer_status dr_csg_finish(durer_scene *s, dr_object *o)
{
    (void)o;
    return LEFT_OUT(s, "durer_scene_commit", "CSG is");
}
#if DURER_FEATURE_PARSER /* its one caller */
durer_status dr_csg_check_children(durer_scene *s, uint32_t children, size_t first)
{
    (void)children, (void)first;
    return LEFT_OUT(s, "CSG", "CSG is");
}
#endif
#endif

#if !DURER_FEATURE_FLOAT
/* Never called: DR_PRECISION is always double and the option refuses float;
 * these only keep a compiler that does not fold the dispatch linking. */
int dr_sphere_roots_float(int method, const dr_sphere *sp, const dr_ray *r, double *t0, double *t1)
{
    (void)method, (void)sp, (void)r, (void)t0, (void)t1;
    return 0;
}
int dr_triangle_hit_float(int method, const dr_ray *r, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double tmin,
                          double tmax, double *t, double *u, double *v)
{
    (void)method, (void)r, (void)v0, (void)v1, (void)v2, (void)tmin, (void)tmax, (void)t, (void)u, (void)v;
    return 0;
}
#endif

#if !DR_TRIANGLE_T_ERROR_BUILT
/* Never called: only the methods, float and CSG left out bound a t so. */
double dr_triangle_t_error(const dr_ray *r, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2, double t)
{
    (void)r, (void)v0, (void)v1, (void)v2, (void)t;
    return INFINITY;
}
#endif

#if !DURER_FEATURE_PARSER
durer_status durer_scene_load(durer_scene *s, const char *path)
{
    (void)path;
    return s ? LEFT_OUT(s, "durer_scene_load", "the scene parser is") : DURER_ERROR_UNSUPPORTED;
}
durer_status durer_scene_load_memory(durer_scene *s, const char *text, size_t length, const char *name,
                                     const char *base_dir)
{
    (void)text, (void)length, (void)name, (void)base_dir;
    return s ? LEFT_OUT(s, "durer_scene_load_memory", "the scene parser is") : DURER_ERROR_UNSUPPORTED;
}
durer_status durer_scene_load_obj(durer_scene *s, uint32_t group, const char *path, uint32_t material, uint32_t *id)
{
    (void)group, (void)path, (void)material, (void)id;
    return s ? LEFT_OUT(s, "durer_scene_load_obj", "the OBJ parser is") : DURER_ERROR_UNSUPPORTED;
}
durer_status durer_scene_load_obj_memory(durer_scene *s, uint32_t group, const char *text, size_t length,
                                         const char *name, uint32_t material, uint32_t *id)
{
    (void)group, (void)text, (void)length, (void)name, (void)material, (void)id;
    return s ? LEFT_OUT(s, "durer_scene_load_obj_memory", "the OBJ parser is") : DURER_ERROR_UNSUPPORTED;
}
#endif

#if !DURER_FEATURE_SPAWN
durer_status durer_spawn_ray(const durer_hit *hit, durer_vec3 direction, durer_ray *out)
{
    (void)hit, (void)direction, (void)out;
    return DURER_ERROR_UNSUPPORTED;
}
durer_status durer_spawn_ray_to(const durer_hit *hit, durer_vec3 target, durer_ray *out)
{
    (void)hit, (void)target, (void)out;
    return DURER_ERROR_UNSUPPORTED;
}
durer_status durer_spawn_ray_between(const durer_hit *from, const durer_hit *to, durer_ray *out)
{
    (void)from, (void)to, (void)out;
    return DURER_ERROR_UNSUPPORTED;
}
#endif

#if !DURER_FEATURE_RENDER
/* Streams cast through the render's bundles (accel/bundle.c). */
void durer_stream_options_default(durer_stream_options *o)
{
    if (o) o->threads = 0;
}
durer_status durer_cast_stream(const durer_scene *s, const durer_ray *rays, size_t n, durer_hit *hits, int *results,
                               const durer_stream_options *options)
{
    (void)s, (void)rays, (void)n, (void)hits, (void)results, (void)options;
    return DURER_ERROR_UNSUPPORTED;
}
durer_status durer_occluded_stream(const durer_scene *s, const durer_ray *rays, size_t n, int *results,
                                   const durer_stream_options *options)
{
    (void)s, (void)rays, (void)n, (void)results, (void)options;
    return DURER_ERROR_UNSUPPORTED;
}
durer_status durer_render(const durer_scene *s, const durer_camera *camera, const durer_render_options *options,
                          durer_framebuffer *fb)
{
    (void)s, (void)camera, (void)options, (void)fb;
    return DURER_ERROR_UNSUPPORTED;
}
durer_status durer_shade(const durer_scene *s, const durer_ray *ray, const durer_hit *hit, int shadows,
                         durer_color *color)
{
    (void)s, (void)ray, (void)hit, (void)shadows, (void)color;
    return DURER_ERROR_UNSUPPORTED;
}
durer_status durer_camera_ray(const durer_camera *c, int width, int height, double px, double py, durer_ray *ray)
{
    (void)c, (void)width, (void)height, (void)px, (void)py, (void)ray;
    return DURER_ERROR_UNSUPPORTED;
}
durer_status durer_scene_set_camera(durer_scene *s, const durer_camera *c)
{
    (void)c;
    return s ? LEFT_OUT(s, "durer_scene_set_camera", "cameras (render) are") : DURER_ERROR_UNSUPPORTED;
}
durer_status durer_scene_add_directional_light(durer_scene *s, durer_vec3 direction, durer_color color, uint32_t *id)
{
    (void)direction, (void)color, (void)id;
    return s ? LEFT_OUT(s, "durer_scene_add_directional_light", "lights (render) are") : DURER_ERROR_UNSUPPORTED;
}
durer_status durer_scene_add_point_light(durer_scene *s, durer_vec3 position, durer_color color, double c, double lin,
                                         double q, uint32_t *id)
{
    (void)position, (void)color, (void)c, (void)lin, (void)q, (void)id;
    return s ? LEFT_OUT(s, "durer_scene_add_point_light", "lights (render) are") : DURER_ERROR_UNSUPPORTED;
}
durer_status durer_scene_add_checker(durer_scene *s, const double matrix[16], uint32_t a, uint32_t b, uint32_t *id)
{
    (void)matrix, (void)a, (void)b, (void)id;
    return s ? LEFT_OUT(s, "durer_scene_add_checker", "checker materials (render) are") : DURER_ERROR_UNSUPPORTED;
}
durer_status durer_scene_set_background(durer_scene *s, durer_color c)
{
    (void)c;
    return s ? LEFT_OUT(s, "durer_scene_set_background", "the background (render) is") : DURER_ERROR_UNSUPPORTED;
}
durer_status durer_scene_set_ambient(durer_scene *s, durer_color c)
{
    (void)c;
    return s ? LEFT_OUT(s, "durer_scene_set_ambient", "the ambient light (render) is") : DURER_ERROR_UNSUPPORTED;
}
durer_status durer_scene_get_camera(const durer_scene *s, durer_camera *c)
{
    (void)s, (void)c;
    return DURER_ERROR_UNSUPPORTED;
}
#endif
