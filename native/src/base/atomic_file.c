/* atomic_file.c: temporary-then-rename writes (STYLE.md 11). */
#define _POSIX_C_SOURCE 200809L
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "context.h"

wisp_status atomic_file_open(wisp_context *ctx, atomic_file *f, const char *path)
{
    memset(f, 0, sizeof *f);
    if (!path || !*path)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "output path is empty");
    size_t n = strlen(path);
    f->path = malloc(n + 1);
    f->tmp_path = malloc(n + 16);
    if (!f->path || !f->tmp_path) {
        free(f->path);
        free(f->tmp_path);
        memset(f, 0, sizeof *f);
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory", path);
    }
    memcpy(f->path, path, n + 1);
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        free(f->tmp_path);
        f->tmp_path = NULL;
        if (S_ISDIR(st.st_mode)) {
            free(f->path);
            memset(f, 0, sizeof *f);
            return wisp_fail(ctx, WISP_STATUS_IO, "%s: is a folder, not a file", path);
        }
        f->fp = fopen(path, "wb");
        if (!f->fp) {
            int e = errno;
            free(f->path);
            memset(f, 0, sizeof *f);
            return wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot open: %s", path, strerror(e));
        }
        return WISP_STATUS_OK;
    }
    /* ".<name>.XXXXXX" would hide it, but a visible suffix tells a user what
     * a leftover from a killed process is. */
    snprintf(f->tmp_path, n + 16, "%s.tmp.XXXXXX", path);
    int fd = mkstemp(f->tmp_path);
    if (fd < 0) {
        int e = errno;
        free(f->path);
        free(f->tmp_path);
        memset(f, 0, sizeof *f);
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot create file: %s", path, strerror(e));
    }
    fchmod(fd, 0644);
    f->fp = fdopen(fd, "wb");
    if (!f->fp) {
        int e = errno;
        close(fd);
        unlink(f->tmp_path);
        free(f->path);
        free(f->tmp_path);
        memset(f, 0, sizeof *f);
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot open: %s", path, strerror(e));
    }
    return WISP_STATUS_OK;
}

static void release(atomic_file *f)
{
    free(f->path);
    free(f->tmp_path);
    memset(f, 0, sizeof *f);
}

wisp_status atomic_file_commit(wisp_context *ctx, atomic_file *f)
{
    if (!f->fp)
        return wisp_fail(ctx, WISP_STATUS_INTERNAL, "atomic file committed twice");
    int err = 0;
    if (ferror(f->fp))
        err = EIO;
    if (!err && fflush(f->fp) != 0)
        err = errno ? errno : EIO;
    if (!err && f->tmp_path && fsync(fileno(f->fp)) != 0 && errno != EINVAL && errno != EROFS)
        err = errno;
    if (fclose(f->fp) != 0 && !err)
        err = errno ? errno : EIO;
    f->fp = NULL;
    if (!err && f->tmp_path && rename(f->tmp_path, f->path) != 0)
        err = errno;
    if (err) {
        if (f->tmp_path)
            unlink(f->tmp_path);
        wisp_status s = wisp_fail(ctx, WISP_STATUS_IO, "%s: write failed: %s", f->path, strerror(err));
        release(f);
        return s;
    }
    release(f);
    return WISP_STATUS_OK;
}

void atomic_file_abort(atomic_file *f)
{
    if (f->fp)
        fclose(f->fp);
    if (f->tmp_path)
        unlink(f->tmp_path);
    release(f);
}
