/* info_cmd.c -- `durer info`: what a scene file holds, numbered as cast numbers it. */
#include "cli.h"

#include <stdio.h>
#include <string.h>

static const cli_option info_options[] = {
    {NULL, 0, 0, NULL, "options:", 0},
    CLI_OPTION_ACCEL,
    CLI_OPTION_METHOD,
    CLI_OPTION_HELP,
};

static const cli_command info_command = {"info",
                                         "SCENE [--accel KIND] [--method KEY=VALUE]...",
                                         "Print what SCENE holds (- reads it from standard input): object counts\n"
                                         "by type, world bounds (planes left out), camera, background, materials,\n"
                                         "lights, every object with its id (the ids `durer cast` prints: each\n"
                                         "object statement in file order, a mesh being one object), instances,\n"
                                         "the acceleration structures built (--accel chooses the one over the root\n"
                                         "group's members), the methods in force (--method), and the memory the\n"
                                         "scene uses.\n",
                                         info_options,
                                         sizeof info_options / sizeof info_options[0],
                                         "\n" CLI_EXIT_HELP};

static void print_vec(const char *label, durer_vec3 v) { printf(" %s (%g, %g, %g)", label, v.x, v.y, v.z); }

static void print_color(const char *label, durer_color c) { printf(" %s (%g, %g, %g)", label, c.r, c.g, c.b); }

static void print_material_ref(uint32_t id)
{
    if (id == DURER_DEFAULT_MATERIAL) printf(" material default");
    else printf(" material %lu", (unsigned long)id);
}

/* A structure's shape: " (N nodes)" for a BVH, " (XxYxZ cells, R
 * references)" for a grid, nothing for none. */
static void print_accel_shape(const durer_accel_stats *st)
{
    if (st->nodes) printf(" (%lu nodes)", (unsigned long)st->nodes);
    if (st->cells[0])
        printf(" (%dx%dx%d cells, %lu references)", st->cells[0], st->cells[1], st->cells[2],
               (unsigned long)st->references);
}

static void print_counts(const durer_scene *scene)
{
    size_t counts[DURER_OBJECT_TYPE_COUNT], triangles = 0, n = durer_scene_object_count(scene), k;
    size_t meshes = 0, shared = 0, sharers = 0, held = 0;
    char methods[512];
    uint32_t id;
    int first = 1;
    memset(counts, 0, sizeof counts);
    for (id = 0; id < n; id++) {
        durer_object_info info;
        if (durer_scene_get_object(scene, id, &info) != DURER_OK || (size_t)info.type >= DURER_OBJECT_TYPE_COUNT)
            continue;
        counts[info.type]++;
        if (info.type != DURER_OBJECT_MESH) continue;
        triangles += info.u.mesh.triangle_count;
        if (info.u.mesh.mesh != id) continue;
        meshes++;
        if (info.u.mesh.users > 1) shared++, sharers += info.u.mesh.users;
        held += info.u.mesh.triangle_count;
    }
    printf("objects: %lu (", (unsigned long)n);
    for (k = 0; k < DURER_OBJECT_TYPE_COUNT; k++) {
        if (!counts[k]) continue;
        printf("%s%lu %s", first ? "" : ", ", (unsigned long)counts[k], durer_object_type_name((durer_object_type)k));
        if (k == DURER_OBJECT_MESH) printf(" of %lu triangles", (unsigned long)triangles);
        first = 0;
    }
    printf(")\n");
    if (shared) /* only when objects share meshes (durer_scene_share_mesh, one OBJ placed many times) */
        printf("meshes: %lu distinct of %lu triangles, %lu of them drawn by %lu objects\n", (unsigned long)meshes,
               (unsigned long)held, (unsigned long)shared, (unsigned long)sharers);
    printf("groups: %lu, instances: %lu\n", (unsigned long)durer_scene_group_count(scene),
           (unsigned long)durer_scene_instance_count(scene));
    durer_accel_stats st;
    printf("accel: %s (the root group's)", cli_accel_name(durer_scene_group_accel(scene, DURER_ROOT_GROUP)));
    if (durer_scene_group_accel_stats(scene, DURER_ROOT_GROUP, &st) == DURER_OK) print_accel_shape(&st);
    printf("\n");
    printf("methods: %s\n", cli_methods_in_force(scene, methods, sizeof methods));
}

static void print_view(const durer_scene *scene)
{
    durer_box bounds;
    durer_camera cam;
    if (durer_scene_bounds(scene, &bounds) == DURER_OK && bounds.min.x <= bounds.max.x)
        printf("bounds: (%g, %g, %g) to (%g, %g, %g)\n", bounds.min.x, bounds.min.y, bounds.min.z, bounds.max.x,
               bounds.max.y, bounds.max.z);
    else printf("bounds: empty\n");
    if (durer_scene_get_camera(scene, &cam) == DURER_OK) {
        printf("camera: %s", cam.kind == DURER_CAMERA_PERSPECTIVE ? "perspective" : "orthographic");
        print_vec("position", cam.position);
        print_vec("direction", cam.direction);
        print_vec("up", cam.up);
        if (cam.kind == DURER_CAMERA_PERSPECTIVE) printf(" fov %g", cam.fov_degrees);
        else printf(" size %g", cam.size);
        if (cam.aspect > 0) printf(" aspect %g", cam.aspect);
        printf("\n");
    } else {
        printf("camera: none\n");
    }
    printf("background:");
    print_color("color", durer_scene_get_background(scene));
    print_color("ambient", durer_scene_get_ambient(scene));
    printf("\n");
}

static void print_material(const durer_scene *scene, uint32_t id)
{
    durer_material_info m;
    if (durer_scene_get_material(scene, id, &m) != DURER_OK) return;
    if (m.kind == DURER_MATERIAL_CHECKER) {
        printf(" checker of %lu and %lu", (unsigned long)m.material_a, (unsigned long)m.material_b);
        return;
    }
    printf(" phong");
    print_color("diffuse", m.phong.diffuse);
    print_color("specular", m.phong.specular);
    printf(" exponent %g ambient %g", m.phong.exponent, m.phong.ambient);
}

static void print_light(const durer_scene *scene, uint32_t id)
{
    durer_light_info l;
    if (durer_scene_get_light(scene, id, &l) != DURER_OK) return;
    if (l.kind == DURER_LIGHT_DIRECTIONAL) {
        printf(" directional");
        print_vec("direction", l.direction);
        print_color("color", l.color);
    } else {
        printf(" point");
        print_vec("position", l.position);
        print_color("color", l.color);
        printf(" attenuation %g %g %g", l.constant, l.linear, l.quadratic);
    }
}

/* "TITLE: N", then one line "  id: ..." per entry. */
static void print_numbered(const durer_scene *scene, const char *title, size_t n,
                           void (*print_one)(const durer_scene *scene, uint32_t id))
{
    uint32_t id;
    printf("%s: %lu\n", title, (unsigned long)n);
    for (id = 0; id < n; id++) {
        printf("  %lu:", (unsigned long)id);
        print_one(scene, id);
        printf("\n");
    }
}

static void print_object(const durer_scene *scene, uint32_t id)
{
    durer_object_info info;
    const durer_object_info *o = &info;
    if (durer_scene_get_object(scene, id, &info) != DURER_OK) return;
    printf(" %s", durer_object_type_name(o->type) ? durer_object_type_name(o->type) : "unknown");
    switch (o->type) {
    case DURER_OBJECT_SPHERE:
        print_vec("center", o->u.sphere.center);
        printf(" radius %g", o->u.sphere.radius);
        break;
    case DURER_OBJECT_PLANE:
        print_vec("normal", o->u.plane.normal);
        printf(" offset %g", o->u.plane.offset);
        break;
    case DURER_OBJECT_BOX:
        print_vec("min", o->u.box.min);
        print_vec("max", o->u.box.max);
        break;
    case DURER_OBJECT_TRIANGLE:
        print_vec("v0", o->u.triangle.v[0]);
        print_vec("v1", o->u.triangle.v[1]);
        print_vec("v2", o->u.triangle.v[2]);
        break;
    case DURER_OBJECT_POLYGON: printf(" %lu vertices", (unsigned long)o->u.polygon.count); break;
    case DURER_OBJECT_MESH: {
        durer_accel_stats st;
        printf(" %lu triangles %lu vertices accel %s", (unsigned long)o->u.mesh.triangle_count,
               (unsigned long)o->u.mesh.vertex_count, cli_accel_name(durer_scene_object_accel(scene, id)));
        if (durer_scene_object_accel_stats(scene, id, &st) == DURER_OK) print_accel_shape(&st);
        if (o->u.mesh.mesh != id) printf(" shares the mesh of object %lu", (unsigned long)o->u.mesh.mesh);
        else if (o->u.mesh.users > 1) printf(" mesh shared by %lu objects", (unsigned long)o->u.mesh.users);
        if (o->u.mesh.caller_buffers) printf(" caller's buffers stride %lu", (unsigned long)o->u.mesh.vertex_stride);
        break;
    }
    case DURER_OBJECT_CSG:
        printf(" %s of group %lu",
               o->u.csg.op == DURER_CSG_UNION          ? "union"
               : o->u.csg.op == DURER_CSG_INTERSECTION ? "intersection"
                                                       : "difference",
               (unsigned long)o->u.csg.children);
        break;
    }
    print_material_ref(o->material);
    printf(" group %lu", (unsigned long)o->group);
}

static void print_instance(const durer_scene *scene, uint32_t id)
{
    durer_instance_info inst;
    const double *m = inst.matrix;
    if (durer_scene_get_instance(scene, id, &inst) != DURER_OK) return;
    printf(" group %lu in group %lu, matrix [%g %g %g %g; %g %g %g %g; %g %g %g %g]", (unsigned long)inst.child,
           (unsigned long)inst.group, m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8], m[9], m[10], m[11]);
}

/* Under the world-space transform method (Option 1), what its copies cost:
 * a mesh instanced k times is k copies. */
static void print_world_copies(const durer_scene *scene)
{
    durer_world_stats w;
    if (durer_scene_world_stats(scene, &w) != DURER_OK || (w.copies == 0 && w.kept_instances == 0)) return;
    printf("world-space copies: %lu primitives (%lu triangles), %lu bytes (%.1f KiB) of the memory; instances kept "
           "in object space: %lu\n",
           (unsigned long)w.copies, (unsigned long)w.triangles, (unsigned long)w.bytes, (double)w.bytes / 1024.0,
           (unsigned long)w.kept_instances);
}

int cli_info(int argc, char **argv)
{
    const char *scene_path;
    cli_methods methods;
    int done, status;
    durer_scene *scene;
    size_t bytes;
    status = cli_scene_args(&info_command, argc, argv, &scene_path, &methods, &done);
    if (status != CLI_EXIT_OK || done) return status;
    status = cli_open_scene(scene_path, &methods, &scene);
    if (status != CLI_EXIT_OK) return status;
    printf("scene: %s\n", cli_scene_name(scene_path));
    print_counts(scene);
    print_view(scene);
    print_numbered(scene, "materials", durer_scene_material_count(scene), print_material);
    print_numbered(scene, "lights", durer_scene_light_count(scene), print_light);
    print_numbered(scene, "object list", durer_scene_object_count(scene), print_object);
    print_numbered(scene, "instance list", durer_scene_instance_count(scene), print_instance);
    bytes = durer_scene_memory(scene);
    printf("memory: %lu bytes (%.1f KiB)\n", (unsigned long)bytes, (double)bytes / 1024.0);
    print_world_copies(scene);
    durer_scene_free(scene);
    if (fflush(stdout) != 0 || ferror(stdout)) {
        cli_error("writing stdout failed");
        return CLI_EXIT_OUTPUT;
    }
    return CLI_EXIT_OK;
}
