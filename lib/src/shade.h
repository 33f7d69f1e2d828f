/*
 * shade.h -- Phong shading of a hit.
 */
#ifndef DURER_SHADE_H
#define DURER_SHADE_H

#include "durer.h"

/* Phong colour of a hit seen along ray (shade.c). */
durer_color dr_shade(const durer_scene *s, const durer_ray *ray, const durer_hit *hit, int shadows);
#endif
