/* import_sequence.h: the frames of a numbered file sequence on disk, for
 * `wisp import` of a simulation's cache (fluid_data_####.vdb).
 *
 * A pattern is a path whose file name holds one run of '#': the frame
 * number goes there, zero-padded to the run's width (Blender's and the
 * scene format's rule: "cache/fluid_data_####.vdb", frame 7 is
 * "cache/fluid_data_0007.vdb"; a number wider than the run is written in
 * full).  The folder itself holds no '#'. */
#ifndef WISP_IMPORT_SEQUENCE_H
#define WISP_IMPORT_SEQUENCE_H

#include <stddef.h>

typedef struct import_frame {
    long number;
    char *path; /* the pattern with the number in place; owned */
} import_frame;

typedef struct import_sequence {
    import_frame *frames; /* by number, ascending */
    size_t count;
} import_sequence;

/* Whether path's file name holds a run of '#' (a pattern). */
int import_is_pattern(const char *path);

/* Lists the files of the pattern's folder that match it, by frame number.
 * Returns 0 and fills seq (count may be 0), or -1 with errno set when the
 * folder cannot be read, or -2 when the pattern is malformed (two runs of
 * '#', or '#' in the folder).  Free with import_sequence_free. */
int import_sequence_list(const char *pattern, import_sequence *seq);
void import_sequence_free(import_sequence *seq);

/* The pattern with number in place (newly allocated; NULL: out of memory). */
char *import_sequence_path(const char *pattern, long number);

#endif
