/* march_skip.h: empty-space skipping.
 *
 * Per volume a coarse grid of cells over its bounds (MARCH_SKIP_RES along
 * the longest side, proportionally fewer on the others) flags the cells in
 * which the density is provably 0: those where the model's max_density hook
 * (density.h: a conservative upper bound over a box) returns 0 for the cell
 * grown by a small margin.  march_density() does not evaluate the model at
 * samples in such cells and writes 0 instead, so skipping never changes a
 * value: with a conservative hook images are bit-identical with skipping on
 * and off, for both integrators, for shadow rays and for table builds (the
 * tests check this).  A model without the hook is never skipped (no bound,
 * no proof); sampling would only be conservative up to its sampling. */
#ifndef WISP_MARCH_SKIP_H
#define WISP_MARCH_SKIP_H

#include <stddef.h>

#include "density.h"
#include "vec.h"

/* Cells along the longest side of a volume's bounds.  A build may define
 * a smaller count (the fuzz build does, so that a render's set-up is cheap);
 * skipping stays exact at any count. */
#ifndef MARCH_SKIP_RES
#define MARCH_SKIP_RES 32
#endif

typedef struct march_skip {
    unsigned char *empty; /* n[0] n[1] n[2] flags, x fastest; NULL: no skipping */
    int n[3];
    vec3 origin;          /* bounds.min */
    vec3 inv_cell;        /* cells per metre on each axis */
    size_t empty_cells;   /* how many flags are set */
} march_skip;

/* Builds the grid for volume v over box at time t.  Returns 0 only on
 * allocation failure; a model without max_density (or a grid with no empty
 * cell) leaves sk->empty NULL, which means "evaluate everywhere". */
int march_skip_build(march_skip *sk, const wisp_volume *v, aabb box, float t);
/* The same from a volume's density cache (march_cache.h), which the marcher
 * reads instead of the model: a cell is empty when every cache node that a
 * trilinear read inside it can touch is 0, which is exact for the cache
 * (and much tighter than a model's analytic bound).  Replaces what sk held;
 * returns 0 only on allocation failure. */
struct march_cache;
int march_skip_from_cache(march_skip *sk, const struct march_cache *c, aabb box);
void march_skip_release(march_skip *sk);

/* The live runs of the ray o + t d (any |d| > 0: a ray taken into a
 * volume's own frame keeps its world t), t in [a, b], through the
 * grid: the parts that cross cells not flagged empty, found by walking the
 * cells the ray crosses (Amanatides and Woo 1987), in increasing order,
 * each grown by half a percent of the smallest cell side so that a sample
 * outside every run lies well inside an empty cell (whose emptiness was
 * proved for the cell grown by 1%).  Writes up to max runs to r0/r1 and
 * returns their count, or -1 when there are more (then treat the whole
 * segment as live).  sk->empty must be set. */
int march_skip_live_runs(const march_skip *sk, vec3 o, vec3 d, float a, float b, float *r0,
                         float *r1, int max);

/* Whether the point (x, y, z), inside the box the grid was built over, lies
 * in an empty cell. */
static inline int march_skip_empty(const march_skip *sk, float x, float y, float z)
{
    int i = cell_index((x - sk->origin.x) * sk->inv_cell.x, sk->n[0]);
    int j = cell_index((y - sk->origin.y) * sk->inv_cell.y, sk->n[1]);
    int k = cell_index((z - sk->origin.z) * sk->inv_cell.z, sk->n[2]);
    return sk->empty[((size_t)k * (size_t)sk->n[1] + (size_t)j) * (size_t)sk->n[0] + (size_t)i];
}

#endif
