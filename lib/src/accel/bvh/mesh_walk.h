/* mesh_walk.h -- the walk of a mesh BVH as a template, included by
 * bvh/mesh.c once per instruction set: MESH_WALK_NAME tests the mesh's
 * bounds with MESH_WALK_MEETS (dr_box_meets or its lanes), then visits the
 * leaves MESH_WALK_NEXT yields (or MESH_WALK_NEXT_PLAIN, if defined, for
 * plain rays: dr_box_ray_plain) and tests their triangles with
 * MESH_WALK_LEAF, with MESH_WALK_ATTR on the function; MESH_WALK_SETUP
 * prepares the ray for that walk's box test.  The query comes with its ray
 * part alone (query_ray); its triangles' part (query_triangles, the leaf
 * filter) is made at the first leaf, so a ray that reaches none pays for
 * no more than its box tests.  No include guard. */

MESH_WALK_ATTR static void MESH_WALK_NAME(const durer_scene *s, const dr_object *o, const dr_mesh_bvh *a,
                                          mesh_query *q, dr_best *best)
{
    dr_box_ray br;
    dr_bvh_walk w;
    uint32_t first, count;
    float tmax;
    int ready = 0;
    if (!MESH_WALK_MEETS(q->r, &o->bounds, q->m->magnitude, q->tmin, best->t)) return; /* before any set-up */
    MESH_WALK_SETUP(&br, q->r, q->tmin, q->m->magnitude);
    dr_bvh_walk_init(&w, &a->bvh);
    dr_bvh_walk_leaves(&w, a->tris, 4 * sizeof *a->tris);
    tmax = dr_box_tmax(&br, best->t);
#define MESH_WALK_LOOP(next)                                                                               \
    while (next(&w, &br, tmax, &first, &count)) {                                                          \
        if (!ready) {                                                                                      \
            query_triangles(q, s);                                                                         \
            dr_mesh_bvh_filter(q, a);                                                                      \
            ready = 1;                                                                                     \
        }                                                                                                  \
        if (MESH_WALK_LEAF(q, a->tris + 4 * (size_t)first, count, best)) tmax = dr_box_tmax(&br, best->t); \
    }
#ifdef MESH_WALK_NEXT_PLAIN
    if (dr_box_ray_plain(&br)) {
        MESH_WALK_LOOP(MESH_WALK_NEXT_PLAIN)
        return;
    }
#endif
    MESH_WALK_LOOP(MESH_WALK_NEXT)
#undef MESH_WALK_LOOP
}

#undef MESH_WALK_NAME
#undef MESH_WALK_NEXT
#undef MESH_WALK_NEXT_PLAIN
#undef MESH_WALK_ATTR
#undef MESH_WALK_SETUP
#undef MESH_WALK_MEETS
#undef MESH_WALK_LEAF
