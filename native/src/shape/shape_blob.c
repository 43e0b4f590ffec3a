/* shape_blob.c: the primitive kind "blob" (centre, radius, strength), Wyvill's
 * soft object (Wyvill, McPheeters, Wyvill 1986, in the simplified form
 * Texturing and Modeling ch. 9 uses): the additive term strength (1 -
 * r^2/R^2)^3 for r < R, else 0.  Blobs add (metaballs); a negative
 * strength carves. */
#include <math.h>
#include <stdio.h>

#include "shape.h"
#include "shape_keys.h"

static int blob_prepare(const wisp_primitive *in, shape_prim *out, char *err, size_t errlen,
                        const char **key)
{
    if (in->strength == 0.0) {
        *key = "strength";
        snprintf(err, errlen, "a blob of strength 0 adds nothing");
        return 0;
    }
    out->center = v3_from_d(in->center);
    out->radius = (float)in->radius;
    out->radii = v3(out->radius, out->radius, out->radius);
    out->strength = (float)in->strength;
    out->min = v3_sub(out->center, out->radii);
    out->max = v3_add(out->center, out->radii);
    return 1;
}

/* The term without clamping (negative strength subtracts). */
static float blob_term(const shape_prim *s, vec3 p)
{
    vec3 d = v3_sub(p, s->center);
    float r2 = v3_dot(d, d) / (s->radius * s->radius);
    if (r2 >= 1.0f)
        return 0.0f;
    float u = 1.0f - r2;
    return s->strength * u * u * u;
}

static float blob_field(const shape_prim *s, vec3 p)
{
    float b = blob_term(s, p);
    return b < 0.0f ? 0.0f : b > 1.0f ? 1.0f : b;
}

/* The term exceeds its share b where r^2 < 1 - (b / strength)^(1/3), and
 * nowhere when b >= strength. */
static int blob_core(const shape_prim *s, float x_e, double share, float slack, shape_core *out)
{
    (void)x_e, (void)slack;
    if (share >= (double)s->strength)
        return SHAPE_CORE_NONE;
    out->rho = (float)sqrt(1.0 - cbrt(share / (double)s->strength));
    return SHAPE_CORE_ROUND;
}

const shape_kind shape_blob = {
    .name = "blob",
    .title = "Blob",
    .help = "a metaball term: centre, radius, strength",
    .nkeys = 3,
    .keys = {SHAPE_KEY_CENTER, SHAPE_KEY_RADIUS,
             {"strength", offsetof(wisp_primitive, strength), 1, 1.0, -INFINITY, INFINITY, 0, "",
              "the term's weight, not 0 (negative: it carves)"}},
    .prepare = blob_prepare,
    .extent = shape_radius_extent,
    .field = blob_field,
    .term = blob_term,
    .core = blob_core,
};
