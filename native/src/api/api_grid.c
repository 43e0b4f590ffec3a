/* api_grid.c: the API boundary for wisp_grid (a dense float grid, x fastest;
 * grid.c allocates it, overflow- and limit-checked, STYLE.md 9), the bake
 * (bake.c) and the grid files: df3 (df3.c) and OpenVDB (vdb_loader.c). */
#include <stdlib.h>
#include <math.h>
#include <string.h>

#include "context.h"
#include "df3.h"
#include "grid.h"
#include "safe_name.h"
#include "vdb_module.h"
#include "volume.h"
#include "xform.h"

wisp_status wisp_grid_create(wisp_context *ctx, size_t nx, size_t ny, size_t nz, wisp_grid **out)
{
    if (!out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "wisp_grid_create: out is NULL");
    *out = NULL;
    if (!ctx)
        return WISP_STATUS_INVALID_ARGUMENT;
    return grid_alloc(ctx, nx, ny, nz, "wisp_grid_create", out);
}

void wisp_grid_destroy(wisp_grid *grid) { grid_destroy(grid); }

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

/* ---- baking (bake.c) ------------------------------------------------------ */

wisp_status wisp_bake(const wisp_volume *volume, size_t nx, size_t ny, size_t nz, double t,
                      wisp_progress_fn progress, void *user, wisp_grid **out)
{
    return volume_bake(volume, nx, ny, nz, t, progress, user, out);
}

wisp_status wisp_bake_into(const wisp_volume *volume, size_t nx, size_t ny, size_t nz, double t,
                           wisp_progress_fn progress, void *user, float *out)
{
    return volume_bake_into(volume, nx, ny, nz, t, progress, user, out);
}

wisp_status wisp_bake_slab(const wisp_volume *volume, size_t nx, size_t ny, size_t nz, size_t z0,
                           size_t z1, double t, wisp_progress_fn progress, void *user, float *out)
{
    return volume_bake_slab(volume, nx, ny, nz, z0, z1, t, progress, user, out);
}

/* ---- df3 files (df3.c) ---------------------------------------------------- */

void wisp_df3_options_default(wisp_df3_options *opt) { df3_options_default(opt); }

wisp_status wisp_grid_write_df3(const wisp_grid *grid, const char *path,
                                const wisp_df3_options *opt)
{
    return df3_write(grid, path, opt);
}

wisp_status wisp_grid_read_df3(wisp_context *ctx, const char *path, wisp_grid **out)
{
    return df3_read(ctx, path, out);
}

/* ---- OpenVDB files (vdb_loader.c) ----------------------------------------- */

bool wisp_has_openvdb(void) { return vdb_available(); }

wisp_status wisp_grid_write_vdb(const wisp_grid *grid, const char *path)
{
    return vdb_grid_write(grid, path);
}

wisp_status wisp_grid_read_vdb_grid(wisp_context *ctx, const char *path,
                                    const wisp_vdb_read_options *opt, wisp_grid **out)
{
    return vdb_grid_read(ctx, path, opt, out);
}

wisp_status wisp_grid_read_vdb(wisp_context *ctx, const char *path, wisp_grid **out)
{
    return vdb_grid_read(ctx, path, NULL, out);
}

wisp_status wisp_vdb_list_grids(wisp_context *ctx, const char *path, wisp_vdb_grid_info *out,
                                size_t cap, size_t *count)
{
    /* out[0].size is every record's size (the array's stride); this
     * library knows one. */
    if (cap > 0 && out && out[0].size != sizeof *out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "wisp_vdb_grid_info: size %zu is not a known size of the struct (%zu..%zu "
                         "bytes): set out[0].size to sizeof(wisp_vdb_grid_info)",
                         out[0].size, sizeof *out, sizeof *out);
    return vdb_grid_list(ctx, path, out, cap, count);
}

/* ---- sizes and names ------------------------------------------------------ */

wisp_status wisp_grid_dims_for_res(const double min[3], const double max[3], int res,
                                   size_t dims[3])
{
    if (!min || !max || !dims || res < 1 || res > 65535)
        return WISP_STATUS_INVALID_ARGUMENT;
    for (int a = 0; a < 3; a++)
        if (!isfinite(min[a]) || !isfinite(max[a]))
            return WISP_STATUS_INVALID_ARGUMENT;
    grid_dims_for_res(min, max, res, dims);
    return WISP_STATUS_OK;
}

size_t wisp_safe_name(const char *name, char *buf, size_t len)
{
    if (!buf || len == 0)
        return 0;
    return safe_name_clean(name, buf, len);
}
