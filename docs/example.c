/* The README example: build a scene, cast one ray, render an image. */
#include <durer.h>
#include <stdio.h>
#include <stdlib.h>

int main(void)
{
    durer_scene *scene = durer_scene_create();
    durer_material red = {{0.9, 0.1, 0.1}, {0.5, 0.5, 0.5}, 30, 1};
    durer_vec3 center = {0, 0, 0}, light = {-1, -1, -1};
    durer_color white = {1, 1, 1};
    durer_camera camera = {DURER_CAMERA_PERSPECTIVE, {0, 0, 5}, {0, 0, -1}, {0, 1, 0}, 40, 0, 0};
    durer_ray ray = {{0, 0, 5}, {0, 0, -1}, 0, 1e30};
    durer_framebuffer fb = {64, 64, NULL, NULL, NULL, NULL, NULL};
    durer_hit hit;
    uint32_t material;

    durer_scene_add_material(scene, &red, &material);
    durer_scene_add_sphere(scene, DURER_ROOT_GROUP, center, 1.0, material, NULL);
    durer_scene_add_directional_light(scene, light, white, NULL);
    if (durer_scene_commit(scene) != DURER_OK) return fprintf(stderr, "%s\n", durer_scene_error(scene)), 1;

    if (durer_cast(scene, &ray, &hit) == DURER_HIT) /* t = 4, normal (0, 0, 1) */
        printf("hit object %u at t = %g, normal (%g, %g, %g)\n", hit.object_id, hit.t, hit.normal.x, hit.normal.y,
               hit.normal.z);

    fb.color = malloc(sizeof(float) * 3 * 64 * 64);
    if (durer_render(scene, &camera, NULL, &fb) == DURER_OK)
        printf("centre pixel: %.3f %.3f %.3f\n", fb.color[3 * (32 * 64 + 32)], fb.color[3 * (32 * 64 + 32) + 1],
               fb.color[3 * (32 * 64 + 32) + 2]);
    free(fb.color);
    durer_scene_free(scene);
    return 0;
}
