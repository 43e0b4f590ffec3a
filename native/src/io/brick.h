/* brick.h: brick files of split bakes and renders and their merge
 * (brick.c), one function for each wisp_brick_* call of wisp.h with the
 * same contract: wisp.h is their manual. */
#ifndef WISP_BRICK_H
#define WISP_BRICK_H

#include "wisp/wisp.h"

wisp_status brick_range(wisp_context *ctx, size_t nz, int index, int count, size_t *z0,
                        size_t *z1);
wisp_status brick_write(wisp_context *ctx, const char *path, const wisp_brick_info *info,
                        const float *data);
wisp_status brick_read(wisp_context *ctx, const char *path, wisp_brick_info *info,
                       wisp_grid **slab);
wisp_status brick_merge(wisp_context *ctx, const char *const *paths, size_t count,
                        wisp_brick_info *info, wisp_grid **out);

#endif
