/* methods.c -- the intersection methods under test, one entry per method and
 * precision, and scenes built with a method's options. */
#include "lab.h"

#include <stdio.h>

#define D DURER_PRECISION_DOUBLE
#define F DURER_PRECISION_FLOAT

static const lab_method sphere_methods[] = {
    {LAB_SPHERE, "stable", "double", DURER_OPTION_SPHERE_METHOD, DURER_SPHERE_STABLE, D, 1},
    {LAB_SPHERE, "textbook", "double", DURER_OPTION_SPHERE_METHOD, DURER_SPHERE_TEXTBOOK, D, 0},
    {LAB_SPHERE, "stable", "float", DURER_OPTION_SPHERE_METHOD, DURER_SPHERE_STABLE, F, 0},
    {LAB_SPHERE, "textbook", "float", DURER_OPTION_SPHERE_METHOD, DURER_SPHERE_TEXTBOOK, F, 0},
};

static const lab_method triangle_methods[] = {
    {LAB_TRIANGLE, "watertight", "double", DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_WATERTIGHT, D, 1},
    {LAB_TRIANGLE, "moller-trumbore", "double", DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_MOLLER_TRUMBORE, D, 0},
    {LAB_TRIANGLE, "plane-edges", "double", DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_PLANE_EDGES, D, 0},
    {LAB_TRIANGLE, "project-2d", "double", DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_PROJECT_2D, D, 0},
    {LAB_TRIANGLE, "watertight", "float", DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_WATERTIGHT, F, 0},
    {LAB_TRIANGLE, "moller-trumbore", "float", DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_MOLLER_TRUMBORE, F, 0},
    {LAB_TRIANGLE, "plane-edges", "float", DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_PLANE_EDGES, F, 0},
    {LAB_TRIANGLE, "project-2d", "float", DURER_OPTION_TRIANGLE_METHOD, DURER_TRIANGLE_PROJECT_2D, F, 0},
};

/* Boxes have double kernels only: DURER_PRECISION_FLOAT leaves them double. */
static const lab_method box_methods[] = {
    {LAB_BOX, "robust", "double", DURER_OPTION_BOX_METHOD, DURER_BOX_ROBUST, D, 1},
    {LAB_BOX, "lecture", "double", DURER_OPTION_BOX_METHOD, DURER_BOX_LECTURE, D, 0},
};

static const lab_method transform_methods[] = {
    {LAB_TRANSFORM, "unnormalized", "double", DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_UNNORMALIZED, D, 1},
    {LAB_TRANSFORM, "normalized", "double", DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_NORMALIZED, D, 0},
    {LAB_TRANSFORM, "world", "double", DURER_OPTION_TRANSFORM_METHOD, DURER_TRANSFORM_WORLD_SPACE, D, 0},
};

/* Polygons have one kernel; the entry lets them share the sweep code. */
static const lab_method polygon_methods[] = {
    {LAB_POLYGON, "even-odd", "double", 0, 0, D, 1},
};

#undef D
#undef F

size_t lab_methods(lab_prim prim, const lab_method **list)
{
    switch (prim) {
    case LAB_SPHERE: *list = sphere_methods; return sizeof sphere_methods / sizeof *sphere_methods;
    case LAB_TRIANGLE: *list = triangle_methods; return sizeof triangle_methods / sizeof *triangle_methods;
    case LAB_BOX: *list = box_methods; return sizeof box_methods / sizeof *box_methods;
    case LAB_TRANSFORM: *list = transform_methods; return sizeof transform_methods / sizeof *transform_methods;
    case LAB_POLYGON: *list = polygon_methods; return sizeof polygon_methods / sizeof *polygon_methods;
    default: *list = NULL; return 0;
    }
}

const lab_method *lab_default_method(lab_prim prim)
{
    const lab_method *list;
    size_t n = lab_methods(prim, &list), k;
    for (k = 0; k < n; k++)
        if (list[k].is_default) return &list[k];
    return NULL;
}

const char *lab_label(const lab_method *m)
{
    static char buf[4][64];
    static int next;
    char *b = buf[next++ % 4];
    snprintf(b, sizeof buf[0], "%s/%s", m->name, m->precision);
    return b;
}

void lab_must(durer_scene *s, durer_status st, const char *what)
{
    if (st != DURER_OK) lab_fatal("%s: %s (%s)", what, durer_status_string(st), s ? durer_scene_error(s) : "");
}

durer_scene *lab_scene(const lab_method *m)
{
    durer_scene *s = durer_scene_create();
    if (!s) lab_must(NULL, DURER_ERROR_OUT_OF_MEMORY, "durer_scene_create");
    if (m && m->option) lab_must(s, durer_scene_set_option(s, (durer_option)m->option, m->value), "set method");
    if (m) lab_must(s, durer_scene_set_option(s, DURER_OPTION_PRECISION, m->prec), "set precision");
    return s;
}

void lab_commit(durer_scene *s) { lab_must(s, durer_scene_commit(s), "commit"); }

void lab_build_shape(durer_scene *s, const void *ctx)
{
    const lab_shape *g = (const lab_shape *)ctx;
    durer_status st;
    switch (g->type) {
    case DURER_OBJECT_SPHERE:
        st = durer_scene_add_sphere(s, DURER_ROOT_GROUP, g->v[0], g->r, DURER_DEFAULT_MATERIAL, NULL);
        break;
    case DURER_OBJECT_TRIANGLE:
        st = durer_scene_add_triangle(s, DURER_ROOT_GROUP, g->v[0], g->v[1], g->v[2], DURER_DEFAULT_MATERIAL, NULL);
        break;
    case DURER_OBJECT_BOX:
        st = durer_scene_add_box(s, DURER_ROOT_GROUP, g->v[0], g->v[1], DURER_DEFAULT_MATERIAL, NULL);
        break;
    default: st = DURER_ERROR_UNSUPPORTED; break;
    }
    lab_must(s, st, "add shape");
}

or_answer lab_exact(const lab_shape *g, const durer_ray *ray)
{
    switch (g->type) {
    case DURER_OBJECT_SPHERE: return or_sphere(ray, g->v[0], g->r);
    case DURER_OBJECT_TRIANGLE: return or_triangle(ray, g->v);
    default: return or_box(ray, g->v[0], g->v[1]);
    }
}
