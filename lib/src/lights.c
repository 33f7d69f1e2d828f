/* lights.c -- the lights that shading reads (shade.c); part of render
 * (lib/features.mk). */
#include "memory.h"
#include "scene.h"
#include "vec.h"

#include <string.h>

static int color_ok(durer_color c) { return isfinite(c.r) && isfinite(c.g) && isfinite(c.b); }

static durer_status push_light(durer_scene *s, const durer_light_info *l, uint32_t *id)
{
    durer_status st;
    if (s->light_count >= DURER_MAX_OBJECTS) return dr_error(s, DURER_ERROR_LIMIT, "too many lights");
    st = dr_reserve(s, (void **)&s->lights, &s->light_cap, s->light_count + 1, sizeof *s->lights);
    if (st) return st;
    s->lights[s->light_count] = *l;
    if (id) *id = (uint32_t)s->light_count;
    s->light_count++;
    return DURER_OK;
}

durer_status durer_scene_add_directional_light(durer_scene *s, durer_vec3 direction, durer_color color, uint32_t *id)
{
    static const char call[] = "durer_scene_add_directional_light";
    durer_light_info l;
    durer_status st = dr_check_mutable(s, call);
    if (st) return st;
    if (!dr_finite3(direction) || dr_length(direction) == 0 || !isfinite(dr_length(direction)))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: direction must be finite and non-zero", call);
    if (!color_ok(color)) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: colour must be finite", call);
    memset(&l, 0, sizeof l);
    l.kind = DURER_LIGHT_DIRECTIONAL;
    l.direction = dr_normalize(direction);
    l.color = color;
    l.constant = 1;
    return push_light(s, &l, id);
}

durer_status durer_scene_add_point_light(durer_scene *s, durer_vec3 position, durer_color color, double c, double lin,
                                         double q, uint32_t *id)
{
    static const char call[] = "durer_scene_add_point_light";
    durer_light_info l;
    durer_status st = dr_check_mutable(s, call);
    if (st) return st;
    if (!dr_finite3(position)) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: position must be finite", call);
    if (!color_ok(color)) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: colour must be finite", call);
    if (!isfinite(c) || !isfinite(lin) || !isfinite(q) || c < 0 || lin < 0 || q < 0 || c + lin + q <= 0)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                        "%s: attenuation must be finite, >= 0 and not all zero, got %g %g %g", call, c, lin, q);
    memset(&l, 0, sizeof l);
    l.kind = DURER_LIGHT_POINT;
    l.position = position;
    l.color = color;
    l.constant = c;
    l.linear = lin;
    l.quadratic = q;
    return push_light(s, &l, id);
}
