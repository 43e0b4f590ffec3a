/* shape.c: layer 2, implicit macro shapes (Ebert 2003, Texturing and
 * Modeling ch. 9: a cloud is an implicit macro shape displaced by noise) and
 * the volume bounding shapes.
 *
 * Every primitive's field is 1 deep inside and falls smoothly (a C1
 * smoothstep) to exactly 0 at its surface:
 * - sphere, ellipsoid: r = |(p - c) / radii| (1 on the surface);
 *   f = smoothstep(0, 1, (1 - r) / SHAPE_SOFT_WIDTH), so the soft rim is the
 *   outer SHAPE_SOFT_WIDTH of the radius along every ray from the centre.
 * - box, rounded box: d = signed distance to the (rounded) box, negative
 *   inside; f = smoothstep(0, 1, -d / (SHAPE_SOFT_WIDTH h)) with h half the
 *   smallest side, so the rim is SHAPE_SOFT_WIDTH of the half-size deep.
 * - blob: Wyvill's soft object (Wyvill, McPheeters, Wyvill 1986, in the
 *   simplified form Texturing and Modeling ch. 9 uses):
 *   strength (1 - r^2/R^2)^3 for r < R, else 0.  Blobs add (metaballs).
 * The union: blobs sum, clamped to [0, 1]; that sum and the other
 * primitives join by the algebraic sum 1 - prod(1 - f_i) (fuzzy OR), a
 * smooth maximum that is >= every term, is 0 only where every term is 0 and
 * 1 wherever any term is 1. */
#include "shape.h"

#include <math.h>
#include <stdio.h>


static float smooth01(float x)
{
    if (x <= 0.0f)
        return 0.0f;
    if (x >= 1.0f)
        return 1.0f;
    return x * x * (3.0f - 2.0f * x);
}

static int finite3(const double d[3])
{
    return isfinite(d[0]) && isfinite(d[1]) && isfinite(d[2]);
}

static const char *prim_name(wisp_primitive_type t)
{
    switch (t) {
    case WISP_PRIM_SPHERE: return "sphere";
    case WISP_PRIM_ELLIPSOID: return "ellipsoid";
    case WISP_PRIM_BOX: return "box";
    case WISP_PRIM_BLOB: return "blob";
    }
    return "primitive";
}

int shape_prim_from_public(const wisp_primitive *in, shape_prim *out, char *err, size_t errlen)
{
    static const shape_prim zero;
    *out = zero;
    out->type = in->type;
    const char *name = prim_name(in->type);
    switch (in->type) {
    case WISP_PRIM_SPHERE:
    case WISP_PRIM_BLOB:
        if (!finite3(in->center)) {
            snprintf(err, errlen, "%s: center must be finite", name);
            return 0;
        }
        if (!(isfinite(in->radius) && in->radius > 0.0)) {
            snprintf(err, errlen, "%s: radius %g must be finite and > 0", name, in->radius);
            return 0;
        }
        if (in->type == WISP_PRIM_BLOB && !(isfinite(in->strength) && in->strength != 0.0)) {
            snprintf(err, errlen, "blob: strength %g must be finite and not 0", in->strength);
            return 0;
        }
        out->center = v3_from_d(in->center);
        out->radius = (float)in->radius;
        out->radii = v3(out->radius, out->radius, out->radius);
        out->strength = in->type == WISP_PRIM_BLOB ? (float)in->strength : 1.0f;
        out->min = v3_sub(out->center, out->radii);
        out->max = v3_add(out->center, out->radii);
        return 1;
    case WISP_PRIM_ELLIPSOID:
        if (!finite3(in->center)) {
            snprintf(err, errlen, "ellipsoid: center must be finite");
            return 0;
        }
        for (int a = 0; a < 3; a++)
            if (!(isfinite(in->radii[a]) && in->radii[a] > 0.0)) {
                snprintf(err, errlen, "ellipsoid: radii[%d] %g must be finite and > 0", a,
                         in->radii[a]);
                return 0;
            }
        out->center = v3_from_d(in->center);
        out->radii = v3_from_d(in->radii);
        out->radius = fminf(out->radii.x, fminf(out->radii.y, out->radii.z));
        out->strength = 1.0f;
        out->min = v3_sub(out->center, out->radii);
        out->max = v3_add(out->center, out->radii);
        return 1;
    case WISP_PRIM_BOX: {
        if (!finite3(in->min) || !finite3(in->max)) {
            snprintf(err, errlen, "box: min and max must be finite");
            return 0;
        }
        for (int a = 0; a < 3; a++)
            if (!(in->min[a] < in->max[a])) {
                snprintf(err, errlen, "box: min[%d] %g must be below max[%d] %g", a, in->min[a],
                         a, in->max[a]);
                return 0;
            }
        out->min = v3_from_d(in->min);
        out->max = v3_from_d(in->max);
        out->center = v3_scale(v3_add(out->min, out->max), 0.5f);
        out->radii = v3_scale(v3_sub(out->max, out->min), 0.5f);
        out->radius = fminf(out->radii.x, fminf(out->radii.y, out->radii.z));
        if (!(isfinite(in->rounding) && in->rounding >= 0.0 && in->rounding <= out->radius)) {
            snprintf(err, errlen,
                     "box: rounding %g must be in [0, %g] (half the smallest side)", in->rounding,
                     (double)out->radius);
            return 0;
        }
        out->rounding = (float)in->rounding;
        out->strength = 1.0f;
        return 1;
    }
    }
    snprintf(err, errlen, "primitive: type %d is not a wisp_primitive_type (0..3)", (int)in->type);
    return 0;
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

/* The blob term without clamping (negative strength subtracts). */
static float blob_term(const shape_prim *s, vec3 p)
{
    vec3 d = v3_sub(p, s->center);
    float r2 = v3_dot(d, d) / (s->radius * s->radius);
    if (r2 >= 1.0f)
        return 0.0f;
    float u = 1.0f - r2;
    return s->strength * u * u * u;
}

float shape_prim_field(const shape_prim *s, vec3 p)
{
    switch (s->type) {
    case WISP_PRIM_SPHERE:
    case WISP_PRIM_ELLIPSOID: {
        vec3 d = v3_sub(p, s->center);
        vec3 n = v3(d.x / s->radii.x, d.y / s->radii.y, d.z / s->radii.z);
        float r = v3_len(n);
        return smooth01((1.0f - r) / SHAPE_SOFT_WIDTH);
    }
    case WISP_PRIM_BOX:
        return smooth01(-rounded_box_sdf(s, p) / (SHAPE_SOFT_WIDTH * s->radius));
    case WISP_PRIM_BLOB: {
        float b = blob_term(s, p);
        return b < 0.0f ? 0.0f : b > 1.0f ? 1.0f : b;
    }
    }
    return 0.0f;
}

aabb shape_prim_bounds(const shape_prim *s)
{
    aabb b = {s->min, s->max};
    return b;
}

float shape_union_field(const shape_prim *prims, size_t n, vec3 p)
{
    float blobs = 0.0f, outside = 1.0f; /* outside: prod (1 - f_i) */
    int any_blob = 0;
    for (size_t i = 0; i < n; i++) {
        const shape_prim *s = &prims[i];
        /* Every field is 0 outside its bounds: skip the work there. */
        if (p.x < s->min.x || p.y < s->min.y || p.z < s->min.z || p.x > s->max.x ||
            p.y > s->max.y || p.z > s->max.z)
            continue;
        if (s->type == WISP_PRIM_BLOB) {
            blobs += blob_term(s, p);
            any_blob = 1;
        } else {
            outside *= 1.0f - shape_prim_field(s, p);
        }
    }
    if (any_blob) {
        float b = blobs < 0.0f ? 0.0f : blobs > 1.0f ? 1.0f : blobs;
        outside *= 1.0f - b;
    }
    float f = 1.0f - outside;
    return f < 0.0f ? 0.0f : f > 1.0f ? 1.0f : f;
}

aabb shape_union_bounds(const shape_prim *prims, size_t n)
{
    aabb b = {v3(INFINITY, INFINITY, INFINITY), v3(-INFINITY, -INFINITY, -INFINITY)};
    int any = 0;
    for (size_t i = 0; i < n; i++) {
        /* A negative blob only carves: it adds no support. */
        if (prims[i].type == WISP_PRIM_BLOB && prims[i].strength < 0.0f)
            continue;
        b.min = v3_min(b.min, prims[i].min);
        b.max = v3_max(b.max, prims[i].max);
        any = 1;
    }
    if (!any) {
        /* Nothing with support: an empty box at the origin. */
        b.min = b.max = v3(0.0f, 0.0f, 0.0f);
    }
    return b;
}

/* The sphere inscribed in box b: its centre and radius (half the smallest
 * side). */
static void inscribed_sphere(aabb b, vec3 *c, float *r)
{
    *c = v3_scale(v3_add(b.min, b.max), 0.5f);
    vec3 h = v3_scale(v3_sub(b.max, b.min), 0.5f);
    *r = fminf(h.x, fminf(h.y, h.z));
}

int shape_bounds_inside(wisp_bounds_shape shape, aabb b, vec3 p)
{
    if (shape == WISP_BOUNDS_SPHERE) {
        vec3 c;
        float r;
        inscribed_sphere(b, &c, &r);
        vec3 d = v3_sub(p, c);
        return v3_dot(d, d) <= r * r;
    }
    return p.x >= b.min.x && p.y >= b.min.y && p.z >= b.min.z && p.x <= b.max.x &&
           p.y <= b.max.y && p.z <= b.max.z;
}

float shape_bounds_edge_distance(wisp_bounds_shape shape, aabb b, vec3 p)
{
    if (shape == WISP_BOUNDS_SPHERE) {
        vec3 c;
        float r;
        inscribed_sphere(b, &c, &r);
        return r - v3_len(v3_sub(p, c));
    }
    /* Inside: distance to the nearest face.  Outside: minus the Euclidean
     * distance to the box. */
    float lo = fminf(fminf(p.x - b.min.x, p.y - b.min.y), p.z - b.min.z);
    float hi = fminf(fminf(b.max.x - p.x, b.max.y - p.y), b.max.z - p.z);
    float in = fminf(lo, hi);
    if (in >= 0.0f)
        return in;
    vec3 q = v3(fmaxf(fmaxf(b.min.x - p.x, p.x - b.max.x), 0.0f),
                fmaxf(fmaxf(b.min.y - p.y, p.y - b.max.y), 0.0f),
                fmaxf(fmaxf(b.min.z - p.z, p.z - b.max.z), 0.0f));
    return -v3_len(q);
}

float shape_bounds_column_radius(wisp_bounds_shape shape, aabb b)
{
    if (shape == WISP_BOUNDS_SPHERE) {
        vec3 c;
        float r;
        inscribed_sphere(b, &c, &r);
        return r;
    }
    return 0.5f * fminf(b.max.x - b.min.x, b.max.y - b.min.y);
}

float shape_bounds_axis_distance2(aabb b, vec3 p)
{
    float dx = p.x - 0.5f * (b.min.x + b.max.x), dy = p.y - 0.5f * (b.min.y + b.max.y);
    return dx * dx + dy * dy;
}

float shape_bounds_cap_distance(wisp_bounds_shape shape, aabb b, vec3 p)
{
    if (shape == WISP_BOUNDS_SPHERE)
        return shape_bounds_edge_distance(shape, b, p);
    return fminf(p.z - b.min.z, b.max.z - p.z);
}
