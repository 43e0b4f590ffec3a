/* api_brick.c: the brick files of split bakes and renders (wisp.h,
 * "Bricks"): thin wrappers over io/brick.c that read and write the
 * caller's wisp_brick_info by its size (struct_size.h). */
#include "brick.h"
#include "struct_size.h"

wisp_status wisp_brick_range(wisp_context *ctx, size_t nz, int index, int count, size_t *z0,
                             size_t *z1)
{
    return brick_range(ctx, nz, index, count, z0, z1);
}

/* A caller's record to be written: its size must be one this library
 * knows, checked before any file is touched. */
static wisp_status check_out(wisp_context *ctx, const wisp_brick_info *info)
{
    if (info && info->size != sizeof *info)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "wisp_brick_info: size %zu is not a known size of the struct (%zu..%zu "
                         "bytes): set it to sizeof(wisp_brick_info)",
                         info->size, sizeof *info, sizeof *info);
    return WISP_STATUS_OK;
}

wisp_status wisp_brick_write(wisp_context *ctx, const char *path, const wisp_brick_info *info,
                             const float *data)
{
    if (!info)
        return brick_write(ctx, path, NULL, data);
    wisp_brick_info in = {.size = sizeof in};
    wisp_status s = struct_size_read(ctx, "wisp_brick_info", &in, sizeof in, info, sizeof in);
    return s ? s : brick_write(ctx, path, &in, data);
}

wisp_status wisp_brick_read(wisp_context *ctx, const char *path, wisp_brick_info *info,
                            wisp_grid **slab)
{
    wisp_status s = check_out(ctx, info);
    if (s || !info)
        return s ? s : brick_read(ctx, path, NULL, slab);
    wisp_brick_info got;
    s = brick_read(ctx, path, &got, slab);
    return s ? s : struct_size_write(ctx, "wisp_brick_info", info, &got, sizeof got, sizeof got);
}

wisp_status wisp_brick_merge(wisp_context *ctx, const char *const *paths, size_t count,
                             wisp_brick_info *info, wisp_grid **out)
{
    wisp_status s = check_out(ctx, info);
    if (s)
        return s;
    wisp_brick_info got;
    s = brick_merge(ctx, paths, count, info ? &got : NULL, out);
    return s || !info ? s
                      : struct_size_write(ctx, "wisp_brick_info", info, &got, sizeof got,
                                          sizeof got);
}
