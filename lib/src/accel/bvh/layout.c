/* layout.c -- the wide nodes traversal walks (bvh.h), laid out from the
 * builder's tasks (build.h): Wald et al. 2008's collapse of the binary
 * splits into DR_BVH_WIDTH-wide nodes, done on the fly.  A second layout
 * can take the same builder without touching it. */
#include "memory.h"
#include "accel/bvh/build.h"

#include <string.h>

static void set_child(dr_bvh_node *q, int k, const dr_fbox *b, uint32_t ref, uint32_t count)
{
    int j;
    for (j = 0; j < 3; j++) {
        q->b[j][k] = b->lo[j];
        q->b[3 + j][k] = b->hi[j];
    }
    q->ref[k] = ref;
    q->count[k] = count;
}

static void set_empty(dr_bvh_node *q, int k)
{
    int j;
    for (j = 0; j < 3; j++) {
        q->b[j][k] = INFINITY;
        q->b[3 + j][k] = -INFINITY;
    }
    q->ref[k] = DR_BVH_EMPTY;
    q->count[k] = 0;
}

/* The child to split next: the inner one (leaves = 0), or the leaf of two
 * or more items (leaves = 1), of largest area; -1 if none. */
static int pick(const dr_bvh_task *kids, int nk, int leaves)
{
    int k, best = -1;
    float area = -1;
    for (k = 0; k < nk; k++) {
        float a = dr_fbox_half_area(&kids[k].bounds);
        if (kids[k].leaf == leaves && (!leaves || kids[k].end - kids[k].begin > 1) && a > area) {
            area = a;
            best = k;
        }
    }
    return best;
}

/* The wide tree over the root task: a node starts with one inner child and
 * keeps splitting the inner child of largest area until it has
 * DR_BVH_WIDTH children; leaves are items, inner children become nodes of
 * their own.  Slots still free then go to halves of the largest leaves:
 * smaller boxes in a node that is visited anyway.  Returns the number of
 * nodes. */
static size_t build_nodes(dr_bvh_builder *bd, dr_bvh_node *out, dr_bvh_task *stack, const dr_bvh_task *root)
{
    size_t next = 1;
    int top = 1;
    stack[0] = *root;
    stack[0].node = 0;
    while (top > 0) {
        dr_bvh_task kids[DR_BVH_WIDTH];
        dr_bvh_node *q;
        int nk = 1, k;
        kids[0] = stack[--top];
        q = &out[kids[0].node];
        while (nk < DR_BVH_WIDTH) {
            int open = pick(kids, nk, 0), leaf = 0;
            if (open < 0) { /* no inner child left: split leaves into the free slots */
                open = pick(kids, nk, 1);
                leaf = 1;
            }
            if (open < 0) break;
            dr_bvh_split_task(bd, &kids[open], &kids[open], &kids[nk]);
            kids[open].leaf |= leaf;
            kids[nk].leaf |= leaf;
            nk++;
        }
        for (k = 0; k < DR_BVH_WIDTH; k++) {
            if (k >= nk) {
                set_empty(q, k);
            } else if (kids[k].leaf) {
                set_child(q, k, &kids[k].bounds, kids[k].begin, kids[k].end - kids[k].begin);
            } else {
                set_child(q, k, &kids[k].bounds, (uint32_t)next, 0);
                stack[top] = kids[k];
                stack[top++].node = (uint32_t)next++;
            }
        }
    }
    return next;
}

/* Nodes live in a 64-byte aligned block: room for `count` of them.
 * `optional`: a failure is no error (the caller does without). */
static int alloc_nodes(durer_scene *s, dr_bvh *b, size_t count, int optional)
{
    if (count > ((size_t)-1 - 64) / sizeof(dr_bvh_node)) { /* wraps on 32-bit size_t */
        if (!optional) dr_error(s, DURER_ERROR_OUT_OF_MEMORY, "a BVH of %lu nodes overflows", (unsigned long)count);
        return 0;
    }
    b->block_size = count * sizeof(dr_bvh_node) + 64;
    b->block = optional ? dr_try_alloc(s, b->block_size) : dr_alloc(s, b->block_size);
    if (!b->block) return 0;
    b->nodes = (dr_bvh_node *)((char *)b->block + (64 - (uintptr_t)b->block % 64) % 64);
    return 1;
}

/* Lay out the nodes over the builder's items, keeping the leaf order in
 * out->items.  A root that is a leaf still gets a node (one child). */
static durer_status lay_out(durer_scene *s, dr_bvh_builder *bd, dr_bvh *out)
{
    dr_bvh_task root, *stack;
    size_t i, n = bd->n, stack_size = ((DR_BVH_WIDTH - 1) * DR_BVH_MAX_DEPTH + DR_BVH_WIDTH) * sizeof *stack;
    dr_bvh_root(bd, &root);
    /* Every node but the root holds an inner node's range: at most n. */
    stack = (dr_bvh_task *)dr_alloc(s, stack_size);
    if (!stack || !alloc_nodes(s, out, n + 1, 0)) {
        if (stack) dr_free(s, stack, stack_size);
        return DURER_ERROR_OUT_OF_MEMORY;
    }
    if (root.leaf) {
        set_child(out->nodes, 0, &root.bounds, 0, (uint32_t)n);
        for (i = 1; i < DR_BVH_WIDTH; i++) set_empty(out->nodes, (int)i);
        out->node_count = 1;
    } else {
        root.leaf = 0;
        out->node_count = build_nodes(bd, out->nodes, stack, &root);
    }
    dr_free(s, stack, stack_size);
    if (out->node_count < n + 1) { /* keep only what the tree uses */
        dr_bvh tight = *out;
        if (alloc_nodes(s, &tight, out->node_count, 1)) {
            memcpy(tight.nodes, out->nodes, out->node_count * sizeof *out->nodes);
            dr_free(s, out->block, out->block_size);
            *out = tight;
        }
    }
    return DURER_OK;
}

/* Items from double boxes (boxes) or from triangles (v, idx). */
static durer_status build(durer_scene *s, const durer_box *boxes, const double *v, size_t stride, const uint32_t *idx,
                          size_t n, int max_leaf, dr_bvh *out)
{
    dr_bvh_builder bd;
    durer_status st;
    memset(out, 0, sizeof *out);
    if (n == 0) return DURER_OK;
    if (n > 0x7FFFFFFFu) return dr_error(s, DURER_ERROR_LIMIT, "bvh: more than 2^31 items");
    out->items = (uint32_t *)dr_alloc_array(s, n, sizeof *out->items);
    if (!out->items) return DURER_ERROR_OUT_OF_MEMORY;
    out->item_count = n;
    st = dr_bvh_builder_init(s, &bd, boxes, v, stride, idx, n, max_leaf, out->items);
    if (st == DURER_OK) st = lay_out(s, &bd, out);
    dr_bvh_builder_free(s, &bd);
    if (st != DURER_OK) dr_bvh_release(s, out);
    return st;
}

durer_status dr_bvh_build(durer_scene *s, const durer_box *boxes, size_t n, int max_leaf, dr_bvh *out)
{
    return build(s, boxes, NULL, 0, NULL, n, max_leaf, out);
}

durer_status dr_bvh_build_triangles(durer_scene *s, const double *v, size_t stride, const uint32_t *idx, size_t n,
                                    int max_leaf, dr_bvh *out)
{
    return build(s, NULL, v, stride, idx, n, max_leaf, out);
}

void dr_bvh_release(durer_scene *s, dr_bvh *b)
{
    if (b->block) dr_free(s, b->block, b->block_size);
    if (b->items) dr_free(s, b->items, b->item_count * sizeof *b->items);
    memset(b, 0, sizeof *b);
}

size_t dr_bvh_bytes(const dr_bvh *b) { return b->node_count * sizeof(dr_bvh_node) + b->item_count * sizeof(uint32_t); }
