/* bounds.c -- axis-aligned bounding boxes (durer_box) used for culling. */
#include "bounds.h"
#include "vec.h"

durer_box dr_box_empty(void)
{
    durer_box b;
    b.min = dr_v3(INFINITY, INFINITY, INFINITY);
    b.max = dr_v3(-INFINITY, -INFINITY, -INFINITY);
    return b;
}

durer_box dr_box_infinite(void)
{
    durer_box b;
    b.min = dr_v3(-INFINITY, -INFINITY, -INFINITY);
    b.max = dr_v3(INFINITY, INFINITY, INFINITY);
    return b;
}

void dr_box_grow(durer_box *b, durer_vec3 p)
{
    b->min = dr_vmin(b->min, p);
    b->max = dr_vmax(b->max, p);
}

void dr_box_union(durer_box *b, const durer_box *o)
{
    b->min = dr_vmin(b->min, o->min);
    b->max = dr_vmax(b->max, o->max);
}

int dr_box_is_finite(const durer_box *b) { return dr_finite3(b->min) && dr_finite3(b->max); }

double dr_box_magnitude(const durer_box *b)
{
    const double c[6] = {b->min.x, b->min.y, b->min.z, b->max.x, b->max.y, b->max.z};
    double m = 0;
    int k;
    for (k = 0; k < 6; k++) {
        double v = fabs(c[k]);
        v = v < INFINITY ? v : 0;
        m = v > m ? v : m;
    }
    return m;
}
