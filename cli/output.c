/* output.c -- staged output files: temporary in the same folder, then rename. */
#define _XOPEN_SOURCE 700 /* mkstemp, fchmod */
#include "output.h"
#include "cli.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The folder part of path ("." if none), in a new string. */
static char *folder_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    size_t n = slash ? (size_t)(slash - path) : 1;
    char *dir = malloc(n + 1);
    if (!dir) return NULL;
    if (!slash) memcpy(dir, ".", 2);
    else if (n == 0) memcpy(dir, "/", 2);
    else {
        memcpy(dir, path, n);
        dir[n] = '\0';
    }
    return dir;
}

int staged_check_folder(const char *path)
{
    char *dir = folder_of(path);
    struct stat st;
    const char *why = NULL;
    if (!dir) {
        cli_error("out of memory");
        return -1;
    }
    if (stat(dir, &st) != 0) why = strerror(errno);
    else if (!S_ISDIR(st.st_mode)) why = "not a folder";
    else if (access(dir, W_OK | X_OK) != 0) why = strerror(errno);
    if (why) cli_error("cannot write %s: folder %s: %s", path, dir, why);
    free(dir);
    return why ? -1 : 0;
}

/* mkstemp makes files 0600; give it the mode a new file would get.  A
 * failure is harmless: the file stays private. (umask is read by setting it
 * back; no other thread runs while outputs are written.) */
static void give_default_mode(int fd)
{
    mode_t mask = umask(0);
    umask(mask);
    if (fchmod(fd, 0666 & ~mask) != 0) return;
}

int staged_open(staged_file *s, const char *path)
{
    static const char suffix[] = ".tmp-XXXXXX";
    size_t n = strlen(path);
    int fd;
    s->path = path;
    s->f = NULL;
    s->temp = malloc(n + sizeof suffix);
    if (!s->temp) {
        cli_error("out of memory");
        return -1;
    }
    memcpy(s->temp, path, n);
    memcpy(s->temp + n, suffix, sizeof suffix);
    fd = mkstemp(s->temp);
    if (fd < 0) {
        cli_error("cannot create %s: %s", s->temp, strerror(errno));
        free(s->temp);
        s->temp = NULL;
        return -1;
    }
    give_default_mode(fd);
    s->f = fdopen(fd, "wb");
    if (!s->f) {
        cli_error("cannot write %s: %s", s->temp, strerror(errno));
        close(fd);
        staged_discard(s);
        return -1;
    }
    return 0;
}

int staged_close(staged_file *s)
{
    int failed = ferror(s->f) != 0;
    int saved = errno;
    if (fclose(s->f) != 0) {
        failed = 1;
        saved = errno;
    }
    s->f = NULL;
    if (failed) {
        cli_error("cannot write %s: %s", s->path, strerror(saved ? saved : EIO));
        staged_discard(s);
        return -1;
    }
    return 0;
}

int staged_publish(staged_file *s)
{
    if (rename(s->temp, s->path) != 0) {
        cli_error("cannot write %s: %s", s->path, strerror(errno));
        staged_discard(s);
        return -1;
    }
    free(s->temp);
    s->temp = NULL;
    return 0;
}

void staged_discard(staged_file *s)
{
    if (s->f) {
        fclose(s->f);
        s->f = NULL;
    }
    if (s->temp) {
        remove(s->temp);
        free(s->temp);
        s->temp = NULL;
    }
}
