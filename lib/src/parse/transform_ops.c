/* transform_ops.c -- the ops of a Transform (and of a texture's Transform):
 * Scale, UniformScale, Translate, X/Y/ZRotate, Rotate { axis degrees } and
 * Matrix { 16 numbers, row-major }.  As in the course, each op multiplies
 * the matrix on the right, so the first op listed is outermost (applied
 * last to the object).  Matrices act on column vectors (durer.h). */
#include "matrix.h"
#include "parse/parser.h"

#include <math.h>
#include <string.h>

#define DR_PI 3.14159265358979323846

const char dr_transform_op_names[] = "Scale, UniformScale, Translate, XRotate, YRotate, ZRotate, Rotate, Matrix";

/* Exact for multiples of 90 degrees, so that axis-aligned rotations stay
 * axis-aligned (cos 90 = 6e-17 otherwise). */
static void sin_cos_degrees(double degrees, double *s, double *c)
{
    double r = fmod(degrees, 360.0);
    if (r < 0) r += 360.0;
    if (r == 0.0) {
        *s = 0;
        *c = 1;
    } else if (r == 90.0) {
        *s = 1;
        *c = 0;
    } else if (r == 180.0) {
        *s = 0;
        *c = -1;
    } else if (r == 270.0) {
        *s = -1;
        *c = 0;
    } else {
        *s = sin(r * (DR_PI / 180.0));
        *c = cos(r * (DR_PI / 180.0));
    }
}

/* Rotation by `degrees` about unit axis (x, y, z), right-handed (Rodrigues). */
static void axis_rotation(double x, double y, double z, double degrees, double m[16])
{
    double s, c, t;
    sin_cos_degrees(degrees, &s, &c);
    t = 1 - c;
    dr_mat_identity(m);
    m[0] = t * x * x + c;
    m[1] = t * x * y - z * s;
    m[2] = t * x * z + y * s;
    m[4] = t * x * y + z * s;
    m[5] = t * y * y + c;
    m[6] = t * y * z - x * s;
    m[8] = t * x * z - y * s;
    m[9] = t * y * z + x * s;
    m[10] = t * z * z + c;
}

/* Rotation about coordinate axis k; exact zeros off the rotation plane. */
static void coordinate_rotation(int k, double degrees, double m[16])
{
    double s, c;
    int a = (k + 1) % 3, b = (k + 2) % 3; /* the plane a -> b turns */
    sin_cos_degrees(degrees, &s, &c);
    dr_mat_identity(m);
    m[a * 4 + a] = c;
    m[a * 4 + b] = -s;
    m[b * 4 + a] = s;
    m[b * 4 + b] = c;
}

static durer_status parse_rotate(dr_parser *p, dr_token kw, double op[16])
{
    dr_token open;
    double v[4], len;
    durer_status st;
    if ((st = dr_parse_open(p, kw, &open)) || (st = dr_parse_numbers(p, open, v, 4)) ||
        (st = dr_parse_close(p, kw, open)))
        return st;
    len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(len > 0) || !isfinite(len))
        return dr_parse_error(p, kw, DURER_ERROR_PARSE, "expected a non-zero axis in Rotate, found %g %g %g", v[0],
                              v[1], v[2]);
    axis_rotation(v[0] / len, v[1] / len, v[2] / len, v[3], op);
    return DURER_OK;
}

static durer_status parse_matrix(dr_parser *p, dr_token kw, double op[16])
{
    dr_token open;
    durer_status st;
    if ((st = dr_parse_open(p, kw, &open)) || (st = dr_parse_numbers(p, open, op, 16)) ||
        (st = dr_parse_close(p, kw, open)))
        return st;
    if (op[12] != 0 || op[13] != 0 || op[14] != 0 || op[15] != 1)
        return dr_parse_error(p, kw, DURER_ERROR_UNSUPPORTED,
                              "expected an affine Matrix with last row 0 0 0 1, found %g %g %g %g", op[12], op[13],
                              op[14], op[15]);
    return DURER_OK;
}

/* One op into `op`: 1 if `kw` was one, 0 if not, or a negative status. */
static int parse_op(dr_parser *p, dr_token kw, double op[16])
{
    static const char *const rotations[3] = {"XRotate", "YRotate", "ZRotate"};
    double v[3];
    durer_status st;
    int k;
    dr_mat_identity(op);
    if (dr_token_is(kw, "Scale") || dr_token_is(kw, "UniformScale")) {
        int uniform = dr_token_is(kw, "UniformScale");
        if ((st = dr_parse_numbers(p, kw, v, uniform ? 1 : 3))) return st;
        if (uniform) v[1] = v[2] = v[0];
        op[0] = v[0];
        op[5] = v[1];
        op[10] = v[2];
        return 1;
    }
    if (dr_token_is(kw, "Translate")) {
        if ((st = dr_parse_numbers(p, kw, v, 3))) return st;
        op[3] = v[0];
        op[7] = v[1];
        op[11] = v[2];
        return 1;
    }
    for (k = 0; k < 3; k++)
        if (dr_token_is(kw, rotations[k])) {
            if ((st = dr_parse_numbers(p, kw, v, 1))) return st;
            coordinate_rotation(k, v[0], op);
            return 1;
        }
    if (dr_token_is(kw, "Rotate")) return (st = parse_rotate(p, kw, op)) ? st : 1;
    if (dr_token_is(kw, "Matrix")) return (st = parse_matrix(p, kw, op)) ? st : 1;
    return 0;
}

durer_status dr_parse_transform_ops(dr_parser *p, double m[16])
{
    double op[16], inv[16];
    dr_lexer before;
    dr_token kw;
    int r;
    dr_mat_identity(m);
    for (;;) {
        before = p->lex;
        kw = dr_lex_next(&p->lex);
        r = parse_op(p, kw, op);
        if (r < 0) return (durer_status)r;
        if (r == 0) {
            p->lex = before; /* not an op: leave it for the caller */
            return DURER_OK;
        }
        /* Instances need an inverse: say which op lost it, where it is. */
        if (!dr_mat_inverse(op, inv))
            return dr_parse_error(p, kw, DURER_ERROR_PARSE,
                                  "'%.*s' is singular or nearly so (condition number above 2^40)", (int)kw.len,
                                  kw.text);
        dr_mat_mul(m, op, m);
        if (!dr_mat_inverse(m, inv))
            return dr_parse_error(
                p, kw, DURER_ERROR_PARSE,
                "the transform is singular or nearly so (condition number above 2^40) once '%.*s' is applied",
                (int)kw.len, kw.text);
    }
}
