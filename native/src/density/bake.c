/* bake.c: samples a committed volume's density at the centre of every
 * voxel of a grid over its bounds (voxel (i,j,k) centre = min + (i + 1/2) h,
 * h = (max - min) / n per axis).
 *
 * Determinism: every voxel is computed on its own from its indices, so the
 * grid is the same bits for any thread count, and a slab of z layers
 * (wisp_bake_slab, a brick of docs/scale-out.md) is the same bits as those
 * layers of the whole grid.  Threads: one OpenMP region
 * in which each thread takes x-rows from a shared counter; the calling
 * thread (and only it) reports progress between its rows and may cancel
 * (STYLE.md 12). */
#include <math.h>
#include <omp.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "context.h"
#include "density.h"
#include "density_util.h"
#include "grid.h"
#include "volume.h"

/* The x-coordinates of a row are the same for every row: computed once.
 * Rows go through the model's batch form, which equals per-point density
 * bit for bit. */
static void bake_row(const wisp_volume *v, size_t nx, const float *xs, float y, float z, float t,
                     float *ys, float *zs, float *out)
{
    for (size_t i = 0; i < nx; i++) {
        ys[i] = y;
        zs[i] = z;
    }
    volume_density_batch(v, nx, xs, ys, zs, t, out);
}

/* Floats per cache line (64 bytes on every target wisp runs on). */
#define BAKE_LINE_FLOATS 16

static wisp_status bake_checks(const wisp_volume *v, size_t nx, size_t ny, size_t nz, double t)
{
    if (!v)
        return WISP_STATUS_INVALID_ARGUMENT;
    if (!v->committed)
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "bake: the %s volume is not committed (call wisp_volume_commit first)",
                         v->model->name);
    if (nx == 0 || ny == 0 || nz == 0)
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "bake: resolution %zu x %zu x %zu: every axis needs at least 1 voxel", nx,
                         ny, nz);
    if (!isfinite(t))
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT, "bake: time %g is not finite", t);
    return WISP_STATUS_OK;
}

/* The bake proper; zero_on_cancel clears the caller's buffer so that a
 * cancelled bake_into leaves no half grid (wisp_bake frees its grid
 * instead, which is much faster than touching every page of it). */
static wisp_status bake_run(const wisp_volume *v, size_t nx, size_t ny, size_t nz, size_t z0,
                            size_t z1, double t, wisp_progress_fn progress, void *user, float *out,
                            int zero_on_cancel)
{
    wisp_status s = bake_checks(v, nx, ny, nz, t);
    if (s != WISP_STATUS_OK)
        return s;
    if (!(z0 < z1 && z1 <= nz))
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "bake: z layers %zu..%zu are not a slab of a grid with %zu layers", z0, z1,
                         nz);
    size_t bytes;
    s = grid_check_size(v->ctx, nx, ny, z1 - z0, "bake", &bytes);
    if (s != WISP_STATUS_OK)
        return s;
    if (!out)
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT, "bake: output buffer is NULL");

    const double lo[3] = {v->bounds.min.x, v->bounds.min.y, v->bounds.min.z};
    const double hi[3] = {v->bounds.max.x, v->bounds.max.y, v->bounds.max.z};
    const double h[3] = {(hi[0] - lo[0]) / (double)nx, (hi[1] - lo[1]) / (double)ny,
                         (hi[2] - lo[2]) / (double)nz};
    const int threads = wisp_thread_count(v->ctx);
    /* Per-thread row buffers (y, z; the x coordinates are shared and
     * read-only), each padded to whole cache lines and line-aligned, so
     * that no two threads write into one line. */
    size_t stride = (2 * nx + BAKE_LINE_FLOATS - 1) / BAKE_LINE_FLOATS * BAKE_LINE_FLOATS;
    size_t scratch_bytes;
    if (stride < nx || __builtin_mul_overflow(stride, (size_t)threads * sizeof(float), &scratch_bytes))
        return wisp_fail(v->ctx, WISP_STATUS_OUT_OF_MEMORY, "bake: rows of %zu voxels too long", nx);
    float *xs = malloc(nx * sizeof(float));
    float *scratch = aligned_alloc(BAKE_LINE_FLOATS * sizeof(float), scratch_bytes);
    if (!xs || !scratch) {
        free(xs);
        free(scratch);
        return wisp_fail(v->ctx, WISP_STATUS_OUT_OF_MEMORY, "bake: out of memory for row buffers");
    }
    for (size_t i = 0; i < nx; i++)
        xs[i] = (float)(lo[0] + ((double)i + 0.5) * h[0]);

    /* One parallel region for the whole grid: each thread takes the next
     * few rows from a shared counter until none are left, so no thread
     * waits for another except once at the end.  (A region per chunk of
     * rows, as before, put a barrier after every chunk: on a loaded machine
     * every chunk then waited for whichever thread the scheduler had
     * paused, and 2 threads ran slower than 1.)  The calling thread (thread
     * 0 of the team) reports progress about every 2^16 voxels, between its
     * rows, and a cancel stops every thread before its next rows (a few
     * rows' time: well under a millisecond).  The order of the rows never
     * changes a value. */
    const size_t rows_total = ny * (z1 - z0);
    const size_t report_rows = ((size_t)1 << 16) / nx > 0 ? ((size_t)1 << 16) / nx : 1;
    const size_t grab = nx >= 256 ? 1 : 256 / nx; /* rows per take: short rows in bunches */
    const float tf = (float)t;
    atomic_size_t next_row = 0, rows_done = 0;
    atomic_int stop = 0;
    int cancelled = 0;
    if (progress && !progress(user, 0.0))
        cancelled = 1;
    if (!cancelled) {
#pragma omp parallel num_threads(threads)
        {
            const int me = omp_get_thread_num();
            float *buf = scratch + (size_t)me * stride;
            size_t reported = 0;
            while (!atomic_load_explicit(&stop, memory_order_relaxed)) {
                size_t r0 = atomic_fetch_add_explicit(&next_row, grab, memory_order_relaxed);
                if (r0 >= rows_total)
                    break;
                size_t r1 = r0 + grab < rows_total ? r0 + grab : rows_total;
                for (size_t row = r0; row < r1; row++) {
                    size_t j = row % ny, k = z0 + row / ny;
                    float y = (float)(lo[1] + ((double)j + 0.5) * h[1]);
                    float z = (float)(lo[2] + ((double)k + 0.5) * h[2]);
                    bake_row(v, nx, xs, y, z, tf, buf, buf + nx, out + row * nx);
                }
                size_t done = atomic_fetch_add(&rows_done, r1 - r0) + (r1 - r0);
                if (me == 0 && progress && done - reported >= report_rows && done < rows_total) {
                    reported = done;
                    if (!progress(user, (double)done / (double)rows_total))
                        atomic_store(&stop, 1);
                }
            }
        }
        cancelled = atomic_load(&stop);
        if (!cancelled && progress && !progress(user, 1.0))
            cancelled = 1;
    }
    free(xs);
    free(scratch);
    if (cancelled) {
        /* No partial output: the caller's buffer holds zeros, not half a
         * grid. */
        if (zero_on_cancel)
            memset(out, 0, bytes);
        return wisp_fail(v->ctx, WISP_STATUS_CANCELLED, "bake: cancelled by the progress callback");
    }
    return WISP_STATUS_OK;
}

wisp_status volume_bake_into(const wisp_volume *v, size_t nx, size_t ny, size_t nz, double t,
                             wisp_progress_fn progress, void *user, float *out)
{
    return bake_run(v, nx, ny, nz, 0, nz, t, progress, user, out, 1);
}

wisp_status volume_bake_slab(const wisp_volume *v, size_t nx, size_t ny, size_t nz, size_t z0,
                             size_t z1, double t, wisp_progress_fn progress, void *user, float *out)
{
    return bake_run(v, nx, ny, nz, z0, z1, t, progress, user, out, 1);
}

wisp_status volume_bake(const wisp_volume *v, size_t nx, size_t ny, size_t nz, double t,
                        wisp_progress_fn progress, void *user, wisp_grid **out)
{
    if (!out)
        return v ? wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT, "bake: out is NULL")
                 : WISP_STATUS_INVALID_ARGUMENT;
    *out = NULL;
    wisp_status s = bake_checks(v, nx, ny, nz, t);
    if (s != WISP_STATUS_OK)
        return s;
    wisp_grid *g;
    s = grid_alloc(v->ctx, nx, ny, nz, "bake", &g);
    if (s != WISP_STATUS_OK)
        return s;
    s = bake_run(v, nx, ny, nz, 0, nz, t, progress, user, g->data, 0);
    if (s != WISP_STATUS_OK) {
        grid_destroy(g);
        return s;
    }
    volume_get_bounds(v, g->min, g->max);
    /* the grid is in the volume's own frame: keep its placement */
    if (v->xf.active) {
        g->has_xform = 1;
        memcpy(g->xform, v->xf.m, sizeof g->xform);
    }
    *out = g;
    return WISP_STATUS_OK;
}
