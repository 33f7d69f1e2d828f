/* merge.c -- `durer-verify --merge-reports OUT DIR...`: the reports of a
 * sharded run (--shard K/N, one per job of an array) joined into one.
 *
 * Each report leaves rows.tsv beside its index.html: one line per row with
 * its place in the unsharded run, its name, ok or FAIL, why, and its link.
 * The merge reads them all, refuses a row that two shards both ran, sorts
 * by that place, and writes OUT/index.html (totals, the FAIL list, every
 * row linking to its shard's page, images and all) and OUT/rows.tsv, which
 * is the unsharded run's own rows.tsv but for the links; so merges nest. */
#define _DEFAULT_SOURCE /* realpath */
#include "verify.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

typedef struct merged_row {
    long order;
    int shard;          /* which folder */
    char *name, *status, *why, *href; /* into the shard's text */
} merged_row;

typedef struct merge_state {
    char **texts; /* each shard's rows.tsv */
    char (*links)[PATH_MAX]; /* each shard's folder, relative to OUT */
    merged_row *rows;
    int count, cap;
} merge_state;

/* The whole of a file, NUL-terminated; NULL with a message. */
static char *read_all(const char *path, char *err, size_t err_size)
{
    FILE *f = fopen(path, "rb");
    size_t used = 0, cap = 4096, got;
    char *text = malloc(cap);
    if (!f || !text) {
        snprintf(err, err_size, "%s: %s", path, f ? "out of memory" : strerror(errno));
        if (f) fclose(f);
        free(text);
        return NULL;
    }
    while ((got = fread(text + used, 1, cap - used - 1, f)) > 0) {
        used += got;
        if (used + 1 == cap) {
            char *bigger = realloc(text, cap * 2);
            if (!bigger) {
                snprintf(err, err_size, "out of memory");
                free(text);
                fclose(f);
                return NULL;
            }
            text = bigger;
            cap *= 2;
        }
    }
    fclose(f);
    text[used] = '\0';
    return text;
}

/* to as seen from the folder from (both existing): "../b" for /x/a, /x/b. */
static int relative_path(const char *from, const char *to, char *out, size_t size, char *err, size_t err_size)
{
    char a[PATH_MAX], b[PATH_MAX];
    size_t common = 0, k, used = 0;
    if (!realpath(from, a) || !realpath(to, b)) {
        snprintf(err, err_size, "%s: %s", realpath(from, a) ? to : from, strerror(errno));
        return -1;
    }
    /* The longest common prefix that ends at a component's end. */
    for (k = 0; a[k] && a[k] == b[k]; k++)
        if (a[k] == '/') common = k;
    if (!a[k] && (!b[k] || b[k] == '/')) common = k;
    else if (!b[k] && a[k] == '/') common = k;
    out[0] = '\0';
    for (k = common; a[k]; k++)
        if (a[k] == '/' && used + 4 < size) used += (size_t)snprintf(out + used, size - used, "../");
    if (b[common] == '/') common++;
    snprintf(out + used, size - used, "%s", b[common] ? b + common : (used ? "" : "."));
    if (used && !b[common] && used > 0) out[used - 1] = '\0'; /* "../.." rather than "../../" */
    return 0;
}

static int cmp_rows(const void *x, const void *y)
{
    const merged_row *a = x, *b = y;
    if (a->order != b->order) return a->order < b->order ? -1 : 1;
    return a->shard - b->shard;
}

/* Split shard k's rows.tsv into rows; a VF_EXIT_ code. */
static int take_rows(merge_state *m, int k, const char *path, char *err, size_t err_size)
{
    char *line = m->texts[k];
    int lineno = 0;
    while (*line) {
        char *end = strchr(line, '\n'), *field[5], *p = line, *stop;
        int f;
        lineno++;
        if (end) *end = '\0';
        for (f = 0; f < 5; f++) {
            field[f] = p;
            stop = strchr(p, '\t');
            if (!stop && f < 4) {
                snprintf(err, err_size, "%s:%d: expected 5 tab-separated fields", path, lineno);
                return VF_EXIT_INPUT;
            }
            if (stop) *stop = '\0';
            p = stop ? stop + 1 : p + strlen(p);
        }
        if (m->count == m->cap) {
            int bigger = m->cap ? 2 * m->cap : 256;
            merged_row *grown = realloc(m->rows, (size_t)bigger * sizeof *grown);
            if (!grown) {
                snprintf(err, err_size, "out of memory");
                return VF_EXIT_OUTPUT;
            }
            m->rows = grown;
            m->cap = bigger;
        }
        m->rows[m->count].order = strtol(field[0], &stop, 10);
        if (stop == field[0] || *stop || (strcmp(field[2], "ok") != 0 && strcmp(field[2], "FAIL") != 0)) {
            snprintf(err, err_size, "%s:%d: not a row of a durer-verify report", path, lineno);
            return VF_EXIT_INPUT;
        }
        m->rows[m->count].shard = k;
        m->rows[m->count].name = field[1];
        m->rows[m->count].status = field[2];
        m->rows[m->count].why = field[3];
        m->rows[m->count].href = field[4];
        m->count++;
        if (!end) break;
        line = end + 1;
    }
    return VF_EXIT_OK;
}

static void put_href(FILE *f, const merge_state *m, const merged_row *r)
{
    fputs("<a href=\"", f);
    if (strcmp(m->links[r->shard], ".") != 0) {
        vf_put_escaped(f, m->links[r->shard]);
        fputc('/', f);
    }
    vf_put_escaped(f, r->href);
    fputs("\">", f);
    vf_put_escaped(f, r->name);
    fputs("</a>", f);
}

/* OUT/index.html and OUT/rows.tsv from the sorted rows; a VF_EXIT_ code. */
static int write_merged(const char *out, const merge_state *m, int passed, char *err, size_t err_size)
{
    char *html = NULL, *tsv = NULL, path[4200];
    size_t html_size = 0, tsv_size = 0;
    FILE *h = open_memstream(&html, &html_size), *t = h ? open_memstream(&tsv, &tsv_size) : NULL;
    int k, rc;
    if (!t) {
        if (h) fclose(h);
        free(html);
        snprintf(err, err_size, "open_memstream: %s", strerror(errno));
        return VF_EXIT_OUTPUT;
    }
    fprintf(h, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>durer against POV-Ray</title>\n"
               "<style>body{font-family:sans-serif;background:#fafafa}td{border:1px solid #ccc;padding:4px}"
               "table{border-collapse:collapse}.ok{color:#070}.FAIL{color:#c00;font-weight:bold}"
               ".totals{font-size:18px}</style></head><body>\n<h1>durer against POV-Ray 3.7</h1>\n");
    fprintf(h, "<p class=\"totals\">%d scenes: <span class=\"ok\">%d ok</span>, <span class=\"%s\">%d FAIL</span></p>\n",
            m->count, passed, passed < m->count ? "FAIL" : "ok", m->count - passed);
    fprintf(h, "<p>Joined from %s report%s (durer-verify --merge-reports); each row links to its own.</p>\n",
            m->count ? "the shards'" : "no", m->count == 1 ? "" : "s");
    if (passed < m->count) {
        fputs("<h2 class=\"FAIL\">FAIL</h2>\n<ul>\n", h);
        for (k = 0; k < m->count; k++)
            if (strcmp(m->rows[k].status, "FAIL") == 0) {
                fputs("<li>", h);
                put_href(h, m, &m->rows[k]);
                fputs(": ", h);
                vf_put_escaped(h, m->rows[k].why);
                fputs("</li>\n", h);
            }
        fputs("</ul>\n", h);
    }
    fputs("<table>\n", h);
    for (k = 0; k < m->count; k++) {
        const merged_row *r = &m->rows[k];
        fputs("<tr><td>", h);
        put_href(h, m, r);
        fprintf(h, "</td><td class=\"%s\">%s</td><td>", r->status, r->status);
        vf_put_escaped(h, r->why);
        fputs("</td></tr>\n", h);
        fprintf(t, "%ld\t%s\t%s\t%s\t%s%s%s\n", r->order, r->name, r->status, r->why,
                strcmp(m->links[r->shard], ".") ? m->links[r->shard] : "", strcmp(m->links[r->shard], ".") ? "/" : "",
                r->href);
    }
    fputs("</table>\n</body></html>\n", h);
    fclose(h);
    fclose(t);
    snprintf(path, sizeof path, "%s/rows.tsv", out);
    rc = vf_write_file(path, tsv, tsv_size, err, err_size);
    snprintf(path, sizeof path, "%s/index.html", out);
    if (rc == 0) rc = vf_write_file(path, html, html_size, err, err_size);
    free(html);
    free(tsv);
    return rc == 0 ? VF_EXIT_OK : VF_EXIT_OUTPUT;
}

int vf_merge_reports(const char *out, const char *const *dirs, int dir_count, int *passed, int *rows, char *err,
                     size_t err_size)
{
    merge_state m;
    int k, status = VF_EXIT_OK;
    memset(&m, 0, sizeof m);
    *passed = *rows = 0;
    if (vf_make_dirs(out, err, err_size) != 0) return VF_EXIT_OUTPUT;
    m.texts = calloc((size_t)dir_count, sizeof *m.texts);
    m.links = calloc((size_t)dir_count, sizeof *m.links);
    if (!m.texts || !m.links) {
        snprintf(err, err_size, "out of memory");
        status = VF_EXIT_OUTPUT;
    }
    for (k = 0; k < dir_count && status == VF_EXIT_OK; k++) {
        char path[4200];
        snprintf(path, sizeof path, "%s/rows.tsv", dirs[k]);
        m.texts[k] = read_all(path, err, err_size);
        if (!m.texts[k]) status = VF_EXIT_INPUT;
        else if (relative_path(out, dirs[k], m.links[k], sizeof m.links[k], err, err_size) != 0)
            status = VF_EXIT_INPUT;
        else status = take_rows(&m, k, path, err, err_size);
    }
    if (status == VF_EXIT_OK) {
        qsort(m.rows, (size_t)m.count, sizeof *m.rows, cmp_rows);
        for (k = 0; k < m.count; k++) {
            if (k > 0 && m.rows[k].order == m.rows[k - 1].order) {
                snprintf(err, err_size, "%s (row %ld) is in both %s and %s: shards must not overlap", m.rows[k].name,
                         m.rows[k].order, dirs[m.rows[k - 1].shard], dirs[m.rows[k].shard]);
                status = VF_EXIT_INPUT;
                break;
            }
            *passed += strcmp(m.rows[k].status, "ok") == 0;
        }
    }
    if (status == VF_EXIT_OK) status = write_merged(out, &m, *passed, err, err_size);
    *rows = m.count;
    for (k = 0; m.texts && k < dir_count; k++) free(m.texts[k]);
    free(m.texts);
    free(m.links);
    free(m.rows);
    return status;
}
