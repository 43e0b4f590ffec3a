/* shape_box.c: the primitive kind "box" (min, max, rounding: the radius of
 * its rounded edges, 0 sharp).  With d the signed distance to the rounded
 * box (negative inside) and h half its smallest side, the field is
 * smooth01(-d / (SHAPE_SOFT_WIDTH h)): the rim is SHAPE_SOFT_WIDTH of the
 * half size deep. */
#include <stdio.h>

#include "shape.h"
#include "shape_keys.h"

static int box_prepare(const wisp_primitive *in, shape_prim *out, char *err, size_t errlen,
                       const char **key)
{
    for (int a = 0; a < 3; a++)
        if (!(in->min[a] < in->max[a])) {
            *key = "max";
            snprintf(err, errlen, "max[%d] %g is not above min[%d] %g", a, in->max[a], a,
                     in->min[a]);
            return 0;
        }
    out->min = v3_from_d(in->min);
    out->max = v3_from_d(in->max);
    out->center = v3_scale(v3_add(out->min, out->max), 0.5f);
    out->radii = v3_scale(v3_sub(out->max, out->min), 0.5f);
    out->radius = fminf(out->radii.x, fminf(out->radii.y, out->radii.z));
    if (!(in->rounding <= out->radius)) {
        *key = "rounding";
        snprintf(err, errlen, "rounding %g must be in [0, %g] (half the smallest side)",
                 in->rounding, (double)out->radius);
        return 0;
    }
    out->rounding = (float)in->rounding;
    return 1;
}

static void box_extent(const wisp_primitive *in, double lo[3], double hi[3])
{
    for (int a = 0; a < 3; a++)
        lo[a] = in->min[a], hi[a] = in->max[a];
}

/* Signed distance to the box of half-size radii around center with edges
 * rounded by rounding (the box shrunk by rounding, then offset by it). */
static float rounded_box_sdf(const shape_prim *s, vec3 p)
{
    vec3 q = v3_sub(v3(fabsf(p.x - s->center.x), fabsf(p.y - s->center.y),
                       fabsf(p.z - s->center.z)),
                    v3_sub(s->radii, v3(s->rounding, s->rounding, s->rounding)));
    vec3 qp = v3_max(q, v3(0.0f, 0.0f, 0.0f));
    float inside = fminf(fmaxf(q.x, fmaxf(q.y, q.z)), 0.0f);
    return v3_len(qp) + inside - s->rounding;
}

static float box_field(const shape_prim *s, vec3 p)
{
    return shape_smooth01(-rounded_box_sdf(s, p) / (SHAPE_SOFT_WIDTH * s->radius));
}

/* The field exceeds smooth01(x_e) only in the box shrunk by
 * SHAPE_SOFT_WIDTH h x_e (a rounded box's field is at most the sharp
 * box's). */
static int box_core(const shape_prim *s, float x_e, double share, float slack, shape_core *out)
{
    (void)share;
    float d = SHAPE_SOFT_WIDTH * s->radius * x_e * (1.0f - slack);
    out->lo = v3_add(s->min, v3(d, d, d));
    out->hi = v3_sub(s->max, v3(d, d, d));
    return SHAPE_CORE_BOX;
}

const shape_kind shape_box = {
    .name = "box",
    .title = "Box",
    .help = "min and max corners, rounded edges",
    .nkeys = 3,
    .keys = {{"min", offsetof(wisp_primitive, min), 3, -1.0, -INFINITY, INFINITY, 0, "metres",
              "the lower corner"},
             {"max", offsetof(wisp_primitive, max), 3, 1.0, -INFINITY, INFINITY, 0, "metres",
              "the upper corner, above min on every axis"},
             {"rounding", offsetof(wisp_primitive, rounding), 1, 0.0, 0.0, INFINITY, 0,
              "metres", "radius of the rounded edges, at most half the smallest side (0: sharp)"}},
    .prepare = box_prepare,
    .extent = box_extent,
    .field = box_field,
    .core = box_core,
};
