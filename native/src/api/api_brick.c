/* api_brick.c: the brick files of split bakes and renders (wisp.h,
 * "Bricks"): thin wrappers over io/brick.c. */
#include "brick.h"

wisp_status wisp_brick_range(wisp_context *ctx, size_t nz, int index, int count, size_t *z0,
                             size_t *z1)
{
    return brick_range(ctx, nz, index, count, z0, z1);
}

wisp_status wisp_brick_write(wisp_context *ctx, const char *path, const wisp_brick_info *info,
                             const float *data)
{
    return brick_write(ctx, path, info, data);
}

wisp_status wisp_brick_read(wisp_context *ctx, const char *path, wisp_brick_info *info,
                            wisp_grid **slab)
{
    return brick_read(ctx, path, info, slab);
}

wisp_status wisp_brick_merge(wisp_context *ctx, const char *const *paths, size_t count,
                             wisp_brick_info *info, wisp_grid **out)
{
    return brick_merge(ctx, paths, count, info, out);
}
