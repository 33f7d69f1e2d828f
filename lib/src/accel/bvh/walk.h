/* walk.h -- the BVH walk as a template: each inclusion defines one
 * leaf iterator, DR_WALK_NAME, testing nodes with DR_WALK_BOX and compiled
 * with DR_WALK_ATTR (empty, or an instruction-set target), so that the
 * AVX2 build of the walk inlines its own box test.  No include guard. */

/* The next leaf to test ([*first, *first + *count) in leaf order), or 0
 * once no box the ray meets before tmax is left.  Children hit are taken
 * nearest first: the nearest one goes on, the others onto the stack,
 * farthest deepest. */
DR_WALK_ATTR static inline int DR_WALK_NAME(dr_bvh_walk *w, const dr_box_ray *br, float tmax, uint32_t *first,
                                            uint32_t *count)
{
    while (w->top > 0) {
        dr_bvh_entry cur = w->stack[--w->top];
        if (cur.t > tmax) continue;
        while (cur.count == 0) {
            const dr_bvh_node *n = w->nodes + cur.ref;
            float t[DR_BVH_WIDTH];
            unsigned mask = (unsigned)(br->unbounded ? dr_box_all(n->b, br, t) : DR_WALK_BOX(n->b, br, tmax, t));
            int i0, i1, base, j, k;
            if (!mask) break;
            i0 = dr_lowest_bit(mask);
            mask &= mask - 1;
            if (!mask) { /* one child */
                cur.ref = n->ref[i0];
                cur.count = n->count[i0];
                cur.t = t[i0];
                continue;
            }
            i1 = dr_lowest_bit(mask);
            mask &= mask - 1;
            if (!mask) { /* two: the farther one waits */
                int near = t[i1] < t[i0] ? i1 : i0, far = i0 + i1 - near;
                dr_bvh_push(w, n, far, t[far]);
                cur.ref = n->ref[near];
                cur.count = n->count[near];
                cur.t = t[near];
                continue;
            }
            /* more: push them all, sort them farthest first */
            base = w->top;
            dr_bvh_push(w, n, i0, t[i0]);
            dr_bvh_push(w, n, i1, t[i1]);
            while (mask) {
                i0 = dr_lowest_bit(mask);
                mask &= mask - 1;
                dr_bvh_push(w, n, i0, t[i0]);
            }
            for (j = base + 1; j < w->top; j++) {
                dr_bvh_entry e = w->stack[j];
                for (k = j; k > base && w->stack[k - 1].t < e.t; k--) w->stack[k] = w->stack[k - 1];
                w->stack[k] = e;
            }
            cur = w->stack[--w->top];
        }
        if (cur.count) {
            *first = cur.ref;
            *count = cur.count;
            return 1;
        }
    }
    return 0;
}

#undef DR_WALK_NAME
#undef DR_WALK_BOX
#undef DR_WALK_ATTR
