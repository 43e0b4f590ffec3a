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

/* How a grid's values are read between and beyond its samples: a property
 * of the data, decided by where it came from (density_grid.c does the
 * arithmetic, docs/models.md the rules).
 *   GRID_SAMPLE_POV_DF3: as POV-Ray 3.7 reads a df3 (sample i at i/N of the
 *     bounds, the last cell wrapping to the first, 0 outside the half-open
 *     box): df3 files and wisp_volume_set_grid;
 *   GRID_SAMPLE_VDB_BOX: as OpenVDB reads a grid (sample i at the voxel
 *     centre min + (i + 1/2) h, OpenVDB's tools::BoxSampler or PointSampler
 *     between them, the grid's background beyond the dense block): .vdb
 *     files. */
typedef enum grid_sampling {
    GRID_SAMPLE_POV_DF3 = 0,
    GRID_SAMPLE_VDB_BOX = 1
} grid_sampling;

/* A dense block as a GRID_SAMPLE_VDB_BOX sampler reads it: n[0] n[1] n[2]
 * values, x fastest, value (i, j, k) at index point (i, j, k); every index
 * outside the block reads background. */
typedef struct grid_block {
    const float *data;
    size_t n[3];
    float background;
} grid_block;

/* The value at continuous index point ijk of a block: OpenVDB's
 * tools::BoxSampler, or with nearest its PointSampler (the OpenVDB module
 * provides it; the boundary layer hands it to the volume with the data).
 * Pure and thread-safe. */
typedef float (*grid_sampler_fn)(const grid_block *block, int nearest, const double ijk[3]);

struct wisp_grid {
    wisp_context *ctx;
    size_t dims[3];
    double min[3], max[3];
    float *data; /* dims[0]*dims[1]*dims[2] floats (at least one allocated) */
    grid_sampling sampling; /* GRID_SAMPLE_POV_DF3 unless read from a .vdb */
    float background;       /* value beyond the block (VDB_BOX; 0 otherwise) */
    int index_min[3];       /* a .vdb's index coordinate of voxel (0,0,0); 0 otherwise */
    /* has_xform: min/max are in the grid's own frame, placed in the world
     * by xform (row-major 4x4, world = xform own): a .vdb whose transform
     * rotates, shears or mirrors, or a bake of a transformed volume */
    int has_xform;
    double xform[16];
};

/* Allocates a zero-filled grid with bounds [0,1]^3.  A zero dimension is
 * allowed (an empty grid, as a df3 with a zero size).  Fails with
 * WISP_STATUS_OUT_OF_MEMORY, naming what and the bytes asked against
 * wisp_alloc_limit(), when the product overflows or exceeds the limit;
 * `what` names the caller's object in that message ("grid", "bake", a path). */
wisp_status grid_alloc(wisp_context *ctx, size_t nx, size_t ny, size_t nz, const char *what,
                       wisp_grid **out);

/* Frees a grid and its data; NULL is a no-op. */
void grid_destroy(wisp_grid *grid);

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
