/* structure.c -- the scene's structure from durer's introspection, and the
 * comparison with the one verify's own reader takes from the file's text
 * (reader.c).  A difference is a FAIL of its own kind, `translation`: a
 * parser or build bug that the introspection path would carry into POV-Ray
 * unseen (docs/verification.md). */
#include "verify.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

vf_shape *vf_structure_add_shape(vf_structure *st)
{
    vf_shape *sh;
    if (st->count == st->cap) {
        size_t bigger = st->cap ? 2 * st->cap : 16;
        vf_shape *grown = realloc(st->shapes, bigger * sizeof *grown);
        if (!grown) return NULL;
        st->shapes = grown;
        st->cap = bigger;
    }
    sh = &st->shapes[st->count++];
    memset(sh, 0, sizeof *sh);
    memcpy(sh->world, identity, sizeof identity);
    sh->material = DURER_DEFAULT_MATERIAL;
    sh->csg_parent = DURER_INVALID_ID;
    return sh;
}

vf_material_desc *vf_structure_add_material(vf_structure *st)
{
    vf_material_desc *m;
    if (st->material_count == st->material_cap) {
        size_t bigger = st->material_cap ? 2 * st->material_cap : 8;
        vf_material_desc *grown = realloc(st->materials, bigger * sizeof *grown);
        if (!grown) return NULL;
        st->materials = grown;
        st->material_cap = bigger;
    }
    m = &st->materials[st->material_count++];
    memset(m, 0, sizeof *m);
    return m;
}

vf_light_desc *vf_structure_add_light(vf_structure *st)
{
    vf_light_desc *l;
    if (st->light_count == st->light_cap) {
        size_t bigger = st->light_cap ? 2 * st->light_cap : 8;
        vf_light_desc *grown = realloc(st->lights, bigger * sizeof *grown);
        if (!grown) return NULL;
        st->lights = grown;
        st->light_cap = bigger;
    }
    l = &st->lights[st->light_count++];
    memset(l, 0, sizeof *l);
    return l;
}

void vf_light_numbers(double d[VF_LIGHT_NUMBERS], int kind, const double dir_or_pos[3], const double color[3],
                      const double attenuation[3])
{
    double len = 1;
    int k;
    if (kind == DURER_LIGHT_DIRECTIONAL)
        len = sqrt(dir_or_pos[0] * dir_or_pos[0] + dir_or_pos[1] * dir_or_pos[1] + dir_or_pos[2] * dir_or_pos[2]);
    if (!(len > 0)) len = 1;
    d[0] = kind;
    for (k = 0; k < 3; k++) {
        d[1 + k] = dir_or_pos[k] / len;
        d[4 + k] = color[k];
        d[7 + k] = kind == DURER_LIGHT_DIRECTIONAL ? 0 : attenuation[k];
    }
}

void vf_structure_free(vf_structure *st)
{
    size_t k;
    for (k = 0; k < st->count; k++) {
        free(st->shapes[k].v);
        free(st->shapes[k].index);
    }
    free(st->shapes);
    free(st->materials);
    free(st->lights);
    memset(st, 0, sizeof *st);
}

void vf_mat_mul(const double a[16], const double b[16], double out[16])
{
    double t[16];
    int i, j, k;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            double s = 0;
            for (k = 0; k < 4; k++) s += a[4 * i + k] * b[4 * k + j];
            t[4 * i + j] = s;
        }
    memcpy(out, t, sizeof t);
}

static int put_vecs(vf_shape *sh, const durer_vec3 *v, size_t n, size_t extra)
{
    size_t k;
    sh->v = malloc((3 * n + extra) * sizeof *sh->v);
    if (!sh->v) return -1;
    for (k = 0; k < n; k++) {
        sh->v[3 * k] = v[k].x;
        sh->v[3 * k + 1] = v[k].y;
        sh->v[3 * k + 2] = v[k].z;
    }
    sh->count = 3 * n + extra;
    return 0;
}

static int walk(const durer_scene *s, vf_structure *st, uint32_t group, const double w[16], uint32_t csg, int depth);

static int add_object(const durer_scene *s, vf_structure *st, uint32_t id, const double w[16], uint32_t csg, int depth)
{
    durer_object_info o;
    vf_shape *sh;
    int rc = 0;
    if (durer_scene_get_object(s, id, &o) != DURER_OK || !(sh = vf_structure_add_shape(st))) return -1;
    sh->object = id;
    sh->type = (int)o.type;
    sh->material = o.material;
    sh->csg_parent = csg;
    memcpy(sh->world, w, sizeof sh->world);
    switch (o.type) {
    case DURER_OBJECT_SPHERE:
        rc = put_vecs(sh, &o.u.sphere.center, 1, 1);
        if (rc == 0) sh->v[3] = o.u.sphere.radius;
        break;
    case DURER_OBJECT_PLANE:
        rc = put_vecs(sh, &o.u.plane.normal, 1, 1);
        if (rc == 0) sh->v[3] = o.u.plane.offset;
        break;
    case DURER_OBJECT_BOX: {
        durer_vec3 b[2];
        b[0] = o.u.box.min;
        b[1] = o.u.box.max;
        rc = put_vecs(sh, b, 2, 0);
        break;
    }
    case DURER_OBJECT_TRIANGLE: rc = put_vecs(sh, o.u.triangle.v, 3, 0); break;
    case DURER_OBJECT_POLYGON: rc = put_vecs(sh, o.u.polygon.vertices, o.u.polygon.count, 0); break;
    case DURER_OBJECT_MESH:
        rc = put_vecs(sh, o.u.mesh.vertices, o.u.mesh.vertex_count, 0);
        sh->index_count = 3 * o.u.mesh.triangle_count;
        sh->index = malloc((sh->index_count ? sh->index_count : 1) * sizeof *sh->index);
        if (!sh->index) rc = -1;
        else if (sh->index_count) memcpy(sh->index, o.u.mesh.indices, sh->index_count * sizeof *sh->index);
        break;
    case DURER_OBJECT_CSG:
        sh->csg_op = (int)o.u.csg.op;
        rc = walk(s, st, o.u.csg.children, w, id, depth + 1);
        break;
    }
    return rc;
}

static int walk(const durer_scene *s, vf_structure *st, uint32_t group, const double w[16], uint32_t csg, int depth)
{
    size_t n = durer_scene_group_size(s, group), k;
    if (depth > DURER_MAX_NESTING + 1) return -1;
    for (k = 0; k < n; k++) {
        durer_member m;
        if (durer_scene_get_member(s, group, k, &m) != DURER_OK) return -1;
        if (m.kind == DURER_MEMBER_INSTANCE) {
            durer_instance_info in;
            double wc[16];
            if (durer_scene_get_instance(s, m.id, &in) != DURER_OK) return -1;
            vf_mat_mul(w, in.matrix, wc);
            if (walk(s, st, in.child, wc, csg, depth + 1) != 0) return -1;
        } else if (add_object(s, st, m.id, w, csg, depth) != 0) {
            return -1;
        }
    }
    return 0;
}

static int by_object(const void *a, const void *b)
{
    const vf_shape *x = a, *y = b;
    return x->object < y->object ? -1 : x->object > y->object;
}

int vf_structure_of_scene(const durer_scene *s, vf_structure *out, char *err, size_t err_size)
{
    size_t n = durer_scene_material_count(s), k;
    memset(out, 0, sizeof *out);
    for (k = 0; k < n; k++) {
        durer_material_info mi;
        vf_material_desc *m = vf_structure_add_material(out);
        if (!m || durer_scene_get_material(s, (uint32_t)k, &mi) != DURER_OK) goto fail;
        m->kind = (int)mi.kind;
        m->phong[0] = mi.phong.diffuse.r, m->phong[1] = mi.phong.diffuse.g, m->phong[2] = mi.phong.diffuse.b;
        m->phong[3] = mi.phong.specular.r, m->phong[4] = mi.phong.specular.g, m->phong[5] = mi.phong.specular.b;
        m->phong[6] = mi.phong.exponent;
        if (mi.kind == DURER_MATERIAL_CHECKER) {
            memcpy(m->matrix, mi.matrix, sizeof m->matrix);
            m->a = mi.material_a;
            m->b = mi.material_b;
        }
    }
    for (k = 0; k < durer_scene_light_count(s); k++) {
        durer_light_info li;
        vf_light_desc *l = vf_structure_add_light(out);
        durer_vec3 at;
        double where[3], color[3], att[3];
        if (!l || durer_scene_get_light(s, (uint32_t)k, &li) != DURER_OK) goto fail;
        at = li.kind == DURER_LIGHT_DIRECTIONAL ? li.direction : li.position;
        where[0] = at.x, where[1] = at.y, where[2] = at.z;
        color[0] = li.color.r, color[1] = li.color.g, color[2] = li.color.b;
        att[0] = li.constant, att[1] = li.linear, att[2] = li.quadratic;
        vf_light_numbers(l->v, (int)li.kind, where, color, att);
    }
    if (walk(s, out, DURER_ROOT_GROUP, identity, DURER_INVALID_ID, 0) != 0) goto fail;
    qsort(out->shapes, out->count, sizeof *out->shapes, by_object);
    return 0;
fail:
    vf_structure_free(out);
    snprintf(err, err_size, "the scene's structure cannot be read (out of memory?)");
    return -1;
}

static int same(double a, double b)
{
    double scale = fmax(1.0, fmax(fabs(a), fabs(b)));
    return fabs(a - b) <= 1e-12 * scale;
}

/* The first index where two arrays of numbers differ, or -1. */
static long first_difference(const double *a, const double *b, size_t n)
{
    size_t k;
    for (k = 0; k < n; k++)
        if (!same(a[k], b[k])) return (long)k;
    return -1;
}

static const char *type_name(int type)
{
    const char *name = durer_object_type_name((durer_object_type)type);
    return name ? name : "object";
}

int vf_structure_compare(const vf_structure *a, const vf_structure *b, char *why, size_t why_size)
{
    size_t k;
    long at;
    if (a->material_count != b->material_count) {
        snprintf(why, why_size, "%lu materials in durer's scene, %lu in the file", (unsigned long)a->material_count,
                 (unsigned long)b->material_count);
        return -1;
    }
    for (k = 0; k < a->material_count; k++) {
        const vf_material_desc *x = &a->materials[k], *y = &b->materials[k];
        if (x->kind != y->kind || (x->kind == DURER_MATERIAL_PHONG && first_difference(x->phong, y->phong, 7) >= 0) ||
            (x->kind == DURER_MATERIAL_CHECKER &&
             (x->a != y->a || x->b != y->b || first_difference(x->matrix, y->matrix, 16) >= 0))) {
            snprintf(why, why_size, "material %lu differs", (unsigned long)k);
            return -1;
        }
    }
    if (a->light_count != b->light_count) {
        snprintf(why, why_size, "%lu lights in durer's scene, %lu in the file", (unsigned long)a->light_count,
                 (unsigned long)b->light_count);
        return -1;
    }
    for (k = 0; k < a->light_count; k++)
        if ((at = first_difference(a->lights[k].v, b->lights[k].v, VF_LIGHT_NUMBERS)) >= 0) {
            snprintf(why, why_size, "light %lu differs (number %ld: %.17g, the file's %.17g)", (unsigned long)k, at,
                     a->lights[k].v[at], b->lights[k].v[at]);
            return -1;
        }
    if (a->count != b->count) {
        snprintf(why, why_size, "%lu objects in durer's scene, %lu in the file", (unsigned long)a->count,
                 (unsigned long)b->count);
        return -1;
    }
    for (k = 0; k < a->count; k++) {
        const vf_shape *x = &a->shapes[k], *y = &b->shapes[k];
        const char *what = NULL;
        char detail[160] = "";
        if (x->object != y->object || x->type != y->type) what = "the object's id or type";
        else if (x->csg_parent != y->csg_parent) what = "the CSG object holding it";
        else if (x->type == DURER_OBJECT_CSG && x->csg_op != y->csg_op) what = "the CSG operation";
        else if (x->type != DURER_OBJECT_CSG && x->material != y->material) what = "the material";
        else if ((at = first_difference(x->world, y->world, 16)) >= 0) {
            what = "the transform";
            snprintf(detail, sizeof detail, " (matrix element %ld: %.17g, the file's %.17g)", at, x->world[at],
                     y->world[at]);
        } else if (x->count != y->count || x->index_count != y->index_count) what = "the number of vertices or triangles";
        else if ((at = first_difference(x->v, y->v, x->count)) >= 0) {
            what = "the shape";
            snprintf(detail, sizeof detail, " (number %ld: %.17g, the file's %.17g)", at, x->v[at], y->v[at]);
        } else if (x->index_count && memcmp(x->index, y->index, x->index_count * sizeof *x->index) != 0)
            what = "the triangles";
        if (what) {
            snprintf(why, why_size, "object %lu (%s): durer's scene and the file differ in %s%s",
                     (unsigned long)x->object, type_name(x->type), what, detail);
            return -1;
        }
    }
    return 0;
}

static int by_id(const void *key, const void *shape)
{
    uint32_t id = *(const uint32_t *)key;
    const vf_shape *sh = shape;
    return id < sh->object ? -1 : id > sh->object;
}

static durer_vec3 vec_at(const double *v)
{
    durer_vec3 r;
    r.x = v[0];
    r.y = v[1];
    r.z = v[2];
    return r;
}

int vf_object_from_file(const vf_structure *file, uint32_t id, durer_object_info *o, double world[16],
                        durer_vec3 **scratch)
{
    const vf_shape *sh = bsearch(&id, file->shapes, file->count, sizeof *file->shapes, by_id);
    size_t k, n;
    *scratch = NULL;
    if (!sh || sh->type != (int)o->type) return 0;
    memcpy(world, sh->world, sizeof sh->world);
    if (o->type != DURER_OBJECT_CSG) o->material = sh->material;
    switch (o->type) {
    case DURER_OBJECT_SPHERE:
        o->u.sphere.center = vec_at(sh->v);
        o->u.sphere.radius = sh->v[3];
        break;
    case DURER_OBJECT_PLANE:
        o->u.plane.normal = vec_at(sh->v);
        o->u.plane.offset = sh->v[3];
        break;
    case DURER_OBJECT_BOX:
        o->u.box.min = vec_at(sh->v);
        o->u.box.max = vec_at(sh->v + 3);
        break;
    case DURER_OBJECT_TRIANGLE:
        for (k = 0; k < 3; k++) o->u.triangle.v[k] = vec_at(sh->v + 3 * k);
        break;
    case DURER_OBJECT_POLYGON:
    case DURER_OBJECT_MESH:
        n = sh->count / 3;
        *scratch = malloc((n ? n : 1) * sizeof **scratch);
        if (!*scratch) return -1;
        for (k = 0; k < n; k++) (*scratch)[k] = vec_at(sh->v + 3 * k);
        if (o->type == DURER_OBJECT_POLYGON) {
            o->u.polygon.vertices = *scratch;
            o->u.polygon.count = n;
        } else {
            o->u.mesh.vertices = *scratch;
            o->u.mesh.vertex_count = n;
            o->u.mesh.indices = sh->index;
            o->u.mesh.triangle_count = sh->index_count / 3;
        }
        break;
    case DURER_OBJECT_CSG: o->u.csg.op = (durer_csg_op)sh->csg_op; break;
    }
    return 1;
}

void vf_material_from_file(const vf_structure *file, uint32_t k, durer_material_info *mi)
{
    const vf_material_desc *m;
    if (k >= file->material_count || file->materials[k].kind != (int)mi->kind) return;
    m = &file->materials[k];
    if (m->kind == DURER_MATERIAL_CHECKER) {
        memcpy(mi->matrix, m->matrix, sizeof mi->matrix);
        mi->material_a = m->a;
        mi->material_b = m->b;
        return;
    }
    mi->phong.diffuse.r = m->phong[0], mi->phong.diffuse.g = m->phong[1], mi->phong.diffuse.b = m->phong[2];
    mi->phong.specular.r = m->phong[3], mi->phong.specular.g = m->phong[4], mi->phong.specular.b = m->phong[5];
    mi->phong.exponent = m->phong[6];
}
