/* test_bake.c: baking samples voxel centres min + (i + 1/2) h, gives the
 * same bits (and the same df3 bytes) for 1 and 2 threads, reports progress
 * only from the calling thread, cancels cleanly, and refuses grids above
 * the allocation limit before allocating. */
#define _DEFAULT_SOURCE
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "wisp/wisp.h"

static wisp_context *ctx;

static wisp_volume *gas(void)
{
    wisp_volume *v;
    CHECK_OK(ctx, wisp_volume_create(ctx, "gas", &v));
    double lo[3] = {-1, -0.5, 0}, hi[3] = {1, 0.5, 2};
    CHECK_OK(ctx, wisp_volume_set_bounds(v, lo, hi, WISP_BOUNDS_BOX));
    CHECK_OK(ctx, wisp_volume_set_param(v, "seed", 11));
    CHECK_OK(ctx, wisp_volume_commit(v));
    return v;
}


typedef struct progress_log {
    pthread_t caller;
    int calls, wrong_thread, non_monotone, cancel_at;
    double last;
} progress_log;

static bool on_progress(void *user, double done)
{
    progress_log *p = user;
    if (!pthread_equal(pthread_self(), p->caller))
        p->wrong_thread++;
    if (done < p->last || done > 1.0)
        p->non_monotone++;
    p->last = done;
    p->calls++;
    return !(p->cancel_at && p->calls >= p->cancel_at);
}

static void test_centres_and_threads(void)
{
    wisp_volume *v = gas();
    const size_t nx = 24, ny = 13, nz = 17;
    wisp_grid *g1 = NULL, *g2 = NULL;
    progress_log log = {pthread_self(), 0, 0, 0, 0, 0.0};
    CHECK_OK(ctx, wisp_context_set_threads(ctx, 1));
    CHECK_OK(ctx, wisp_bake(v, nx, ny, nz, 0.5, on_progress, &log, &g1));
    CHECK_OK(ctx, wisp_context_set_threads(ctx, 2));
    CHECK_OK(ctx, wisp_bake(v, nx, ny, nz, 0.5, on_progress, &log, &g2));
    CHECK(log.calls >= 4 && log.wrong_thread == 0);
    CHECK(log.last == 1.0);
    if (!g1 || !g2)
        return;
    size_t dims[3];
    wisp_grid_dims(g1, dims);
    CHECK(dims[0] == nx && dims[1] == ny && dims[2] == nz);
    double lo[3], hi[3];
    wisp_grid_bounds(g1, lo, hi);
    CHECK(lo[0] == -1 && hi[2] == 2);
    const float *a = wisp_grid_data_const(g1), *b = wisp_grid_data_const(g2);
    CHECK(memcmp(a, b, nx * ny * nz * sizeof(float)) == 0);
    /* Voxel (i,j,k) holds the density at its centre, bit for bit. */
    int exact = 1;
    double sum = 0;
    for (size_t k = 0; k < nz; k++)
        for (size_t j = 0; j < ny; j++)
            for (size_t i = 0; i < nx; i++) {
                float x = (float)(-1 + (i + 0.5) * (2.0 / nx));
                float y = (float)(-0.5 + (j + 0.5) * (1.0 / ny));
                float z = (float)(0 + (k + 0.5) * (2.0 / nz));
                float d = wisp_volume_density(v, x, y, z, 0.5);
                float got = a[i + nx * (j + ny * k)];
                if (memcmp(&d, &got, sizeof d) != 0)
                    exact = 0;
                sum += d;
            }
    CHECK(exact);
    CHECK(sum > 0);

    /* The df3 files of the two grids are byte-identical. */
    char dir[] = "/tmp/wisp_test_bake_XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char p1[128], p2[128];
    snprintf(p1, sizeof p1, "%s/one.df3", dir);
    snprintf(p2, sizeof p2, "%s/two.df3", dir);
    wisp_df3_options o;
    wisp_df3_options_default(&o);
    o.scale = 8.0;
    o.pad = 2;
    CHECK_OK(ctx, wisp_grid_write_df3(g1, p1, &o));
    CHECK_OK(ctx, wisp_grid_write_df3(g2, p2, &o));
    size_t n1 = 0, n2 = 0;
    unsigned char *f1 = check_slurp(p1, &n1), *f2 = check_slurp(p2, &n2);
    CHECK(f1 && f2 && n1 == n2 && n1 == 6 + 2 * (nx + 4) * (ny + 4) * (nz + 4));
    if (f1 && f2 && n1 == n2)
        CHECK(memcmp(f1, f2, n1) == 0);
    free(f1);
    free(f2);
    unlink(p1);
    unlink(p2);
    rmdir(dir);

    /* bake_into gives the same values into a caller's buffer. */
    float *buf = malloc(nx * ny * nz * sizeof(float));
    CHECK_OK(ctx, wisp_bake_into(v, nx, ny, nz, 0.5, NULL, NULL, buf));
    CHECK(memcmp(buf, a, nx * ny * nz * sizeof(float)) == 0);
    free(buf);
    wisp_grid_destroy(g1);
    wisp_grid_destroy(g2);
    wisp_volume_destroy(v);
}

static void test_uniform_exact(void)
{
    wisp_volume *v;
    CHECK_OK(ctx, wisp_volume_create(ctx, "uniform", &v));
    CHECK_OK(ctx, wisp_volume_set_param(v, "density", 3.25));
    CHECK_OK(ctx, wisp_volume_commit(v));
    wisp_grid *g;
    CHECK_OK(ctx, wisp_bake(v, 5, 6, 7, 0, NULL, NULL, &g));
    int all = 1;
    for (size_t i = 0; i < 5 * 6 * 7; i++)
        if (wisp_grid_data(g)[i] != 3.25f)
            all = 0;
    CHECK(all);
    wisp_grid_destroy(g);
    wisp_volume_destroy(v);
}

static void test_cancel(void)
{
    wisp_volume *v = gas();
    CHECK_OK(ctx, wisp_context_set_threads(ctx, 2));
    /* Cancelled at the second report: the first between rows, or, when
     * the other thread took every row while thread 0 (the reporter) was
     * descheduled, the closing done = 1 (which also cancels). */
    progress_log log = {pthread_self(), 0, 0, 0, 2, 0.0};
    wisp_grid *g = (wisp_grid *)&log; /* must be reset to NULL */
    CHECK(wisp_bake(v, 64, 64, 64, 0, on_progress, &log, &g) == WISP_STATUS_CANCELLED);
    CHECK(g == NULL);
    CHECK(log.calls == 2 && log.wrong_thread == 0);
    CHECK(strstr(wisp_context_last_error(ctx), "cancel"));
    /* Into a buffer: no half grid is left, the buffer is zeros. */
    float *buf = malloc(64 * 64 * 64 * sizeof(float));
    for (size_t i = 0; i < 64 * 64 * 64; i++)
        buf[i] = -1.0f;
    log.calls = 0;
    log.last = 0;
    CHECK(wisp_bake_into(v, 64, 64, 64, 0, on_progress, &log, buf) == WISP_STATUS_CANCELLED);
    int zeros = 1;
    for (size_t i = 0; i < 64 * 64 * 64; i++)
        if (buf[i] != 0.0f)
            zeros = 0;
    CHECK(zeros);
    free(buf);
    /* Cancelling at the first report (done = 0) also works. */
    log.calls = 0;
    log.cancel_at = 1;
    log.last = 0;
    CHECK(wisp_bake(v, 8, 8, 8, 0, on_progress, &log, &g) == WISP_STATUS_CANCELLED && g == NULL);
    wisp_volume_destroy(v);
}

static void test_limits(void)
{
    wisp_volume *v = gas();
    wisp_grid *g = NULL;
    /* 10^15 voxels: refused at once (no allocation is attempted: this test
     * would take the machine down otherwise). */
    CHECK(wisp_bake(v, 100000, 100000, 100000, 0, NULL, NULL, &g) == WISP_STATUS_OUT_OF_MEMORY);
    CHECK(g == NULL);
    const char *msg = wisp_context_last_error(ctx);
    CHECK(strstr(msg, "4000000000000000 bytes") && strstr(msg, "limit"));
    /* A product that overflows size_t. */
    CHECK(wisp_bake(v, SIZE_MAX / 2, 4, 4, 0, NULL, NULL, &g) == WISP_STATUS_OUT_OF_MEMORY);
    CHECK(wisp_grid_create(ctx, SIZE_MAX / 2, 4, 4, &g) == WISP_STATUS_OUT_OF_MEMORY && !g);
    CHECK(wisp_grid_byte_size(SIZE_MAX / 2, 4, 4) == 0);
    CHECK(wisp_grid_byte_size(2, 3, 4) == 96);
    /* WISP_MAX_ALLOC lowers the limit: 100^3 floats = 4 MB > 1 MB. */
    setenv("WISP_MAX_ALLOC", "1000000", 1);
    CHECK(wisp_bake(v, 100, 100, 100, 0, NULL, NULL, &g) == WISP_STATUS_OUT_OF_MEMORY);
    msg = wisp_context_last_error(ctx);
    CHECK(strstr(msg, "4000000 bytes") && strstr(msg, "1000000 bytes"));
    CHECK(wisp_grid_create(ctx, 100, 100, 100, &g) == WISP_STATUS_OUT_OF_MEMORY);
    CHECK_OK(ctx, wisp_grid_create(ctx, 50, 50, 50, &g)); /* 500 kB fits */
    wisp_grid_destroy(g);
    unsetenv("WISP_MAX_ALLOC");
    /* Bad resolutions and uncommitted volumes. */
    CHECK(wisp_bake(v, 0, 4, 4, 0, NULL, NULL, &g) == WISP_STATUS_INVALID_ARGUMENT);
    wisp_volume *u;
    CHECK_OK(ctx, wisp_volume_create(ctx, "uniform", &u));
    CHECK(wisp_bake(u, 4, 4, 4, 0, NULL, NULL, &g) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "not committed"));
    wisp_volume_destroy(u);
    wisp_volume_destroy(v);
}

/* A grid of many report intervals (64^3 = 4096 rows of 64, a report about
 * every 2^16 voxels = 1024 rows), and a cloud whose rows differ in cost
 * (empty rows are culled early), baked by rows taken from a shared counter:
 * the same bits for 1, 2 and 3 threads, progress only from the caller,
 * monotone, with intermediate reports and 1.0 last. */
static void test_rows_and_reports(void)
{
    wisp_volume *v;
    CHECK_OK(ctx, wisp_volume_create(ctx, "cloud", &v));
    wisp_primitive p;
    memset(&p, 0, sizeof p);
    p.size = sizeof p;
    p.type = WISP_PRIM_SPHERE;
    p.center[0] = 0.3;
    p.radius = 0.45;
    CHECK_OK(ctx, wisp_volume_add_primitive(v, &p));
    CHECK_OK(ctx, wisp_volume_commit(v));
    const size_t n = 64, voxels = n * n * n;
    wisp_grid *g[3] = {NULL, NULL, NULL};
    for (int t = 0; t < 3; t++) {
        progress_log log = {pthread_self(), 0, 0, 0, 0, 0.0};
        CHECK_OK(ctx, wisp_context_set_threads(ctx, t + 1));
        CHECK_OK(ctx, wisp_bake(v, n, n, n, 0.0, on_progress, &log, &g[t]));
        CHECK(log.wrong_thread == 0 && log.non_monotone == 0);
        CHECK(log.last == 1.0);
        /* One thread: 0, after 1024, 2048 and 3072 rows, 1.  With more,
         * the caller reports only between its own rows, so it may skip
         * reports (even all between 0 and 1, if the scheduler starves it),
         * never add one. */
        if (t == 0)
            CHECK(log.calls == 5);
        else
            CHECK(log.calls >= 2 && log.calls <= 5);
    }
    if (g[0] && g[1] && g[2]) {
        const float *a = wisp_grid_data_const(g[0]);
        CHECK(memcmp(a, wisp_grid_data_const(g[1]), voxels * sizeof(float)) == 0);
        CHECK(memcmp(a, wisp_grid_data_const(g[2]), voxels * sizeof(float)) == 0);
        size_t nonzero = 0;
        for (size_t i = 0; i < voxels; i++)
            nonzero += a[i] > 0.0f;
        CHECK(nonzero > 0 && nonzero < voxels / 2); /* a puff, not a fill */
    }
    for (int t = 0; t < 3; t++)
        wisp_grid_destroy(g[t]);
    wisp_volume_destroy(v);
}

int main(void)
{
    wisp_context_create(&ctx);
    test_centres_and_threads();
    test_uniform_exact();
    test_cancel();
    test_rows_and_reports();
    test_limits();
    wisp_context_destroy(ctx);
    return check_summary();
}
