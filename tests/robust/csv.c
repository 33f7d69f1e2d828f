/* csv.c -- the lab's CSV files: one per family sweep, kept in memory and
 * written at the end with each (variant, method) block together, so that a
 * chart draws one unbroken line per method. */
#include "lab.h"

#include <stdlib.h>
#include <string.h>

static const char header[] =
    "variant,method,precision,default,param,x,rays,wrong,wrong_rate,false_hits,false_misses,wrong_surface,boundary,nan,"
    "cracks,crack_rate,errors,ulp_p50,ulp_p99,ulp_max,rel_max,angle_p50,angle_max,ns_per_ray,ns_per_ray_slowest_round\n";

static char *copy(const char *s)
{
    char *c = (char *)malloc(strlen(s) + 1);
    if (!c) lab_fatal("out of memory");
    strcpy(c, s);
    return c;
}

static lab_csv *csv_file(lab *L, const char *name)
{
    int k;
    lab_csv *f;
    for (k = 0; k < L->nfiles; k++)
        if (!strcmp(L->files[k].name, name)) return &L->files[k];
    if (L->nfiles == LAB_MAX_FILES) lab_fatal("more than %d CSV files", LAB_MAX_FILES);
    f = &L->files[L->nfiles++];
    memset(f, 0, sizeof *f);
    snprintf(f->name, sizeof f->name, "%s", name);
    return f;
}

static void csv_add(lab_csv *f, const char *key, const char *row)
{
    size_t cap = f->cap;
    f->rows = (char **)lab_grow(f->rows, &cap, f->n, sizeof *f->rows);
    f->keys = (char **)lab_grow(f->keys, &f->cap, f->n, sizeof *f->keys);
    f->rows[f->n] = copy(row);
    f->keys[f->n] = copy(key);
    f->n++;
}

void lab_row(lab *L, const char *file, const char *variant, const lab_method *m, const char *param, double x,
             lab_tally *t)
{
    char row[1024], key[160];
    double n = t->rays ? (double)t->rays : 1, judged = (double)(t->rays - t->boundary - t->errors);
    const char *name = m ? m->name : "default", *prec = m ? m->precision : "double";
    if (!L->out || L->quick) return;
    if (judged < 1) judged = 1;
    snprintf(row, sizeof row,
             "%s,%s,%s,%d,%s,%.17g,%ld,%ld,%.9g,%ld,%ld,%ld,%ld,%ld,%ld,%.9g,%ld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%.6g\n",
             variant, name, prec, m ? m->is_default : 1, param, x, t->rays, t->wrong, (double)t->wrong / judged,
             t->false_hits, t->false_misses, t->wrong_prim, t->boundary, t->nan, t->cracks, (double)t->cracks / n,
             t->errors, lab_stat_pct(&t->ulps, 50), lab_stat_pct(&t->ulps, 99), lab_stat_max(&t->ulps),
             lab_stat_max(&t->rel), lab_stat_pct(&t->angle, 50), lab_stat_max(&t->angle),
             t->ns_rays ? t->ns_sum / (double)t->ns_rays : 0.0, t->ns_rays ? t->ns_slow_sum / (double)t->ns_rays : 0.0);
    snprintf(key, sizeof key, "%s|%s|%s", variant, name, prec);
    csv_add(csv_file(L, file), key, row);
}

void lab_csv_row(lab *L, const char *file, const char *head, const char *key, const char *row)
{
    lab_csv *f;
    if (!L->out || L->quick) return;
    f = csv_file(L, file);
    f->header = head;
    csv_add(f, key, row);
}

/* Each key's rows together, keys in the order they first appeared. */
static void csv_write(const lab *L, lab_csv *f)
{
    char path[1024];
    FILE *out;
    size_t i, j;
    snprintf(path, sizeof path, "%s/%s.csv", L->out, f->name);
    out = fopen(path, "w");
    if (!out) {
        fprintf(stdout, "FAIL lab: cannot write %s\n", path);
        return;
    }
    fputs(f->header ? f->header : header, out);
    for (i = 0; i < f->n; i++) {
        int first = 1;
        for (j = 0; j < i && first; j++) first = strcmp(f->keys[j], f->keys[i]) != 0;
        if (!first) continue;
        for (j = i; j < f->n; j++)
            if (!strcmp(f->keys[j], f->keys[i])) fputs(f->rows[j], out);
    }
    fclose(out);
}

void lab_close_files(lab *L)
{
    int k;
    size_t i;
    for (k = 0; k < L->nfiles; k++) {
        lab_csv *f = &L->files[k];
        if (L->out) csv_write(L, f);
        for (i = 0; i < f->n; i++) {
            free(f->rows[i]);
            free(f->keys[i]);
        }
        free(f->rows);
        free(f->keys);
    }
    L->nfiles = 0;
}
