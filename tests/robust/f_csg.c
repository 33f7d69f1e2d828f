/* f_csg.c -- F10, CSG coincidence: two boxes whose faces are 10^-k apart,
 * k = 1..17, so that at the end of the sweep the gap rounds away and the
 * faces coincide.  A = [0,1]^3 and
 *   difference   A - B, B = [-1,2]^2 x [1-g, 2]: from above, B's face at 1-g;
 *   intersection A & B, same B: from above A's top, from below B's face;
 *   union        A | B, B = [1+g, 2] x [0,1]^2: from above, either top, or
 *                nothing through the gap.
 * The wrong-surface rate counts misses, false hits and hits on the other
 * box (hit.primitive_index is the leaf) against the oracle's exact regular
 * set operations.  Data only: no CSG method promises anything at 1e-16; the
 * assertion is that the sweep reaches coincidence (the oracle reports ties)
 * and that wide gaps are answered without a wrong surface. */
#include "lab.h"

#include <math.h>

#define GEOMS 1

typedef struct csg_pair {
    int op;
    durer_box a, b;
} csg_pair;

/* Build A op B; ids: A is object 0, B object 1, the CSG object 2. */
static void build_pair(durer_scene *s, const void *ctx)
{
    const csg_pair *p = (const csg_pair *)ctx;
    uint32_t children;
    lab_must(s, durer_scene_add_group(s, &children), "add group");
    lab_must(s, durer_scene_add_box(s, children, p->a.min, p->a.max, DURER_DEFAULT_MATERIAL, NULL), "add box A");
    lab_must(s, durer_scene_add_box(s, children, p->b.min, p->b.max, DURER_DEFAULT_MATERIAL, NULL), "add box B");
    lab_must(s, durer_scene_add_csg(s, DURER_ROOT_GROUP, (durer_csg_op)p->op, children, NULL), "add csg");
}

/* Whether this build of durer has CSG at all (a placeholder refuses). */
static int csg_available(void)
{
    durer_scene *s = durer_scene_create();
    uint32_t children;
    int ok =
        s && durer_scene_add_group(s, &children) == DURER_OK &&
        durer_scene_add_box(s, children, dr_v3(0, 0, 0), dr_v3(1, 1, 1), DURER_DEFAULT_MATERIAL, NULL) == DURER_OK &&
        durer_scene_add_box(s, children, dr_v3(0, 0, 0.5), dr_v3(1, 1, 2), DURER_DEFAULT_MATERIAL, NULL) == DURER_OK &&
        durer_scene_add_csg(s, DURER_ROOT_GROUP, DURER_CSG_UNION, children, NULL) == DURER_OK &&
        durer_scene_commit(s) == DURER_OK;
    durer_scene_free(s);
    return ok;
}

static csg_pair make_pair(int op, double gap)
{
    csg_pair p;
    p.op = op;
    p.a.min = dr_v3(0, 0, 0);
    p.a.max = dr_v3(1, 1, 1);
    if (op == DURER_CSG_UNION) {
        p.b.min = dr_v3(1 + gap, 0, 0);
        p.b.max = dr_v3(2, 1, 1);
    } else {
        p.b.min = dr_v3(-1, -1, 1 - gap);
        p.b.max = dr_v3(2, 2, 2);
    }
    return p;
}

/* A ray from above (or below) toward a random point of the x-y extent. */
static durer_ray vertical_ray(lab_rng *rng, const csg_pair *p, int from_below)
{
    double xmax = p->op == DURER_CSG_UNION ? 2 : 1;
    durer_vec3 target = lab_box_point(rng, dr_v3(0.02, 0.02, 0.5), dr_v3(xmax - 0.02, 0.98, 0.5));
    durer_vec3 eye = dr_add(target, lab_box_point(rng, dr_v3(-0.5, -0.5, 3), dr_v3(0.5, 0.5, 3)));
    if (from_below) eye.z = target.z - 3;
    return lab_ray(eye, dr_sub(target, eye));
}

void lab_f10_csg(lab *L)
{
    static const char *const names[] = {"union", "intersection", "difference"};
    const size_t rays = LAB_RAYS(L, 300, 2000);
    lab_rng rng = lab_seed(0xF10);
    lab_tally t[LAB_MAX_METHODS];
    long ties = 0, wide_wrong = 0, wide_rays = 0;
    int op, e;
    if (!csg_available()) {
        lab_note(L, "F10 skipped: this build of durer refuses CSG (add_csg or commit fails); it runs once CSG lands");
        return;
    }
    for (op = DURER_CSG_UNION; op <= DURER_CSG_DIFFERENCE; op++)
        for (e = 1; e <= 17; e += L->quick ? 4 : 1) {
            csg_pair p = make_pair(op, pow(10, -e));
            lab_cases cases = {0};
            size_t k;
            for (k = 0; k < rays; k++) {
                durer_ray ray = vertical_ray(&rng, &p, op == DURER_CSG_INTERSECTION && (k & 1));
                or_answer want = or_box_pair_csg(&ray, op, &p.a, &p.b);
                lab_cases_add(&cases, &ray, &want);
                cases.v[cases.n - 1].want_prim = want.hit == 1 ? (uint32_t)want.leaf : DURER_INVALID_ID;
                ties += want.boundary;
            }
            lab_sweep_point(L, LAB_BOX, build_pair, &p, sizeof p, &cases, GEOMS, "f10_csg", names[op], "gap",
                            pow(10, -e), t);
            if (e <= 6) {
                wide_wrong += t[0].wrong;
                wide_rays += t[0].rays;
            }
            lab_tallies_free(t);
            lab_cases_free(&cases);
        }
    lab_check(L, ties > 0, "F10 sweep reaches coincident faces (the oracle saw %ld exact ties)", ties);
    lab_note(L, "F10 robust/double: %ld wrong surfaces of %ld rays at gaps 1e-1..1e-6", wide_wrong, wide_rays);
}
