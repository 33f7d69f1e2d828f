/* files.c -- folders for the report and the runs, and whole files written at once. */
#include "verify.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

int vf_make_dirs(const char *dir, char *err, size_t err_size)
{
    char path[4096];
    size_t k, n = strlen(dir);
    struct stat st;
    if (n == 0 || n >= sizeof path) {
        snprintf(err, err_size, "'%s': not a usable folder name", dir);
        return -1;
    }
    memcpy(path, dir, n + 1);
    /* Each prefix ending at a '/', then the whole path. */
    for (k = 1; k <= n; k++) {
        char keep;
        if (path[k] != '/' && path[k] != 0) continue;
        keep = path[k];
        path[k] = 0;
        if (mkdir(path, 0755) != 0 && errno != EEXIST) {
            snprintf(err, err_size, "%s: cannot make the folder: %s", path, strerror(errno));
            return -1;
        }
        path[k] = keep;
    }
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        snprintf(err, err_size, "%s: not a folder", dir);
        return -1;
    }
    return 0;
}

int vf_write_file(const char *path, const char *text, size_t size, char *err, size_t err_size)
{
    char tmp[4200];
    FILE *f;
    int bad;
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    f = fopen(tmp, "w");
    if (!f) {
        snprintf(err, err_size, "%s: %s", tmp, strerror(errno));
        return -1;
    }
    errno = 0;
    bad = fwrite(text, 1, size, f) != size;
    if (fclose(f) != 0) bad = 1; /* always closed: it also reports what could not be flushed */
    if (bad) {
        snprintf(err, err_size, "%s: cannot write: %s", tmp, errno ? strerror(errno) : "write error");
        remove(tmp);
        return -1;
    }
    if (rename(tmp, path) != 0) {
        snprintf(err, err_size, "%s: cannot rename to %s: %s", tmp, path, strerror(errno));
        remove(tmp);
        return -1;
    }
    return 0;
}
