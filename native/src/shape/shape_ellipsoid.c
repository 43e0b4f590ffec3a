/* shape_ellipsoid.c: the primitive kind "ellipsoid" (centre, three radii
 * along the axes): the sphere's field (shape_sphere.c) with r = |(p - c) /
 * radii|, so the soft rim is the outer SHAPE_SOFT_WIDTH of the radius along
 * every ray from the centre. */
#include "shape.h"
#include "shape_keys.h"

static int ellipsoid_prepare(const wisp_primitive *in, shape_prim *out, char *err,
                             size_t errlen, const char **key)
{
    (void)err, (void)errlen, (void)key;
    out->center = v3_from_d(in->center);
    out->radii = v3_from_d(in->radii);
    out->radius = fminf(out->radii.x, fminf(out->radii.y, out->radii.z));
    out->min = v3_sub(out->center, out->radii);
    out->max = v3_add(out->center, out->radii);
    return 1;
}

static void ellipsoid_extent(const wisp_primitive *in, double lo[3], double hi[3])
{
    for (int a = 0; a < 3; a++)
        lo[a] = in->center[a] - in->radii[a], hi[a] = in->center[a] + in->radii[a];
}

const shape_kind shape_ellipsoid = {
    .name = "ellipsoid",
    .title = "Ellipsoid",
    .help = "centre and three radii",
    .nkeys = 2,
    .keys = {SHAPE_KEY_CENTER,
             {"radii", offsetof(wisp_primitive, radii), 3, 1.0, 0.0, INFINITY, 1, "metres",
              "the radii along x, y and z"}},
    .prepare = ellipsoid_prepare,
    .extent = ellipsoid_extent,
    .field = shape_round_field,
    .core = shape_round_core,
};
