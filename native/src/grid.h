/* grid.h: the wisp_grid object (a dense float grid, x fastest, with the
 * world bounds it covers) and its internal allocator, shared by bake.c,
 * df3.c, api_grid.c and the VDB reader/writer. */
#ifndef WISP_GRID_H
#define WISP_GRID_H

#include <stddef.h>
#include "wisp/wisp.h"

#ifdef __cplusplus
extern "C" {
#endif

struct wisp_grid {
    wisp_context *ctx;
    size_t dims[3];
    double min[3], max[3];
    float *data; /* dims[0]*dims[1]*dims[2] floats (at least one allocated) */
};

/* Allocates a zero-filled grid with bounds [0,1]^3.  A zero dimension is
 * allowed (an empty grid, as a df3 with a zero size).  Fails with
 * WISP_STATUS_OUT_OF_MEMORY, naming what and the bytes asked against
 * wisp_alloc_limit(), when the product overflows or exceeds the limit;
 * `what` names the caller's object in that message ("grid", "bake", a path). */
wisp_status grid_alloc(wisp_context *ctx, size_t nx, size_t ny, size_t nz, const char *what,
                       wisp_grid **out);

/* Checks that an nx*ny*nz float grid fits wisp_alloc_limit() without
 * allocating; *bytes gets its size.  Same messages as grid_alloc. */
wisp_status grid_check_size(wisp_context *ctx, size_t nx, size_t ny, size_t nz, const char *what,
                            size_t *bytes);

/* Voxels along the longest side of a baked volume when nothing else is
 * asked: the POV-Ray export's default (wisp_pov_options.res) and the pov37
 * density cache's (march_cache.h), which must agree so that wisp and
 * POV-Ray read the same voxels. */
#define GRID_DEFAULT_RES 64

/* The grid size for bounds bmin..bmax: res voxels along the longest side,
 * the others in proportion, rounded to nearest (at least 1).  The export
 * and the density cache both bake with it. */
void grid_dims_for_res(const double bmin[3], const double bmax[3], int res, size_t n[3]);

#ifdef __cplusplus
}
#endif

#endif
