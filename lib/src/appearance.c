/* appearance.c -- materials, background and ambient light (lights: lights.c). */
#include "matrix.h"
#include "memory.h"
#include "scene.h"
#include "vec.h"

#include <string.h>

static int color_ok(durer_color c) { return isfinite(c.r) && isfinite(c.g) && isfinite(c.b); }
static int color_nonneg(durer_color c) { return c.r >= 0 && c.g >= 0 && c.b >= 0; }

static durer_status push_material(durer_scene *s, const durer_material_info *info, uint32_t *id)
{
    durer_status st;
    if (s->material_count >= DURER_MAX_OBJECTS) return dr_error(s, DURER_ERROR_LIMIT, "too many materials");
    st = dr_reserve(s, (void **)&s->materials, &s->material_cap, s->material_count + 1, sizeof *s->materials);
    if (st) return st;
    s->materials[s->material_count] = *info;
    if (id) *id = (uint32_t)s->material_count;
    s->material_count++;
    return DURER_OK;
}

durer_status durer_scene_add_material(durer_scene *s, const durer_material *m, uint32_t *id)
{
    static const char call[] = "durer_scene_add_material";
    durer_material_info info;
    durer_status st = dr_check_mutable(s, call);
    if (st) return st;
    if (!m) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: material is NULL", call);
    if (!color_ok(m->diffuse) || !color_ok(m->specular) || !color_nonneg(m->diffuse) || !color_nonneg(m->specular))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: colours must be finite and >= 0", call);
    if (!isfinite(m->exponent) || m->exponent < 0)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: exponent must be finite and >= 0, got %g", call,
                        m->exponent);
    if (!isfinite(m->ambient) || m->ambient < 0)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: ambient factor must be finite and >= 0, got %g", call,
                        m->ambient);
    memset(&info, 0, sizeof info);
    info.kind = DURER_MATERIAL_PHONG;
    info.phong = *m;
    dr_mat_identity(info.matrix);
    info.material_a = info.material_b = DURER_INVALID_ID;
    return push_material(s, &info, id);
}

#if DURER_FEATURE_RENDER /* only shading reads these (lib/features.mk; else feature_set.c) */
durer_status durer_scene_add_checker(durer_scene *s, const double matrix[16], uint32_t a, uint32_t b, uint32_t *id)
{
    static const char call[] = "durer_scene_add_checker";
    durer_material_info info;
    double inv[16];
    durer_status st = dr_check_mutable(s, call);
    if (st) return st;
    memset(&info, 0, sizeof info);
    info.kind = DURER_MATERIAL_CHECKER;
    if (matrix) memcpy(info.matrix, matrix, sizeof info.matrix);
    else dr_mat_identity(info.matrix);
    if (!dr_mat_inverse(info.matrix, inv))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                        "%s: the matrix is singular or nearly so (condition number above 2^40), or not finite", call);
    if (a >= s->material_count || b >= s->material_count)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: materials %u and %u must exist (the scene has %lu)", call,
                        (unsigned)a, (unsigned)b, (unsigned long)s->material_count);
    if (s->materials[a].kind != DURER_MATERIAL_PHONG || s->materials[b].kind != DURER_MATERIAL_PHONG)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: both materials must be Phong materials", call);
    info.material_a = a;
    info.material_b = b;
    return push_material(s, &info, id);
}

durer_status durer_scene_set_background(durer_scene *s, durer_color c)
{
    durer_status st = dr_check_mutable(s, "durer_scene_set_background");
    if (st) return st;
    if (!color_ok(c))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "durer_scene_set_background: colour must be finite");
    s->background = c;
    return DURER_OK;
}

durer_status durer_scene_set_ambient(durer_scene *s, durer_color c)
{
    durer_status st = dr_check_mutable(s, "durer_scene_set_ambient");
    if (st) return st;
    if (!color_ok(c))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "durer_scene_set_ambient: colour must be finite");
    s->ambient = c;
    return DURER_OK;
}

#endif

durer_color durer_scene_get_background(const durer_scene *s)
{
    durer_color zero = {0, 0, 0};
    return s ? s->background : zero;
}

durer_color durer_scene_get_ambient(const durer_scene *s)
{
    durer_color zero = {0, 0, 0};
    return s ? s->ambient : zero;
}
