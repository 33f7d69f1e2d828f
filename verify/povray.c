/* povray.c -- one POV-Ray run per scene: every pass is an animation frame
 * (POV-Ray takes most of a second to start), written as a 16-bit binary PPM
 * with file gamma 1 and no anti-aliasing, so each sample is exactly
 * round(65535 * pigment). */
#include "verify.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

/* The next header token of a PPM, skipping blanks and '#' comments. */
static int ppm_token(FILE *f, char *tok, size_t size)
{
    int ch;
    size_t n = 0;
    for (;;) {
        ch = fgetc(f);
        if (ch == '#')
            while (ch != '\n' && ch != EOF) ch = fgetc(f);
        else if (ch != ' ' && ch != '\t' && ch != '\n' && ch != '\r') break;
    }
    while (ch != EOF && ch != ' ' && ch != '\t' && ch != '\n' && ch != '\r' && n + 1 < size) {
        tok[n++] = (char)ch;
        ch = fgetc(f);
    }
    tok[n] = 0;
    return n > 0 ? 0 : -1; /* the single blank after maxval is consumed */
}

int vf_ppm_read(const char *path, int *width, int *height, uint16_t **rgb, char *err, size_t err_size)
{
    FILE *f = fopen(path, "rb");
    char tok[32];
    long w = 0, h = 0, maxval = 0;
    size_t n, k;
    uint16_t *out;
    if (!f) {
        snprintf(err, err_size, "%s: %s", path, strerror(errno));
        return -1;
    }
    if (ppm_token(f, tok, sizeof tok) || strcmp(tok, "P6") || ppm_token(f, tok, sizeof tok) ||
        (w = strtol(tok, NULL, 10)) <= 0 || ppm_token(f, tok, sizeof tok) || (h = strtol(tok, NULL, 10)) <= 0 ||
        ppm_token(f, tok, sizeof tok) || ((maxval = strtol(tok, NULL, 10)) != 255 && maxval != 65535) || w > 1 << 16 ||
        h > 1 << 16) {
        fclose(f);
        snprintf(err, err_size, "%s: not a binary PPM of maxval 255 or 65535", path);
        return -1;
    }
    n = (size_t)w * (size_t)h * 3;
    out = malloc(n * sizeof *out);
    if (!out) {
        fclose(f);
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    for (k = 0; k < n; k++) {
        int hi = fgetc(f), lo = maxval == 65535 ? fgetc(f) : 0;
        if (hi == EOF || lo == EOF) {
            free(out);
            fclose(f);
            snprintf(err, err_size, "%s: truncated", path);
            return -1;
        }
        out[k] = maxval == 65535 ? (uint16_t)(hi << 8 | lo) : (uint16_t)(hi * 257);
    }
    fclose(f);
    *width = (int)w;
    *height = (int)h;
    *rgb = out;
    return 0;
}

void vf_frames_free(vf_frames *fr)
{
    int k;
    for (k = 0; k < VF_PASS_COUNT; k++) free(fr->rgb[k]);
    memset(fr, 0, sizeof *fr);
}

/* The last lines of POV-Ray's log, to say why a run failed. */
static void log_tail(const char *path, char *out, size_t size)
{
    FILE *f = fopen(path, "rb");
    long len;
    size_t got;
    out[0] = 0;
    if (!f) return;
    fseek(f, 0, SEEK_END);
    len = ftell(f);
    fseek(f, len > (long)size - 1 ? len - (long)size + 1 : 0, SEEK_SET);
    got = fread(out, 1, size - 1, f);
    out[got] = 0;
    fclose(f);
}

/* What the child reports through the pipe when it cannot become POV-Ray. */
typedef struct child_failure {
    int stage; /* 0 opening the log, 1 entering the folder, 2 exec */
    int error; /* errno */
} child_failure;

int vf_povray_start(const char *povray, const char *dir, int width, int height, long *pid_out, char *err,
                    size_t err_size)
{
    static const char *stages[] = {"cannot open POV-Ray's log", "cannot enter the run's folder", "cannot run"};
    char w_arg[32], h_arg[32], last_arg[32], path[4096];
    child_failure failure;
    int fds[2], status;
    ssize_t got;
    pid_t pid;
    snprintf(w_arg, sizeof w_arg, "+W%d", width);
    snprintf(h_arg, sizeof h_arg, "+H%d", height);
    snprintf(last_arg, sizeof last_arg, "+KFF%d", VF_PASS_COUNT - 1);
    snprintf(path, sizeof path, "%s/povray.log", dir);
    /* The pipe closes on a successful exec; otherwise the child writes why. */
    if (pipe(fds) != 0) {
        snprintf(err, err_size, "pipe: %s", strerror(errno));
        return -1;
    }
    if (fcntl(fds[1], F_SETFD, FD_CLOEXEC) != 0) {
        snprintf(err, err_size, "fcntl: %s", strerror(errno));
        close(fds[0]);
        close(fds[1]);
        return -1;
    }
    fflush(NULL);
    pid = fork();
    if (pid < 0) {
        snprintf(err, err_size, "fork: %s", strerror(errno));
        close(fds[0]);
        close(fds[1]);
        return -1;
    }
    if (pid == 0) {
        int log;
        close(fds[0]);
        failure.stage = 0;
        log = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (log >= 0) failure.stage = chdir(dir) == 0 ? 2 : 1;
        if (failure.stage == 2) {
            dup2(log, 1);
            dup2(log, 2);
            /* One thread: the images are small, and runs go side by side. */
            execlp(povray, povray, "+Iscene.pov", "+Oframe.ppm", w_arg, h_arg, "+FP16", "File_Gamma=1.0", "-A", "-D",
                   "-P", "+KFI0", last_arg, "+WT1", (char *)NULL);
        }
        failure.error = errno;
        if (write(fds[1], &failure, sizeof failure) < 0) _exit(126);
        _exit(127);
    }
    close(fds[1]);
    do got = read(fds[0], &failure, sizeof failure);
    while (got < 0 && errno == EINTR);
    close(fds[0]);
    if (got == (ssize_t)sizeof failure) {
        const char *what;
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) continue;
        if (failure.stage < 0 || failure.stage > 2) failure.stage = 2;
        what = failure.stage == 0 ? path : failure.stage == 1 ? dir : povray;
        snprintf(err, err_size, "%s '%s': %s%s", stages[failure.stage], what, strerror(failure.error),
                 failure.stage == 2 && failure.error == ENOENT ? " (Debian package povray)" : "");
        return -1;
    }
    *pid_out = (long)pid;
    return 0;
}

int vf_povray_finish(const char *povray, long pid, const char *dir, int width, int height, vf_frames *fr, char *err,
                     size_t err_size)
{
    char path[4096], tail[1200];
    int status, k;
    memset(fr, 0, sizeof *fr);
    while (waitpid((pid_t)pid, &status, 0) < 0)
        if (errno != EINTR) {
            snprintf(err, err_size, "waitpid: %s", strerror(errno));
            return -1;
        }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        snprintf(path, sizeof path, "%s/povray.log", dir);
        log_tail(path, tail, sizeof tail);
        if (WIFSIGNALED(status))
            snprintf(err, err_size, "'%s' was killed by signal %d (see %s):\n%s", povray, WTERMSIG(status), path, tail);
        else
            snprintf(err, err_size, "'%s' failed with exit status %d (see %s):\n%s", povray, WEXITSTATUS(status), path,
                     tail);
        return -1;
    }
    fr->width = width;
    fr->height = height;
    for (k = 0; k < VF_PASS_COUNT; k++) {
        int w, h;
        vf_frame_path(dir, k, path, sizeof path);
        if (vf_ppm_read(path, &w, &h, &fr->rgb[k], err, err_size) != 0) {
            vf_frames_free(fr);
            return -1;
        }
        if (w != width || h != height) {
            vf_frames_free(fr);
            snprintf(err, err_size, "%s: %dx%d, expected %dx%d", path, w, h, width, height);
            return -1;
        }
        fr->count = k + 1;
    }
    return 0;
}

/* POV-Ray pads frame numbers to the width of the last one. */
void vf_frame_path(const char *dir, int frame, char *path, size_t size)
{
    snprintf(path, size, "%s/frame%0*d.ppm", dir, VF_PASS_COUNT > 10 ? 2 : 1, frame);
}
