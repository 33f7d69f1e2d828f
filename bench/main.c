/* main.c -- durer-bench: for each mesh, durer's durer_cast (default
 * watertight triangles, auto structure = BVH) against Embree 3's
 * rtcIntersect1 on the same rays in the same run, 1 and 2 threads; build
 * times (durer on 1 and 2 threads, Embree on 1) and memory; durer_render
 * and durer_cast_stream against rtcIntersect8 packets; POV-Ray's
 * trace time; every course scene rendered whole against POV-Ray; and the
 * cost per ray against N for none/grid/bvh/Embree.
 * Every figure is the median of several runs after a warm-up. */
#include "bench.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct config {
    int quick, runs, povray, chart, course, course_only, course_res, threads[2];
    int coherent_res;
    int bvh_quality; /* --bvh-quality: DURER_OPTION_BVH_QUALITY of every durer scene */
    size_t incoherent;
    const char *out_dir, *course_dir, *only;
    const char *objs[16];
    int obj_count;
    FILE *csv;
} config;

/* Mrays/s over runs after one warm-up; durer and Embree alternate so that
 * both see the same machine load. */
static void measure(const config *c, bench_trace_job *j, int threads, bench_stat *durer, bench_stat *embree)
{
    double dv[32], ev[32];
    int k, runs = c->runs;
    bench_parallel(threads, j->rays->n, bench_trace_durer, j, NULL);
    bench_parallel(threads, j->rays->n, bench_trace_embree, j, NULL);
    for (k = 0; k < runs; k++) {
        dv[k] = j->rays->n / bench_parallel(threads, j->rays->n, bench_trace_durer, j, NULL) / 1e6;
        ev[k] = j->rays->n / bench_parallel(threads, j->rays->n, bench_trace_embree, j, NULL) / 1e6;
    }
    *durer = bench_stats(dv, runs);
    *embree = bench_stats(ev, runs);
}

static void csv_row(const config *c, const char *workload, size_t tris, const char *rays, int threads, bench_stat d,
                    bench_stat e, double durer_build, double embree_build, double durer_bpt, double embree_bpt,
                    double agree)
{
    fprintf(c->csv, "%s,%lu,%s,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.2f,%.1f,%.1f,%.4f\n", workload,
            (unsigned long)tris, rays, threads, d.median, d.min, d.max, e.median, e.min, e.max,
            e.median > 0 ? d.median / e.median : 0, durer_build, embree_build,
            durer_build > 0 ? embree_build / durer_build : 0, durer_bpt, embree_bpt, agree);
    fflush(c->csv);
}

/* Median build times: durer on one thread (db) and two (db2), Embree on one. */
static void median_build(const config *c, const bench_mesh *m, durer_side *d, embree_peer **e, double *db, double *db2,
                         double *eb, size_t *ebytes)
{
    double dv[8], dv2[8], ev[8];
    int k, n = c->quick ? 1 : 3;
    for (k = 0; k < n; k++) {
        if (k) {
            durer_side_free(d);
            embree_free(*e);
        }
        if (durer_side_build(d, m, DURER_ACCEL_AUTO, 2, c->bvh_quality) != 0) {
            fprintf(stderr, "durer-bench: %s: %s\n", m->name, durer_scene_error(d->scene));
            exit(1);
        }
        dv2[k] = d->build_s;
        durer_side_free(d);
        if (durer_side_build(d, m, DURER_ACCEL_AUTO, 1, c->bvh_quality) != 0) {
            fprintf(stderr, "durer-bench: %s: %s\n", m->name, durer_scene_error(d->scene));
            exit(1);
        }
        *e = embree_build(m, 0, &ev[k], ebytes);
        if (!*e) {
            fprintf(stderr, "durer-bench: Embree device failed\n");
            exit(1);
        }
        dv[k] = d->build_s;
    }
    *db = bench_stats(dv, n).median;
    *db2 = bench_stats(dv2, n).median;
    *eb = bench_stats(ev, n).median;
}

static void workload(const config *c, bench_mesh *m)
{
    durer_side d;
    embree_peer *e = NULL;
    durer_camera cam = bench_camera(m);
    double db, db2, eb, dbpt, ebpt;
    size_t ebytes = 0;
    int kind, t;
    if (c->only && !strstr(m->name, c->only)) return;
    median_build(c, m, &d, &e, &db, &db2, &eb, &ebytes);
    dbpt = (double)d.bytes / m->nt;
    ebpt = (double)ebytes / m->nt;
    printf("build %s tris=%lu durer=%.1fms (%.2f Mtris/s, %.1f B/tri) embree=%.1fms (%.2f Mtris/s, %.1f B/tri) "
           "ratio=%.2f\n",
           m->name, (unsigned long)m->nt, 1e3 * db, m->nt / db / 1e6, dbpt, 1e3 * eb, m->nt / eb / 1e6, ebpt, eb / db);
    printf("build2 %s tris=%lu durer_1_thread=%.1fms durer_2_threads=%.1fms speedup=%.2f\n", m->name,
           (unsigned long)m->nt, 1e3 * db, 1e3 * db2, db / db2);
    for (kind = 0; kind < 2; kind++) {
        bench_rays rays;
        bench_trace_job j;
        size_t same, stride;
        double agree;
        if (kind == 0 ? bench_coherent_rays(m, c->coherent_res, &rays)
                      : bench_incoherent_rays(m, c->incoherent, 7, &rays)) {
            fprintf(stderr, "durer-bench: out of memory for rays\n");
            exit(1);
        }
        embree_set_rays(e, &rays);
        stride = rays.n / 8192 ? rays.n / 8192 : 1;
        same = embree_agree(e, d.scene, &rays, stride);
        agree = (double)same / ((rays.n + stride - 1) / stride);
        j.d = &d;
        j.e = e;
        j.rays = &rays;
        for (t = 0; t < 2; t++) {
            bench_stat ds, es;
            if (!c->threads[t]) continue;
            measure(c, &j, c->threads[t], &ds, &es);
            printf("bench %s tris=%lu rays=%s threads=%d durer=%.3f embree=%.3f ratio=%.3f "
                   "(Mrays/s; durer %.3f-%.3f, embree %.3f-%.3f; agree %.2f%%)\n",
                   m->name, (unsigned long)m->nt, kind ? "incoherent" : "coherent", c->threads[t], ds.median, es.median,
                   ds.median / es.median, ds.min, ds.max, es.min, es.max, 100 * agree);
            csv_row(c, m->name, m->nt, kind ? "incoherent" : "coherent", c->threads[t], ds, es, db, eb, dbpt, ebpt,
                    agree);
        }
        bench_rays_free(&rays);
    }
    for (t = 0; t < 2; t++) {
        /* primary rays two ways against the same packets: durer_render, and
         * durer_cast_stream of rays made in row order */
        static const struct {
            const char *row, *what;
            double (*run)(durer_side *, const durer_camera *, int, int);
        } ways[] = {{"render8", "durer_render vs rtcIntersect8", durer_side_render},
                    {"stream8", "durer_cast_stream of row-order primary rays vs rtcIntersect8, ray making included",
                     durer_side_stream}};
        double n = (double)c->coherent_res * c->coherent_res;
        size_t w;
        if (!c->threads[t]) continue;
        for (w = 0; w < sizeof ways / sizeof ways[0]; w++) {
            double dv[32], ev[32];
            bench_stat ds, es;
            int k;
            ways[w].run(&d, &cam, c->coherent_res, c->threads[t]);
            embree_render8(e, &cam, c->coherent_res, c->threads[t]);
            for (k = 0; k < c->runs; k++) {
                dv[k] = n / ways[w].run(&d, &cam, c->coherent_res, c->threads[t]) / 1e6;
                ev[k] = n / embree_render8(e, &cam, c->coherent_res, c->threads[t]) / 1e6;
            }
            ds = bench_stats(dv, c->runs);
            es = bench_stats(ev, c->runs);
            printf("bench %s tris=%lu rays=%s threads=%d durer=%.3f embree=%.3f ratio=%.3f (%s, Mrays/s)\n", m->name,
                   (unsigned long)m->nt, ways[w].row, c->threads[t], ds.median, es.median, ds.median / es.median,
                   ways[w].what);
            csv_row(c, m->name, m->nt, ways[w].row, c->threads[t], ds, es, db, eb, dbpt, ebpt, 1);
        }
    }
    if (c->povray) {
        double pt = povray_trace_time(m, &cam, c->coherent_res, c->out_dir);
        if (pt > 0) {
            double n = (double)c->coherent_res * c->coherent_res, dt = durer_side_render(&d, &cam, c->coherent_res, 1);
            bench_stat ps, ds;
            ps.median = ps.min = ps.max = n / pt / 1e6;
            ds.median = ds.min = ds.max = n / dt / 1e6;
            printf("povray %s tris=%lu trace=%.3fs (%.3f Mrays/s) durer_render=%.3fs ratio=%.1f\n", m->name,
                   (unsigned long)m->nt, pt, ps.median, dt, pt / dt);
            csv_row(c, m->name, m->nt, "povray", 1, ds, ps, db, 0, dbpt, 0, 1);
        } else {
            printf("povray %s: not measured (povray missing or failed)\n", m->name);
        }
    }
    embree_free(e);
    durer_side_free(&d);
}

/* ns/ray against N for each structure, incoherent rays, one thread. */
static void scaling_chart(const config *c)
{
    static const size_t sizes[] = {10, 100, 1000, 10000, 100000, 1000000};
    /* Every structure (durer_accel from NONE on), then Embree. */
    enum { STRUCTURES = DURER_ACCEL_COUNT - DURER_ACCEL_NONE, COLUMNS = STRUCTURES + 1 };
    char path[1024];
    FILE *dat;
    size_t si, count = c->quick ? 5 : 6;
    int k;
    snprintf(path, sizeof path, "%s/scaling.dat", c->out_dir);
    dat = fopen(path, "w");
    if (!dat) return;
    fprintf(dat, "triangles");
    for (k = 0; k < STRUCTURES; k++) fprintf(dat, " %s", durer_accel_name((durer_accel)(DURER_ACCEL_NONE + k)));
    fprintf(dat, " embree\n"); /* ns per incoherent ray, one thread; gnuplot reads the names as column heads */
    for (si = 0; si < count; si++) {
        bench_mesh m;
        bench_rays rays;
        double ns[COLUMNS];
        if (bench_height_field(&m, sizes[si], 11) != 0) return;
        bench_incoherent_rays(&m, c->quick ? 1 << 13 : 1 << 16, 5, &rays);
        fprintf(dat, "%lu", (unsigned long)m.nt);
        for (k = 0; k < COLUMNS; k++) {
            const int kind = DURER_ACCEL_NONE + k;
            bench_trace_job j;
            durer_side d;
            embree_peer *e = NULL;
            double v[8], build, best;
            size_t ebytes, n = rays.n;
            int r, runs = 3;
            memset(&d, 0, sizeof d);
            if (k < STRUCTURES) {
                durer_side_build(&d, &m, kind, 1, c->bvh_quality);
                if (kind == DURER_ACCEL_NONE) { /* O(N) per ray: fewer rays */
                    size_t limit = (size_t)(4e7 / (double)m.nt);
                    if (limit < 64) limit = 64;
                    if (n > limit) n = limit;
                    runs = m.nt > 10000 ? 1 : 3;
                }
            } else {
                e = embree_build(&m, 0, &build, &ebytes);
                embree_set_rays(e, &rays);
            }
            j.d = &d;
            j.e = e;
            j.rays = &rays;
            bench_parallel(1, n, k < STRUCTURES ? bench_trace_durer : bench_trace_embree, &j, NULL);
            for (r = 0; r < runs; r++)
                v[r] = bench_parallel(1, n, k < STRUCTURES ? bench_trace_durer : bench_trace_embree, &j, NULL) / n;
            best = bench_stats(v, runs).median;
            ns[k] = 1e9 * best;
            fprintf(dat, " %.2f", ns[k]);
            fprintf(c->csv, "scaling_%s,%lu,incoherent,1,%.4f,0,0,0,0,0,0,0,0,0,0,0,1\n",
                    k < STRUCTURES ? durer_accel_name((durer_accel)kind) : "embree", (unsigned long)m.nt, 1e3 / ns[k]);
            if (e) embree_free(e);
            else durer_side_free(&d);
        }
        fprintf(dat, "\n");
        printf("scaling tris=%lu ns/ray", (unsigned long)m.nt);
        for (k = 0; k < COLUMNS; k++)
            printf(" %s=%.1f", k < STRUCTURES ? durer_accel_name((durer_accel)(DURER_ACCEL_NONE + k)) : "embree",
                   ns[k]);
        printf("\n");
        fflush(stdout);
        bench_rays_free(&rays);
        bench_mesh_free(&m);
    }
    fclose(dat);
}

static int usage(void)
{
    fprintf(
        stderr,
        "usage: durer-bench [--quick] [--runs N] [--threads 1|2|1,2] [--obj FILE]... [--out DIR]\n"
        "                   [--course DIR] [--no-povray] [--no-chart] [--no-course] [--course-res N] [--no-builtin]\n"
        "                   [--only NAME] (only the workloads whose name holds NAME) [--course-only]\n"
        "                   [--bvh-quality default|high] (DURER_OPTION_BVH_QUALITY)\n");
    return 2;
}

int main(int argc, char **argv)
{
    config c;
    char path[1024];
    int i, builtin = 1;
    memset(&c, 0, sizeof c);
    c.runs = 5;
    c.povray = 1;
    c.chart = 1;
    c.course = 1;
    c.course_res = 256;
    c.threads[0] = 1;
    c.threads[1] = 2;
    c.out_dir = "build/bench";
    c.course_dir = "scenes/mit6837";
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--quick")) c.quick = 1;
        else if (!strcmp(argv[i], "--no-povray")) c.povray = 0;
        else if (!strcmp(argv[i], "--no-chart")) c.chart = 0;
        else if (!strcmp(argv[i], "--no-course")) c.course = 0;
        else if (!strcmp(argv[i], "--course-res") && i + 1 < argc) c.course_res = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--no-builtin")) builtin = 0;
        else if (!strcmp(argv[i], "--course-only")) { /* the course scenes against POV-Ray, nothing else */
            c.course_only = 1;
            builtin = c.chart = 0;
        }
        else if (!strcmp(argv[i], "--runs") && i + 1 < argc) c.runs = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--out") && i + 1 < argc) c.out_dir = argv[++i];
        else if (!strcmp(argv[i], "--bvh-quality") && i + 1 < argc) {
            const char *v = argv[++i];
            for (c.bvh_quality = 0; durer_option_value_name(DURER_OPTION_BVH_QUALITY, c.bvh_quality); c.bvh_quality++)
                if (!strcmp(v, durer_option_value_name(DURER_OPTION_BVH_QUALITY, c.bvh_quality))) break;
            if (!durer_option_value_name(DURER_OPTION_BVH_QUALITY, c.bvh_quality)) return usage();
        }
        else if (!strcmp(argv[i], "--only") && i + 1 < argc) c.only = argv[++i];
        else if (!strcmp(argv[i], "--course") && i + 1 < argc) c.course_dir = argv[++i];
        else if (!strcmp(argv[i], "--obj") && i + 1 < argc && c.obj_count < 16) c.objs[c.obj_count++] = argv[++i];
        else if (!strcmp(argv[i], "--threads") && i + 1 < argc) {
            const char *v = argv[++i];
            c.threads[0] = strchr(v, '1') ? 1 : 0;
            c.threads[1] = strchr(v, '2') ? 2 : 0;
        } else return usage();
    }
    if (c.runs < 1 || c.runs > 32 || c.course_res < 1 || c.course_res > 4096) return usage();
    if (c.quick && c.runs == 5) c.runs = 3;
    c.coherent_res = c.quick ? 256 : 1024;
    c.incoherent = c.quick ? (size_t)1 << 16 : (size_t)1 << 20;
    if (mkdir(c.out_dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "durer-bench: cannot create %s\n", c.out_dir);
        return 1;
    }
    snprintf(path, sizeof path, "%s/results.csv", c.out_dir);
    c.csv = fopen(path, "w");
    if (!c.csv) return 1;
    fprintf(c.csv, "workload,triangles,rays,threads,durer_mrays,durer_min,durer_max,embree_mrays,embree_min,"
                   "embree_max,ratio,durer_build_s,embree_build_s,build_ratio,durer_bytes_per_tri,"
                   "embree_bytes_per_tri,agree\n");
    setvbuf(stdout, NULL, _IOLBF, 0);
    /* first, while this process is small: its child's peak RSS starts from ours */
    if (c.course && !c.course_only) bench_instances(c.course_dir, c.out_dir);
    if (c.course && !c.course_only) bench_world(c.course_dir, c.quick);
    if (builtin) {
        static const size_t sizes[] = {1000, 10000, 100000, 1000000};
        static const char *const bunnies[] = {"bunny_1k.obj", "bunny_5k.obj", "bunny_40k.obj"};
        int n = c.quick ? 3 : 4, k;
        for (k = 0; k < n; k++) {
            bench_mesh m;
            if (bench_height_field(&m, sizes[k], 1) == 0) workload(&c, &m);
            bench_mesh_free(&m);
        }
        for (k = c.quick ? 2 : 0; k < 3; k++) {
            bench_mesh m;
            char name[64];
            snprintf(path, sizeof path, "%s/%s", c.course_dir, bunnies[k]);
            snprintf(name, sizeof name, "course_%.*s", (int)(strlen(bunnies[k]) - 4), bunnies[k]);
            if (access(path, R_OK) == 0 && bench_load_obj(&m, path, name) == 0) workload(&c, &m);
            else printf("skip %s (not found)\n", path);
            bench_mesh_free(&m);
        }
        {
            bench_mesh m;
            if (bench_uneven_mesh(&m, 1) == 0) workload(&c, &m);
            bench_mesh_free(&m);
        }
        if (!c.quick) {
            bench_mesh m;
            const char *glmark = "/usr/share/glmark2/models/bunny.obj";
            if (access(glmark, R_OK) == 0 && bench_load_obj(&m, glmark, "glmark2_bunny") == 0) workload(&c, &m);
            else printf("skip %s (install glmark2-data)\n", glmark);
            bench_mesh_free(&m);
        }
    }
    for (i = 0; i < c.obj_count; i++) {
        bench_mesh m;
        const char *base = strrchr(c.objs[i], '/');
        if (bench_load_obj(&m, c.objs[i], base ? base + 1 : c.objs[i]) == 0) workload(&c, &m);
        else return 1;
        bench_mesh_free(&m);
    }
    if (c.povray && c.course) bench_course(c.course_dir, c.out_dir, c.course_res, c.quick ? 1 : 3, c.csv);
    if (c.chart) scaling_chart(&c);
    fclose(c.csv);
    return 0;
}
