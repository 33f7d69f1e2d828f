/* decode.c -- POV-Ray's 16-bit frames back into hit buffers.
 *
 * A coarse sample c = round(65535 v) knows v to 1/131070; a fine sample of
 * frac(K v) then fixes v to 1/(131070 K), and a second, of frac(K^2 v), to
 * 1/(131070 K^2): about 5e-13 of the encoded range with K = 4096. */
#include "verify.h"

#include <math.h>
#include <string.h>

double vf_refine(double coarse, double fine, double k) { return (floor(k * coarse - fine + 0.5) + fine) / k; }

double vf_decode_levels(const uint16_t samples[VF_FINE_LEVELS])
{
    double v = samples[0] / 65535.0, k = 1;
    int level;
    for (level = 1; level < VF_FINE_LEVELS; level++) {
        k *= VF_FINE_K;
        v = vf_refine(v, samples[level] / 65535.0, k);
    }
    return v;
}

double vf_slope_to_component(double v) { return sin(3.14159265358979323846 * (v - 0.5)); }

static uint32_t id_of(uint16_t sample) { return sample == 0 ? DURER_INVALID_ID : (uint32_t)sample - 1u; }

int vf_decode(const vf_frames *fr, const vf_encoding *enc, const vf_view *view, vf_image *out, char *err,
              size_t err_size)
{
    size_t n = (size_t)fr->width * (size_t)fr->height, p;
    double len =
        sqrt(view->camera.direction.x * view->camera.direction.x + view->camera.direction.y * view->camera.direction.y +
             view->camera.direction.z * view->camera.direction.z);
    double w[3], eye[3];
    int a, level;
    if (fr->count != VF_PASS_COUNT) {
        snprintf(err, err_size, "POV-Ray gave %d frames, expected %d", fr->count, VF_PASS_COUNT);
        return -1;
    }
    if (vf_image_alloc(out, fr->width, fr->height) != 0) {
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    w[0] = view->camera.direction.x / len;
    w[1] = view->camera.direction.y / len;
    w[2] = view->camera.direction.z / len;
    eye[0] = view->camera.position.x;
    eye[1] = view->camera.position.y;
    eye[2] = view->camera.position.z;
    for (p = 0; p < n; p++) {
        const uint16_t *id = fr->rgb[VF_PASS_ID] + 3 * p;
        double along = 0, dist2 = 0;
        for (a = 0; a < 3; a++) out->color[3 * p + a] = (float)(fr->rgb[VF_PASS_BEAUTY][3 * p + a] / 65535.0);
        out->ids[p].object = id_of(id[0]);
        out->ids[p].instance = id_of(id[1]);
        out->ids[p].leaf = id_of(id[2]);
        if (out->ids[p].object == DURER_INVALID_ID) {
            out->depth[p] = INFINITY;
            continue;
        }
        for (a = 0; a < 3; a++) {
            uint16_t pos[VF_FINE_LEVELS], nrm[VF_FINE_LEVELS];
            double x;
            for (level = 0; level < VF_FINE_LEVELS; level++) {
                pos[level] = fr->rgb[VF_PASS_POSITION + level][3 * p + a];
                nrm[level] = fr->rgb[VF_PASS_NORMAL + level][3 * p + a];
            }
            x = enc->lo[a] + vf_decode_levels(pos) * (enc->hi[a] - enc->lo[a]);
            out->position[3 * p + a] = x;
            out->normal[3 * p + a] = vf_slope_to_component(vf_decode_levels(nrm));
            along += (x - eye[a]) * w[a];
            dist2 += (x - eye[a]) * (x - eye[a]);
        }
        /* The slope passes saw the normal turned toward the ray; on the
         * back side (interior_texture) the geometric one is its opposite. */
        out->front[p] = fr->rgb[VF_PASS_FRONT][3 * p] >= 32768;
        if (!out->front[p])
            for (a = 0; a < 3; a++) out->normal[3 * p + a] = -out->normal[3 * p + a];
        /* Depth as durer measures it: along the unit ray from the eye, or
         * from the window plane for orthographic cameras. */
        out->depth[p] = view->camera.kind == DURER_CAMERA_PERSPECTIVE ? sqrt(dist2) : along;
    }
    return 0;
}
