/* povray.c -- POV-Ray's own "Trace Time" for the same mesh and camera:
 * a mesh2 with a flat finish (ambient only, no lights), one work thread,
 * no anti-aliasing, no output file.  POV-Ray is left-handed; mirroring
 * does not change the work, so coordinates are passed as they are. */
#include "bench.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int write_scene(const char *path, const bench_mesh *m, const durer_camera *cam)
{
    FILE *f = fopen(path, "w");
    size_t k;
    if (!f) return -1;
    fprintf(f, "#version 3.7;\nglobal_settings { assumed_gamma 1 }\n");
    fprintf(f, "camera { perspective location <%.9g, %.9g, %.9g> sky <%g, %g, %g>\n", cam->position.x, cam->position.y,
            cam->position.z, cam->up.x, cam->up.y, cam->up.z);
    fprintf(f, "  right x up y angle %g look_at <%.9g, %.9g, %.9g> }\n", cam->fov_degrees,
            cam->position.x + cam->direction.x, cam->position.y + cam->direction.y, cam->position.z + cam->direction.z);
    fprintf(f, "mesh2 {\n vertex_vectors { %lu", (unsigned long)m->nv);
    for (k = 0; k < m->nv; k++) fprintf(f, ",\n<%.9g, %.9g, %.9g>", m->v[k].x, m->v[k].y, m->v[k].z);
    fprintf(f, " }\n face_indices { %lu", (unsigned long)m->nt);
    for (k = 0; k < m->nt; k++) fprintf(f, ",\n<%u, %u, %u>", m->idx[3 * k], m->idx[3 * k + 1], m->idx[3 * k + 2]);
    fprintf(f, " }\n pigment { color rgb 1 } finish { ambient 1 diffuse 0 }\n}\n");
    return fclose(f) == 0 ? 0 : -1;
}

double povray_trace_time(const bench_mesh *m, const durer_camera *cam, int res, const char *work_dir)
{
    char pov[1024], log[1024];
    snprintf(pov, sizeof pov, "%s/%s.pov", work_dir, m->name);
    snprintf(log, sizeof log, "%s/%s.povray.log", work_dir, m->name);
    if (write_scene(pov, m, cam) != 0) return -1;
    return povray_run(pov, log, "", res);
}

double povray_run(const char *pov, const char *log, const char *options, int res)
{
    char cmd[4096], line[512];
    double seconds = -1;
    FILE *f;
    snprintf(cmd, sizeof cmd, "povray -D -A +WT1 -F %s +W%d +H%d +I'%s' > '%s' 2>&1", options, res, res, pov, log);
    if (system(cmd) != 0) return -1;
    f = fopen(log, "r");
    if (!f) return -1;
    /* "Trace Time:       0 hours  0 minutes  2 seconds (2.092 seconds)" */
    while (fgets(line, sizeof line, f)) {
        char *p = strstr(line, "Trace Time:"), *q;
        if (p && (q = strchr(p, '(')) != NULL) seconds = atof(q + 1);
    }
    fclose(f);
    remove(pov);
    return seconds;
}
