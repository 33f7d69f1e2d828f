/* layout.c -- the wide nodes traversal walks (bvh.h), laid out from the
 * builder's tasks (build.h): Wald et al. 2008's collapse of the binary
 * splits into DR_BVH_WIDTH-wide nodes, done on the fly.  A second layout
 * can take the same builder without touching it.
 *
 * Threads: the nodes over DR_BVH_CHUNKED items or more (the top) are laid
 * out first by the calling thread, their splits chunked over threads
 * (build.h); each smaller inner child is a subtree built on its own, the
 * subtrees spread over threads, then put after the top in the order they
 * were found.  None of that depends on the thread count, so neither does
 * the tree. */
#include "memory.h"
#include "accel/bvh/build.h"
#include "scene.h"
#include "threads.h"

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

/* A node's children from its task kids[0]: keep splitting the inner child
 * of largest area until there are DR_BVH_WIDTH children; leaves are items,
 * inner children become nodes of their own.  Slots still free then go to
 * halves of the largest leaves: smaller boxes in a node that is visited
 * anyway.  Returns the number of children. */
static int open_node(dr_bvh_builder *bd, dr_bvh_task kids[DR_BVH_WIDTH])
{
    int nk = 1;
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
    return nk;
}

/* Tasks a depth-first stack holds at once: at most 7 per level and the
 * last node's children, and the pending inner tasks hold 2 items or more
 * each. */
static size_t stack_bound(size_t items)
{
    size_t deep = (DR_BVH_WIDTH - 1) * DR_BVH_MAX_DEPTH + DR_BVH_WIDTH, by_items = items / 2 + DR_BVH_WIDTH;
    return deep < by_items ? deep : by_items;
}

/* A subtree under the top: its task, the slot of the top node that points
 * at it, and its node count.  Built on threads (own = 1), it starts in a
 * room of the tree's block at `at` (room_nodes of its items), and only if
 * it outgrows that room moves to nodes of its own (in_block = 0), grown
 * through the scene's allocator called directly (which must be
 * thread-safe, durer.h), as CSG spans do: only the builder's thread counts
 * the scene's memory. */
typedef struct subtree {
    dr_bvh_task task;
    uint32_t parent;
    int slot, own, in_block, failed;
    size_t count, cap, at;
    dr_bvh_node *nodes;
    dr_bvh_task *stack;
} subtree;

/* The nodes go straight into the tree's own aligned block (out), grown as
 * needed from a first guess and trimmed at the end. */
typedef struct layout {
    durer_scene *s;
    dr_bvh_builder *bd;
    dr_bvh *out;
    size_t node_count, node_cap;
    subtree *subtrees;
    size_t subtree_count, subtree_cap;
} layout;

/* Nodes live in a 64-byte aligned block: room for `count` of them. */
static int alloc_nodes(durer_scene *s, dr_bvh *b, size_t count)
{
    b->block_size = count * sizeof(dr_bvh_node) + 64;
    b->block = dr_alloc(s, b->block_size);
    if (!b->block) return 0;
    b->nodes = (dr_bvh_node *)((char *)b->block + (64 - (uintptr_t)b->block % 64) % 64);
    return 1;
}

/* Room for `need` nodes in L's block (all it held kept: a subtree being
 * built lies past node_count). */
static durer_status reserve_nodes(layout *L, size_t need)
{
    dr_bvh old = *L->out;
    size_t cap = L->node_cap * 2 > need ? L->node_cap * 2 : need;
    if (need <= L->node_cap) return DURER_OK;
    if (!alloc_nodes(L->s, L->out, cap)) {
        *L->out = old;
        return DURER_ERROR_OUT_OF_MEMORY;
    }
    if (old.block) {
        memcpy(L->out->nodes, old.nodes, L->node_cap * sizeof *old.nodes);
        dr_free(L->s, old.block, old.block_size);
    }
    L->node_cap = cap;
    return DURER_OK;
}

/* Keep only the nodes the tree uses: shrunk in place where the allocator
 * can, the nodes moved back to 64-byte alignment if the block moved. */
static void trim_nodes(layout *L)
{
    dr_bvh *b = L->out;
    size_t size = L->node_count * sizeof(dr_bvh_node) + 64, was = (size_t)((char *)b->nodes - (char *)b->block), now;
    char *block;
    if (size >= b->block_size) return;
    block = (char *)dr_try_realloc(L->s, b->block, b->block_size, size);
    if (!block) return; /* the larger block still holds the tree */
    now = (64 - (uintptr_t)block % 64) % 64;
    if (now != was) memmove(block + now, block + was, L->node_count * sizeof(dr_bvh_node));
    b->block = block;
    b->block_size = size;
    b->nodes = (dr_bvh_node *)(block + now);
}

/* Room for `need` nodes of subtree t from its root on: in its own array,
 * or after L's nodes so far.  NULL for lack of memory. */
static dr_bvh_node *subtree_room(layout *L, subtree *t, size_t need)
{
    const durer_allocator *a = &L->s->alloc;
    size_t cap = t->cap * 2 > need ? t->cap * 2 : need;
    dr_bvh_node *p;
    if (!DURER_FEATURE_THREADS || !t->own)
        return reserve_nodes(L, L->node_count + need) == DURER_OK ? L->out->nodes + L->node_count : NULL;
    if (need <= t->cap) return t->nodes;
    if (t->in_block) { /* out of its room: on into an array of its own */
        p = (dr_bvh_node *)a->alloc(a->user, cap * sizeof *p);
        if (p) memcpy(p, t->nodes, t->cap * sizeof *p);
    } else {
        p = (dr_bvh_node *)(t->nodes ? a->realloc(a->user, t->nodes, t->cap * sizeof *p, cap * sizeof *p)
                                     : a->alloc(a->user, cap * sizeof *p));
    }
    if (!p) return NULL;
    t->in_block = 0;
    t->nodes = p;
    t->cap = cap;
    return p;
}

/* Subtree t's wide tree, depth first, its root its node 0; inner children
 * are numbered as they are found; t->count nodes.  Refs are local to the
 * subtree until place_subtree. */
static durer_status build_subtree(layout *L, subtree *t, dr_bvh_task *stack)
{
    size_t next = 1;
    int top = 1;
    stack[0] = t->task;
    stack[0].node = 0;
    while (top > 0) {
        dr_bvh_task kids[DR_BVH_WIDTH];
        dr_bvh_node *room, *q;
        int nk, k;
        kids[0] = stack[--top];
        nk = open_node(L->bd, kids);
        room = subtree_room(L, t, next + DR_BVH_WIDTH);
        if (!room) return DURER_ERROR_OUT_OF_MEMORY;
        q = &room[kids[0].node];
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
    t->count = next;
    return DURER_OK;
}

/* The top: nodes of DR_BVH_CHUNKED items or more, depth first from the
 * root; smaller inner children become subtrees. */
static durer_status build_top(layout *L, dr_bvh_task *stack)
{
    int top = 1;
    stack[0] = L->bd->root;
    stack[0].node = 0;
    L->node_count = 1;
    while (top > 0) {
        dr_bvh_task kids[DR_BVH_WIDTH];
        dr_bvh_node *q;
        int nk, k;
        durer_status st;
        kids[0] = stack[--top];
        nk = open_node(L->bd, kids);
        if ((st = reserve_nodes(L, L->node_count + DR_BVH_WIDTH)) ||
            (st = dr_reserve(L->s, (void **)&L->subtrees, &L->subtree_cap, L->subtree_count + DR_BVH_WIDTH,
                             sizeof *L->subtrees)))
            return st;
        q = &L->out->nodes[kids[0].node];
        for (k = 0; k < DR_BVH_WIDTH; k++) {
            if (k >= nk) {
                set_empty(q, k);
            } else if (kids[k].leaf) {
                set_child(q, k, &kids[k].bounds, kids[k].begin, kids[k].end - kids[k].begin);
            } else if (kids[k].end - kids[k].begin >= DR_BVH_CHUNKED) {
                set_child(q, k, &kids[k].bounds, (uint32_t)L->node_count, 0);
                stack[top] = kids[k];
                stack[top++].node = (uint32_t)L->node_count++;
            } else {
                subtree *t = &L->subtrees[L->subtree_count++];
                set_child(q, k, &kids[k].bounds, DR_BVH_EMPTY, 0); /* set once the subtree has its place */
                t->task = kids[k];
                t->parent = kids[0].node;
                t->slot = k;
            }
        }
    }
    return DURER_OK;
}

#if DURER_FEATURE_THREADS /* lib/features.mk: the subtrees built at once */
static void run_subtree(void *ctx, int i)
{
    layout *L = (layout *)ctx;
    subtree *t = &L->subtrees[i];
    t->failed = build_subtree(L, t, t->stack) != DURER_OK;
}

#endif

/* Subtree t, its nodes at `at` with refs local to it, placed there. */
static void place_subtree(dr_bvh_node *nodes, const subtree *t, size_t at)
{
    size_t k;
    for (k = at; k < at + t->count; k++) {
        int c;
        for (c = 0; c < DR_BVH_WIDTH; c++)
            if (nodes[k].count[c] == 0 && nodes[k].ref[c] != DR_BVH_EMPTY) nodes[k].ref[c] += (uint32_t)at;
    }
    nodes[t->parent].ref[t->slot] = (uint32_t)at;
}

/* One thread: each subtree after the last, in the growing array. */
static durer_status subtrees_in_turn(layout *L)
{
    size_t i, stack_size = 0;
    dr_bvh_task *stack;
    durer_status st = DURER_OK;
    for (i = 0; i < L->subtree_count; i++) {
        size_t need = stack_bound(L->subtrees[i].task.end - L->subtrees[i].task.begin) * sizeof *stack;
        stack_size = need > stack_size ? need : stack_size;
    }
    stack = (dr_bvh_task *)dr_alloc(L->s, stack_size);
    if (!stack) return DURER_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < L->subtree_count && st == DURER_OK; i++) {
        subtree *t = &L->subtrees[i];
        t->own = 0;
        st = build_subtree(L, t, stack);
        if (st == DURER_OK) {
            place_subtree(L->out->nodes, t, L->node_count);
            L->node_count += t->count;
        }
    }
    dr_free(L->s, stack, stack_size);
    return st;
}

#if DURER_FEATURE_THREADS
/* A subtree's room in the tree's block: a little more than its nodes
 * usually take (meshes with leaves of 4 make 0.06-0.08 nodes an item,
 * groups' leaves of 1 about 1/7), so that few outgrow it.  Only a first
 * guess: rooms of the bound, 4/7 of the items, were so sparse that huge
 * pages zeroed 70% more memory than the tree uses. */
static size_t room_nodes(const layout *L, const subtree *t)
{
    return (t->task.end - t->task.begin) / (2 * (size_t)L->bd->max_leaf + 2) + DR_BVH_WIDTH;
}

/* Subtree t (built at t->at, or in its own array) moved to `at`. */
static void move_subtree(dr_bvh_node *nodes, const subtree *t, size_t at)
{
    memmove(nodes + at, t->in_block ? nodes + t->at : t->nodes, t->count * sizeof *nodes);
    place_subtree(nodes, t, at);
}

/* Threads: each subtree in its room of the block (touched once, under the
 * block's huge-page advice, not in fresh 4 KB pages of arrays grown by
 * doubling), then moved down after the one before: the same nodes as in
 * turn.  Rooms moved down in order never overwrite one still to move; the
 * subtrees that outgrew theirs push the rest up, so those are moved from
 * the last, and the arrays of their own copied in at the end. */
static durer_status subtrees_at_once(layout *L, int threads)
{
    const durer_allocator *a = &L->s->alloc;
    size_t i, total = L->node_count, rooms = L->node_count, stacks = 0, stack_size;
    dr_bvh_task *stack;
    durer_status st = DURER_OK;
    for (i = 0; i < L->subtree_count; i++) {
        stacks += stack_bound(L->subtrees[i].task.end - L->subtrees[i].task.begin);
        rooms += room_nodes(L, &L->subtrees[i]);
    }
    stack_size = stacks * sizeof *stack;
    if ((st = reserve_nodes(L, rooms))) return st;
    stack = (dr_bvh_task *)dr_alloc(L->s, stack_size);
    if (!stack) return DURER_ERROR_OUT_OF_MEMORY;
    for (stacks = 0, rooms = L->node_count, i = 0; i < L->subtree_count; i++) {
        subtree *t = &L->subtrees[i];
        t->own = t->in_block = 1;
        t->failed = 0;
        t->at = rooms;
        t->nodes = L->out->nodes + rooms;
        t->cap = room_nodes(L, t);
        t->count = 0;
        t->stack = stack + stacks;
        stacks += stack_bound(t->task.end - t->task.begin);
        rooms += t->cap;
    }
    dr_parallel_for(threads, (int)L->subtree_count, run_subtree, NULL, L);
    dr_free(L->s, stack, stack_size);
    for (i = 0; i < L->subtree_count; i++) {
        total += L->subtrees[i].count;
        if (L->subtrees[i].failed) st = dr_error(L->s, DURER_ERROR_OUT_OF_MEMORY, "bvh: out of memory building a subtree");
    }
    if (st == DURER_OK) st = reserve_nodes(L, total);
    if (st == DURER_OK) {
        size_t at;
        for (at = L->node_count, i = 0; i < L->subtree_count; at += L->subtrees[i++].count)
            if (L->subtrees[i].in_block && at <= L->subtrees[i].at) move_subtree(L->out->nodes, &L->subtrees[i], at);
        for (at = total, i = L->subtree_count; i-- > 0;) {
            at -= L->subtrees[i].count;
            if (L->subtrees[i].in_block && at > L->subtrees[i].at) move_subtree(L->out->nodes, &L->subtrees[i], at);
        }
        for (at = L->node_count, i = 0; i < L->subtree_count; at += L->subtrees[i++].count)
            if (!L->subtrees[i].in_block) move_subtree(L->out->nodes, &L->subtrees[i], at);
        L->node_count = total;
    }
    for (i = 0; i < L->subtree_count; i++) {
        subtree *t = &L->subtrees[i];
        if (!t->in_block) a->free(a->user, t->nodes, t->cap * sizeof *t->nodes);
    }
    return st;
}

#endif

/* Lay out the nodes over the builder's items, keeping the leaf order in
 * out->items.  A root that is a leaf still gets a node (one child). */
static durer_status lay_out(durer_scene *s, dr_bvh_builder *bd, dr_bvh *out)
{
    const dr_bvh_task *root = &bd->root;
    size_t i, n = bd->n, stack_size = stack_bound(n) * sizeof(dr_bvh_task);
    dr_bvh_task *stack;
    layout L;
    durer_status st;
    if (root->leaf) {
        if (!alloc_nodes(s, out, 1)) return DURER_ERROR_OUT_OF_MEMORY;
        set_child(out->nodes, 0, &root->bounds, 0, (uint32_t)n);
        for (i = 1; i < DR_BVH_WIDTH; i++) set_empty(out->nodes, (int)i);
        out->node_count = 1;
        return DURER_OK;
    }
    memset(&L, 0, sizeof L);
    L.s = s;
    L.bd = bd;
    L.out = out;
    /* a first guess: meshes take about 0.06-0.08 nodes per item */
    st = reserve_nodes(&L, n / 8 + DR_BVH_WIDTH);
    stack = st == DURER_OK ? (dr_bvh_task *)dr_alloc(s, stack_size) : NULL;
    st = stack ? build_top(&L, stack) : DURER_ERROR_OUT_OF_MEMORY;
    if (stack) dr_free(s, stack, stack_size);
    if (st == DURER_OK)
#if DURER_FEATURE_THREADS
        st = n >= DR_BVH_CHUNKED && bd->threads > 1 ? subtrees_at_once(&L, bd->threads) : subtrees_in_turn(&L);
#else
        st = subtrees_in_turn(&L);
#endif
    if (L.subtrees) dr_free(s, L.subtrees, L.subtree_cap * sizeof *L.subtrees);
    out->node_count = L.node_count;
    if (st == DURER_OK) trim_nodes(&L);
    return st;
}

/* The thread count a scene's commit builds with. */
static int build_threads(const durer_scene *s)
{
    return s->build_threads ? s->build_threads : dr_online_cores();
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
    st = dr_bvh_builder_init(s, &bd, boxes, v, stride, idx, n, max_leaf, build_threads(s), out->items);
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
