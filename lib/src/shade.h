/*
 * shade.h -- Phong shading of a hit.
 */
#ifndef DURER_SHADE_H
#define DURER_SHADE_H

#include "durer.h"

/* Phong colour of a hit seen along ray (shade.c). */
durer_color dr_shade(const durer_scene *s, const durer_ray *ray, const durer_hit *hit, int shadows);
/* The colours of a bundle's n pixels, each dr_shade's to the bit (the
 * background where results[i] is not DURER_HIT). */
void dr_shade_bundle(const durer_scene *s, const durer_ray *rays, const durer_hit *hits, const int *results, int n,
                     int shadows, durer_color *out);
#endif
