/* embree_peer.c -- the peer: the same mesh in Embree 3 (float vertices),
 * default scene flags (or ROBUST), the default MEDIUM build on one thread,
 * the same rays through rtcIntersect1, and primary rays in packets of 8. */
#include "bench.h"

#include <embree3/rtcore.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct embree_peer {
    RTCDevice device;
    RTCScene scene;
    ssize_t bytes;
    float *rays; /* 6 floats per ray: origin, direction */
    size_t ray_count;
};

static bool count_bytes(void *user, ssize_t bytes, bool post)
{
    (void)post;
    ((embree_peer *)user)->bytes += bytes;
    return true;
}

/* A one-thread device counting its bytes, and an empty scene. */
static embree_peer *peer_new(void)
{
    embree_peer *e = (embree_peer *)calloc(1, sizeof *e);
    if (!e) return NULL;
    e->device = rtcNewDevice("threads=1");
    if (!e->device) {
        free(e);
        return NULL;
    }
    rtcSetDeviceMemoryMonitorFunction(e->device, count_bytes, e);
    e->scene = rtcNewScene(e->device);
    return e;
}

/* One triangle geometry of m's vertices, each mapped by xf (NULL: as they are). */
static RTCGeometry mesh_geometry(RTCDevice device, const bench_mesh *m, const double *xf)
{
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    float *v =
        (float *)rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m->nv);
    unsigned *idx =
        (unsigned *)rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m->nt);
    size_t k;
    for (k = 0; k < m->nv; k++) {
        durer_vec3 p = m->v[k];
        const double q[3] = {p.x, p.y, p.z};
        int i;
        for (i = 0; i < 3; i++)
            v[3 * k + i] =
                (float)(xf ? xf[4 * i] * q[0] + xf[4 * i + 1] * q[1] + xf[4 * i + 2] * q[2] + xf[4 * i + 3] : q[i]);
    }
    memcpy(idx, m->idx, 3 * m->nt * sizeof *idx);
    rtcCommitGeometry(g);
    return g;
}

embree_peer *embree_build(const bench_mesh *m, int robust, double *build_s, size_t *bytes)
{
    embree_peer *e = peer_new();
    RTCGeometry g;
    double t0;
    if (!e) return NULL;
    if (robust) rtcSetSceneFlags(e->scene, RTC_SCENE_FLAG_ROBUST);
    g = mesh_geometry(e->device, m, NULL);
    rtcAttachGeometry(e->scene, g);
    rtcReleaseGeometry(g);
    /* Only the acceleration structure: what the buffers took so far is not counted. */
    e->bytes = 0;
    t0 = bench_now();
    rtcCommitScene(e->scene);
    *build_s = bench_now() - t0;
    *bytes = e->bytes > 0 ? (size_t)e->bytes : 0;
    return e;
}

embree_peer *embree_build_instances(const bench_mesh *m, const double *xf, size_t n, int flatten, double *build_s,
                                    size_t *bytes)
{
    embree_peer *e = peer_new();
    RTCScene child = NULL;
    size_t k;
    double t0;
    if (!e) return NULL;
    t0 = bench_now();
    if (!flatten) {
        RTCGeometry g = mesh_geometry(e->device, m, NULL);
        child = rtcNewScene(e->device);
        rtcAttachGeometry(child, g);
        rtcReleaseGeometry(g);
        rtcCommitScene(child);
    }
    for (k = 0; k < n; k++) {
        RTCGeometry g;
        if (flatten) {
            g = mesh_geometry(e->device, m, xf + 16 * k);
        } else {
            float f[12];
            int i;
            for (i = 0; i < 12; i++) f[i] = (float)xf[16 * k + i];
            g = rtcNewGeometry(e->device, RTC_GEOMETRY_TYPE_INSTANCE);
            rtcSetGeometryInstancedScene(g, child);
            rtcSetGeometryTimeStepCount(g, 1);
            rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, f);
            rtcCommitGeometry(g);
        }
        rtcAttachGeometry(e->scene, g);
        rtcReleaseGeometry(g);
    }
    rtcCommitScene(e->scene);
    *build_s = bench_now() - t0;
    *bytes = e->bytes > 0 ? (size_t)e->bytes : 0;
    if (child) rtcReleaseScene(child); /* the instances keep it */
    return e;
}

void embree_set_rays(embree_peer *e, const bench_rays *rays)
{
    size_t k;
    free(e->rays);
    e->rays = (float *)malloc(6 * rays->n * sizeof *e->rays);
    e->ray_count = e->rays ? rays->n : 0;
    for (k = 0; k < e->ray_count; k++) {
        const durer_ray *r = &rays->r[k];
        float *f = e->rays + 6 * k;
        f[0] = (float)r->origin.x;
        f[1] = (float)r->origin.y;
        f[2] = (float)r->origin.z;
        f[3] = (float)r->direction.x;
        f[4] = (float)r->direction.y;
        f[5] = (float)r->direction.z;
    }
}

static void ray_hit_init(struct RTCRayHit *rh, const float *f)
{
    rh->ray.org_x = f[0];
    rh->ray.org_y = f[1];
    rh->ray.org_z = f[2];
    rh->ray.dir_x = f[3];
    rh->ray.dir_y = f[4];
    rh->ray.dir_z = f[5];
    rh->ray.tnear = 0;
    rh->ray.tfar = INFINITY;
    rh->ray.time = 0;
    rh->ray.mask = 0xFFFFFFFFu;
    rh->ray.id = 0;
    rh->ray.flags = 0;
    rh->hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

size_t embree_trace(const embree_peer *e, size_t begin, size_t end)
{
    struct RTCIntersectContext ctx;
    struct RTCRayHit rh;
    size_t k, hits = 0;
    rtcInitIntersectContext(&ctx);
    for (k = begin; k < end; k++) {
        ray_hit_init(&rh, e->rays + 6 * k);
        rtcIntersect1(e->scene, &ctx, &rh);
        hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
    return hits;
}

size_t bench_trace_embree(void *job, size_t begin, size_t end)
{
    const bench_trace_job *j = (const bench_trace_job *)job;
    return embree_trace(j->e, begin, end);
}

typedef struct packet_job {
    const embree_peer *e;
    const durer_camera *cam;
    int res;
} packet_job;

/* Packets p in [begin, end): 4 x 2 pixels each, rows of res / 4 packets. */
static size_t packets(void *arg, size_t begin, size_t end)
{
    const packet_job *j = (const packet_job *)arg;
    struct RTCIntersectContext ctx;
    RTC_ALIGN(32) struct RTCRayHit8 rh;
    RTC_ALIGN(32) int valid[8];
    size_t p, hits = 0;
    int per_row = j->res / 4, k;
    rtcInitIntersectContext(&ctx);
    for (p = begin; p < end; p++) {
        int px = (int)(p % (size_t)per_row) * 4, py = (int)(p / (size_t)per_row) * 2;
        for (k = 0; k < 8; k++) {
            durer_ray r;
            durer_camera_ray(j->cam, j->res, j->res, px + (k % 4) + 0.5, py + k / 4 + 0.5, &r);
            valid[k] = -1;
            rh.ray.org_x[k] = (float)r.origin.x;
            rh.ray.org_y[k] = (float)r.origin.y;
            rh.ray.org_z[k] = (float)r.origin.z;
            rh.ray.dir_x[k] = (float)r.direction.x;
            rh.ray.dir_y[k] = (float)r.direction.y;
            rh.ray.dir_z[k] = (float)r.direction.z;
            rh.ray.tnear[k] = 0;
            rh.ray.tfar[k] = INFINITY;
            rh.ray.time[k] = 0;
            rh.ray.mask[k] = 0xFFFFFFFFu;
            rh.ray.id[k] = 0;
            rh.ray.flags[k] = 0;
            rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect8(valid, j->e->scene, &ctx, &rh);
        for (k = 0; k < 8; k++) hits += rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
    }
    return hits;
}

double embree_render8(const embree_peer *e, const durer_camera *cam, int res, int threads)
{
    packet_job j;
    j.e = e;
    j.cam = cam;
    j.res = res;
    return bench_parallel(threads, (size_t)(res / 4) * (size_t)(res / 2), packets, &j, NULL);
}

size_t embree_agree(const embree_peer *e, const durer_scene *s, const bench_rays *rays, size_t stride)
{
    struct RTCIntersectContext ctx;
    size_t k, same = 0;
    rtcInitIntersectContext(&ctx);
    for (k = 0; k < rays->n; k += stride) {
        struct RTCRayHit rh;
        durer_hit h;
        int dh = durer_cast(s, &rays->r[k], &h) == DURER_HIT, eh;
        ray_hit_init(&rh, e->rays + 6 * k);
        rtcIntersect1(e->scene, &ctx, &rh);
        eh = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        same += dh == eh && (!dh || fabs(h.t - rh.ray.tfar) <= 1e-4 * h.t);
    }
    return same;
}

void embree_free(embree_peer *e)
{
    if (!e) return;
    rtcReleaseScene(e->scene);
    rtcReleaseDevice(e->device);
    free(e->rays);
    free(e);
}
