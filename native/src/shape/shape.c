/* shape.c: the table of primitive kinds and what every kind shares:
 * checking a public primitive against its row's keys, the smooth union of
 * a macro shape, and the volume bounding shapes.  The kinds are implicit
 * macro shapes (Ebert 2003, Texturing and Modeling ch. 9: a cloud is an
 * implicit macro shape displaced by noise), one file each
 * (shape_sphere.c, shape_ellipsoid.c, shape_box.c, shape_blob.c).
 *
 * Every primitive's field is 1 deep inside and falls smoothly (a C1
 * smoothstep) to exactly 0 at its surface.  The union: additive terms
 * (blobs) sum, clamped to [0, 1]; that sum and the other primitives join by
 * the algebraic sum 1 - prod(1 - f_i) (fuzzy OR), a smooth maximum that is
 * >= every term, is 0 only where every term is 0 and 1 wherever any term
 * is 1. */
#include "shape.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* One row per kind, each defined in its own file (shape_<name>.c); the
 * order is the public index (wisp_primitive_type, wisp_primitive_kind_*). */
extern const shape_kind shape_sphere, shape_ellipsoid, shape_box, shape_blob;
const shape_kind *const shape_kinds[] = {&shape_sphere, &shape_ellipsoid, &shape_box, &shape_blob};
const size_t shape_kind_count = sizeof shape_kinds / sizeof shape_kinds[0];

const shape_kind *shape_kind_find(const char *name)
{
    for (size_t i = 0; name && i < shape_kind_count; i++)
        if (!strcmp(shape_kinds[i]->name, name))
            return shape_kinds[i];
    return NULL;
}

const shape_kind *shape_kind_at(wisp_primitive_type t)
{
    return (size_t)t < shape_kind_count ? shape_kinds[t] : NULL;
}

/* "> 0", "in [0, 2]", "" (any finite value) for a key's range. */
static void range_text(const shape_key *k, char *buf, size_t len)
{
    if (k->min == -INFINITY && k->max == INFINITY)
        snprintf(buf, len, "%s", "");
    else if (k->max == INFINITY)
        snprintf(buf, len, " and %s %g", k->min_open ? ">" : ">=", k->min);
    else
        snprintf(buf, len, " and in %c%g, %g]", k->min_open ? '(' : '[', k->min, k->max);
}

int shape_prim_from_public(const wisp_primitive *in, shape_prim *out, char *err, size_t errlen)
{
    static const shape_prim zero;
    *out = zero;
    const shape_kind *kind = shape_kind_at(in->type);
    if (!kind) {
        snprintf(err, errlen, "primitive: type %d is not a row of the primitive table (0..%zu)",
                 (int)in->type, shape_kind_count - 1);
        return 0;
    }
    for (int i = 0; i < kind->nkeys; i++) {
        const shape_key *k = &kind->keys[i];
        const double *v = (const double *)(const void *)((const char *)in + k->offset);
        for (int a = 0; a < k->components; a++) {
            double x = v[a];
            if (isfinite(x) && (k->min_open ? x > k->min : x >= k->min) && x <= k->max)
                continue;
            char range[64], index[16] = "";
            range_text(k, range, sizeof range);
            if (k->components > 1)
                snprintf(index, sizeof index, "[%d]", a);
            snprintf(err, errlen, "%s: %s%s %g must be finite%s", kind->name, k->name, index, x,
                     range);
            return 0;
        }
    }
    out->kind = kind;
    out->type = in->type;
    out->strength = 1.0f;
    char why[200] = "";
    const char *key = NULL;
    if (!kind->prepare(in, out, why, sizeof why, &key)) {
        snprintf(err, errlen, "%s: %s", kind->name, why);
        return 0;
    }
    return 1;
}

float shape_prim_field(const shape_prim *s, vec3 p) { return s->kind->field(s, p); }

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
        if (s->kind->term) {
            blobs += s->kind->term(s, p);
            any_blob = 1;
        } else {
            outside *= 1.0f - s->kind->field(s, p);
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
        if (!shape_prim_supports(&prims[i]))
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
