/* corpus.c -- the answers of the ray corpus (tests/cross/rays.txt), for the
 * portability check of make cross (tests/cross/README.md).
 *
 *   corpus SOURCE_DIR RAYS > answers
 *
 * For each `scene PATH` of RAYS (PATH relative to SOURCE_DIR) and each
 * precision (double, float), the scene is loaded three times, with no
 * structure, a BVH and a grid, and every ray after it is cast into each.
 * It prints the answers of the first, one line a ray: t, object,
 * primitive, instance and the unit normal, the doubles as %.17g (exact), or
 * `miss`; the BVH's and the grid's answers must equal them to the bit, and
 * each one that does not is a line `MISMATCH ...` (on stdout too, so the
 * comparison with the reference fails).  Exit 0 if every scene loaded. */
#include "durer.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_RAYS 4096

typedef struct answer {
    int rc;
    durer_hit hit;
} answer;

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

static int same_answer(const answer *a, const answer *b)
{
    if (a->rc != b->rc) return 0;
    if (a->rc != DURER_HIT) return 1;
    return same_bits(a->hit.t, b->hit.t) && a->hit.object_id == b->hit.object_id &&
           a->hit.primitive_index == b->hit.primitive_index && a->hit.instance_id == b->hit.instance_id &&
           same_bits(a->hit.normal.x, b->hit.normal.x) && same_bits(a->hit.normal.y, b->hit.normal.y) &&
           same_bits(a->hit.normal.z, b->hit.normal.z);
}

static void print_answer(const answer *a)
{
    if (a->rc == DURER_HIT)
        printf("%.17g %lu %lu %lu %.17g %.17g %.17g\n", a->hit.t, (unsigned long)a->hit.object_id,
               (unsigned long)a->hit.primitive_index, (unsigned long)a->hit.instance_id, a->hit.normal.x,
               a->hit.normal.y, a->hit.normal.z);
    else if (a->rc == DURER_MISS) printf("miss\n");
    else printf("error %d\n", a->rc);
}

/* Cast every ray into the scene at `path` built with these options. */
static int cast_all(const char *path, int precision, int accel, const durer_ray *rays, size_t n, answer *out)
{
    durer_scene *s = durer_scene_create();
    size_t k;
    if (!s) return -1;
    if (durer_scene_set_option(s, DURER_OPTION_PRECISION, precision) != DURER_OK ||
        durer_scene_set_option(s, DURER_OPTION_ACCEL, accel) != DURER_OK || durer_scene_load(s, path) != DURER_OK ||
        durer_scene_commit(s) != DURER_OK) {
        fprintf(stderr, "%s: %s\n", path, durer_scene_error(s));
        durer_scene_free(s);
        return -1;
    }
    for (k = 0; k < n; k++) out[k].rc = durer_cast(s, &rays[k], &out[k].hit);
    durer_scene_free(s);
    return 0;
}

/* Answer one scene's rays; returns the number of failures. */
static int answer_scene(const char *root, const char *scene, const durer_ray *rays, size_t n, answer *base,
                        answer *other, unsigned long *mismatches)
{
    static const int accels[] = {DURER_ACCEL_BVH, DURER_ACCEL_GRID};
    char path[4096];
    int precision, failures = 0;
    size_t a, k;
    snprintf(path, sizeof path, "%s/%s", root, scene);
    for (precision = 0; precision < DURER_PRECISION_COUNT; precision++) {
        printf("scene %s precision %s\n", scene, precision == DURER_PRECISION_FLOAT ? "float" : "double");
        if (cast_all(path, precision, DURER_ACCEL_NONE, rays, n, base) != 0) {
            printf("error loading\n");
            failures++;
            continue;
        }
        for (k = 0; k < n; k++) print_answer(&base[k]);
        for (a = 0; a < sizeof accels / sizeof accels[0]; a++) {
            if (cast_all(path, precision, accels[a], rays, n, other) != 0) {
                failures++;
                continue;
            }
            for (k = 0; k < n; k++)
                if (!same_answer(&base[k], &other[k])) {
                    printf("MISMATCH %s ray %lu: %s gives ", durer_accel_name((durer_accel)accels[a]),
                           (unsigned long)k + 1, durer_accel_name(DURER_ACCEL_NONE));
                    print_answer(&base[k]);
                    printf("    but %s gives ", durer_accel_name((durer_accel)accels[a]));
                    print_answer(&other[k]);
                    (*mismatches)++;
                }
        }
    }
    return failures;
}

int main(int argc, char **argv)
{
    static durer_ray rays[MAX_RAYS];
    static answer base[MAX_RAYS], other[MAX_RAYS];
    char line[1024], scene[1024] = "";
    size_t n = 0;
    unsigned long mismatches = 0;
    int failures = 0;
    FILE *f;
    if (argc != 3) {
        fprintf(stderr, "usage: corpus SOURCE_DIR RAYS\n");
        return 1;
    }
    f = fopen(argv[2], "r");
    if (!f) {
        perror(argv[2]);
        return 1;
    }
    for (;;) {
        int end = fgets(line, sizeof line, f) == NULL;
        if (end || strncmp(line, "scene ", 6) == 0) {
            if (scene[0]) failures += answer_scene(argv[1], scene, rays, n, base, other, &mismatches);
            if (end) break;
            line[strcspn(line, "\r\n")] = '\0';
            snprintf(scene, sizeof scene, "%s", line + 6);
            n = 0;
        } else if (line[0] != '#' && line[0] != '\n') {
            double v[6];
            if (n == MAX_RAYS ||
                sscanf(line, "%lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]) != 6) {
                fprintf(stderr, "%s: bad ray line: %s", argv[2], line);
                return 1;
            }
            rays[n].origin.x = v[0], rays[n].origin.y = v[1], rays[n].origin.z = v[2];
            rays[n].direction.x = v[3], rays[n].direction.y = v[4], rays[n].direction.z = v[5];
            rays[n].tmin = 0;
            rays[n].tmax = INFINITY;
            n++;
        }
    }
    fclose(f);
    fprintf(stderr, "corpus: %lu structure mismatches, %d scenes failed\n", mismatches, failures);
    return failures || mismatches ? 1 : 0;
}
