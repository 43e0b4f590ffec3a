/* fuzz_common.h: what the three libFuzzer targets share.
 *
 * Each target is LLVMFuzzerTestOneInput over one hostile input surface of
 * the public API.  A target aborts (FUZZ_ASSERT) when a documented contract
 * of wisp.h is broken, so libFuzzer reports it like a crash:
 *   - a failing call leaves a message on the context;
 *   - wisp_volume_density() is >= 0 and finite for any point;
 *   - a successful call's outputs are well formed (dims, finite values).
 * The same files are built with fuzz_replay.c's main() in every build, so the
 * seed corpus and each saved crash (regressions/) replay as ordinary tests. */
#ifndef WISP_FUZZ_COMMON_H
#define WISP_FUZZ_COMMON_H

#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <unistd.h>

#include <wisp/wisp.h>

#define FUZZ_ASSERT(cond)                                                                 \
    do {                                                                                  \
        if (!(cond)) {                                                                    \
            fprintf(stderr, "%s:%d: fuzz invariant broken: %s\n", __FILE__, __LINE__, #cond); \
            abort();                                                                      \
        }                                                                                 \
    } while (0)

/* A failed call must say why: a clear message. */
#define FUZZ_ASSERT_MESSAGE(ctx, status)                                                  \
    do {                                                                                  \
        if ((status) != WISP_STATUS_OK && !wisp_context_last_error(ctx)[0]) {             \
            fprintf(stderr, "%s:%d: status %d (%s) with an empty message\n", __FILE__,     \
                    __LINE__, (int)(status), wisp_status_string(status));                  \
            abort();                                                                      \
        }                                                                                 \
    } while (0)

/* With WISP_FUZZ_VERBOSE set (replays), each call's status and message. */
static inline void fuzz_log(wisp_context *ctx, const char *what, wisp_status s)
{
    if (getenv("WISP_FUZZ_VERBOSE"))
        fprintf(stderr, "  %s: %s%s%s\n", what, wisp_status_string(s), s ? ": " : "",
                s ? wisp_context_last_error(ctx) : "");
}

/* Keeps the library's allocation ceiling (wisp_alloc_limit, WISP_MAX_ALLOC)
 * below libFuzzer's -malloc_limit_mb, so that a "too big" input is refused
 * by wisp's own check and not reported as an out-of-memory by the fuzzer. */
static inline void fuzz_limit_memory(void) { setenv("WISP_MAX_ALLOC", "268435456", 0); }

/* The process's private folder (mkdtemp), removed with its files at exit.
 * In /dev/shm when there is one (unless WISP_FUZZ_TMPDIR names another
 * folder): every file wisp writes is fsynced before its rename
 * (atomic_file.c), which on a disk made the round-trip targets 40 times
 * slower (125 PFM inputs a second instead of 5500); on tmpfs it is free. */
static char fuzz_dir[512];

static void fuzz_remove_tmpdir(void)
{
    DIR *d = opendir(fuzz_dir);
    if (d) {
        struct dirent *e;
        char path[1024];
        while ((e = readdir(d)) != NULL)
            if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
                snprintf(path, sizeof path, "%s/%s", fuzz_dir, e->d_name);
                unlink(path);
            }
        closedir(d);
    }
    rmdir(fuzz_dir);
}

static inline const char *fuzz_tmpdir(void)
{
    if (!fuzz_dir[0]) {
        const char *base = getenv("WISP_FUZZ_TMPDIR");
        if (!base || !*base)
            base = access("/dev/shm", W_OK | X_OK) == 0 ? "/dev/shm" : getenv("TMPDIR");
        snprintf(fuzz_dir, sizeof fuzz_dir, "%s/wisp-fuzz-XXXXXX", base && *base ? base : "/tmp");
        if (!mkdtemp(fuzz_dir)) {
            perror("mkdtemp");
            abort();
        }
        atexit(fuzz_remove_tmpdir);
    }
    return fuzz_dir;
}

/* Writes n bytes to path; aborts on failure (the harness's own I/O). */
static inline void fuzz_write_file(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f || (n && fwrite(data, 1, n, f) != n) || fclose(f) != 0) {
        perror(path);
        abort();
    }
}

/* A small valid df3: nx*ny*nz 8-bit voxels, value (i*37) mod 256. */
static inline void fuzz_write_small_df3(const char *path, unsigned nx, unsigned ny, unsigned nz)
{
    size_t n = (size_t)nx * ny * nz;
    unsigned char *b = malloc(6 + n);
    if (!b)
        abort();
    b[0] = (unsigned char)(nx >> 8), b[1] = (unsigned char)nx;
    b[2] = (unsigned char)(ny >> 8), b[3] = (unsigned char)ny;
    b[4] = (unsigned char)(nz >> 8), b[5] = (unsigned char)nz;
    for (size_t i = 0; i < n; i++)
        b[6 + i] = (unsigned char)((i * 37) & 255);
    fuzz_write_file(path, b, 6 + n);
    free(b);
}

/* Density of a committed volume at (x, y, z): must be >= 0 and finite. */
static inline void fuzz_check_density(const wisp_volume *v, double x, double y, double z, double t)
{
    float d = wisp_volume_density(v, x, y, z, t);
    if (!(d >= 0.0f) || !isfinite(d)) {
        fprintf(stderr, "density(%.17g, %.17g, %.17g, t=%.17g) = %g (model %s)\n", x, y, z, t,
                (double)d, wisp_volume_model(v));
        abort();
    }
}

/* Probes a committed volume at its centre, corners, faces and outside, then
 * bakes a 2x2x2 grid single-threaded (the bake's sampling code is the same
 * at any size, and eight values cost a third of 27); every value must be
 * >= 0 and finite. */
static inline void fuzz_probe_volume(wisp_context *ctx, const wisp_volume *v, double t)
{
    double lo[3], hi[3];
    wisp_volume_get_bounds(v, lo, hi);
    static const double f[] = {-0.5, 0.0, 0.25, 0.5, 0.999999, 1.0, 1.5};
    for (size_t a = 0; a < 7; a += 2)
        for (size_t b = 1; b < 7; b += 2)
            for (size_t c = 0; c < 7; c += 3)
                fuzz_check_density(v, lo[0] + f[a] * (hi[0] - lo[0]), lo[1] + f[b] * (hi[1] - lo[1]),
                                   lo[2] + f[c] * (hi[2] - lo[2]), t);
    /* Non-finite query points are checked once, in
     * tests/native/test_reliability_api.c, not on every fuzz input. */
    float xs[4] = {(float)lo[0], (float)(0.5 * (lo[0] + hi[0])), (float)hi[0], (float)(lo[0] - 1)};
    float ys[4] = {(float)lo[1], (float)(0.5 * (lo[1] + hi[1])), (float)hi[1], (float)lo[1]};
    float zs[4] = {(float)lo[2], (float)(0.5 * (lo[2] + hi[2])), (float)hi[2], (float)hi[2]};
    float out[4];
    wisp_volume_density_batch(v, 4, xs, ys, zs, (float)t, out);
    for (int i = 0; i < 4; i++)
        FUZZ_ASSERT(out[i] >= 0.0f && isfinite(out[i]));
    float grid[8];
    wisp_status s = wisp_bake_into(v, 2, 2, 2, t, NULL, NULL, grid);
    FUZZ_ASSERT_MESSAGE(ctx, s);
    if (s == WISP_STATUS_OK)
        for (int i = 0; i < 8; i++)
            FUZZ_ASSERT(grid[i] >= 0.0f && isfinite(grid[i]));
}

#endif
