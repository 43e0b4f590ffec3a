/* fuzz_vdb.c: the .vdb reader (wisp_grid_read_vdb: vdb_loader.c opening the
 * OpenVDB module io_vdb.cpp, whose pre-flight check walks the file's layout
 * before OpenVDB's own reader, with all of OpenVDB's checks, reads it) on
 * arbitrary bytes.
 *
 * The bytes go to a file (the reader takes a path).  FUZZ_VDB_MODULE, set
 * by the build, is the module compiled with the fuzzer's instrumentation;
 * it is handed to the loader as WISP_VDB_MODULE unless the environment
 * already names one.  Contracts checked:
 *   - the module loads (else every input would test only the refusal);
 *   - a failure has a message and leaves no grid;
 *   - a grid read has every dimension at least 1 and its bounds in order;
 *   - a grid with finite values and bounds is given to the "grid" model,
 *     committed and probed (density >= 0 and finite), then written as .vdb
 *     and re-read: that succeeds unless every voxel is 0 (zeros are
 *     OpenVDB's background, so the re-read's active box can only shrink).
 * The last two only for grids of at most FUZZ_VDB_DENSE_MAX voxels: a file
 * of two leaves far apart is a dense box of 10^6 voxels or more, which the
 * model and the writer (OpenVDB's copyFromDense, instrumented here) take
 * seconds over, and their handling of big grids is the unit tests' and the
 * CLI tests' job; here it is the reader's. */
#include "fuzz_common.h"

#define FUZZ_VDB_DENSE_MAX ((size_t)1 << 16) /* 40^3 voxels */

static char in_path[600], out_path[600];

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    /* A 10 kB file's tiles can make a dense box of 10^8 voxels: above
     * 1 MiB the reader's refusal (the memory limit, named) is what such
     * files test, not a 400 MB copy under the sanitizers and the coverage
     * callbacks of every voxel loop. */
    setenv("WISP_MAX_ALLOC", "1048576", 0);
    fuzz_limit_memory();
#ifdef FUZZ_VDB_MODULE
    setenv("WISP_VDB_MODULE", FUZZ_VDB_MODULE, 0);
#endif
    if (!wisp_has_openvdb()) {
        wisp_context *ctx = NULL;
        wisp_grid *g = NULL;
        if (wisp_context_create(&ctx) == WISP_STATUS_OK)
            wisp_grid_read_vdb(ctx, "-", &g); /* the message says why */
        fprintf(stderr, "fuzz_vdb: the OpenVDB module does not load: %s\n",
                ctx ? wisp_context_last_error(ctx) : "");
        abort();
    }
    snprintf(in_path, sizeof in_path, "%s/in.vdb", fuzz_tmpdir());
    snprintf(out_path, sizeof out_path, "%s/out.vdb", fuzz_tmpdir());
    return 0;
}

static int all_finite(const float *v, size_t n, int *any_nonzero)
{
    *any_nonzero = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v[i]))
            return 0;
        if (v[i] != 0.0f)
            *any_nonzero = 1;
    }
    return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!in_path[0])
        LLVMFuzzerInitialize(NULL, NULL);
    fuzz_write_file(in_path, data, size);
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK)
        return 0;
    wisp_context_set_threads(ctx, 1);
    wisp_grid *g = NULL;
    wisp_status s = wisp_grid_read_vdb(ctx, in_path, &g);
    FUZZ_ASSERT_MESSAGE(ctx, s);
    fuzz_log(ctx, "wisp_grid_read_vdb", s);
    FUZZ_ASSERT((s == WISP_STATUS_OK) == (g != NULL));
    if (s == WISP_STATUS_OK) {
        size_t d[3];
        double lo[3], hi[3];
        wisp_grid_dims(g, d);
        wisp_grid_bounds(g, lo, hi);
        int bounded = 1;
        for (int a = 0; a < 3; a++) {
            FUZZ_ASSERT(d[a] >= 1);
            FUZZ_ASSERT(!(hi[a] < lo[a]));
            bounded &= isfinite(lo[a]) && isfinite(hi[a]) && hi[a] > lo[a];
        }
        int nonzero = 0;
        size_t n = d[0] * d[1] * d[2];
        if (bounded && n <= FUZZ_VDB_DENSE_MAX && all_finite(wisp_grid_data_const(g), n, &nonzero)) {
            wisp_volume *vol = NULL;
            if (wisp_volume_create(ctx, "grid", &vol) == WISP_STATUS_OK) {
                wisp_status gs = wisp_volume_set_grid(vol, d[0], d[1], d[2], wisp_grid_data_const(g));
                FUZZ_ASSERT_MESSAGE(ctx, gs);
                if (gs == WISP_STATUS_OK) {
                    gs = wisp_volume_set_bounds(vol, lo, hi, WISP_BOUNDS_BOX);
                    FUZZ_ASSERT_MESSAGE(ctx, gs);
                }
                if (gs == WISP_STATUS_OK) {
                    wisp_status c = wisp_volume_commit(vol);
                    FUZZ_ASSERT_MESSAGE(ctx, c);
                    if (c == WISP_STATUS_OK)
                        fuzz_probe_volume(ctx, vol, 0.0);
                }
                wisp_volume_destroy(vol);
            }
            wisp_status w = wisp_grid_write_vdb(g, out_path);
            FUZZ_ASSERT_MESSAGE(ctx, w);
            if (w == WISP_STATUS_OK) {
                wisp_grid *back = NULL;
                wisp_status r = wisp_grid_read_vdb(ctx, out_path, &back);
                FUZZ_ASSERT_MESSAGE(ctx, r);
                FUZZ_ASSERT(r == WISP_STATUS_OK || !nonzero);
                if (r == WISP_STATUS_OK) {
                    size_t bd[3];
                    wisp_grid_dims(back, bd);
                    for (int a = 0; a < 3; a++)
                        FUZZ_ASSERT(bd[a] <= d[a]);
                }
                wisp_grid_destroy(back);
            }
        }
    }
    wisp_grid_destroy(g);
    wisp_context_destroy(ctx);
    return 0;
}
