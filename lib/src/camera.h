/*
 * camera.h -- a camera's rays through image points.
 */
#ifndef DURER_CAMERA_H
#define DURER_CAMERA_H

#include "durer.h"
#include "vec.h"

/* A camera's basis and extents, computed once per image. */
typedef struct dr_camera_frame {
    int kind;
    durer_vec3 eye, w, right, up;
    double half_w, half_h; /* half extents: tan(fov/2) scaled, or window halves */
    double inv_w, inv_h;   /* 1 / image size in pixels */
} dr_camera_frame;
durer_status dr_camera_frame_init(dr_camera_frame *f, const durer_camera *c, int width, int height);
void dr_camera_frame_ray(const dr_camera_frame *f, double px, double py, durer_ray *ray);
/* The centre rays of pixels x0 .. x0 + n - 1 of row y, as dr_camera_frame_ray's. */
void dr_camera_frame_row(const dr_camera_frame *f, int x0, int n, int y, durer_ray *rays);
#endif
