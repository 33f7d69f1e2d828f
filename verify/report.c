/* report.c -- the report folder: index.html and, per scene, durer's image,
 * POV-Ray's, and heat-maps of the image, depth and normal differences.
 *
 * The page opens with the totals, every failure linked to its row, and a
 * link to a related report; so rows are held in memory until the end, and
 * index.html is written beside its name and renamed when complete.  Image
 * files start with the row number: two scenes of the same file name in
 * different folders keep their own.
 *
 * Heat-maps are on a log scale relative to each threshold: blue (1e-10 of
 * it) through green to yellow at the threshold, red at 100x; grey: a
 * silhouette or edge pixel; magenta: ids that differ elsewhere; black: both
 * miss.  Each has its scale drawn under it.  A map whose figure is not held
 * to a threshold (the image, when the lighting does not map exactly) is
 * drawn in grey levels, with the reason, so no red map sits beside "ok". */
#include "verify.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SCALE_LO (-10.0) /* log10(error / limit) at the left end */
#define SCALE_HI 2.0     /* ... and at the right */

typedef struct fail_entry {
    int row;
    char name[256];
    char why[512];
} fail_entry;

struct vf_report {
    char dir[2048], link[1024];
    char tmp_path[4200], path[4200];
    FILE *html; /* index.html's temporary, open from the start */
    FILE *rows; /* the table's rows, in memory */
    char *rows_text;
    size_t rows_size;
    FILE *tsv; /* rows.tsv's lines, in memory */
    char *tsv_text;
    size_t tsv_size;
    vf_thresholds t;
    int scenes, ok;
    fail_entry *fails;
    int fail_count;
};

static void heat_color(double e, double limit, unsigned char *out)
{
    double x;
    if (isnan(e)) {
        out[0] = out[1] = out[2] = 0;
        return;
    }
    x = e > 0 ? log10(e / limit) : SCALE_LO;
    if (x < SCALE_LO) x = SCALE_LO;
    if (x < 0) { /* dark blue -> green, under the threshold */
        double s = (x - SCALE_LO) / -SCALE_LO;
        out[0] = 0;
        out[1] = (unsigned char)(40 + 180 * s);
        out[2] = (unsigned char)(140 * (1 - s) + 20);
    } else { /* yellow -> red, over it */
        double s = x > SCALE_HI ? 1 : x / SCALE_HI;
        out[0] = 255;
        out[1] = (unsigned char)(255 * (1 - s));
        out[2] = 0;
    }
}

/* Grey levels of the same brightness, for figures that are not thresholded. */
static void to_grey(unsigned char *rgb)
{
    unsigned char g = (unsigned char)((30 * rgb[0] + 59 * rgb[1] + 11 * rgb[2] + 50) / 100);
    rgb[0] = rgb[1] = rgb[2] = g;
}

static void class_color(const vf_result *r, size_t px, int edge_bit, unsigned char *out)
{
    if (r->cls[px] == VF_PX_DISAGREE) {
        out[0] = 255, out[1] = 0, out[2] = 255;
    } else if (r->cls[px] == VF_PX_SILHOUETTE || (r->edge[px] & edge_bit)) {
        out[0] = out[1] = out[2] = 150;
    }
}

static void image_bytes(const vf_image *im, unsigned char *out)
{
    size_t n = (size_t)im->width * (size_t)im->height * 3, k;
    for (k = 0; k < n; k++) out[k] = (unsigned char)floor(im->color[k] * 255.0f + 0.5f);
}

/* The heat-map of one error buffer. */
static void heat_bytes(const vf_result *r, const double *err, double limit, int edge_bit, int grey, unsigned char *out)
{
    size_t n = (size_t)r->width * (size_t)r->height, px;
    for (px = 0; px < n; px++) {
        heat_color(err[px], limit, out + 3 * px);
        class_color(r, px, edge_bit, out + 3 * px);
        if (grey) to_grey(out + 3 * px);
    }
}

void vf_put_escaped(FILE *f, const char *s)
{
    for (; *s; s++) {
        if (*s == '<') fputs("&lt;", f);
        else if (*s == '>') fputs("&gt;", f);
        else if (*s == '&') fputs("&amp;", f);
        else if (*s == '"') fputs("&quot;", f);
        else fputc(*s, f);
    }
}

/* The heat-map's colour scale: a CSS gradient sampled from heat_color at
 * every decade, the values at its ends, middle and the threshold. */
static void put_scale(FILE *f, double limit, const char *unit, int grey)
{
    double x;
    fputs("<div class=\"scale\" style=\"background:linear-gradient(to right", f);
    for (x = SCALE_LO; x <= SCALE_HI + 1e-9; x += 1) {
        unsigned char c[3];
        double at = 100 * (x - SCALE_LO) / (SCALE_HI - SCALE_LO);
        if (x == 0) { /* the jump from green to yellow at the threshold */
            heat_color(limit * 0.999, limit, c);
            if (grey) to_grey(c);
            fprintf(f, ",rgb(%d,%d,%d) %.2f%%", c[0], c[1], c[2], at);
        }
        heat_color(limit * pow(10, x), limit, c);
        if (grey) to_grey(c);
        fprintf(f, ",rgb(%d,%d,%d) %.2f%%", c[0], c[1], c[2], at);
    }
    fprintf(f, ")\"><span class=\"mark\" style=\"left:%.2f%%\"></span></div>", 100 * -SCALE_LO / (SCALE_HI - SCALE_LO));
    fprintf(f,
            "<div class=\"ticks\"><span style=\"left:0\">%.0e</span>"
            "<span style=\"left:50%%;transform:translateX(-50%%)\">%.0e</span>"
            "<span style=\"right:0\">%.0e</span></div>"
            "<div class=\"unit\">%s; limit %g at the mark</div>",
            limit * pow(10, SCALE_LO), limit * pow(10, (SCALE_LO + SCALE_HI) / 2), limit * pow(10, SCALE_HI), unit,
            limit);
}

vf_report *vf_report_open(const char *dir, const vf_thresholds *t, const char *link_url, char *err, size_t err_size)
{
    vf_report *rep;
    if (strlen(dir) >= sizeof rep->dir || (link_url && strlen(link_url) >= sizeof rep->link)) {
        snprintf(err, err_size, "%s: the report folder's name is too long", dir);
        return NULL;
    }
    if (vf_make_dirs(dir, err, err_size) != 0) return NULL;
    rep = calloc(1, sizeof *rep);
    if (!rep) {
        snprintf(err, err_size, "out of memory");
        return NULL;
    }
    strcpy(rep->dir, dir);
    if (link_url) strcpy(rep->link, link_url);
    rep->t = *t;
    snprintf(rep->path, sizeof rep->path, "%s/index.html", dir);
    snprintf(rep->tmp_path, sizeof rep->tmp_path, "%s/index.html.tmp", dir);
    /* Opened now, so a folder that cannot be written stops the run at once. */
    rep->html = fopen(rep->tmp_path, "w");
    if (!rep->html) {
        snprintf(err, err_size, "%s: %s", rep->tmp_path, strerror(errno));
        free(rep);
        return NULL;
    }
    rep->rows = open_memstream(&rep->rows_text, &rep->rows_size);
    rep->tsv = rep->rows ? open_memstream(&rep->tsv_text, &rep->tsv_size) : NULL;
    if (!rep->tsv) {
        snprintf(err, err_size, "open_memstream: %s", strerror(errno));
        if (rep->rows) fclose(rep->rows);
        free(rep->rows_text);
        fclose(rep->html);
        remove(rep->tmp_path);
        free(rep);
        return NULL;
    }
    return rep;
}

static int add_fail(vf_report *rep, const char *name, const char *why)
{
    fail_entry *grown = realloc(rep->fails, (size_t)(rep->fail_count + 1) * sizeof *grown);
    if (!grown) return -1;
    rep->fails = grown;
    grown += rep->fail_count++;
    grown->row = rep->scenes;
    snprintf(grown->name, sizeof grown->name, "%s", name);
    snprintf(grown->why, sizeof grown->why, "%s", why);
    return 0;
}

/* Write dir/base.what.png; *rc becomes -1 on failure, and err keeps the
 * first message while the other files are still tried. */
static void write_png(const vf_report *rep, const char *base, const char *what, int w, int h, const unsigned char *rgb,
                      int *rc, char *err, size_t err_size)
{
    char path[4200], later[512];
    snprintf(path, sizeof path, "%s/%s.%s.png", rep->dir, base, what);
    if (vf_png_write(path, w, h, rgb, *rc ? later : err, *rc ? sizeof later : err_size) != 0) *rc = -1;
}

/* One heat-map cell: the image, its scale, and a note when not thresholded. */
static void put_heat_cell(FILE *f, const char *base, const char *what, double limit, const char *unit,
                          const char *not_thresholded)
{
    fprintf(f, "<td%s><img src=\"%s.%s.png\" alt=\"%s\">", not_thresholded ? " class=\"nt\"" : "", base, what, what);
    put_scale(f, limit, unit, not_thresholded != NULL);
    if (not_thresholded) {
        fputs("<div class=\"why\">not thresholded: ", f);
        vf_put_escaped(f, not_thresholded);
        fputs("</div>", f);
    }
    fputs("</td>", f);
}

/* rows.tsv's line for the row just added: tabs and newlines in the texts
 * become blanks, so every line has its five fields. */
static void put_tsv(vf_report *rep, const char *name, long order, int ok, const char *why)
{
    const char *texts[2];
    int k;
    texts[0] = name;
    texts[1] = why;
    fprintf(rep->tsv, "%ld", order);
    for (k = 0; k < 2; k++) {
        const char *c;
        fputc('\t', rep->tsv);
        if (k == 1) fprintf(rep->tsv, "%s\t", ok ? "ok" : "FAIL");
        for (c = texts[k]; *c; c++) fputc(*c == '\t' || *c == '\n' || *c == '\r' ? ' ' : *c, rep->tsv);
    }
    fprintf(rep->tsv, "\tindex.html#row-%d\n", rep->scenes);
}

int vf_report_add(vf_report *rep, const char *name, long order, const vf_image *d, const vf_image *p,
                  const vf_result *r, const vf_mapping *m, const char *error, char *err, size_t err_size)
{
    char base[300], line[512], nt[600];
    size_t k, at;
    unsigned char *rgb;
    int rc = 0, w, h;
    FILE *f = rep->rows;
    rep->scenes++;
    at = (size_t)snprintf(base, sizeof base, "%03d-", rep->scenes);
    for (k = 0; name[k] && at + 1 < sizeof base; k++) {
        char ch = name[k];
        base[at++] = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '-' ||
                             ch == '_' || ch == '.' || ch == '+'
                         ? ch
                         : '_';
    }
    base[at] = 0;
    fprintf(f, "<tr id=\"row-%d\"><td><b>", rep->scenes);
    vf_put_escaped(f, name);
    fputs("</b></td>", f);
    if (error) {
        fputs("<td colspan=\"6\" class=\"FAIL\">error: ", f);
        vf_put_escaped(f, error);
        fputs("</td></tr>\n", f);
        snprintf(line, sizeof line, "error: %s", error);
        put_tsv(rep, name, order, 0, line);
        if (add_fail(rep, name, line) != 0) goto oom;
        return 0;
    }
    w = r->width;
    h = r->height;
    rgb = malloc(3 * (size_t)w * (size_t)h);
    if (!rgb) goto oom;
    image_bytes(d, rgb);
    write_png(rep, base, "durer", w, h, rgb, &rc, err, err_size);
    image_bytes(p, rgb);
    write_png(rep, base, "povray", w, h, rgb, &rc, err, err_size);
    heat_bytes(r, r->image_err, rep->t.image_pixel_tol, 2, !m->lighting_exact, rgb);
    write_png(rep, base, "image", w, h, rgb, &rc, err, err_size);
    heat_bytes(r, r->depth_err, m->single_precision ? rep->t.depth_rel_max_single : rep->t.depth_rel_max, 0, 0, rgb);
    write_png(rep, base, "depth", w, h, rgb, &rc, err, err_size);
    heat_bytes(r, r->normal_err, rep->t.normal_deg_max, 1, 0, rgb);
    write_png(rep, base, "normal", w, h, rgb, &rc, err, err_size);
    free(rgb);
    fprintf(f, "<td><img src=\"%s.durer.png\" alt=\"durer\"></td><td><img src=\"%s.povray.png\" alt=\"POV-Ray\"></td>",
            base, base);
    snprintf(nt, sizeof nt, "the lighting does not map to POV-Ray exactly (%s)", m->why);
    put_heat_cell(f, base, "image", rep->t.image_pixel_tol, "largest channel difference, colour 0..1",
                  m->lighting_exact ? NULL : nt);
    put_heat_cell(f, base, "depth", m->single_precision ? rep->t.depth_rel_max_single : rep->t.depth_rel_max,
                  "depth error, relative", NULL);
    put_heat_cell(f, base, "normal", rep->t.normal_deg_max, "normal error, degrees", NULL);
    vf_result_line(r, name, line, sizeof line);
    fprintf(f,
            "<td><span class=\"%s\">%s</span><br>id agreement %.4f%%<br>depth rel max %.3g, p99 %.3g<br>"
            "position rel max %.3g<br>normal max %.3g&deg;<br>",
            r->status_ok ? "ok" : "FAIL", r->status_ok ? "ok" : "FAIL", r->id_agreement, r->depth_rel_max,
            r->depth_rel_p99, r->position_rel_max, r->normal_deg_max);
    if (m->lighting_exact) fprintf(f, "image PSNR %.1f dB", r->image_psnr);
    else fprintf(f, "<span class=\"nt\">image PSNR %.1f dB: not thresholded</span>", r->image_psnr);
    fprintf(f, "<br>silhouette px %lu, edge px %lu, disagreeing px %lu<br>%dx%d", (unsigned long)r->silhouette_px,
            (unsigned long)r->edge_px, (unsigned long)r->disagree_px, w, h);
    put_tsv(rep, name, order, r->status_ok, r->status_ok ? "" : r->why);
    if (!r->status_ok) {
        fputs("<br><b>", f);
        vf_put_escaped(f, r->why);
        fputs("</b>", f);
        if (add_fail(rep, name, r->why) != 0) goto oom;
    } else {
        rep->ok++;
    }
    fputs("<br><code>", f);
    vf_put_escaped(f, line);
    fputs("</code></td></tr>\n", f);
    return rc;
oom:
    snprintf(err, err_size, "out of memory");
    return -1;
}

static void put_head(const vf_report *rep)
{
    FILE *f = rep->html;
    const vf_thresholds *t = &rep->t;
    int k;
    fputs("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>durer against POV-Ray</title>\n"
          "<style>body{font-family:sans-serif;background:#fafafa}table{border-collapse:collapse}"
          "td,th{border:1px solid #ccc;padding:4px;vertical-align:top;font-size:13px}"
          "img{width:160px;image-rendering:pixelated;background:#000;display:block}"
          ".ok{color:#070}.FAIL{color:#c00;font-weight:bold}code{font-size:12px}"
          ".scale{position:relative;width:160px;height:8px;margin-top:3px}"
          ".mark{position:absolute;top:-3px;height:14px;border-left:2px solid #000}"
          ".ticks{position:relative;width:160px;height:13px;font-size:10px}.ticks span{position:absolute}"
          ".unit{width:160px;font-size:10px;color:#555}.why{width:160px;font-size:10px;color:#777}"
          "td.nt img{opacity:.45}.nt{color:#888}"
          ".sw{display:inline-block;width:10px;height:10px;border:1px solid #999;vertical-align:middle}"
          ".totals{font-size:18px}</style></head><body>\n<h1>durer against POV-Ray 3.7</h1>\n",
          f);
    fprintf(f,
            "<p class=\"totals\">%d scenes: <span class=\"ok\">%d ok</span>, <span class=\"%s\">%d FAIL</span></p>\n",
            rep->scenes, rep->ok, rep->fail_count ? "FAIL" : "ok", rep->fail_count);
    if (rep->link[0]) {
        fputs("<p>See also: <a href=\"", f);
        vf_put_escaped(f, rep->link);
        fputs("\">", f);
        vf_put_escaped(f, rep->link);
        fputs("</a></p>\n", f);
    }
    if (rep->fail_count) {
        fputs("<h2 class=\"FAIL\">FAIL</h2>\n<ul>\n", f);
        for (k = 0; k < rep->fail_count; k++) {
            fprintf(f, "<li><a href=\"#row-%d\">", rep->fails[k].row);
            vf_put_escaped(f, rep->fails[k].name);
            fputs("</a>: ", f);
            vf_put_escaped(f, rep->fails[k].why);
            fputs("</li>\n", f);
        }
        fputs("</ul>\n", f);
    }
    fprintf(f,
            "<p>Each scene is rendered by durer (durer_render, one ray per pixel) and by POV-Ray from a translation "
            "of the committed scene (docs/verification.md). Heat-maps use a log scale relative to each threshold "
            "(the scale under each map gives its values): blue at 1e-10 of it, green below it, yellow at it, red at "
            "100 times; <span class=\"sw\" style=\"background:#969696\"></span> silhouette and edge pixels, "
            "<span class=\"sw\" style=\"background:#f0f\"></span> ids that differ away from any outline, "
            "<span class=\"sw\" style=\"background:#000\"></span> pixels both renderers miss. A map drawn in grey "
            "is not held to a threshold.</p>\n"
            "<p>Thresholds: id agreement &ge; %g%%, depth and position &le; %g (%g with single-precision meshes), "
            "normals &le; %g&deg;, image PSNR &ge; %g dB when the lighting maps exactly; probes at %g px.</p>\n"
            "<table><tr><th>scene</th><th>durer</th><th>POV-Ray</th><th>image difference</th>"
            "<th>depth error</th><th>normal error</th><th>figures</th></tr>\n",
            t->id_agreement_min, t->depth_rel_max, t->depth_rel_max_single, t->normal_deg_max, t->image_psnr_min,
            t->probe_px);
}

int vf_report_close(vf_report *rep, char *err, size_t err_size)
{
    char tsv_path[4200];
    int rc = 0;
    errno = 0;
    if (fclose(rep->rows) != 0) rc = -1;
    if (fclose(rep->tsv) != 0) rc = -1;
    if (rc != 0) {
        snprintf(err, err_size, "the report's rows: %s", strerror(errno));
        rc = -1;
    }
    snprintf(tsv_path, sizeof tsv_path, "%s/rows.tsv", rep->dir);
    if (rc == 0) rc = vf_write_file(tsv_path, rep->tsv_text ? rep->tsv_text : "", rep->tsv_size, err, err_size);
    if (rc == 0) {
        put_head(rep);
        if (rep->rows_size) fwrite(rep->rows_text, 1, rep->rows_size, rep->html);
        fputs("</table>\n</body></html>\n", rep->html);
        errno = 0;
        /* Both always run: fclose also reports what fflush could not write. */
        if (ferror(rep->html) | (fclose(rep->html) != 0)) {
            snprintf(err, err_size, "%s: cannot write: %s", rep->tmp_path, errno ? strerror(errno) : "write error");
            rc = -1;
        } else if (rename(rep->tmp_path, rep->path) != 0) {
            snprintf(err, err_size, "%s: cannot rename to index.html: %s", rep->tmp_path, strerror(errno));
            rc = -1;
        }
    } else {
        fclose(rep->html);
    }
    if (rc != 0) remove(rep->tmp_path);
    free(rep->rows_text);
    free(rep->tsv_text);
    free(rep->fails);
    free(rep);
    return rc;
}
