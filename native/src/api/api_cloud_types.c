/* api_cloud_types.c: the API boundary for the cloud-shape generator
 * (wisp.h, "Cloud types"): checks the type name and the size, then hands
 * them to cloud_types.c. */
#include <math.h>
#include <stddef.h>

#include "cloud_types.h"
#include "struct_size.h"
#include "wisp/wisp.h"

size_t wisp_cloud_type_count(void) { return cloud_type_count(); }

wisp_status wisp_cloud_type_get_info(size_t index, wisp_cloud_type_info *out)
{
    const cloud_type_desc *d = cloud_type_at(index);
    if (!d || !out)
        return WISP_STATUS_INVALID_ARGUMENT;
    const wisp_cloud_type_info row = {sizeof row,
                                      d->name,
                                      d->help,
                                      {d->default_size[0], d->default_size[1], d->default_size[2]},
                                      d->billow};
    return struct_size_write(NULL, "wisp_cloud_type_info", out, &row, sizeof row, sizeof row);
}

wisp_status wisp_cloud_generate(const char *type, uint32_t seed, const double size[3],
                                         const double center[3], wisp_primitive *out, size_t cap,
                                         size_t *count)
{
    int t = cloud_type_find(type);
    if (t < 0 || !size || !count || (!out && cap > 0))
        return WISP_STATUS_INVALID_ARGUMENT;
    for (int a = 0; a < 3; a++)
        if (!(size[a] > 0.0) || !isfinite(size[a]) || (center && !isfinite(center[a])))
            return WISP_STATUS_INVALID_ARGUMENT;
    cloud_type_generate((size_t)t, seed, size, center, out, cap, count);
    return WISP_STATUS_OK;
}

wisp_status wisp_cloud_type_params(const char *type, const double size[3], double *frequency,
                                   double *displacement, double *density)
{
    int t = cloud_type_find(type);
    if (t < 0)
        return WISP_STATUS_INVALID_ARGUMENT;
    const double *sz = size ? size : cloud_type_at((size_t)t)->default_size;
    for (int a = 0; a < 3; a++)
        if (!(sz[a] > 0.0) || !isfinite(sz[a]))
            return WISP_STATUS_INVALID_ARGUMENT;
    cloud_type_look look;
    cloud_type_params((size_t)t, sz, &look);
    if (frequency)
        *frequency = look.frequency;
    if (displacement)
        *displacement = look.displacement;
    if (density)
        *density = look.density;
    return WISP_STATUS_OK;
}

double wisp_cloud_type_base(double base_z, double min_z, double max_z)
{
    return cloud_type_base(base_z, min_z, max_z);
}
