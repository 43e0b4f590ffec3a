/* fuzz_brick.c: the brick reader of `wisp merge` on arbitrary bytes.
 *
 * The bytes go to a file (the reader's only input is a path), then
 * wisp_brick_read, whose success must agree with native/src/io/brick.c's
 * layout: the size is exactly the 224-byte header plus the slab's floats,
 * the slab is the z range brick K of N gives, every value is finite and
 * >= 0.  A brick that read back is written again and must come back with
 * the same bytes; a brick 1 of 1 also merges alone into its whole grid. */
#include "fuzz_common.h"

#include <math.h>
#include <string.h>

static char in_path[600], out_path[600];

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_limit_memory();
    snprintf(in_path, sizeof in_path, "%s/in.wbrick", fuzz_tmpdir());
    snprintf(out_path, sizeof out_path, "%s/out.wbrick", fuzz_tmpdir());
    return 0;
}

static unsigned char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *buf = malloc(len > 0 ? (size_t)len : 1);
    *n = buf && len >= 0 ? fread(buf, 1, (size_t)len, f) : 0;
    fclose(f);
    return buf;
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
    wisp_brick_info b = {.size = sizeof b};
    wisp_grid *slab = NULL;
    wisp_status s = wisp_brick_read(ctx, in_path, &b, &slab);
    FUZZ_ASSERT_MESSAGE(ctx, s);
    fuzz_log(ctx, "wisp_brick_read", s);
    if (s == WISP_STATUS_OK) {
        size_t z0, z1, dims[3];
        FUZZ_ASSERT(wisp_brick_range(ctx, b.dims[2], b.index, b.count, &z0, &z1) == WISP_STATUS_OK);
        FUZZ_ASSERT(z0 == b.z0 && z1 == b.z1 && z0 < z1);
        wisp_grid_dims(slab, dims);
        FUZZ_ASSERT(dims[0] == b.dims[0] && dims[1] == b.dims[1] && dims[2] == z1 - z0);
        size_t n = dims[0] * dims[1] * dims[2];
        FUZZ_ASSERT(size == 224 + 4 * n);
        const float *v = wisp_grid_data_const(slab);
        for (size_t i = 0; i < n; i++)
            FUZZ_ASSERT(v[i] >= 0.0f && isfinite(v[i]));
        FUZZ_ASSERT(wisp_brick_write(ctx, out_path, &b, v) == WISP_STATUS_OK);
        size_t m = 0;
        unsigned char *back = slurp(out_path, &m);
        /* The names are NUL-padded when written: bytes after a name's NUL may differ. */
        FUZZ_ASSERT(back && m == size && memcmp(back + 216, data + 216, size - 216) == 0 &&
                    memcmp(back, data, 120) == 0);
        free(back);
        if (b.count == 1) {
            const char *paths[1] = {in_path};
            wisp_grid *g = NULL;
            wisp_status ms = wisp_brick_merge(ctx, paths, 1, NULL, &g);
            FUZZ_ASSERT(ms == WISP_STATUS_OK);
            size_t gd[3];
            wisp_grid_dims(g, gd);
            FUZZ_ASSERT(gd[0] == b.dims[0] && gd[1] == b.dims[1] && gd[2] == b.dims[2]);
            FUZZ_ASSERT(memcmp(wisp_grid_data_const(g), v, n * sizeof(float)) == 0);
            wisp_grid_destroy(g);
        }
    }
    wisp_grid_destroy(slab);
    wisp_context_destroy(ctx);
    return 0;
}
