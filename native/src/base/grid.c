/* grid.c: the wisp_grid object's allocation, overflow- and limit-checked
 * (STYLE.md 9), its release and the grid size for a resolution. */
#include <math.h>
#include <stdlib.h>

#include "context.h"
#include "grid.h"

wisp_status grid_check_size(wisp_context *ctx, size_t nx, size_t ny, size_t nz, const char *what,
                            size_t *bytes)
{
    size_t n, b;
    size_t limit = wisp_alloc_limit();
    if (!wisp_mul3_size(nx, ny, nz, &n) || __builtin_mul_overflow(n, sizeof(float), &b))
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY,
                         "%s: a %zu x %zu x %zu float grid needs more bytes than a size_t holds "
                         "(limit %zu bytes)",
                         what, nx, ny, nz, limit);
    if (b > limit)
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY,
                         "%s: a %zu x %zu x %zu float grid needs %zu bytes, above the limit of "
                         "%zu bytes (3/4 of physical memory, or WISP_MAX_ALLOC)",
                         what, nx, ny, nz, b, limit);
    *bytes = b;
    return WISP_STATUS_OK;
}

wisp_status grid_alloc(wisp_context *ctx, size_t nx, size_t ny, size_t nz, const char *what,
                       wisp_grid **out)
{
    size_t bytes = 0; /* set by grid_check_size; 0 keeps -Wmaybe-uninitialized quiet */
    *out = NULL;
    wisp_status s = grid_check_size(ctx, nx, ny, nz, what, &bytes);
    if (s != WISP_STATUS_OK)
        return s;
    wisp_grid *g = calloc(1, sizeof *g);
    /* calloc: the zero fill is the empty grid's value and costs nothing
     * extra for fresh pages. */
    float *data = calloc(bytes ? bytes / sizeof(float) : 1, sizeof(float));
    if (!g || !data) {
        free(g);
        free(data);
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: cannot allocate %zu bytes", what,
                         bytes);
    }
    g->ctx = ctx;
    g->dims[0] = nx;
    g->dims[1] = ny;
    g->dims[2] = nz;
    for (int a = 0; a < 3; a++) {
        g->min[a] = 0.0;
        g->max[a] = 1.0;
    }
    g->data = data;
    *out = g;
    return WISP_STATUS_OK;
}

void grid_destroy(wisp_grid *grid)
{
    if (!grid)
        return;
    free(grid->data);
    free(grid);
}

void grid_dims_for_res(const double bmin[3], const double bmax[3], int res, size_t n[3])
{
    double ext[3], longest = 0.0;
    for (int a = 0; a < 3; a++) {
        ext[a] = bmax[a] - bmin[a];
        if (ext[a] > longest)
            longest = ext[a];
    }
    for (int a = 0; a < 3; a++) {
        double k = longest > 0.0 ? floor(res * ext[a] / longest + 0.5) : 1.0;
        n[a] = k < 1.0 ? 1 : (size_t)k;
    }
}
