/* run.c -- one comparison: durer renders, POV-Ray renders the translation in
 * a folder of its own, and the two are compared. */
#include "verify.h"

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

static void remove_run_folder(vf_outcome *out, const vf_run_options *opt)
{
    static const char *names[] = {"scene.pov", "povray.log"};
    char path[4200];
    int k;
    if (!out->folder[0] || opt->keep) return;
    for (k = 0; k < 2; k++) {
        snprintf(path, sizeof path, "%s/%s", out->folder, names[k]);
        unlink(path);
    }
    for (k = 0; k < VF_PASS_COUNT; k++) {
        vf_frame_path(out->folder, k, path, sizeof path);
        unlink(path);
    }
    rmdir(out->folder);
    out->folder[0] = 0;
}

int vf_run_start(const vf_view *durer_view, const vf_view *pov_view, const vf_run_options *opt, vf_outcome *out,
                 char *err, size_t err_size)
{
    char path[4200];
    FILE *f;
    memset(out, 0, sizeof *out);
    out->view = *durer_view;
    if (vf_durer_render(durer_view, &out->durer, err, err_size) != 0) return -1;
    vf_encoding_from_hits(&out->durer, &out->encoding);
    snprintf(out->folder, sizeof out->folder, "%s/durer-verify-XXXXXX", opt->work_dir ? opt->work_dir : "/tmp");
    if (!mkdtemp(out->folder)) {
        snprintf(err, err_size, "%s: cannot make the run's folder: %s", out->folder, strerror(errno));
        out->folder[0] = 0;
        return -1;
    }
    snprintf(path, sizeof path, "%s/scene.pov", out->folder);
    f = fopen(path, "w");
    if (!f) {
        snprintf(err, err_size, "%s: %s", path, strerror(errno));
        return -1;
    }
    if (vf_translate(f, pov_view, &out->encoding, &out->mapping, err, err_size) != 0) {
        fclose(f);
        return -1;
    }
    /* fclose flushes: a full disk shows here, or in ferror. */
    errno = 0;
    if (ferror(f) | (fclose(f) != 0)) {
        snprintf(err, err_size, "%s: cannot write: %s", path, errno ? strerror(errno) : "write error");
        return -1;
    }
    return vf_povray_start(opt->povray ? opt->povray : "povray", out->folder, durer_view->width, durer_view->height,
                           &out->pid, err, err_size);
}

int vf_run_finish(const vf_run_options *opt, vf_outcome *out, char *err, size_t err_size)
{
    vf_frames frames;
    const char *povray = opt->povray ? opt->povray : "povray";
    int rc = -1, again;
    long pid = out->pid;
    out->pid = 0;
    for (again = 0;; again++) {
        if (vf_povray_finish(povray, pid, out->folder, out->view.width, out->view.height, &frames, err, err_size) == 0)
            break;
        /* POV-Ray 3.7 gives up when its worker thread is slow to start, as
         * on a loaded machine: not the scene's fault, so run it again (twice
         * at most). */
        if (again == 2 || !strstr(err, VF_POVRAY_THREAD_TIMEOUT) ||
            vf_povray_start(povray, out->folder, out->view.width, out->view.height, &pid, err, err_size) != 0)
            goto done;
    }
    if (vf_decode(&frames, &out->encoding, &out->view, &out->pov, err, err_size) != 0) goto done;
    if (vf_compare(&out->view, &out->durer, &out->pov, &out->mapping, &opt->thresholds, &out->result) != 0) {
        snprintf(err, err_size, "out of memory");
        goto done;
    }
    rc = 0;
done:
    /* The folder an error may point into goes, unless it is kept. */
    if (rc != 0 && !opt->keep && strlen(err) + 40 < err_size) strcat(err, " (--keep keeps the run's folder)");
    vf_frames_free(&frames);
    remove_run_folder(out, opt);
    return rc;
}

int vf_run(const vf_view *durer_view, const vf_view *pov_view, const vf_run_options *opt, vf_outcome *out, char *err,
           size_t err_size)
{
    if (vf_run_start(durer_view, pov_view, opt, out, err, err_size) != 0) return -1;
    return vf_run_finish(opt, out, err, err_size);
}

void vf_outcome_free(vf_outcome *out, const vf_run_options *opt)
{
    if (out->pid > 0) {
        int status;
        kill((pid_t)out->pid, SIGTERM);
        waitpid((pid_t)out->pid, &status, 0);
        out->pid = 0;
    }
    remove_run_folder(out, opt);
    vf_image_free(&out->durer);
    vf_image_free(&out->pov);
    vf_result_free(&out->result);
}
