/* shape_sphere.c: the primitive kind "sphere" (centre, radius).  With r =
 * |p - c| / radius (1 on the surface) the field is
 * smooth01((1 - r) / SHAPE_SOFT_WIDTH): the soft rim is the outer
 * SHAPE_SOFT_WIDTH of the radius. */
#include "shape.h"
#include "shape_keys.h"

static int sphere_prepare(const wisp_primitive *in, shape_prim *out, char *err, size_t errlen,
                          const char **key)
{
    (void)err, (void)errlen, (void)key;
    out->center = v3_from_d(in->center);
    out->radius = (float)in->radius;
    out->radii = v3(out->radius, out->radius, out->radius);
    out->min = v3_sub(out->center, out->radii);
    out->max = v3_add(out->center, out->radii);
    return 1;
}

void shape_radius_extent(const wisp_primitive *in, double lo[3], double hi[3])
{
    for (int a = 0; a < 3; a++)
        lo[a] = in->center[a] - in->radius, hi[a] = in->center[a] + in->radius;
}

/* Also the ellipsoid's field (shape_ellipsoid.c): r = |(p - c) / radii|. */
float shape_round_field(const shape_prim *s, vec3 p)
{
    vec3 d = v3_sub(p, s->center);
    vec3 n = v3(d.x / s->radii.x, d.y / s->radii.y, d.z / s->radii.z);
    float r = v3_len(n);
    return shape_smooth01((1.0f - r) / SHAPE_SOFT_WIDTH);
}

/* Also the ellipsoid's: the field exceeds smooth01(x_e) where r < 1 -
 * SHAPE_SOFT_WIDTH x_e. */
int shape_round_core(const shape_prim *s, float x_e, double share, float slack, shape_core *out)
{
    (void)s, (void)share, (void)slack;
    out->rho = 1.0f - SHAPE_SOFT_WIDTH * x_e;
    return SHAPE_CORE_ROUND;
}

const shape_kind shape_sphere = {
    .name = "sphere",
    .title = "Sphere",
    .help = "centre and radius",
    .nkeys = 2,
    .keys = {SHAPE_KEY_CENTER, SHAPE_KEY_RADIUS},
    .prepare = sphere_prepare,
    .extent = shape_radius_extent,
    .field = shape_round_field,
    .core = shape_round_core,
};
