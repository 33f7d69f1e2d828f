/*
 * shade.h -- Phong shading of a hit.
 */
#ifndef DURER_SHADE_H
#define DURER_SHADE_H

#include "durer.h"

/* Phong colour of a hit seen along ray (shade.c). */
durer_color dr_shade(const durer_scene *s, const durer_ray *ray, const durer_hit *hit, int shadows);
/* The same from the unit vector toward the viewer, v = dr_shade_view(ray),
 * which a bundle's rays of one direction share. */
durer_vec3 dr_shade_view(const durer_ray *ray);
durer_color dr_shade_seen(const durer_scene *s, durer_vec3 v, const durer_hit *hit, int shadows);
#endif
