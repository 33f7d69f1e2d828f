/* compare.c -- the figures of one scene, from durer's and POV-Ray's buffers.
 *
 * Ids must agree (object, instance, CSG leaf, or both miss); depth,
 * position, the geometric normal (never turned toward the ray, so a flipped
 * winding or a CSG bite facing the wrong way shows) and the side met (the
 * front-face buffer) are compared where they do, the image where they do
 * or both miss.  A pixel that disagrees is probed: 8 durer rays at probe_px
 * pixels around its centre.  If one of them sees what POV-Ray saw (the same
 * ids; the normal within normal_deg_max; the colour within image_pixel_tol),
 * the centre lies within probe_px of an outline or crease, and the pixel is
 * an edge pixel: counted, and left out of the figures.  Anything else fails.
 *
 * A pixel whose ids differ but where both renderers hit the same point (the
 * depth within its limit) with the same normal is a tie between surfaces
 * that meet there: a ray through an edge or vertex two triangles share.
 * Either answer is right, so it counts as agreeing (tie_px); a ray that
 * slips between them (a crack) misses in one renderer and is no tie. */
#include "verify.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PROBES 8
#define RAD_TO_DEG (180.0 / 3.14159265358979323846)

enum { EDGE_NORMAL = 1, EDGE_COLOR = 2 };

static double angle_deg(const double *a, const double *b);

/* Both hit, at the same depth (relative to the scene's depth scale) with
 * the same normal. */
static int is_tie(const vf_result *r, const vf_image *d, const vf_image *p, size_t px, double depth_limit,
                  double normal_deg_max)
{
    double den = fabs(d->depth[px]) > r->depth_scale ? fabs(d->depth[px]) : r->depth_scale;
    if (d->ids[px].object == DURER_INVALID_ID || p->ids[px].object == DURER_INVALID_ID) return 0;
    return fabs(p->depth[px] - d->depth[px]) / den <= depth_limit &&
           angle_deg(d->normal + 3 * px, p->normal + 3 * px) <= normal_deg_max;
}

static double angle_deg(const double *a, const double *b)
{
    double c[3], la, lb, d;
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
    la = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    lb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    if (la == 0 || lb == 0) return 180;
    d = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (la * lb);
    return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) / (la * lb), d) * RAD_TO_DEG;
}

static double color_err(const float *a, const float *b)
{
    double e = 0;
    int k;
    for (k = 0; k < 3; k++)
        if (fabs((double)a[k] - b[k]) > e) e = fabs((double)a[k] - b[k]);
    return e;
}

/* durer's view of the 8 probe points around pixel (i, j). */
static int probe(const vf_view *view, const vf_thresholds *t, int i, int j, vf_image *samples)
{
    int k;
    for (k = 0; k < PROBES; k++) {
        double a = k * (2 * 3.14159265358979323846 / PROBES);
        vf_image one;
        one.width = one.height = 1;
        one.ids = samples->ids + k;
        one.position = samples->position + 3 * k;
        one.normal = samples->normal + 3 * k;
        one.front = samples->front + k;
        one.depth = samples->depth + k;
        one.color = samples->color + 3 * k;
        if (vf_durer_sample(view, i + 0.5 + t->probe_px * cos(a), j + 0.5 + t->probe_px * sin(a), &one) != 0) return -1;
    }
    return 0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void fail_why(vf_result *r, const char *what)
{
    size_t len = strlen(r->why);
    r->status_ok = 0;
    snprintf(r->why + len, sizeof r->why - len, "%s%s", len ? "; " : "", what);
}

/* The floor of depth denominators: a fraction of the diagonal of the box
 * holding durer's hit points. */
static double depth_scale(const vf_image *d, double fraction)
{
    size_t n = (size_t)d->width * (size_t)d->height, px;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, diag2 = 0;
    int a;
    for (px = 0; px < n; px++)
        if (d->ids[px].object != DURER_INVALID_ID)
            for (a = 0; a < 3; a++) {
                if (d->position[3 * px + a] < lo[a]) lo[a] = d->position[3 * px + a];
                if (d->position[3 * px + a] > hi[a]) hi[a] = d->position[3 * px + a];
            }
    for (a = 0; a < 3; a++)
        if (hi[a] > lo[a]) diag2 += (hi[a] - lo[a]) * (hi[a] - lo[a]);
    return diag2 > 0 ? fraction * sqrt(diag2) : 1e-300;
}

int vf_compare(const vf_view *view, const vf_image *d, const vf_image *p, const vf_mapping *m, const vf_thresholds *t,
               vf_result *r)
{
    size_t n = (size_t)d->width * (size_t)d->height, px, agree = 0, compared = 0, colored = 0;
    double *sorted, sq = 0, depth_limit;
    vf_image samples;
    int i, j, k;
    memset(r, 0, sizeof *r);
    r->width = d->width;
    r->height = d->height;
    r->cls = calloc(n, 1);
    r->edge = calloc(n, 1);
    r->depth_err = malloc(n * sizeof(double));
    r->position_err = malloc(n * sizeof(double));
    r->normal_err = malloc(n * sizeof(double));
    r->image_err = malloc(n * sizeof(double));
    sorted = malloc(n * sizeof(double));
    if (!r->cls || !r->edge || !r->depth_err || !r->position_err || !r->normal_err || !r->image_err || !sorted ||
        vf_image_alloc(&samples, PROBES, 1) != 0) {
        free(sorted);
        vf_result_free(r);
        return -1;
    }
    r->depth_scale = depth_scale(d, t->depth_scale_floor);
    depth_limit = m->single_precision ? t->depth_rel_max_single : t->depth_rel_max;
    for (j = 0; j < d->height; j++)
        for (i = 0; i < d->width; i++) {
            int probed = 0;
            px = (size_t)j * (size_t)d->width + (size_t)i;
            r->depth_err[px] = r->position_err[px] = r->normal_err[px] = r->image_err[px] = NAN;
            if (!vf_ids_equal(d->ids[px], p->ids[px]) && is_tie(r, d, p, px, depth_limit, t->normal_deg_max))
                r->tie_px++;
            else if (!vf_ids_equal(d->ids[px], p->ids[px])) {
                if (probe(view, t, i, j, &samples) != 0) goto fail;
                r->cls[px] = VF_PX_DISAGREE;
                for (k = 0; k < PROBES; k++)
                    if (vf_ids_equal(samples.ids[k], p->ids[px])) r->cls[px] = VF_PX_SILHOUETTE;
                if (r->cls[px] == VF_PX_SILHOUETTE) r->silhouette_px++;
                else r->disagree_px++;
                continue;
            }
            agree++;
            r->cls[px] = d->ids[px].object == DURER_INVALID_ID ? VF_PX_MISS : VF_PX_AGREE;
            if (r->cls[px] == VF_PX_AGREE) {
                double den = fabs(d->depth[px]) > r->depth_scale ? fabs(d->depth[px]) : r->depth_scale, e2 = 0;
                for (k = 0; k < 3; k++) {
                    double e = p->position[3 * px + k] - d->position[3 * px + k];
                    e2 += e * e;
                }
                r->depth_err[px] = fabs(p->depth[px] - d->depth[px]) / den;
                r->position_err[px] = sqrt(e2) / den;
                r->normal_err[px] = angle_deg(d->normal + 3 * px, p->normal + 3 * px);
                if (r->normal_err[px] > t->normal_deg_max) {
                    if (probe(view, t, i, j, &samples) != 0) goto fail;
                    probed = 1;
                    for (k = 0; k < PROBES; k++)
                        if (vf_ids_equal(samples.ids[k], p->ids[px]) &&
                            angle_deg(samples.normal + 3 * k, p->normal + 3 * px) <= t->normal_deg_max)
                            r->edge[px] |= EDGE_NORMAL;
                }
                sorted[compared++] = r->depth_err[px];
                if (r->depth_err[px] > r->depth_rel_max) r->depth_rel_max = r->depth_err[px];
                if (r->position_err[px] > r->position_rel_max) r->position_rel_max = r->position_err[px];
                if (!(r->edge[px] & EDGE_NORMAL) && r->normal_err[px] > r->normal_deg_max)
                    r->normal_deg_max = r->normal_err[px];
                if (!(r->edge[px] & EDGE_NORMAL) && d->front[px] != p->front[px]) r->front_px++;
            }
            r->image_err[px] = color_err(d->color + 3 * px, p->color + 3 * px);
            if (r->image_err[px] > t->image_pixel_tol) {
                if (!probed && probe(view, t, i, j, &samples) != 0) goto fail;
                for (k = 0; k < PROBES; k++)
                    if (color_err(samples.color + 3 * k, p->color + 3 * px) <= t->image_pixel_tol)
                        r->edge[px] |= EDGE_COLOR;
            }
            if (!(r->edge[px] & EDGE_COLOR)) {
                for (k = 0; k < 3; k++) {
                    double e = (double)d->color[3 * px + k] - p->color[3 * px + k];
                    sq += e * e;
                }
                colored++;
            }
            if (r->edge[px]) r->edge_px++;
        }
    r->id_agreement = n ? 100.0 * (double)agree / (double)n : 100;
    if (compared) {
        qsort(sorted, compared, sizeof *sorted, cmp_double);
        r->depth_rel_p99 = sorted[(size_t)ceil(0.99 * (double)compared) - 1];
    }
    r->image_psnr = sq > 0 ? 10 * log10(3.0 * (double)colored / sq) : INFINITY;
    free(sorted);
    vf_image_free(&samples);

    r->status_ok = 1;
    if (r->id_agreement < t->id_agreement_min) fail_why(r, "id agreement below id_agreement_min");
    if (r->disagree_px) fail_why(r, "pixels whose ids differ away from any outline");
    if (r->depth_rel_max > depth_limit) fail_why(r, "depth error above the limit");
    if (r->position_rel_max > depth_limit) fail_why(r, "position error above the limit");
    if (r->normal_deg_max > t->normal_deg_max) fail_why(r, "normal error above normal_deg_max");
    if (r->front_px) fail_why(r, "pixels where one renderer met the front side and the other the back");
    if (m->lighting_exact && r->image_psnr < t->image_psnr_min) fail_why(r, "image PSNR below image_psnr_min");
    return 0;
fail:
    free(sorted);
    vf_image_free(&samples);
    vf_result_free(r);
    return -1;
}

void vf_result_free(vf_result *r)
{
    free(r->cls);
    free(r->edge);
    free(r->depth_err);
    free(r->position_err);
    free(r->normal_err);
    free(r->image_err);
    r->cls = r->edge = NULL;
    r->depth_err = r->position_err = r->normal_err = r->image_err = NULL;
}

void vf_result_translation(vf_result *r, const char *why)
{
    char what[600];
    snprintf(r->translation, sizeof r->translation, "%s", why);
    snprintf(what, sizeof what, "translation: %s", why);
    fail_why(r, what);
}

void vf_result_line(const vf_result *r, const char *name, char *out, size_t size)
{
    /* Rounded down, so that 99.999% never reads as 100.00%. */
    double id = floor(r->id_agreement * 100) / 100;
    char psnr[32];
    if (isinf(r->image_psnr)) snprintf(psnr, sizeof psnr, "inf");
    else snprintf(psnr, sizeof psnr, "%.1f", r->image_psnr);
    snprintf(out, size,
             "%s id=%.2f%% depth_rel_max=%.3g depth_rel_p99=%.3g normal_deg_max=%.3g image_psnr=%sdB "
             "silhouette_px=%lu %sstatus=%s",
             name, id, r->depth_rel_max, r->depth_rel_p99, r->normal_deg_max, psnr, (unsigned long)r->silhouette_px,
             r->translation[0] ? "translation=FAIL " : "", r->status_ok ? "ok" : "FAIL");
}
