/* accel.c -- which structure serves a group or a mesh: the dispatch table,
 * the automatic rule (docs/performance.md), and the calls that show it. */
#include "accel/accel.h"
#include "scene.h"

#include <string.h>

/* Up to this many members or triangles a plain loop with bounding boxes is
 * as fast as any structure and costs nothing to build. */
#define AUTO_FEW 8

/* The one table of accelerators: the name users give (the CLI, the docs),
 * what serves a group, the box index the levels walk, and the mesh level.
 * AUTO is a choice, not a structure (dr_accel_choose); NONE has no index:
 * groups loop over their members, meshes over their triangles. */
static const struct {
    const char *name;
    int built; /* in this build (feature_set.h) */
    const dr_accel_ops *group;
    const dr_index_ops *index;
    const dr_mesh_accel_ops *mesh;
} accels[DURER_ACCEL_COUNT] = {
    [DURER_ACCEL_AUTO] = {"auto", 1, NULL, NULL, NULL},
    [DURER_ACCEL_NONE] = {"none", 1, &dr_accel_none_ops, NULL, NULL},
    [DURER_ACCEL_BVH] = {"bvh", 1, &dr_accel_index_ops, &dr_bvh_index_ops, &dr_mesh_bvh_ops},
    [DURER_ACCEL_GRID] = {"grid", DURER_FEATURE_GRID, &dr_accel_index_ops,
                          DURER_FEATURE_GRID ? &dr_grid_index_ops : NULL,
                          DURER_FEATURE_GRID ? &dr_mesh_index_ops : NULL},
};

static int is_structure(int kind) { return kind > DURER_ACCEL_AUTO && kind < DURER_ACCEL_COUNT; }

const dr_accel_ops *dr_accel_ops_of(int kind) { return is_structure(kind) ? accels[kind].group : &dr_accel_none_ops; }

/* The casts' two dispatches through the table, each one call: no accessor
 * call before the structure's own. */
int dr_accel_group_intersect(const durer_scene *s, const dr_group *g, const dr_ray *r, double tmin, double tmax,
                             dr_hit *h, int any)
{
    const dr_accel_ops *ops = is_structure(g->accel_kind) ? accels[g->accel_kind].group : &dr_accel_none_ops;
    return ops->intersect(s, g, r, tmin, tmax, h, any);
}

int dr_mesh_accel_intersect(const durer_scene *s, const dr_object *o, const dr_ray *r, double tmin, double tmax,
                            dr_hit *h)
{
    return accels[o->u.mesh.accel_kind].mesh->intersect(s, o, r, tmin, tmax, h); /* a mesh with m->accel: built */
}

const dr_index_ops *dr_accel_index_of(int kind) { return is_structure(kind) ? accels[kind].index : NULL; }

const dr_mesh_accel_ops *dr_accel_mesh_of(int kind) { return is_structure(kind) ? accels[kind].mesh : NULL; }

int dr_accel_built(int kind) { return kind >= 0 && kind < DURER_ACCEL_COUNT && accels[kind].built; }

const char *durer_accel_name(durer_accel kind)
{
    return (int)kind >= 0 && kind < DURER_ACCEL_COUNT ? accels[kind].name : NULL;
}

/* Auto: none for a few members, else a BVH (the grid is never chosen: on
 * the benchmark scenes it is never faster, and it degrades on uneven ones). */
int dr_accel_choose(const durer_scene *s, const dr_group *g)
{
    (void)s;
    return g->count <= AUTO_FEW ? DURER_ACCEL_NONE : DURER_ACCEL_BVH;
}

int dr_mesh_accel_choose(const durer_scene *s, const dr_mesh *m)
{
    int kind = s->options[DURER_OPTION_ACCEL];
    if (kind != DURER_ACCEL_AUTO) return kind;
    return m->nt <= AUTO_FEW ? DURER_ACCEL_NONE : DURER_ACCEL_BVH;
}

int durer_scene_group_accel(const durer_scene *s, uint32_t group)
{
    if (!s) return DURER_ERROR_INVALID_ARGUMENT;
    if (!s->committed) return DURER_ERROR_NOT_COMMITTED;
    if (group >= s->group_count) return DURER_ERROR_INVALID_ARGUMENT;
    return s->groups[group].accel_kind;
}

int durer_scene_object_accel(const durer_scene *s, uint32_t id)
{
    if (!s) return DURER_ERROR_INVALID_ARGUMENT;
    if (!s->committed) return DURER_ERROR_NOT_COMMITTED;
    if (id >= s->object_count) return DURER_ERROR_INVALID_ARGUMENT;
    if (s->objects[id].type != DURER_OBJECT_MESH) return DURER_ACCEL_NONE;
    return s->objects[id].u.mesh.accel_kind ? s->objects[id].u.mesh.accel_kind : DURER_ACCEL_NONE;
}

durer_status durer_scene_group_accel_stats(const durer_scene *s, uint32_t group, durer_accel_stats *out)
{
    if (!s || !out) return DURER_ERROR_INVALID_ARGUMENT;
    if (!s->committed) return DURER_ERROR_NOT_COMMITTED;
    if (group >= s->group_count) return DURER_ERROR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    out->kind = s->groups[group].accel_kind;
    dr_group_accel_stats(&s->groups[group], out);
    return DURER_OK;
}

durer_status durer_scene_object_accel_stats(const durer_scene *s, uint32_t id, durer_accel_stats *out)
{
    if (!s || !out) return DURER_ERROR_INVALID_ARGUMENT;
    if (!s->committed) return DURER_ERROR_NOT_COMMITTED;
    if (id >= s->object_count) return DURER_ERROR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    out->kind = durer_scene_object_accel(s, id);
    if (s->objects[id].type == DURER_OBJECT_MESH) dr_mesh_accel_stats(&s->objects[id].u.mesh, out);
    return DURER_OK;
}
