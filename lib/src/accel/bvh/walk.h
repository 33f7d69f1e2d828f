/* walk.h -- the BVH walk as a template: each inclusion defines one
 * leaf iterator, DR_WALK_NAME, testing nodes with DR_WALK_BOX and compiled
 * with DR_WALK_ATTR (empty, or an instruction-set target), so that the
 * AVX2 build of the walk inlines its own box test; DR_WALK_PLAIN 1 (else 0)
 * makes one for plain rays only (dr_box_ray_plain), without the unbounded
 * origin's case; DR_WALK_PUSH_SORTED(w, n, t, mask), if defined, pushes
 * three or more children at once, leaving the nearest just past the top
 * (dr_bvh_push_sorted_avx2).  No include guard. */
#ifndef DR_WALK_PLAIN
#define DR_WALK_PLAIN 0
#endif

/* The next leaf to test ([*first, *first + *count) in leaf order), or 0
 * once no box the ray meets before tmax is left.  Children hit are taken
 * nearest first: the nearest one goes on, the others onto the stack with
 * their entry t, farthest deepest, so that an entry beyond the best hit by
 * the time it is popped is dropped without touching its node.  The common
 * cases stay short: one child hit needs neither its t nor the stack; three
 * or more are ordered by a sorting network of keys (no branches on the
 * distances). */
DR_WALK_ATTR static inline int DR_WALK_NAME(dr_bvh_walk *w, const dr_box_ray *br, float tmax, uint32_t *first,
                                            uint32_t *count)
{
    while (w->top > 0) {
        size_t k = --w->top;
        uint32_t ref, cnt;
        if (w->t[k] > tmax) continue;
        ref = w->ref[k];
        cnt = w->count[k];
        while (cnt == 0) {
            const dr_bvh_node *n = w->nodes + ref;
            float t[DR_BVH_WIDTH];
#ifndef DR_WALK_PUSH_SORTED
            uint32_t key[8];
            int hit, j;
#endif
            unsigned mask;
            int i0, i1;
            dr_prefetch(n->ref); /* the references' line, wanted as soon as the mask is known */
            mask =
                (unsigned)(!DR_WALK_PLAIN && br->unbounded ? dr_box_all(n->b, br, t) : DR_WALK_BOX(n->b, br, tmax, t));
            if (!mask) break;
            i0 = dr_lowest_bit(mask);
            mask &= mask - 1;
            if (!mask) { /* one child: its t is not needed */
                ref = n->ref[i0];
                cnt = n->count[i0];
                continue;
            }
            i1 = dr_lowest_bit(mask);
            mask &= mask - 1;
            if (!mask) { /* two: the farther one waits */
                int near = t[i1] < t[i0] ? i1 : i0, far = i0 + i1 - near;
                dr_bvh_push(w, n, far, t[far]);
                ref = n->ref[near];
                cnt = n->count[near];
                continue;
            }
            /* more: their keys sorted, pushed farthest first, the nearest taken */
#ifdef DR_WALK_PUSH_SORTED
            DR_WALK_PUSH_SORTED(w, n, t, mask | 1u << i0 | 1u << i1);
            ref = w->ref[w->top];
            cnt = w->count[w->top];
#else
            key[0] = dr_bvh_key(t[i0], i0);
            key[1] = dr_bvh_key(t[i1], i1);
            for (hit = 2; hit < 8; hit++) key[hit] = UINT32_MAX;
            for (hit = 2; mask; hit++) {
                i0 = dr_lowest_bit(mask);
                mask &= mask - 1;
                key[hit] = dr_bvh_key(t[i0], i0);
            }
            dr_bvh_sort_keys(key, hit);
            for (j = hit - 1; j > 0; j--) dr_bvh_push(w, n, (int)(key[j] & 7), t[key[j] & 7]);
            ref = n->ref[key[0] & 7];
            cnt = n->count[key[0] & 7];
#endif
        }
        if (cnt) {
            *first = ref;
            *count = cnt;
            return 1;
        }
    }
    return 0;
}

#undef DR_WALK_NAME
#undef DR_WALK_BOX
#undef DR_WALK_ATTR
#undef DR_WALK_PLAIN
#undef DR_WALK_PUSH_SORTED
