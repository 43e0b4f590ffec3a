/* api_grid.c: the API boundary for wisp_grid (a dense float grid, x fastest)
 * and its overflow- and limit-checked allocation (STYLE.md 9). */
#include <stdlib.h>
#include <math.h>
#include <string.h>

#include "context.h"
#include "grid.h"
#include "xform.h"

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

wisp_status wisp_grid_create(wisp_context *ctx, size_t nx, size_t ny, size_t nz, wisp_grid **out)
{
    if (!out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "wisp_grid_create: out is NULL");
    *out = NULL;
    if (!ctx)
        return WISP_STATUS_INVALID_ARGUMENT;
    return grid_alloc(ctx, nx, ny, nz, "wisp_grid_create", out);
}

void wisp_grid_destroy(wisp_grid *grid)
{
    if (!grid)
        return;
    free(grid->data);
    free(grid);
}

void wisp_grid_dims(const wisp_grid *grid, size_t dims[3])
{
    for (int a = 0; a < 3; a++)
        dims[a] = grid ? grid->dims[a] : 0;
}

void wisp_grid_bounds(const wisp_grid *grid, double min[3], double max[3])
{
    for (int a = 0; a < 3; a++) {
        min[a] = grid ? grid->min[a] : 0.0;
        max[a] = grid ? grid->max[a] : 1.0;
    }
}

void wisp_grid_set_bounds(wisp_grid *grid, const double min[3], const double max[3])
{
    if (!grid || !min || !max)
        return;
    memcpy(grid->min, min, sizeof grid->min);
    memcpy(grid->max, max, sizeof grid->max);
}

void wisp_grid_get_transform(const wisp_grid *grid, double m[16])
{
    if (!m)
        return;
    if (grid && grid->has_xform)
        memcpy(m, grid->xform, sizeof grid->xform);
    else
        xform_identity_matrix(m);
}

wisp_status wisp_grid_set_transform(wisp_grid *grid, const double m[16])
{
    if (!grid)
        return WISP_STATUS_INVALID_ARGUMENT;
    double id[16];
    xform_identity_matrix(id);
    char err[256];
    xform x;
    if (!xform_from_matrix(&x, m ? m : id, err, sizeof err))
        return wisp_fail(grid->ctx, WISP_STATUS_INVALID_ARGUMENT, "grid transform: %s", err);
    grid->has_xform = x.active;
    memcpy(grid->xform, x.m, sizeof grid->xform);
    return WISP_STATUS_OK;
}

float *wisp_grid_data(wisp_grid *grid) { return grid ? grid->data : NULL; }
const float *wisp_grid_data_const(const wisp_grid *grid) { return grid ? grid->data : NULL; }

size_t wisp_grid_byte_size(size_t nx, size_t ny, size_t nz)
{
    size_t n, b;
    if (!wisp_mul3_size(nx, ny, nz, &n) || __builtin_mul_overflow(n, sizeof(float), &b))
        return 0;
    return b;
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
