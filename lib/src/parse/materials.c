/* materials.c -- the Materials block.  Every material statement adds one
 * scene material, so a file's material index is the scene's material id.
 *
 * Material and PhongMaterial are synonyms.  Reflection and refraction are
 * read and reported (durer casts rays, it does not trace them).  Noise,
 * Marble and Wood are read, reported, and shade with their first material. */
#include "matrix.h"
#include "parse/parser.h"

#include <stdio.h>
#include <string.h>

#define OPTIONAL(name, count, values) DR_FIELD(name, count, 0, values)

static int nonzero(const double *v, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (v[i] != 0) return 1;
    return 0;
}

/* One warning per material for what ray casting leaves out, at the first
 * such field; f holds reflectiveColor, transparentColor, indexOfRefraction. */
static void warn_untraced(dr_parser *p, const dr_field *f, int reflective, int transparent, int refraction)
{
    const char *names[3] = {NULL, NULL, NULL};
    int given[3], i, n = 0, first = -1;
    given[0] = reflective;
    given[1] = transparent;
    given[2] = refraction;
    for (i = 0; i < 3; i++)
        if (given[i]) {
            names[n++] = f[i].name;
            if (first < 0 || f[i].at.line < f[first].at.line ||
                (f[i].at.line == f[first].at.line && f[i].at.col < f[first].at.col))
                first = i;
        }
    if (n == 0) return;
    dr_parse_warning(p, f[first].at, "%s%s%s%s%s %s read but not rendered: durer casts rays, it does not trace %s",
                     names[0], n > 1 ? (n > 2 ? ", " : " and ") : "", n > 1 ? names[1] : "", n > 2 ? " and " : "",
                     n > 2 ? names[2] : "", n > 1 ? "are" : "is",
                     reflective && (transparent || refraction) ? "reflection or refraction"
                                                               : (reflective ? "reflection" : "refraction"));
}

static durer_status parse_phong(dr_parser *p, dr_token kw)
{
    double diffuse[3] = {1, 1, 1}, specular[3] = {0, 0, 0}, exponent = 1;
    double reflective[3] = {0, 0, 0}, transparent[3] = {0, 0, 0}, ior = 1;
    dr_field f[6] = {OPTIONAL("diffuseColor", 3, diffuse),         OPTIONAL("specularColor", 3, specular),
                     OPTIONAL("exponent", 1, &exponent),           OPTIONAL("reflectiveColor", 3, reflective),
                     OPTIONAL("transparentColor", 3, transparent), OPTIONAL("indexOfRefraction", 1, &ior)};
    durer_material m;
    durer_status st = dr_parse_fields(p, kw, f, 6);
    if (st) return st;
    warn_untraced(p, f + 3, nonzero(reflective, 3), nonzero(transparent, 3), ior != 1);
    m.diffuse.r = diffuse[0];
    m.diffuse.g = diffuse[1];
    m.diffuse.b = diffuse[2];
    m.specular.r = specular[0];
    m.specular.g = specular[1];
    m.specular.b = specular[2];
    m.exponent = exponent;
    m.ambient = 1; /* the course's ambient term: ambient light times diffuse */
    return dr_parse_relay(p, kw, kw, durer_scene_add_material(p->scene, &m, NULL));
}

/* A copy of material `id`, standing in for a texture durer does not draw. */
static durer_status copy_material(durer_scene *s, uint32_t id)
{
    durer_material_info info;
    durer_status st = durer_scene_get_material(s, id, &info);
    if (st) return st;
    if (info.kind == DURER_MATERIAL_CHECKER)
        return durer_scene_add_checker(s, info.matrix, info.material_a, info.material_b, NULL);
    return durer_scene_add_material(s, &info.phong, NULL);
}

/* Checkerboard, Noise, Marble, Wood:
 *   { [Transform { op ... }] materialIndex A materialIndex B [octaves N frequency F amplitude A] } */
static durer_status parse_texture(dr_parser *p, dr_token kw)
{
    int checker = dr_token_is(kw, "Checkerboard");
    double m[16], extra;
    uint32_t index[2];
    int indices = 0;
    dr_token open, t, transform_at = DR_NO_TOKEN, inner_open;
    durer_status st = dr_parse_open(p, kw, &open);
    char where[64];
    if (st) return st;
    dr_mat_identity(m);
    snprintf(where, sizeof where, "in %.*s", (int)kw.len, kw.text);
    for (;;) {
        t = dr_lex_next(&p->lex);
        if (dr_token_eof(t)) return dr_parse_unterminated(p, kw, open, t);
        if (dr_token_is(t, "}")) break;
        if (dr_token_is(t, "Transform")) {
            if (transform_at.text)
                return dr_parse_error(p, t, DURER_ERROR_PARSE, "'Transform' given twice in %.*s (first at %ld:%ld)",
                                      (int)kw.len, kw.text, transform_at.line, transform_at.col);
            transform_at = t;
            if ((st = dr_parse_open(p, t, &inner_open)) || (st = dr_parse_transform_ops(p, m)) ||
                (st = dr_parse_close(p, t, inner_open)))
                return st;
        } else if (dr_token_is(t, "materialIndex")) {
            if (indices == 2)
                return dr_parse_error(p, t, DURER_ERROR_PARSE, "expected 2 'materialIndex' in %.*s, found a third",
                                      (int)kw.len, kw.text);
            if ((st = dr_parse_material_index(p, t, &index[indices]))) return st;
            indices++;
        } else if (!checker &&
                   (dr_token_is(t, "octaves") || dr_token_is(t, "frequency") || dr_token_is(t, "amplitude"))) {
            if ((st = dr_parse_numbers(p, t, &extra, 1))) return st;
        } else {
            return dr_parse_unknown(p, t, where,
                                    checker
                                        ? "'Transform', 'materialIndex' or '}'"
                                        : "'Transform', 'materialIndex', 'octaves', 'frequency', 'amplitude' or '}'");
        }
    }
    if (indices < 2)
        return dr_parse_error(p, t, DURER_ERROR_PARSE,
                              "expected 2 'materialIndex' in %.*s (opened at %ld:%ld), found '}' after %d", (int)kw.len,
                              kw.text, open.line, open.col, indices);
    if (checker) return dr_parse_relay(p, kw, kw, durer_scene_add_checker(p->scene, m, index[0], index[1], NULL));
    dr_parse_warning(p, kw, "%.*s is read but not rendered: it shades with its first material (materialIndex %lu)",
                     (int)kw.len, kw.text, (unsigned long)index[0]);
    return dr_parse_relay(p, kw, kw, copy_material(p->scene, index[0]));
}

static durer_status material_statement(dr_parser *p, void *ctx, dr_token t)
{
    durer_status st;
    (void)ctx;
    if (dr_token_is(t, "Material") || dr_token_is(t, "PhongMaterial")) st = parse_phong(p, t);
    else if (dr_token_is(t, "Checkerboard") || dr_token_is(t, "Noise") || dr_token_is(t, "Marble") ||
             dr_token_is(t, "Wood"))
        st = parse_texture(p, t);
    else
        return dr_parse_unknown(p, t, "in Materials",
                                "Material, PhongMaterial, Checkerboard, Noise, Marble, Wood or '}'");
    if (st == DURER_OK) p->materials++;
    return st;
}

durer_status dr_parse_materials(dr_parser *p, dr_token keyword)
{
    static const char *const nouns[2] = {"material", "materials"};
    return dr_parse_counted(p, keyword, "numMaterials", DURER_MAX_OBJECTS, nouns, NULL, material_statement, NULL);
}
