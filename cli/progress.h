/* progress.h -- a render progress bar on stderr.
 *
 * Shown only when stderr is a terminal, not --quiet, and the render has
 * run longer than a delay: 1 second, or DURER_PROGRESS_DELAY seconds.  It
 * advances by the share of pixels done (what durer_render reports), and
 * shows the time elapsed, the time left and, when the total is known, the
 * rate:
 *
 *   [#########...........]  47%  0:03 elapsed, 0:04 left, 1.2 Mpixel/s
 *
 * All the state is in the progress_bar; the line itself is made by
 * progress_format, a pure function. */
#ifndef DURER_CLI_PROGRESS_H
#define DURER_CLI_PROGRESS_H

#include <stddef.h>

typedef struct progress_bar {
    int enabled;      /* a terminal, and not quiet */
    int columns;      /* the terminal's width (80 if unknown) */
    double start;     /* monotonic seconds */
    double delay;     /* seconds before the bar appears */
    double pixels;    /* pixels in the render; 0 = unknown, no rate shown */
    int shown;        /* drawn, and not cleared since */
    int last_percent; /* at the last draw */
    double last_draw; /* monotonic seconds of the last draw */
} progress_bar;

void progress_start(progress_bar *bar, int quiet);
/* The number of pixels rendered (width * height), for the rate; call it
 * after progress_start. */
void progress_set_total(progress_bar *bar, double pixels);
/* A durer_render_options.progress callback; user is the progress_bar.
 * fraction is the share of pixels done.  Redraws when the percentage
 * changes, else at most 4 times a second, so the clocks tick. */
void progress_update(void *user, double fraction);
/* Clear the bar's line if it was drawn. */
void progress_finish(progress_bar *bar);
/* Monotonic seconds. */
double progress_now(void);

/* The bar's line for fraction done (clamped to [0,1]; NaN counts as 0)
 * after elapsed seconds, of a render of `pixels` pixels (0 or less:
 * unknown, no rate), in a terminal `width` columns wide: at most width - 1
 * characters (the last column would wrap on some terminals), the bar
 * taking what the text leaves, up to 40 cells, and left out below 10.
 * Times are m:ss, h:mm:ss from an hour; elapsed rounds down, the time left
 * up (it says 0:00 only when done), and is "--:--" while nothing is done
 * or past 100 hours.  The rate is in pixel/s, kpixel/s, Mpixel/s or
 * Gpixel/s.  Writes at most size bytes with the NUL; returns the length
 * written. */
size_t progress_format(char *buf, size_t size, double fraction, double elapsed, double pixels, int width);

#endif
