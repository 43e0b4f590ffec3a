/* march_cache.h: the per-render density cache.
 *
 * A procedural cloud costs three or four fractal noise sums per density
 * sample, and a render asks for millions of samples, most of them a fraction
 * of a voxel apart.  So each costly volume is baked once per render, in
 * parallel, into a float grid over its bounds, and the marcher reads the
 * grid trilinearly instead of calling the model (march_density).  This is
 * what POV-Ray does with the df3 that `wisp export-pov` writes, and the cache
 * samples exactly as POV-Ray samples that df3:
 *
 *   procedural volumes (gas, cloud): voxel (i, j, k) of an n[0] x n[1] x n[2]
 *   bake (bake.c: centre min + (i + 1/2) h) is node (i+1, j+1, k+1) of a grid
 *   with a border of zero nodes, read trilinearly; so the density is V at the
 *   voxel centres, blends between them, and falls to half the outer voxel's
 *   value at the bounds' faces, as POV-Ray's interpolate 1 on the export's
 *   padded, half-voxel-shifted df3 (pov_export.c, POVRAY.md 2).  n comes
 *   from the resolution along the longest side by the export's own rule, so
 *   `wisp render --integrator pov37` with cache res R reads the same numbers
 *   as POV-Ray rendering `wisp export-pov --res R` (up to the df3's 16-bit
 *   quantisation);
 *
 *   grid volumes (interpolate 1, box bounds, finite non-negative values):
 *   node k sits at k/N of the bounds, with node N a copy of node 0 (POV-Ray's
 *   wrap of the last cell) and 0 outside the half-open cube: the grid model's
 *   own rule (density_grid.c), in float instead of double;
 *
 *   grid volumes read from a .vdb (GRID_SAMPLE_VDB_BOX, same conditions):
 *   the procedural layout above with the grid's own voxels and a border of
 *   background nodes: OpenVDB's BoxSampler on the same lattice, in float.
 *
 * Uniform volumes are never cached (one multiply per sample already; a
 * cache would only blur the box's edges).  A cache changes the density
 * between voxel centres from the model's to the trilinear blend, which is
 * the cache's only error: at the automatic resolution (a voxel per view
 * step) it is far below POV-Ray's own at its default export resolution
 * (bench/RESULTS.md, docs/rendering.md). */
#ifndef WISP_MARCH_CACHE_H
#define WISP_MARCH_CACHE_H

#include <limits.h>
#include <math.h>
#include <stddef.h>

#include "density.h"
#include "grid.h"
#include "vec.h"

/* Auto resolution, pov37: the export's default (wisp_pov_options.res), so
 * that wisp and POV-Ray render the same data. */
#define MARCH_CACHE_POV37_RES GRID_DEFAULT_RES
/* Auto resolution, exact: voxels no larger than the view step; a step finer
 * than the longest side / MARCH_CACHE_MAX_AUTO asks for more detail than a
 * cache should hold, and the model is evaluated directly instead. */
#define MARCH_CACHE_MAX_AUTO 512
/* Largest cache (nodes) built for a volume: 2^26 nodes = 256 MiB; above it
 * the model is evaluated directly. */
#define MARCH_CACHE_MAX_NODES ((size_t)1 << 26)

typedef struct march_cache {
    float *node;     /* n[0] n[1] n[2] values, x fastest; NULL: no cache */
    int n[3];        /* nodes per axis */
    vec3 origin;     /* world position of node (0, 0, 0) */
    vec3 inv_h;      /* nodes per metre on each axis */
    int half_open;   /* grid volumes: 0 where u < 0 or u >= n - 1 on an axis */
    int avx2;        /* march_cache_sample_batch may use its AVX2 path (the CPU has
                      * it and WISP_NOISE_SIMD is not 0) */
} march_cache;

/* Whether volume v's model is one the marcher caches (gas, cloud; grid
 * under the conditions above). */
int march_cache_wanted(const wisp_volume *v);

/* Builds the cache of committed volume v at time t.  res: voxels along the
 * longest side of the bounds (procedural volumes; grid volumes use their own
 * samples).  progress is polled for a cancel (done is always reported as 0:
 * the render's own progress starts after).  On a size above
 * MARCH_CACHE_MAX_NODES or the context's memory limit, leaves c->node NULL
 * and returns OK (the model is used).  Returns CANCELLED or OUT_OF_MEMORY
 * (message on v's context) otherwise. */
wisp_status march_cache_build(march_cache *c, const wisp_volume *v, int res, float t,
                              wisp_progress_fn progress, void *user);
void march_cache_release(march_cache *c);

/* (int)f where an int holds f, else INT_MIN, as the AVX2 form's
 * _mm256_cvttps_epi32 gives: an inf or NaN coordinate (a cell size that
 * underflowed, in a scene of extreme values) reads the first node instead
 * of being undefined, with the same bits in both forms. */
static inline int march_cache_trunc(float f)
{
    return f > -2147483648.0f && f < 2147483648.0f ? (int)f : INT_MIN;
}

/* Density at (x, y, z), a point inside the volume's bounds. */
static inline float march_cache_sample(const march_cache *c, float x, float y, float z)
{
    float u = (x - c->origin.x) * c->inv_h.x;
    float v = (y - c->origin.y) * c->inv_h.y;
    float w = (z - c->origin.z) * c->inv_h.z;
    const int nx = c->n[0], ny = c->n[1], nz = c->n[2];
    if (c->half_open && !(u >= 0.0f && v >= 0.0f && w >= 0.0f && u < (float)(nx - 1) &&
                          v < (float)(ny - 1) && w < (float)(nz - 1)))
        return 0.0f;
    float fu = floorf(u), fv = floorf(v), fw = floorf(w);
    int i = march_cache_trunc(fu), j = march_cache_trunc(fv), k = march_cache_trunc(fw);
    float a = u - fu, b = v - fv, g = w - fw;
    /* points are clamped into the bounds before they get here; the clamps
     * only absorb rounding at the faces */
    if (i < 0) { i = 0; a = 0.0f; } else if (i > nx - 2) { i = nx - 2; a = 1.0f; }
    if (j < 0) { j = 0; b = 0.0f; } else if (j > ny - 2) { j = ny - 2; b = 1.0f; }
    if (k < 0) { k = 0; g = 0.0f; } else if (k > nz - 2) { k = nz - 2; g = 1.0f; }
    const size_t sx = 1, sy = (size_t)nx, sz = (size_t)nx * (size_t)ny;
    const float *p = c->node + (size_t)i + sy * (size_t)j + sz * (size_t)k;
    float c00 = p[0] + a * (p[sx] - p[0]);
    float c10 = p[sy] + a * (p[sy + sx] - p[sy]);
    float c01 = p[sz] + a * (p[sz + sx] - p[sz]);
    float c11 = p[sz + sy] + a * (p[sz + sy + sx] - p[sz + sy]);
    float c0 = c00 + b * (c10 - c00), c1 = c01 + b * (c11 - c01);
    return c0 + g * (c1 - c0);
}

/* march_cache_sample at n points, each first clamped into box (NaN to its
 * min): the same bits as the scalar form, eight points at a time with AVX2
 * when c->avx2 (IEEE single operations in the scalar's order, no fused
 * multiply-add; tests/native/test_render_cache.c compares the two). */
void march_cache_sample_batch(const march_cache *c, aabb box, size_t n, const float *x,
                              const float *y, const float *z, float *out);

#endif
