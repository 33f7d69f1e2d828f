/* lab.c -- the accuracy lab's entry point: run the families, count the
 * assertions, write CSV, and stop a family that does not terminate.
 *
 *   lab [--quick] [--out DIR] [--only F1,F5,...] [--variants box,...]
 *
 * --quick is make check's reduced lab (assertions only); without it the full
 * sweeps run and, with --out, write CSV for the charts.  --variants judges
 * only those variants of the spawn families (F13-F15).  Ends with the line
 * "robust: N passed, N failed" that tools/run-tests adds up. */
#include "lab.h"

#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* The watchdog's clock: the process's CPU time where it has one. */
static timer_t cpu_timer;
static int cpu_limit;

/* SIGALRM after `seconds` (0: never). */
static void arm_watchdog(unsigned seconds)
{
    struct itimerspec when;
    if (!cpu_limit) {
        alarm(seconds);
        return;
    }
    memset(&when, 0, sizeof when);
    when.it_value.tv_sec = (time_t)seconds;
    timer_settime(cpu_timer, 0, &when, NULL);
}

/* The family running, for the watchdog's message (set only by main). */
static const char *volatile running = "";

static void watchdog(int sig)
{
    static const char head[] = "FAIL termination: no answer within the time limit (CPU seconds) in family ";
    static const char tail[] = " (a traversal that never ends?)\nrobust: 0 passed, 1 failed\n";
    (void)sig;
    if (write(1, head, sizeof head - 1) < 0 || write(1, running, strlen(running)) < 0 ||
        write(1, tail, sizeof tail - 1) < 0)
        _exit(2);
    _exit(1);
}

void lab_check(lab *L, int ok, const char *fmt, ...)
{
    va_list ap;
    printf(ok ? "ok   " : "FAIL ");
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf("\n");
    fflush(stdout);
    if (ok) L->passed++;
    else L->failed++;
}

void lab_fatal(const char *fmt, ...)
{
    va_list ap;
    printf("FAIL ");
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf("\nrobust: 0 passed, 1 failed\n");
    exit(1);
}

void lab_note(lab *L, const char *fmt, ...)
{
    va_list ap;
    (void)L;
    printf("     ");
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf("\n");
    fflush(stdout);
}

const char *lab_hex(durer_vec3 v)
{
    static char buf[8][96];
    static int next;
    char *b = buf[next++ % 8];
    snprintf(b, sizeof buf[0], "(%a, %a, %a)", v.x, v.y, v.z);
    return b;
}

const char *lab_hex_ray(const durer_ray *r)
{
    static char buf[4][256];
    static int next;
    char *b = buf[next++ % 4];
    snprintf(b, sizeof buf[0], "origin %s direction %s tmin %a tmax %a", lab_hex(r->origin), lab_hex(r->direction),
             r->tmin, r->tmax);
    return b;
}

typedef struct family {
    const char *name;
    void (*run)(lab *L);
} family;

static const family families[] = {
    {"F1", lab_f1_shared_edge},    {"F2", lab_f2_vertex_fans},     {"F3", lab_f3_closed_mesh},
    {"F4", lab_f4_hard_triangles}, {"F5", lab_f5_spheres},         {"F6", lab_f6_self_intersection},
    {"F7", lab_f7_box_specials},   {"F8", lab_f8_far_from_origin}, {"F9", lab_f9_transforms},
    {"F10", lab_f10_csg},          {"F11", lab_f11_accelerators},  {"F12", lab_f12_polygons},
    {"F13", lab_f13_spawn_triangles}, {"F14", lab_f14_spawn_spheres}, {"F15", lab_f15_spawn_solids},
    {"F16", lab_f16_world_space},  {"F17", lab_f17_filtered_leaves},
    {"speed", lab_speed_accuracy},
};

int lab_selected(const char *only, const char *name)
{
    size_t n = strlen(name);
    const char *p = only;
    if (!only) return 1;
    while ((p = strstr(p, name)) != NULL) {
        if ((p == only || p[-1] == ',') && (p[n] == ',' || p[n] == 0)) return 1;
        p += n;
    }
    return 0;
}

int main(int argc, char **argv)
{
    lab L;
    const char *only = NULL;
    unsigned budget;
    size_t k;
    int i;
    memset(&L, 0, sizeof L);
    L.time_budget = 2e6;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--quick")) L.quick = 1;
        else if (!strcmp(argv[i], "--out") && i + 1 < argc) L.out = argv[++i];
        else if (!strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
        else if (!strcmp(argv[i], "--variants") && i + 1 < argc) L.variants = argv[++i];
        else {
            fprintf(stderr, "usage: %s [--quick] [--out DIR] [--only F1,F5,...] [--variants box,...]\n", argv[0]);
            return 2;
        }
    }
    or_init();
    if (L.out && !L.quick) {
        char path[1024];
        snprintf(path, sizeof path, "%s/cases.txt", L.out);
        L.cases = fopen(path, "w");
        if (!L.cases) {
            fprintf(stderr, "lab: cannot write %s\n", path);
            return 2;
        }
        fprintf(L.cases, "# Misclassified rays, a few per method and sweep point, in hex floats.\n");
    }
    signal(SIGALRM, watchdog);
    /* The limit is of the lab's own CPU time, not the wall clock: on a
     * machine shared with other work (the full F14 got an eighth of a core
     * there), a family that runs gets as far as its time allows, and only
     * one that never ends is stopped.  alarm() where the clock is missing. */
    if (timer_create(CLOCK_PROCESS_CPUTIME_ID, NULL, &cpu_timer) == 0) cpu_limit = 1;
    budget = L.quick ? 90 : 900;
    for (k = 0; k < sizeof families / sizeof families[0]; k++) {
        if (!lab_selected(only, families[k].name)) continue;
        if (L.quick && !strcmp(families[k].name, "speed")) continue;
        running = families[k].name;
        printf("---- %s\n", families[k].name);
        fflush(stdout);
        arm_watchdog(budget);
        families[k].run(&L);
        arm_watchdog(0);
    }
    lab_check(&L, L.nan_hits == 0, "no method returned a NaN or infinite t or normal on a hit (%ld did)", L.nan_hits);
    lab_close_files(&L);
    if (L.cases) fclose(L.cases);
    printf("robust: %ld passed, %ld failed\n", L.passed, L.failed);
    return L.failed ? 1 : 0;
}
