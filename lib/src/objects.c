/* objects.c -- adding objects, groups and instances to a scene. */
#include "matrix.h"
#include "memory.h"
#include "scene.h"
#include "shapes/shape.h"

#include <string.h>

static durer_status check_group(durer_scene *s, uint32_t group, const char *call)
{
    if (group >= s->group_count)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: no group %u (the scene has %lu)", call, (unsigned)group,
                        (unsigned long)s->group_count);
    return DURER_OK;
}

static durer_status check_material(durer_scene *s, uint32_t material, const char *call)
{
    if (material != DURER_DEFAULT_MATERIAL && material >= s->material_count)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: no material %u (the scene has %lu)", call,
                        (unsigned)material, (unsigned long)s->material_count);
    return DURER_OK;
}

static durer_status add_member(durer_scene *s, uint32_t group, durer_member_kind kind, uint32_t id)
{
    dr_group *g = &s->groups[group];
    durer_status st = dr_reserve(s, (void **)&g->members, &g->cap, g->count + 1, sizeof *g->members);
    if (st) return st;
    g->members[g->count].kind = kind;
    g->members[g->count].id = id;
    g->count++;
    return DURER_OK;
}

/* Validate the common arguments and hand out a zeroed object slot; the
 * caller's constructor fills it, then finish_object links it in. */
static durer_status begin_object(durer_scene *s, uint32_t group, uint32_t material, const char *call, dr_object **out)
{
    durer_status st = dr_check_mutable(s, call);
    if (st) return st;
    if ((st = check_group(s, group, call)) || (st = check_material(s, material, call))) return st;
    if (s->object_count >= DURER_MAX_OBJECTS)
        return dr_error(s, DURER_ERROR_LIMIT, "%s: more than %u objects", call, (unsigned)DURER_MAX_OBJECTS);
    if ((st = dr_reserve(s, (void **)&s->objects, &s->object_cap, s->object_count + 1, sizeof *s->objects))) return st;
    /* Reserve the member slot now, so that linking in cannot fail later. */
    if ((st = dr_reserve(s, (void **)&s->groups[group].members, &s->groups[group].cap, s->groups[group].count + 1,
                         sizeof(durer_member))))
        return st;
    *out = &s->objects[s->object_count];
    memset(*out, 0, sizeof **out);
    (*out)->group = group;
    (*out)->material = material;
    return DURER_OK;
}

static durer_status finish_object(durer_scene *s, durer_status made, int type, uint32_t *id)
{
    dr_object *o = &s->objects[s->object_count];
    uint32_t oid = (uint32_t)s->object_count;
    if (made != DURER_OK) return made;
    o->type = type;
    s->object_count++;
    add_member(s, o->group, DURER_MEMBER_OBJECT, oid); /* reserved: cannot fail */
    if (id) *id = oid;
    return DURER_OK;
}

#if DURER_FEATURE_SPHERE /* else feature_set.c */
durer_status durer_scene_add_sphere(durer_scene *s, uint32_t group, durer_vec3 center, double radius, uint32_t material,
                                    uint32_t *id)
{
    dr_object *o;
    durer_status st = begin_object(s, group, material, "durer_scene_add_sphere", &o);
    if (st) return st;
    return finish_object(s, dr_sphere_make(s, o, center, radius), DURER_OBJECT_SPHERE, id);
}
#endif

#if DURER_FEATURE_PLANE /* else feature_set.c */
durer_status durer_scene_add_plane(durer_scene *s, uint32_t group, durer_vec3 normal, double offset, uint32_t material,
                                   uint32_t *id)
{
    dr_object *o;
    durer_status st = begin_object(s, group, material, "durer_scene_add_plane", &o);
    if (st) return st;
    return finish_object(s, dr_plane_make(s, o, normal, offset), DURER_OBJECT_PLANE, id);
}
#endif

#if DURER_FEATURE_BOX /* else feature_set.c */
durer_status durer_scene_add_box(durer_scene *s, uint32_t group, durer_vec3 lo, durer_vec3 hi, uint32_t material,
                                 uint32_t *id)
{
    dr_object *o;
    durer_status st = begin_object(s, group, material, "durer_scene_add_box", &o);
    if (st) return st;
    return finish_object(s, dr_box_make(s, o, lo, hi), DURER_OBJECT_BOX, id);
}
#endif

durer_status durer_scene_add_triangle(durer_scene *s, uint32_t group, durer_vec3 v0, durer_vec3 v1, durer_vec3 v2,
                                      uint32_t material, uint32_t *id)
{
    dr_object *o;
    durer_status st = begin_object(s, group, material, "durer_scene_add_triangle", &o);
    if (st) return st;
    return finish_object(s, dr_triangle_make(s, o, v0, v1, v2), DURER_OBJECT_TRIANGLE, id);
}

#if DURER_FEATURE_POLYGON /* else feature_set.c */
durer_status durer_scene_add_polygon(durer_scene *s, uint32_t group, const durer_vec3 *v, size_t n, uint32_t material,
                                     uint32_t *id)
{
    dr_object *o;
    durer_status st = begin_object(s, group, material, "durer_scene_add_polygon", &o);
    if (st) return st;
    if (!v) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "durer_scene_add_polygon: vertices are NULL");
    if (n > DURER_MAX_POLYGON_VERTICES)
        return dr_error(s, DURER_ERROR_LIMIT, "durer_scene_add_polygon: %lu vertices, more than the limit %u",
                        (unsigned long)n, (unsigned)DURER_MAX_POLYGON_VERTICES);
    return finish_object(s, dr_polygon_make(s, o, v, n), DURER_OBJECT_POLYGON, id);
}
#endif

durer_status durer_scene_add_mesh(durer_scene *s, uint32_t group, const durer_vec3 *v, size_t nv, const uint32_t *idx,
                                  size_t nt, uint32_t material, uint32_t *id)
{
    dr_object *o;
    durer_status st = begin_object(s, group, material, "durer_scene_add_mesh", &o);
    if (st) return st;
    if ((!v && nv) || (!idx && nt))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "durer_scene_add_mesh: vertices or indices are NULL");
    if (nt > 0x55555555u)
        return dr_error(s, DURER_ERROR_LIMIT, "durer_scene_add_mesh: %lu triangles is more than the limit",
                        (unsigned long)nt);
    return finish_object(s, dr_mesh_make(s, o, (const double *)(const void *)v, 3, nv, idx, nt, 0), DURER_OBJECT_MESH,
                         id);
}

durer_status durer_scene_add_mesh_shared(durer_scene *s, uint32_t group, const double *v, size_t nv, size_t stride,
                                         const uint32_t *idx, size_t nt, uint32_t material, uint32_t *id)
{
    dr_object *o;
    durer_status st = begin_object(s, group, material, "durer_scene_add_mesh_shared", &o);
    if (st) return st;
    if (nt > 0x55555555u)
        return dr_error(s, DURER_ERROR_LIMIT, "durer_scene_add_mesh_shared: %lu triangles is more than the limit",
                        (unsigned long)nt);
    return finish_object(s, dr_mesh_make(s, o, v, stride, nv, idx, nt, 1), DURER_OBJECT_MESH, id);
}

durer_status durer_scene_share_mesh(durer_scene *s, uint32_t group, uint32_t mesh, uint32_t material, uint32_t *id)
{
    dr_object *o;
    durer_status st = begin_object(s, group, material, "durer_scene_share_mesh", &o);
    if (st) return st;
    return finish_object(s, dr_mesh_share(s, o, mesh), DURER_OBJECT_MESH, id);
}

#if DURER_FEATURE_CSG /* else feature_set.c */
durer_status durer_scene_add_csg(durer_scene *s, uint32_t group, durer_csg_op op, uint32_t children, uint32_t *id)
{
    dr_object *o;
    durer_status st = begin_object(s, group, DURER_DEFAULT_MATERIAL, "durer_scene_add_csg", &o);
    if (st) return st;
    if (children >= s->group_count || children == DURER_ROOT_GROUP || children == group)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "durer_scene_add_csg: %u is not a usable children group",
                        (unsigned)children);
    return finish_object(s, dr_csg_make(s, o, (int)op, children), DURER_OBJECT_CSG, id);
}
#endif

durer_status durer_scene_add_group(durer_scene *s, uint32_t *group)
{
    durer_status st = dr_check_mutable(s, "durer_scene_add_group");
    if (st) return st;
    if (s->group_count >= DURER_MAX_OBJECTS)
        return dr_error(s, DURER_ERROR_LIMIT, "durer_scene_add_group: more than %u groups",
                        (unsigned)DURER_MAX_OBJECTS);
    if ((st = dr_reserve(s, (void **)&s->groups, &s->group_cap, s->group_count + 1, sizeof *s->groups))) return st;
    memset(&s->groups[s->group_count], 0, sizeof s->groups[0]);
    if (group) *group = (uint32_t)s->group_count;
    s->group_count++;
    return DURER_OK;
}

durer_status durer_scene_add_instance(durer_scene *s, uint32_t group, uint32_t child, const double matrix[16],
                                      uint32_t *instance_id)
{
    static const char call[] = "durer_scene_add_instance";
    dr_instance *in;
    durer_status st = dr_check_mutable(s, call);
    if (st) return st;
    if ((st = check_group(s, group, call))) return st;
    if (child >= s->group_count || child == DURER_ROOT_GROUP)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: %u is not a group that can be instanced", call,
                        (unsigned)child);
    if (child == group)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: group %u cannot contain itself", call, (unsigned)child);
    if (s->groups[child].csg_owner)
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: group %u holds a CSG object's children", call,
                        (unsigned)child);
    if (!matrix) return dr_error(s, DURER_ERROR_INVALID_ARGUMENT, "%s: matrix is NULL", call);
    if ((st = dr_reserve(s, (void **)&s->instances, &s->instance_cap, s->instance_count + 1, sizeof *s->instances)))
        return st;
    if ((st = dr_reserve(s, (void **)&s->groups[group].members, &s->groups[group].cap, s->groups[group].count + 1,
                         sizeof(durer_member))))
        return st;
    in = &s->instances[s->instance_count];
    memset(in, 0, sizeof *in);
    memcpy(in->m, matrix, sizeof in->m);
    if (!dr_mat_inverse(in->m, in->inv))
        return dr_error(s, DURER_ERROR_INVALID_ARGUMENT,
                        "%s: the matrix is singular or nearly so (condition number above 2^40), not finite, "
                        "or its last row is not 0 0 0 1",
                        call);
    in->group = group;
    in->child = child;
    add_member(s, group, DURER_MEMBER_INSTANCE, (uint32_t)s->instance_count);
    if (instance_id) *instance_id = (uint32_t)s->instance_count;
    s->instance_count++;
    return DURER_OK;
}
