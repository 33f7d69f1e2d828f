/* lights.c -- the Lights block: DirectionalLight { direction color } and
 * PointLight { position color [attenuation constant linear quadratic] }. */
#include "parse/parser.h"

static durer_status light_statement(dr_parser *p, void *ctx, dr_token t)
{
    double a[3], color[3], att[3] = {1, 0, 0};
    durer_status st;
    (void)ctx;
    if (dr_token_is(t, "DirectionalLight")) {
        dr_field f[2] = {DR_FIELD("direction", 3, 1, a), DR_FIELD("color", 3, 1, color)};
        if ((st = dr_parse_fields(p, t, f, 2))) return st;
        return dr_parse_relay(p, t, t,
                              durer_scene_add_directional_light(p->scene, dr_vec3_of(a), dr_color3(color), NULL));
    }
    if (dr_token_is(t, "PointLight")) {
        dr_field f[3] = {DR_FIELD("position", 3, 1, a), DR_FIELD("color", 3, 1, color),
                         DR_FIELD("attenuation", 3, 0, att)};
        if ((st = dr_parse_fields(p, t, f, 3))) return st;
        return dr_parse_relay(
            p, t, t,
            durer_scene_add_point_light(p->scene, dr_vec3_of(a), dr_color3(color), att[0], att[1], att[2], NULL));
    }
    return dr_parse_unknown(p, t, "in Lights", "DirectionalLight, PointLight or '}'");
}

durer_status dr_parse_lights(dr_parser *p, dr_token keyword)
{
    static const char *const nouns[2] = {"light", "lights"};
    return dr_parse_counted(p, keyword, "numLights", DURER_MAX_OBJECTS, nouns, NULL, light_statement, NULL);
}
