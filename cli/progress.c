/* progress.c -- the render progress bar. */
#include "progress.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

#define BAR_MAX 40
#define BAR_MIN 10
#define NO_TIME 360000.0 /* 100 hours: a time left past it means nothing */
#define REDRAW_GAP 0.25  /* seconds between redraws at the same percentage */
#define FUZZ 1e-9        /* so that 0.29 * 100 counts as 29, not 28 */

double progress_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The terminal's width, 80 if it does not say. */
static int terminal_columns(void)
{
#ifdef TIOCGWINSZ
    struct winsize ws;
    if (ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
#endif
    return 80;
}

void progress_start(progress_bar *bar, int quiet)
{
    const char *delay = getenv("DURER_PROGRESS_DELAY");
    bar->enabled = !quiet && isatty(STDERR_FILENO);
    bar->columns = bar->enabled ? terminal_columns() : 80;
    bar->start = progress_now();
    bar->delay = 1.0;
    if (delay && *delay) {
        char *end;
        double d = strtod(delay, &end);
        if (*end == '\0' && d >= 0) bar->delay = d;
    }
    bar->pixels = 0;
    bar->shown = 0;
    bar->last_percent = -1;
    bar->last_draw = 0;
}

void progress_set_total(progress_bar *bar, double pixels) { bar->pixels = pixels > 0 ? pixels : 0; }

static double clamp_fraction(double fraction)
{
    if (!(fraction > 0)) return 0; /* also NaN */
    return fraction < 1 ? fraction : 1;
}

static int percent_of(double fraction) { return (int)floor(clamp_fraction(fraction) * 100 + FUZZ); }

/* m:ss, or h:mm:ss from an hour. */
static void format_clock(char *out, size_t size, double seconds)
{
    long s = (long)seconds;
    if (s >= 3600) snprintf(out, size, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
    else snprintf(out, size, "%ld:%02ld", s / 60, s % 60);
}

/* Pixels per second with a unit that keeps it under 1000 as printed. */
static void format_rate(char *out, size_t size, double rate)
{
    if (rate < 999.5) snprintf(out, size, "%.0f pixel/s", rate);
    else if (rate < 999.95e3) snprintf(out, size, "%.1f kpixel/s", rate / 1e3);
    else if (rate < 999.95e6) snprintf(out, size, "%.1f Mpixel/s", rate / 1e6);
    else snprintf(out, size, "%.1f Gpixel/s", rate / 1e9);
}

size_t progress_format(char *buf, size_t size, double fraction, double elapsed, double pixels, int width)
{
    char elapsed_text[32], left_text[32], rate_text[32] = "", text[128], line[192];
    int avail = width > 1 ? width - 1 : 0, cells, n = 0, k;
    size_t length;
    double f = clamp_fraction(fraction);
    if (!(elapsed > 0)) elapsed = 0; /* also NaN */
    format_clock(elapsed_text, sizeof elapsed_text, elapsed < NO_TIME ? floor(elapsed) : NO_TIME);
    if (f > 0 && elapsed * (1 - f) / f < NO_TIME)
        format_clock(left_text, sizeof left_text, ceil(elapsed * (1 - f) / f - FUZZ));
    else snprintf(left_text, sizeof left_text, "--:--");
    if (pixels > 0 && elapsed > 0 && isfinite(f * pixels / elapsed))
        format_rate(rate_text, sizeof rate_text, f * pixels / elapsed);
    snprintf(text, sizeof text, "%3d%%  %s elapsed, %s left%s%s", percent_of(f), elapsed_text, left_text,
             rate_text[0] ? ", " : "", rate_text);

    cells = avail - 3 - (int)strlen(text); /* "[", "] " */
    if (cells > BAR_MAX) cells = BAR_MAX;
    if (cells >= BAR_MIN) {
        int filled = (int)floor(f * cells + FUZZ);
        line[n++] = '[';
        for (k = 0; k < cells; k++) line[n++] = k < filled ? '#' : '.';
        line[n++] = ']';
        line[n++] = ' ';
    }
    memcpy(line + n, text, strlen(text) + 1);
    length = strlen(line);
    if (length > (size_t)avail) length = (size_t)avail; /* never wrap */
    if (size == 0) return 0;
    if (length > size - 1) length = size - 1;
    memcpy(buf, line, length);
    buf[length] = '\0';
    return length;
}

void progress_update(void *user, double fraction)
{
    progress_bar *bar = user;
    char line[192];
    double now, elapsed;
    int percent;
    if (!bar->enabled) return;
    now = progress_now();
    elapsed = now - bar->start;
    if (elapsed < bar->delay) return;
    percent = percent_of(fraction);
    if (bar->shown && percent == bar->last_percent && now - bar->last_draw < REDRAW_GAP) return;
    progress_format(line, sizeof line, fraction, elapsed, bar->pixels, bar->columns);
    fprintf(stderr, "\r%s\033[K", line); /* erase what a longer line left */
    fflush(stderr);
    bar->shown = 1;
    bar->last_percent = percent;
    bar->last_draw = now;
}

void progress_finish(progress_bar *bar)
{
    if (!bar->shown) return;
    fputs("\r\033[K", stderr); /* carriage return, erase the line */
    fflush(stderr);
    bar->shown = 0;
}
