/* image.c -- the hit buffers both renderers fill. */
#include "verify.h"

#include <stdlib.h>
#include <string.h>

int vf_image_alloc(vf_image *im, int width, int height)
{
    size_t n = (size_t)width * (size_t)height;
    memset(im, 0, sizeof *im);
    im->width = width;
    im->height = height;
    im->ids = calloc(n, sizeof *im->ids);
    im->position = calloc(3 * n, sizeof *im->position);
    im->normal = calloc(3 * n, sizeof *im->normal);
    im->front = calloc(n, sizeof *im->front);
    im->depth = calloc(n, sizeof *im->depth);
    im->color = calloc(3 * n, sizeof *im->color);
    if (!im->ids || !im->position || !im->normal || !im->front || !im->depth || !im->color) {
        vf_image_free(im);
        return -1;
    }
    return 0;
}

void vf_image_free(vf_image *im)
{
    free(im->ids);
    free(im->position);
    free(im->normal);
    free(im->front);
    free(im->depth);
    free(im->color);
    memset(im, 0, sizeof *im);
}

int vf_ids_equal(vf_ids a, vf_ids b) { return a.object == b.object && a.instance == b.instance && a.leaf == b.leaf; }
