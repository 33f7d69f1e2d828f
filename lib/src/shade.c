/* shade.c -- the lecture's Phong model, no recursion:
 *   colour = ambient_factor * ambient * diffuse
 *          + sum over lights with N.L > 0 of
 *            (diffuse (N.L) + specular max(R.V, 0)^exponent) * light,
 * with N the geometric normal turned toward the viewer, R = 2(N.L)N - L and
 * V = -unit ray direction.  Lights behind the surface add nothing. */
#include "cast.h" /* dr_same_bits3 */
#include "matrix.h"
#include "scene.h"
#include "shade.h"
#include "vec.h"

static const durer_material default_material = {{1, 1, 1}, {0, 0, 0}, 0, 1};

/* The Phong material at a point: checkers pick one of their two. */
static const durer_material *material_at(const durer_scene *s, uint32_t id, durer_vec3 p)
{
    const durer_material_info *m;
    if (id == DURER_DEFAULT_MATERIAL || id >= s->material_count) return &default_material;
    m = &s->materials[id];
    if (m->kind == DURER_MATERIAL_CHECKER) {
        durer_vec3 q = dr_mat_point(m->matrix, p);
        double cell = floor(q.x) + floor(q.y) + floor(q.z);
        m = &s->materials[fmod(fabs(cell), 2.0) == 0 ? m->material_a : m->material_b];
    }
    return &m->phong;
}

/* Shadow rays leave the surface by the spawn API (spawn.c): off the hit by
 * its own error bound, toward a point light (stopping short of it) or
 * along a directional light's reverse; a hit the API refuses casts none. */
static int in_shadow(const durer_scene *s, const durer_hit *hit, const durer_light_info *li, durer_vec3 l)
{
    durer_ray r;
    durer_status st = li->kind == DURER_LIGHT_DIRECTIONAL ? durer_spawn_ray(hit, l, &r)
                                                          : durer_spawn_ray_to(hit, li->position, &r);
    return st == DURER_OK && durer_occluded(s, &r) == DURER_HIT;
}

/* What a hit's shading takes from its material and its ray, apart, so that
 * a bundle's pixels look each up once (dr_shade_bundle). */
typedef struct shade_setup {
    const durer_material *m;
    durer_color ambient; /* the ambient term */
    int specular;        /* m has one */
    durer_vec3 v;        /* -unit ray direction */
} shade_setup;

static void setup_material(const durer_scene *s, const durer_material *m, shade_setup *u)
{
    u->m = m;
    u->ambient.r = m->ambient * s->ambient.r * m->diffuse.r;
    u->ambient.g = m->ambient * s->ambient.g * m->diffuse.g;
    u->ambient.b = m->ambient * s->ambient.b * m->diffuse.b;
    u->specular = m->specular.r != 0 || m->specular.g != 0 || m->specular.b != 0;
}

static durer_vec3 view_of(const durer_ray *ray) { return dr_neg(dr_normalize(ray->direction)); }

static durer_color shade_lights(const durer_scene *s, const durer_hit *hit, const shade_setup *u, int shadows)
{
    const durer_material *m = u->m;
    durer_vec3 n = hit->normal, v = u->v;
    durer_color c = u->ambient;
    size_t i;
    if (dr_dot(n, v) < 0) n = dr_neg(n); /* seen from behind: shade the flipped normal */
    for (i = 0; i < s->light_count; i++) {
        const durer_light_info *li = &s->lights[i];
        durer_vec3 l;
        double dist = INFINITY, atten = 1, ndotl, spec = 0;
        if (li->kind == DURER_LIGHT_DIRECTIONAL) {
            l = dr_neg(li->direction);
        } else {
            durer_vec3 to = dr_sub(li->position, hit->point);
            dist = dr_length(to);
            if (dist == 0) continue;
            l = dr_scale(to, 1.0 / dist);
            atten = 1.0 / (li->constant + li->linear * dist + li->quadratic * dist * dist);
        }
        ndotl = dr_dot(n, l);
        if (ndotl <= 0) continue;
        if (shadows && in_shadow(s, hit, li, l)) continue;
        if (u->specular) {
            durer_vec3 r = dr_sub(dr_scale(n, 2 * ndotl), l);
            double rv = dr_dot(r, v);
            spec = rv > 0 ? pow(rv, m->exponent) : 0;
        }
        c.r += (m->diffuse.r * ndotl + m->specular.r * spec) * li->color.r * atten;
        c.g += (m->diffuse.g * ndotl + m->specular.g * spec) * li->color.g * atten;
        c.b += (m->diffuse.b * ndotl + m->specular.b * spec) * li->color.b * atten;
    }
    return c;
}

durer_color dr_shade(const durer_scene *s, const durer_ray *ray, const durer_hit *hit, int shadows)
{
    shade_setup u;
    setup_material(s, material_at(s, hit->material_id, hit->point), &u);
    u.v = view_of(ray);
    return shade_lights(s, hit, &u, shadows);
}

/* Each pixel's colour is dr_shade's, by the same operations; a material
 * (but a checker's, which depends on the point) is set up once for a run
 * of hits on it, and V once for a run of rays of one direction (an
 * orthographic camera's; compared by bits, as -0 is not +0). */
void dr_shade_bundle(const durer_scene *s, const durer_ray *rays, const durer_hit *hits, const int *results, int n,
                     int shadows, durer_color *out)
{
    shade_setup u;
    uint32_t id = 0;
    int i, last = -1, cached = 0; /* u holds material id's set-up */
    for (i = 0; i < n; i++) {
        const durer_hit *h = &hits[i];
        if (results[i] != DURER_HIT) {
            out[i] = s->background;
            continue;
        }
        if (!cached || h->material_id != id) {
            id = h->material_id;
            setup_material(s, material_at(s, id, h->point), &u);
            cached = id == DURER_DEFAULT_MATERIAL || id >= s->material_count ||
                     s->materials[id].kind != DURER_MATERIAL_CHECKER;
        }
        if (last < 0 || !dr_same_bits3(rays[i].direction, rays[last].direction))
            u.v = view_of(&rays[i]);
        last = i;
        out[i] = shade_lights(s, h, &u, shadows);
    }
}

durer_status durer_shade(const durer_scene *s, const durer_ray *ray, const durer_hit *hit, int shadows,
                         durer_color *color)
{
    if (!s || !ray || !hit || !color) return DURER_ERROR_INVALID_ARGUMENT;
    if (!s->committed) return DURER_ERROR_NOT_COMMITTED;
    *color = dr_shade(s, ray, hit, shadows);
    return DURER_OK;
}
