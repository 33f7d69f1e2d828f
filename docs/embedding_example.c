/* docs/embedding_example.c: cast only, with the caller's allocator (docs/embedding.md) */
#include <durer.h>
#include <stdio.h>
#include <stdlib.h>

static size_t in_use; /* what the scene holds, as the allocator sees it */
static void *count_alloc(void *user, size_t n) { (void)user; in_use += n; return malloc(n); }
static void *count_realloc(void *user, void *p, size_t old_n, size_t n)
{ (void)user; in_use += n - old_n; return realloc(p, n); }
static void count_free(void *user, void *p, size_t n) { (void)user; in_use -= n; free(p); }

int main(void)
{
    static const durer_vec3 v[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    static const uint32_t tri[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    durer_allocator mine = {count_alloc, count_realloc, count_free, NULL};
    durer_ray ray = {{0.25, 0.25, 4.5}, {0, 0, -1}, 0, 1e30};
    durer_scene *scene;
    durer_hit hit;

    if (durer_scene_create_with(&mine, &scene) != DURER_OK) return 1;
    if (durer_scene_add_mesh(scene, DURER_ROOT_GROUP, v, 4, tri, 4, DURER_DEFAULT_MATERIAL, NULL) != DURER_OK ||
        durer_scene_commit(scene) != DURER_OK)
        return fprintf(stderr, "%s\n", durer_scene_error(scene)), 1;
    if (durer_cast(scene, &ray, &hit) == DURER_HIT) /* the face x + y + z = 1, at t = 4 */
        printf("hit triangle %u at t = %g, normal (%g, %g, %g)\n", hit.primitive_index, hit.t, hit.normal.x,
               hit.normal.y, hit.normal.z);
    printf("durer_scene_load: %s\n", durer_status_string(durer_scene_load(scene, "any.txt"))); /* parser left out? */
    printf("%lu bytes in use\n", (unsigned long)in_use);
    durer_scene_free(scene);
    return in_use != 0; /* everything given back */
}
