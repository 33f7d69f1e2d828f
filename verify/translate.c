/* translate.c -- a committed durer scene as POV-Ray 3.7 SDL: its tree and ids
 * through the public introspection API, and, when the view carries the scene
 * file as verify's own reader read it (vf_view.file), every object's numbers,
 * transform and material from that reading, so that durer's parser is not
 * what POV-Ray is given.
 *
 * Every primitive maps to POV-Ray's analytic one (sphere, box, plane,
 * triangle, polygon; meshes as unions of double-precision triangles, or as
 * mesh2 inside CSG where POV-Ray needs a solid); CSG maps to merge,
 * intersection and difference.  Instances are flattened: each leaf carries
 * the product of the matrices on its path as one `matrix`, and its texture is
 * given after that matrix, so every pattern sees world coordinates.  World
 * coordinates pass unchanged; the camera is given by explicit direction,
 * right and up vectors built from durer's documented camera model (see
 * docs/verification.md on handedness).  One file holds all passes: a macro
 * picks each leaf's texture by frame_number. */
#include "verify.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

typedef struct tr_ctx {
    FILE *f;
    const durer_scene *s;
    const vf_view *view;
    vf_mapping *map;
    unsigned char *mesh_use; /* per object: bit 1 used outside CSG, bit 2 inside */
    double plane_tmin;       /* orthographic: the least t of a plane at the window corners */
    durer_vec3 corner[4];    /* orthographic window corners */
    int failed;
    char *err;
    size_t err_size;
} tr_ctx;

static const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

static void fail(tr_ctx *c, const char *fmt, ...)
{
    va_list ap;
    if (c->failed) return;
    c->failed = 1;
    va_start(ap, fmt);
    vsnprintf(c->err, c->err_size, fmt, ap);
    va_end(ap);
}

static void note(vf_mapping *m, const char *fmt, ...)
{
    size_t len = strlen(m->why);
    va_list ap;
    m->lighting_exact = 0;
    if (len + 3 >= sizeof m->why) return;
    if (len) {
        strcpy(m->why + len, "; ");
        len += 2;
    }
    va_start(ap, fmt);
    vsnprintf(m->why + len, sizeof m->why - len, fmt, ap);
    va_end(ap);
}

/* ---------------------------------------------------------------- math */

static durer_vec3 v3(double x, double y, double z)
{
    durer_vec3 v = {x, y, z};
    return v;
}
static durer_vec3 add(durer_vec3 a, durer_vec3 b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static durer_vec3 sub(durer_vec3 a, durer_vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static durer_vec3 scale(durer_vec3 a, double k) { return v3(a.x * k, a.y * k, a.z * k); }
static double dot(durer_vec3 a, durer_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static durer_vec3 cross(durer_vec3 a, durer_vec3 b)
{
    return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static durer_vec3 normalize(durer_vec3 a) { return scale(a, 1.0 / sqrt(dot(a, a))); }

static durer_vec3 mat_point(const double m[16], durer_vec3 p)
{
    return v3(m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
              m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]);
}
/* A normal through m's linear part, up to a positive factor: the cofactor
 * matrix (det * M^-T), so no inverse is needed. */
static durer_vec3 mat_normal(const double m[16], durer_vec3 n)
{
    durer_vec3 c0 = v3(m[0], m[4], m[8]), c1 = v3(m[1], m[5], m[9]), c2 = v3(m[2], m[6], m[10]);
    durer_vec3 r = add(add(scale(cross(c1, c2), n.x), scale(cross(c2, c0), n.y)), scale(cross(c0, c1), n.z));
    double det = dot(c0, cross(c1, c2));
    return det < 0 ? scale(r, -1) : r;
}
static double mat_det(const double m[16])
{
    return dot(v3(m[0], m[4], m[8]), cross(v3(m[1], m[5], m[9]), v3(m[2], m[6], m[10])));
}
/* Inverse of an affine matrix (3x3 by cofactors); 0 if singular. */
static int affine_inverse(const double m[16], double inv[16])
{
    durer_vec3 c0 = v3(m[0], m[4], m[8]), c1 = v3(m[1], m[5], m[9]), c2 = v3(m[2], m[6], m[10]);
    durer_vec3 r0 = cross(c1, c2), r1 = cross(c2, c0), r2 = cross(c0, c1), t = v3(m[3], m[7], m[11]);
    double det = dot(c0, r0);
    if (det == 0 || !isfinite(det)) return 0;
    r0 = scale(r0, 1 / det);
    r1 = scale(r1, 1 / det);
    r2 = scale(r2, 1 / det);
    inv[0] = r0.x, inv[1] = r0.y, inv[2] = r0.z, inv[3] = -dot(r0, t);
    inv[4] = r1.x, inv[5] = r1.y, inv[6] = r1.z, inv[7] = -dot(r1, t);
    inv[8] = r2.x, inv[9] = r2.y, inv[10] = r2.z, inv[11] = -dot(r2, t);
    inv[12] = inv[13] = inv[14] = 0;
    inv[15] = 1;
    return 1;
}
static int is_identity(const double m[16]) { return memcmp(m, identity, sizeof identity) == 0; }

/* ------------------------------------------------------------- writing */

static void put_vec(FILE *f, durer_vec3 v) { fprintf(f, "<%.17g, %.17g, %.17g>", v.x, v.y, v.z); }
static void put_color(FILE *f, durer_color c) { fprintf(f, "rgb <%.17g, %.17g, %.17g>", c.r, c.g, c.b); }

/* POV-Ray's `matrix` acts on row vectors: its 12 numbers are the columns of
 * durer's upper 3x4, one after the other. */
static void put_matrix(FILE *f, const double m[16])
{
    if (is_identity(m)) return;
    fprintf(f, " matrix <%.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g>", m[0],
            m[4], m[8], m[1], m[5], m[9], m[2], m[6], m[10], m[3], m[7], m[11]);
}

static unsigned long plus_one(uint32_t id) { return id == DURER_INVALID_ID ? 0ul : (unsigned long)id + 1ul; }

static void put_material_name(FILE *f, uint32_t material)
{
    if (material == DURER_DEFAULT_MATERIAL) fputs("VF_MD", f);
    else fprintf(f, "VF_M%lu", (unsigned long)material);
}

/* The end of every leaf: world matrix, then the pass's texture. */
static void put_leaf_tail(tr_ctx *c, const double w[16], uint32_t top, uint32_t inst, uint32_t leaf, uint32_t material)
{
    if (plus_one(top) > 65535 || plus_one(inst) > 65535 || plus_one(leaf) > 65535)
        fail(c, "ids above 65534 do not fit the 16-bit id pass");
    put_matrix(c->f, w);
    fprintf(c->f, " VF_Tex(%lu, %lu, %lu, ", plus_one(top), plus_one(inst), plus_one(leaf));
    put_material_name(c->f, material);
    fputs(")", c->f);
    if (!c->view->shadows) fputs(" no_shadow", c->f);
    fputs(" }\n", c->f);
}

/* ----------------------------------------------------------- the header */

static void put_header(tr_ctx *c, const vf_encoding *enc)
{
    static const char axis[3] = {'x', 'y', 'z'};
    static const char *unit[3] = {"<3,0,0>", "<0,3,0>", "<0,0,3>"};
    FILE *f = c->f;
    durer_color amb = durer_scene_get_ambient(c->s);
    int level, a;
    fputs("// Written by durer-verify from a committed durer scene (docs/verification.md).\n"
          "#version 3.7;\n",
          f);
    fprintf(f, "global_settings { assumed_gamma 1.0 max_trace_level 1 ambient_light ");
    put_color(f, amb);
    fputs(" }\n#declare VF_Pass = frame_number;\n"
          "#declare VF_Flat = finish { ambient 0 diffuse 0 emission 1 }\n"
          "#declare VF_Frac = function(v) { v - floor(v) }\n",
          f);
    /* Position: (p - lo) / (hi - lo) per axis, then frac(K^l ...) for the
     * fine levels.  `average` of three maps to 3x one channel each. */
    for (level = 0; level < VF_FINE_LEVELS; level++) {
        double k = pow(VF_FINE_K, level);
        fprintf(f, "#declare VF_P%d = pigment { average pigment_map {\n", level);
        for (a = 0; a < 3; a++)
            fprintf(f, "  [1 function { VF_Frac(%.17g * (%c - %.17g) / %.17g) } color_map { [0 rgb 0] [1 rgb %s] }]\n",
                    k, axis[a], enc->lo[a], enc->hi[a] - enc->lo[a], unit[a]);
        fputs("} }\n", f);
    }
    /* Normal: slope's value is 0.5 + asin(n.axis)/pi; slope { x, 0, 1/k }
     * gives frac(k value). */
    for (level = 0; level < VF_FINE_LEVELS; level++) {
        double k = pow(VF_FINE_K, level);
        fprintf(f, "#declare VF_N%d = pigment { average pigment_map {\n", level);
        for (a = 0; a < 3; a++) {
            if (level == 0) fprintf(f, "  [1 slope { %c }", axis[a]);
            else fprintf(f, "  [1 slope { %c, 0, %.17g }", axis[a], 1.0 / k);
            fprintf(f, " color_map { [0 rgb 0] [1 rgb %s] }]\n", unit[a]);
        }
        fputs("} }\n", f);
    }
}

/* ------------------------------------------------------------ materials */

static void put_phong(tr_ctx *c, const durer_material *m)
{
    FILE *f = c->f;
    fputs("texture { pigment { ", f);
    put_color(f, m->diffuse);
    fprintf(f, " } finish { ambient %.17g diffuse 1 emission 0", m->ambient);
    if (m->specular.r != 0 || m->specular.g != 0 || m->specular.b != 0)
        fprintf(f, " phong %.17g phong_size %.17g", (m->specular.r + m->specular.g + m->specular.b) / 3, m->exponent);
    fputs(" } }", f);
}

static void put_materials(tr_ctx *c)
{
    size_t n = durer_scene_material_count(c->s), k;
    int pass;
    durer_material def;
    def.diffuse.r = def.diffuse.g = def.diffuse.b = 1; /* durer.h: white diffuse, no specular */
    def.specular.r = def.specular.g = def.specular.b = 0;
    def.exponent = 0;
    def.ambient = 1;
    fputs("#declare VF_MD = ", c->f);
    put_phong(c, &def);
    fputs("\n", c->f);
    /* Phong materials first: checkers name two of them. */
    for (pass = 0; pass < 2; pass++)
        for (k = 0; k < n; k++) {
            durer_material_info mi;
            durer_scene_get_material(c->s, (uint32_t)k, &mi);
            if (c->view->file) vf_material_from_file(c->view->file, (uint32_t)k, &mi);
            if (pass == 0 && mi.kind == DURER_MATERIAL_PHONG) {
                const durer_color *sp = &mi.phong.specular;
                if (sp->r != sp->g || sp->g != sp->b)
                    note(c->map, "material %lu: coloured specular (POV-Ray's phong is grey)", (unsigned long)k);
                fprintf(c->f, "#declare VF_M%lu = ", (unsigned long)k);
                put_phong(c, &mi.phong);
                fputs("\n", c->f);
            } else if (pass == 1 && mi.kind == DURER_MATERIAL_CHECKER) {
                durer_material_info a, b;
                double inv[16];
                durer_scene_get_material(c->s, mi.material_a, &a);
                durer_scene_get_material(c->s, mi.material_b, &b);
                if (c->view->file) {
                    vf_material_from_file(c->view->file, mi.material_a, &a);
                    vf_material_from_file(c->view->file, mi.material_b, &b);
                }
                if (a.kind != DURER_MATERIAL_PHONG || b.kind != DURER_MATERIAL_PHONG)
                    note(c->map, "material %lu: a checker of checkers", (unsigned long)k);
                /* durer evaluates the cell at q = M p; POV-Ray's pattern at
                 * T^-1 p, so T = M^-1. */
                if (!affine_inverse(mi.matrix, inv)) {
                    fail(c, "material %lu: singular checker matrix", (unsigned long)k);
                    return;
                }
                fprintf(c->f, "#declare VF_M%lu = texture { checker texture { VF_M%lu } texture { VF_M%lu }",
                        (unsigned long)k, (unsigned long)mi.material_a, (unsigned long)mi.material_b);
                put_matrix(c->f, inv);
                fputs(" }\n", c->f);
            }
        }
    fputs("#macro VF_Tex(O, I, L, M)\n"
          "  #switch (VF_Pass)\n"
          "  #case (0) texture { pigment { rgb <O, I, L> / 65535 } finish { VF_Flat } } #break\n"
          "  #case (1) texture { pigment { VF_P0 } finish { VF_Flat } } #break\n"
          "  #case (2) texture { pigment { VF_P1 } finish { VF_Flat } } #break\n"
          "  #case (3) texture { pigment { VF_P2 } finish { VF_Flat } } #break\n"
          "  #case (4) texture { pigment { VF_N0 } finish { VF_Flat } } #break\n"
          "  #case (5) texture { pigment { VF_N1 } finish { VF_Flat } } #break\n"
          "  #case (6) texture { pigment { VF_N2 } finish { VF_Flat } } #break\n"
          "  #case (8) texture { pigment { rgb 1 } finish { VF_Flat } }\n"
          "    interior_texture { pigment { rgb 0 } finish { VF_Flat } } #break\n"
          "  #else texture { M }\n"
          "  #end\n"
          "#end\n",
          c->f);
}

/* -------------------------------------------------------- camera, lights */

typedef struct camera_frame {
    durer_vec3 eye, w, right, up; /* right and up span the whole image */
} camera_frame;

/* durer.h's camera: w = normalise(direction), right = normalise(w x up),
 * up' = right x w; perspective extents 2 tan(fov/2) high, orthographic
 * `size` high, aspect times as wide. */
static void camera_frame_of(const vf_view *v, camera_frame *cf)
{
    const durer_camera *cam = &v->camera;
    double aspect = cam->aspect > 0 ? cam->aspect : (double)v->width / (double)v->height;
    double height =
        cam->kind == DURER_CAMERA_PERSPECTIVE ? 2 * tan(cam->fov_degrees * 3.14159265358979323846 / 360.0) : cam->size;
    durer_vec3 r;
    cf->eye = cam->position;
    cf->w = normalize(cam->direction);
    r = normalize(cross(cf->w, cam->up));
    cf->up = scale(cross(r, cf->w), height);
    cf->right = scale(r, height * aspect);
}

static void put_camera(tr_ctx *c, const camera_frame *cf)
{
    FILE *f = c->f;
    if (c->view->camera.kind == DURER_CAMERA_PERSPECTIVE) {
        fputs("camera { perspective location ", f);
        put_vec(f, cf->eye);
    } else {
        /* durer's orthographic rays run from t = -inf: start POV-Ray's far
         * enough behind every finite object and every plane at the corners. */
        durer_box b;
        double tmin = c->plane_tmin, back;
        if (durer_scene_bounds(c->s, &b) == DURER_OK && b.min.x <= b.max.x && b.min.y <= b.max.y &&
            b.min.z <= b.max.z) {
            int k;
            for (k = 0; k < 8; k++) {
                durer_vec3 p = v3(k & 1 ? b.max.x : b.min.x, k & 2 ? b.max.y : b.min.y, k & 4 ? b.max.z : b.min.z);
                double t = dot(sub(p, cf->eye), cf->w);
                if (t < tmin) tmin = t;
            }
        }
        back = (tmin < 0 ? -tmin : 0) * 1.01 + 1.0;
        fputs("camera { orthographic location ", f);
        put_vec(f, sub(cf->eye, scale(cf->w, back)));
    }
    fputs(" direction ", f);
    put_vec(f, cf->w);
    fputs(" right ", f);
    put_vec(f, cf->right);
    fputs(" up ", f);
    put_vec(f, cf->up);
    fputs(" }\n", f);
}

static void put_lights(tr_ctx *c, const camera_frame *cf)
{
    FILE *f = c->f;
    size_t n = durer_scene_light_count(c->s), k;
    durer_box b;
    durer_vec3 center = cf->eye;
    double reach = 1;
    if (durer_scene_bounds(c->s, &b) == DURER_OK && b.min.x <= b.max.x && b.min.y <= b.max.y && b.min.z <= b.max.z) {
        center = scale(add(b.min, b.max), 0.5);
        reach = sqrt(dot(sub(b.max, b.min), sub(b.max, b.min))) + 1;
    }
    reach += sqrt(dot(sub(cf->eye, center), sub(cf->eye, center)));
    fputs("#if (VF_Pass = 7)\nbackground { ", f);
    put_color(f, durer_scene_get_background(c->s));
    fputs(" }\n", f);
    for (k = 0; k < n; k++) {
        durer_light_info li;
        durer_scene_get_light(c->s, (uint32_t)k, &li);
        if (li.kind == DURER_LIGHT_DIRECTIONAL) {
            /* A parallel light far up-stream, pointing along the direction. */
            durer_vec3 at = sub(center, scale(normalize(li.direction), 100 * reach));
            fputs("light_source { ", f);
            put_vec(f, at);
            fputs(", ", f);
            put_color(f, li.color);
            fputs(" parallel point_at ", f);
            put_vec(f, add(at, li.direction));
            fputs(" }\n", f);
        } else {
            /* durer: 1/(c + l d + q d^2).  POV-Ray: 2/(1 + (d/fd)^fp).  With
             * c > 0 and one of l, q: 1/(c + k d^p) = 2/(1 + d^p/(c/k)) / (2c),
             * so fd = (c/k)^(1/p), fp = p and the colour is divided by 2c. */
            durer_color col = li.color;
            double scale_by = 1, k_fade = li.linear != 0 ? li.linear : li.quadratic;
            int power = li.linear != 0 ? 1 : 2, fades = li.linear != 0 || li.quadratic != 0;
            if (fades && (li.constant <= 0 || (li.linear != 0 && li.quadratic != 0)))
                note(c->map, "light %lu: attenuation %g %g %g (POV-Ray's fade is 2/(1+(d/fd)^fp))", (unsigned long)k,
                     li.constant, li.linear, li.quadratic);
            if (li.constant > 0) scale_by = fades ? 1 / (2 * li.constant) : 1 / li.constant;
            col.r *= scale_by;
            col.g *= scale_by;
            col.b *= scale_by;
            fputs("light_source { ", f);
            put_vec(f, li.position);
            fputs(", ", f);
            put_color(f, col);
            if (fades && li.constant > 0)
                fprintf(f, " fade_distance %.17g fade_power %d", pow(li.constant / k_fade, 1.0 / power), power);
            fputs(" }\n", f);
        }
    }
    fputs("#else\nbackground { rgb 0 }\n#end\n", f);
}

/* ------------------------------------------------------------ geometry */

static void emit_members(tr_ctx *c, uint32_t group, const double w[16], uint32_t inst, uint32_t top, int in_csg,
                         int depth);

/* Orthographic: the least t at which a plane meets the window's corner rays. */
static void note_plane(tr_ctx *c, const double w[16], durer_vec3 n, double offset)
{
    durer_vec3 nw = mat_normal(w, n), p0 = mat_point(w, scale(n, offset)), dir = normalize(c->view->camera.direction);
    double den = dot(nw, dir);
    int k;
    if (c->view->camera.kind != DURER_CAMERA_ORTHOGRAPHIC || den == 0) return;
    for (k = 0; k < 4; k++) {
        double t = dot(nw, sub(p0, c->corner[k])) / den;
        if (t < c->plane_tmin) c->plane_tmin = t;
    }
}

/* "triangle { ... }" of object-space vertices a, b, d under the world
 * matrix w, left open for what follows (whose matrix is then the identity).
 * Flat shapes go to POV-Ray in world coordinates: its interior_texture
 * picks the wrong side of a transformed triangle, and the front-face pass
 * needs the right one.  POV-Ray's front side (texture, not interior_texture)
 * is the one its normal (b - a) x (d - a) turned round points to, the
 * opposite of durer's winding side, so two vertices are given the other way
 * round; a mirroring w turns durer's normal (carried by w^-T) the other way
 * from the world winding, so then they are not. */
static void put_triangle(FILE *f, const double w[16], durer_vec3 a, durer_vec3 b, durer_vec3 d)
{
    int mirrored = mat_det(w) < 0;
    fputs("triangle { ", f);
    put_vec(f, mat_point(w, a));
    fputs(", ", f);
    put_vec(f, mat_point(w, mirrored ? b : d));
    fputs(", ", f);
    put_vec(f, mat_point(w, mirrored ? d : b));
}

/* "polygon { ... }" of object-space vertices under w, left open.  POV-Ray
 * takes its normal from the first corner that is not flat, and its front
 * side is where that normal points: so the list starts at the corner that
 * turns most with durer's normal (Newell's, carried by w^-T), whatever the
 * polygon's concave corners. */
static void put_polygon(FILE *f, const double w[16], const durer_vec3 *v, size_t n)
{
    durer_vec3 newell = v3(0, 0, 0);
    int mirrored = mat_det(w) < 0;
    size_t k, start = 0;
    double best = -INFINITY;
#define CORNER(i) mat_point(w, v[mirrored ? (n - (i) % n) % n : (i) % n])
    for (k = 0; k < n; k++) newell = add(newell, cross(CORNER(k), CORNER(k + 1)));
    for (k = 0; k < n; k++) {
        double turn = dot(cross(sub(CORNER(k + 1), CORNER(k)), sub(CORNER(k + 2), CORNER(k))), newell);
        if (turn > best) best = turn, start = k;
    }
    /* POV-Ray closes a polygon by repeating its first vertex. */
    fprintf(f, "polygon { %lu", (unsigned long)n + 1);
    for (k = 0; k <= n; k++) {
        fputs(", ", f);
        put_vec(f, CORNER(start + k));
    }
#undef CORNER
}

static int degenerate(durer_vec3 a, durer_vec3 b, durer_vec3 d)
{
    durer_vec3 n = cross(sub(b, a), sub(d, a));
    return n.x == 0 && n.y == 0 && n.z == 0;
}

/* A drawn mesh: a union of double-precision triangles in world
 * coordinates (put_triangle), left open. */
static void put_mesh(FILE *f, const double w[16], const durer_object_info *o)
{
    size_t t;
    fputs("union {\n", f);
    for (t = 0; t < o->u.mesh.triangle_count; t++) {
        const uint32_t *ix = o->u.mesh.indices + 3 * t;
        const durer_vec3 *v = o->u.mesh.vertices;
        if (degenerate(v[ix[0]], v[ix[1]], v[ix[2]])) continue; /* never hit, as in durer */
        put_triangle(f, w, v[ix[0]], v[ix[1]], v[ix[2]]);
        fputs(" }\n", f);
    }
}

/* Meshes that CSG needs as solids are declared once, as mesh2 (single
 * precision, the only closed mesh POV-Ray has). */
static void declare_meshes(tr_ctx *c)
{
    size_t n = durer_scene_object_count(c->s), id, t;
    for (id = 0; id < n; id++) {
        durer_object_info o;
        durer_vec3 *scratch = NULL;
        double ignored[16];
        if (!c->mesh_use[id] || durer_scene_get_object(c->s, (uint32_t)id, &o) != DURER_OK) continue;
        if (c->view->file && vf_object_from_file(c->view->file, (uint32_t)id, &o, ignored, &scratch) < 0) {
            fail(c, "out of memory");
            return;
        }
        if (c->mesh_use[id] & 2) {
            c->map->single_precision = 1;
            fprintf(c->f, "#declare VF_Solid%lu = mesh2 {\n vertex_vectors { %lu", (unsigned long)id,
                    (unsigned long)o.u.mesh.vertex_count);
            for (t = 0; t < o.u.mesh.vertex_count; t++) {
                fputs(",\n  ", c->f);
                put_vec(c->f, o.u.mesh.vertices[t]);
            }
            fprintf(c->f, " }\n face_indices { %lu", (unsigned long)o.u.mesh.triangle_count);
            for (t = 0; t < o.u.mesh.triangle_count; t++)
                fprintf(c->f, ",\n  <%lu, %lu, %lu>", (unsigned long)o.u.mesh.indices[3 * t],
                        (unsigned long)o.u.mesh.indices[3 * t + 2], (unsigned long)o.u.mesh.indices[3 * t + 1]);
            fputs(" }\n inside_vector <0.2718281828, 0.3141592653, 0.9> }\n", c->f);
        }
        free(scratch);
    }
}

/* Which meshes are drawn, and how (a walk that writes nothing). */
static void mark_meshes(tr_ctx *c, uint32_t group, int in_csg, int depth)
{
    size_t n = durer_scene_group_size(c->s, group), k;
    if (depth > DURER_MAX_NESTING + 1) return;
    for (k = 0; k < n; k++) {
        durer_member m;
        if (durer_scene_get_member(c->s, group, k, &m) != DURER_OK) continue;
        if (m.kind == DURER_MEMBER_INSTANCE) {
            durer_instance_info in;
            if (durer_scene_get_instance(c->s, m.id, &in) == DURER_OK) mark_meshes(c, in.child, in_csg, depth + 1);
        } else {
            durer_object_info o;
            if (durer_scene_get_object(c->s, m.id, &o) != DURER_OK) continue;
            if (o.type == DURER_OBJECT_MESH) c->mesh_use[m.id] |= in_csg ? 2 : 1;
            if (o.type == DURER_OBJECT_CSG) mark_meshes(c, o.u.csg.children, 1, depth + 1);
        }
    }
}

static void emit_object(tr_ctx *c, uint32_t id, const double w[16], uint32_t inst, uint32_t top, int in_csg, int depth)
{
    FILE *f = c->f;
    durer_object_info o;
    uint32_t leaf = in_csg ? id : DURER_INVALID_ID;
    size_t k;
    double from_file[16];
    durer_vec3 *scratch = NULL;
    if (durer_scene_get_object(c->s, id, &o) != DURER_OK) {
        fail(c, "object %lu: cannot be read", (unsigned long)id);
        return;
    }
    /* The scene file's own numbers, transform and material, when read. */
    if (c->view->file) {
        int got = vf_object_from_file(c->view->file, id, &o, from_file, &scratch);
        if (got < 0) {
            fail(c, "out of memory");
            return;
        }
        if (got) w = from_file;
    }
    switch (o.type) {
    case DURER_OBJECT_SPHERE:
        fputs("sphere { ", f);
        put_vec(f, o.u.sphere.center);
        fprintf(f, ", %.17g", o.u.sphere.radius);
        break;
    case DURER_OBJECT_PLANE:
        note_plane(c, w, o.u.plane.normal, o.u.plane.offset);
        fputs("plane { ", f);
        put_vec(f, o.u.plane.normal);
        fprintf(f, ", %.17g", o.u.plane.offset);
        break;
    case DURER_OBJECT_BOX:
        fputs("box { ", f);
        put_vec(f, o.u.box.min);
        fputs(", ", f);
        put_vec(f, o.u.box.max);
        break;
    case DURER_OBJECT_TRIANGLE:
        put_triangle(f, w, o.u.triangle.v[0], o.u.triangle.v[1], o.u.triangle.v[2]);
        w = identity;
        break;
    case DURER_OBJECT_POLYGON:
        put_polygon(f, w, o.u.polygon.vertices, o.u.polygon.count);
        w = identity;
        break;
    case DURER_OBJECT_MESH:
        if (in_csg) {
            fprintf(f, "object { VF_Solid%lu", (unsigned long)id);
            break;
        }
        put_mesh(f, w, &o);
        w = identity;
        break;
    case DURER_OBJECT_CSG: {
        static const char *op[3] = {"merge", "intersection", "difference"};
        uint32_t csg_top = in_csg ? top : id;
        size_t n = durer_scene_group_size(c->s, o.u.csg.children);
        if ((int)o.u.csg.op < 0 || (int)o.u.csg.op > 2) {
            fail(c, "object %lu: unknown CSG operation", (unsigned long)id);
            return;
        }
        fprintf(f, "%s {\n", op[o.u.csg.op]);
        for (k = 0; k < n; k++) {
            durer_member m;
            durer_scene_get_member(c->s, o.u.csg.children, k, &m);
            if (m.kind == DURER_MEMBER_OBJECT) {
                emit_object(c, m.id, w, inst, csg_top, 1, depth + 1);
            } else {
                /* An instanced group is one operand: the merge of its members. */
                durer_instance_info in;
                double wc[16];
                durer_scene_get_instance(c->s, m.id, &in);
                vf_mat_mul(w, in.matrix, wc);
                if (durer_scene_group_size(c->s, in.child) > 1) fputs("merge {\n", f);
                emit_members(c, in.child, wc, inst, csg_top, 1, depth + 1);
                if (durer_scene_group_size(c->s, in.child) > 1) fputs("}\n", f);
            }
        }
        fputs(c->view->shadows ? "}\n" : "no_shadow }\n", f);
        return;
    }
    default: fail(c, "object %lu: unknown type %d", (unsigned long)id, (int)o.type); return;
    }
    free(scratch);
    put_leaf_tail(c, w, top, inst, leaf, o.material);
}

static void emit_members(tr_ctx *c, uint32_t group, const double w[16], uint32_t inst, uint32_t top, int in_csg,
                         int depth)
{
    size_t n = durer_scene_group_size(c->s, group), k;
    if (depth > DURER_MAX_NESTING + 1) {
        fail(c, "nesting deeper than DURER_MAX_NESTING");
        return;
    }
    for (k = 0; k < n && !c->failed; k++) {
        durer_member m;
        if (durer_scene_get_member(c->s, group, k, &m) != DURER_OK) {
            fail(c, "group %lu: member %lu cannot be read", (unsigned long)group, (unsigned long)k);
            return;
        }
        if (m.kind == DURER_MEMBER_OBJECT) {
            emit_object(c, m.id, w, inst, in_csg ? top : m.id, in_csg, depth);
        } else {
            durer_instance_info in;
            double wc[16];
            durer_scene_get_instance(c->s, m.id, &in);
            vf_mat_mul(w, in.matrix, wc);
            /* Inside CSG the object is the CSG node, found through the
             * instances above it: durer reports those, not the inner ones. */
            emit_members(c, in.child, wc, in_csg ? inst : m.id, top, in_csg, depth + 1);
        }
    }
}

int vf_translate(FILE *f, const vf_view *view, const vf_encoding *enc, vf_mapping *mapping, char *err, size_t err_size)
{
    tr_ctx c;
    camera_frame cf;
    size_t objects = durer_scene_object_count(view->scene);
    int k;
    memset(&c, 0, sizeof c);
    memset(mapping, 0, sizeof *mapping);
    mapping->lighting_exact = 1;
    c.f = f;
    c.s = view->scene;
    c.view = view;
    c.map = mapping;
    c.err = err;
    c.err_size = err_size;
    c.plane_tmin = INFINITY;
    c.mesh_use = calloc(objects ? objects : 1, 1);
    if (!c.mesh_use) {
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    camera_frame_of(view, &cf);
    for (k = 0; k < 4; k++)
        c.corner[k] = add(cf.eye, add(scale(cf.right, k & 1 ? 0.5 : -0.5), scale(cf.up, k & 2 ? 0.5 : -0.5)));
    put_header(&c, enc);
    put_materials(&c);
    mark_meshes(&c, DURER_ROOT_GROUP, 0, 0);
    declare_meshes(&c);
    emit_members(&c, DURER_ROOT_GROUP, identity, DURER_INVALID_ID, DURER_INVALID_ID, 0, 0);
    /* The camera last: the planes' reach is known once they are written. */
    put_camera(&c, &cf);
    put_lights(&c, &cf);
    free(c.mesh_use);
    if (!c.failed && ferror(f)) fail(&c, "write error");
    return c.failed ? -1 : 0;
}
