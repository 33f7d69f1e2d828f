/* render_options.c -- the defaults of durer_render_options, in every build
 * (render too may be left out, lib/features.mk), so that a program's
 * set-up code runs unchanged. */
#include "durer.h"

#include <math.h>
#include <string.h>

void durer_render_options_default(durer_render_options *o)
{
    if (!o) return;
    memset(o, 0, sizeof *o);
    o->samples = 1;
    o->tmin = NAN;
    o->tmax = INFINITY;
}
