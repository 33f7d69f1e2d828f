/* workloads.c -- the meshes (noisy height fields, OBJ files) and the two
 * ray sets every peer traces: coherent primary rays and incoherent rays. */
#include "bench.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint64_t next_u64(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * 2685821657736338717ull;
}
static double next_unit(uint64_t *s) { return (double)(next_u64(s) >> 11) * 0x1p-53; }

/* Quad a b (next row: c d) as two triangles a b d, a d c at idx[k..];
 * returns k past them. */
static size_t put_quad(uint32_t *idx, size_t k, uint32_t a, uint32_t b, uint32_t c, uint32_t d)
{
    const uint32_t t[6] = {a, b, d, a, d, c};
    memcpy(idx + k, t, sizeof t);
    return k + 6;
}

/* n x n quads over the unit square, z = smooth waves plus noise. */
int bench_height_field(bench_mesh *m, size_t triangles, uint64_t seed)
{
    size_t n = (size_t)floor(sqrt((double)triangles / 2) + 0.5), i, j, k = 0;
    uint64_t s = seed * 0x9E3779B97F4A7C15ull + 1;
    if (n < 1) n = 1;
    memset(m, 0, sizeof *m);
    m->nv = (n + 1) * (n + 1);
    m->nt = 2 * n * n;
    m->v = (durer_vec3 *)malloc(m->nv * sizeof *m->v);
    m->idx = (uint32_t *)malloc(3 * m->nt * sizeof *m->idx);
    if (!m->v || !m->idx) return -1;
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) {
            double x = (double)i / n, y = (double)j / n;
            durer_vec3 *p = &m->v[j * (n + 1) + i];
            p->x = x;
            p->y = y;
            p->z = 0.06 * sin(9 * x) * cos(7 * y) + 0.03 * sin(31 * x + 17 * y) + 0.01 * (next_unit(&s) - 0.5);
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            uint32_t a = (uint32_t)(j * (n + 1) + i);
            k = put_quad(m->idx, k, a, a + 1, a + (uint32_t)(n + 1), a + (uint32_t)(n + 2));
        }
    m->up = 2;
    if (m->nt >= 1000000) snprintf(m->name, sizeof m->name, "heightfield_%.0fM", m->nt / 1e6);
    else if (m->nt >= 1000) snprintf(m->name, sizeof m->name, "heightfield_%.0fk", m->nt / 1e3);
    else snprintf(m->name, sizeof m->name, "heightfield_%lu", (unsigned long)m->nt);
    return 0;
}

/* The uneven mesh (issue 15): a thin bumpy tube (384 x 500 quads, radius
 * about 0.1, length 10) lying 1 above a large sparse ground (32 x 32 quads
 * over 60 x 60): 386 048 triangles, most of them long and thin, in a small
 * part of the bounds, beside large ones spanning it all. */
int bench_uneven_mesh(bench_mesh *m, uint64_t seed)
{
    enum { AROUND = 384, ALONG = 500, GROUND = 32 };
    const size_t tube_v = (size_t)AROUND * (ALONG + 1);
    uint64_t s = seed * 0x9E3779B97F4A7C15ull + 5;
    size_t i, j, k = 0;
    memset(m, 0, sizeof *m);
    m->nv = tube_v + (GROUND + 1) * (GROUND + 1);
    m->nt = 2 * ((size_t)AROUND * ALONG + GROUND * GROUND);
    m->v = (durer_vec3 *)malloc(m->nv * sizeof *m->v);
    m->idx = (uint32_t *)malloc(3 * m->nt * sizeof *m->idx);
    if (!m->v || !m->idx) return -1;
    for (j = 0; j <= ALONG; j++)
        for (i = 0; i < AROUND; i++) {
            double a = 6.283185307179586 * i / AROUND, x = 10.0 * j / ALONG - 5;
            double r = 0.1 + 0.02 * sin(40 * x) * cos(6 * a) + 0.004 * (next_unit(&s) - 0.5);
            durer_vec3 *p = &m->v[j * AROUND + i];
            p->x = x;
            p->y = r * cos(a);
            p->z = 1 + r * sin(a);
        }
    for (j = 0; j <= GROUND; j++)
        for (i = 0; i <= GROUND; i++) {
            durer_vec3 *p = &m->v[tube_v + j * (GROUND + 1) + i];
            p->x = 60.0 * i / GROUND - 30;
            p->y = 60.0 * j / GROUND - 30;
            p->z = 0.05 * (next_unit(&s) - 0.5);
        }
    for (j = 0; j < ALONG; j++)
        for (i = 0; i < AROUND; i++) {
            uint32_t a = (uint32_t)(j * AROUND + i), b = (uint32_t)(j * AROUND + (i + 1) % AROUND);
            k = put_quad(m->idx, k, a, b, a + AROUND, b + AROUND);
        }
    for (j = 0; j < GROUND; j++)
        for (i = 0; i < GROUND; i++) {
            uint32_t a = (uint32_t)(tube_v + j * (GROUND + 1) + i);
            k = put_quad(m->idx, k, a, a + 1, a + GROUND + 1, a + GROUND + 2);
        }
    m->up = 2;
    snprintf(m->name, sizeof m->name, "uneven_%.0fk", m->nt / 1e3);
    return 0;
}

/* Through durer's own OBJ reader, then copied out by introspection. */
int bench_load_obj(bench_mesh *m, const char *path, const char *name)
{
    durer_scene *s = durer_scene_create();
    durer_object_info info;
    uint32_t id;
    memset(m, 0, sizeof *m);
    if (!s) return -1;
    if (durer_scene_load_obj(s, DURER_ROOT_GROUP, path, DURER_DEFAULT_MATERIAL, &id) != DURER_OK ||
        durer_scene_get_object(s, id, &info) != DURER_OK) {
        fprintf(stderr, "durer-bench: %s\n", durer_scene_error(s));
        durer_scene_free(s);
        return -1;
    }
    m->nv = info.u.mesh.vertex_count;
    m->nt = info.u.mesh.triangle_count;
    m->v = (durer_vec3 *)malloc(m->nv * sizeof *m->v);
    m->idx = (uint32_t *)malloc(3 * m->nt * sizeof *m->idx);
    if (m->v && m->idx) {
        memcpy(m->v, info.u.mesh.vertices, m->nv * sizeof *m->v);
        memcpy(m->idx, info.u.mesh.indices, 3 * m->nt * sizeof *m->idx);
    }
    durer_scene_free(s);
    m->up = 1;
    snprintf(m->name, sizeof m->name, "%s", name);
    return m->v && m->idx ? 0 : -1;
}

void bench_mesh_free(bench_mesh *m)
{
    free(m->v);
    free(m->idx);
    memset(m, 0, sizeof *m);
}

durer_box bench_mesh_bounds(const bench_mesh *m)
{
    durer_box b;
    size_t k;
    b.min = b.max = m->v[m->idx[0]];
    for (k = 0; k < 3 * m->nt; k++) {
        durer_vec3 p = m->v[m->idx[k]];
        if (p.x < b.min.x) b.min.x = p.x;
        if (p.y < b.min.y) b.min.y = p.y;
        if (p.z < b.min.z) b.min.z = p.z;
        if (p.x > b.max.x) b.max.x = p.x;
        if (p.y > b.max.y) b.max.y = p.y;
        if (p.z > b.max.z) b.max.z = p.z;
    }
    return b;
}

static void sphere_of(const bench_mesh *m, durer_vec3 *c, double *radius)
{
    durer_box b = bench_mesh_bounds(m);
    double dx = b.max.x - b.min.x, dy = b.max.y - b.min.y, dz = b.max.z - b.min.z;
    c->x = (b.min.x + b.max.x) / 2;
    c->y = (b.min.y + b.max.y) / 2;
    c->z = (b.min.z + b.max.z) / 2;
    *radius = sqrt(dx * dx + dy * dy + dz * dz) / 2;
}

durer_camera bench_camera(const bench_mesh *m)
{
    durer_camera cam;
    durer_vec3 c, d;
    double r, dist, l;
    sphere_of(m, &c, &r);
    /* Seen from above at an angle: the view direction leans on the up axis. */
    if (m->up == 2) {
        d.x = -0.35;
        d.y = 0.55;
        d.z = -0.75;
    } else {
        d.x = -0.35;
        d.y = -0.45;
        d.z = -0.8;
    }
    l = sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    d.x /= l;
    d.y /= l;
    d.z /= l;
    memset(&cam, 0, sizeof cam);
    cam.kind = DURER_CAMERA_PERSPECTIVE;
    cam.fov_degrees = 40;
    dist = r / sin(cam.fov_degrees * 3.14159265358979 / 360) * 0.8; /* the mesh fills the frame */
    cam.position.x = c.x - dist * d.x;
    cam.position.y = c.y - dist * d.y;
    cam.position.z = c.z - dist * d.z;
    cam.direction = d;
    cam.up.x = cam.up.y = cam.up.z = 0;
    if (m->up == 2) cam.up.z = 1;
    else cam.up.y = 1;
    cam.aspect = 1;
    return cam;
}

int bench_coherent_rays(const bench_mesh *m, int res, bench_rays *out)
{
    durer_camera cam = bench_camera(m);
    int tx, ty, x, y;
    size_t k = 0;
    out->n = (size_t)res * res;
    out->r = (durer_ray *)malloc(out->n * sizeof *out->r);
    if (!out->r) return -1;
    for (ty = 0; ty < res; ty += 8)
        for (tx = 0; tx < res; tx += 8)
            for (y = ty; y < ty + 8 && y < res; y++)
                for (x = tx; x < tx + 8 && x < res; x++)
                    durer_camera_ray(&cam, res, res, x + 0.5, y + 0.5, &out->r[k++]);
    return 0;
}

int bench_incoherent_rays(const bench_mesh *m, size_t n, uint64_t seed, bench_rays *out)
{
    durer_box b = bench_mesh_bounds(m);
    durer_vec3 c;
    double r;
    uint64_t s = seed * 0x9E3779B97F4A7C15ull + 3;
    size_t k;
    sphere_of(m, &c, &r);
    out->n = n;
    out->r = (durer_ray *)malloc(n * sizeof *out->r);
    if (!out->r) return -1;
    for (k = 0; k < n; k++) {
        durer_ray *ray = &out->r[k];
        double z = 2 * next_unit(&s) - 1, a = 6.283185307179586 * next_unit(&s), q = sqrt(1 - z * z), l;
        durer_vec3 p, o;
        o.x = c.x + 1.2 * r * q * cos(a);
        o.y = c.y + 1.2 * r * q * sin(a);
        o.z = c.z + 1.2 * r * z;
        p.x = b.min.x + (b.max.x - b.min.x) * next_unit(&s);
        p.y = b.min.y + (b.max.y - b.min.y) * next_unit(&s);
        p.z = b.min.z + (b.max.z - b.min.z) * next_unit(&s);
        ray->origin = o;
        ray->direction.x = p.x - o.x;
        ray->direction.y = p.y - o.y;
        ray->direction.z = p.z - o.z;
        l = sqrt(ray->direction.x * ray->direction.x + ray->direction.y * ray->direction.y +
                 ray->direction.z * ray->direction.z);
        ray->direction.x /= l;
        ray->direction.y /= l;
        ray->direction.z /= l;
        ray->tmin = 0;
        ray->tmax = INFINITY;
    }
    return 0;
}

void bench_rays_free(bench_rays *r)
{
    free(r->r);
    r->r = NULL;
    r->n = 0;
}
