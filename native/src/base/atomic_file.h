/* atomic_file.h: write a file to a temporary beside it, then rename over it.
 * A failed or abandoned write never leaves a partial file or touches the old
 * one (STYLE.md 11). */
#ifndef WISP_ATOMIC_FILE_H
#define WISP_ATOMIC_FILE_H

#include <stdio.h>
#include "wisp/wisp.h"

typedef struct atomic_file {
    FILE *fp;            /* write here */
    char *path;          /* final path */
    char *tmp_path;      /* temporary beside it; NULL when writing straight to a device */
} atomic_file;

/* Opens a temporary file in path's folder.  A path that exists and is not a
 * regular file (/dev/stdout, /dev/full, a FIFO) is written directly: renaming
 * over a device node would replace it.  On failure records a message. */
wisp_status atomic_file_open(wisp_context *ctx, atomic_file *f, const char *path);
/* Flushes, fsyncs, closes and renames; on any error removes the temporary and
 * records a message naming path.  Always releases f. */
wisp_status atomic_file_commit(wisp_context *ctx, atomic_file *f);
/* Closes and removes the temporary; the old file at path is untouched. */
void atomic_file_abort(atomic_file *f);

#endif
