/* introspect.c -- read-only views of a scene, for tools such as the
 * POV-Ray translator (verify/) and `durer info`. */
#include "scene.h"
#include "shapes/shape.h"

#include <string.h>

size_t durer_scene_object_count(const durer_scene *s) { return s ? s->object_count : 0; }
size_t durer_scene_group_count(const durer_scene *s) { return s ? s->group_count : 0; }
size_t durer_scene_instance_count(const durer_scene *s) { return s ? s->instance_count : 0; }
size_t durer_scene_material_count(const durer_scene *s) { return s ? s->material_count : 0; }
size_t durer_scene_light_count(const durer_scene *s) { return s ? s->light_count : 0; }

durer_status durer_scene_get_object(const durer_scene *s, uint32_t id, durer_object_info *info)
{
    const dr_object *o;
    if (!s || !info || id >= s->object_count) return DURER_ERROR_INVALID_ARGUMENT;
    o = &s->objects[id];
    memset(info, 0, sizeof *info);
    info->type = (durer_object_type)o->type;
    info->group = o->group;
    info->material = o->material;
    info->bounds = o->bounds;
    dr_shape_ops_of(o->type)->describe(o, info);
    if (o->type == DURER_OBJECT_MESH) info->u.mesh.users = s->objects[o->u.mesh.owner].u.mesh.users;
    return DURER_OK;
}

durer_status durer_scene_get_instance(const durer_scene *s, uint32_t id, durer_instance_info *info)
{
    if (!s || !info || id >= s->instance_count) return DURER_ERROR_INVALID_ARGUMENT;
    info->group = s->instances[id].group;
    info->child = s->instances[id].child;
    memcpy(info->matrix, s->instances[id].m, sizeof info->matrix);
    return DURER_OK;
}

durer_status durer_scene_get_material(const durer_scene *s, uint32_t id, durer_material_info *info)
{
    if (!s || !info || id >= s->material_count) return DURER_ERROR_INVALID_ARGUMENT;
    *info = s->materials[id];
    return DURER_OK;
}

durer_status durer_scene_get_light(const durer_scene *s, uint32_t id, durer_light_info *info)
{
    if (!s || !info || id >= s->light_count) return DURER_ERROR_INVALID_ARGUMENT;
    *info = s->lights[id];
    return DURER_OK;
}

size_t durer_scene_group_size(const durer_scene *s, uint32_t group)
{
    return s && group < s->group_count ? s->groups[group].count : 0;
}

durer_status durer_scene_get_member(const durer_scene *s, uint32_t group, size_t k, durer_member *member)
{
    if (!s || !member || group >= s->group_count || k >= s->groups[group].count) return DURER_ERROR_INVALID_ARGUMENT;
    *member = s->groups[group].members[k];
    return DURER_OK;
}
