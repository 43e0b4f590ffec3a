/* api_volume.c: the API boundary for density models and wisp_volume: the
 * model tables, and the wisp_volume_* calls, which volume.c implements
 * (it checks names, ranges, types and state). */

#include "context.h"
#include "density.h"
#include "model_lookup.h"
#include "struct_size.h"
#include "volume.h"
#include "xform.h"

/* ---- models and their tables ------------------------------------------ */

size_t wisp_model_count(void) { return density_model_count(); }
const char *wisp_model_name(size_t i) { return model_lookup_name(i); }
const char *wisp_model_help(size_t i) { return model_lookup_help(i); }

const char *wisp_model_param_choice(const char *model, size_t index, size_t value)
{
    return model_lookup_param_choice(model, index, value);
}

unsigned wisp_model_flags(size_t i)
{
    const density_model *m = density_model_at(i);
    return m ? m->flags & DENSITY_PUBLIC_FLAGS : 0u;
}

wisp_status wisp_model_param_count(const char *model, size_t *count)
{
    return model_lookup_param_count(model, count);
}

wisp_status wisp_model_param_info(const char *model, size_t index, wisp_param_info *out)
{
    wisp_param_info row;
    if (!out || model_lookup_param_info(model, index, &row) != WISP_STATUS_OK)
        return WISP_STATUS_INVALID_ARGUMENT;
    return struct_size_write(NULL, "wisp_param_info", out, &row, sizeof row, sizeof row);
}

/* ---- volumes: volume.c ------------------------------------------------- */

wisp_status wisp_volume_create(wisp_context *ctx, const char *model, wisp_volume **out)
{
    return volume_create(ctx, model, out);
}

void wisp_volume_destroy(wisp_volume *volume) { volume_destroy(volume); }

const char *wisp_volume_model(const wisp_volume *volume) { return volume_model(volume); }

wisp_status wisp_volume_set_param(wisp_volume *volume, const char *name, double value)
{
    return volume_set_param(volume, name, value);
}

wisp_status wisp_volume_get_param(const wisp_volume *volume, const char *name, double *value)
{
    return volume_get_param(volume, name, value);
}

wisp_status wisp_volume_set_bounds(wisp_volume *volume, const double min[3], const double max[3],
                                   wisp_bounds_shape shape)
{
    return volume_set_bounds(volume, min, max, shape);
}

void wisp_volume_get_bounds(const wisp_volume *volume, double min[3], double max[3])
{
    volume_get_bounds(volume, min, max);
}

wisp_status wisp_volume_set_transform(wisp_volume *volume, const double m[16])
{
    return volume_set_transform(volume, m);
}

void wisp_volume_get_transform(const wisp_volume *volume, double m[16])
{
    volume_get_transform(volume, m);
}

void wisp_volume_compose_transform(const double translate[3], const double rotate_deg[3],
                                   const double scale[3], double m[16])
{
    if (m)
        xform_compose(translate, rotate_deg, scale, m);
}

void wisp_volume_get_world_bounds(const wisp_volume *volume, double min[3], double max[3])
{
    volume_get_world_bounds(volume, min, max);
}

wisp_status wisp_volume_add_primitive(wisp_volume *volume, const wisp_primitive *prim)
{
    return volume_add_primitive(volume, prim);
}

size_t wisp_volume_primitive_count(const wisp_volume *volume)
{
    return volume_primitive_count(volume);
}

wisp_status wisp_volume_set_grid(wisp_volume *volume, size_t nx, size_t ny, size_t nz,
                                 const float *data)
{
    return volume_set_grid(volume, nx, ny, nz, data);
}

wisp_status wisp_volume_set_grid_from(wisp_volume *volume, const wisp_grid *grid)
{
    return volume_set_grid_from(volume, grid);
}

wisp_status wisp_volume_load_df3(wisp_volume *volume, const char *path)
{
    return volume_load_df3(volume, path);
}

wisp_status wisp_volume_commit(wisp_volume *volume) { return volume_commit(volume); }

float wisp_volume_density(const wisp_volume *volume, double x, double y, double z, double t)
{
    return volume_density(volume, x, y, z, t);
}

void wisp_volume_density_batch(const wisp_volume *volume, size_t n, const float *x,
                               const float *y, const float *z, float t, float *out)
{
    volume_density_batch(volume, n, x, y, z, t, out);
}
