/* shape.h: implicit macro shapes for the cloud model, one table row per
 * primitive kind, and bounding shapes for volumes.
 *
 * Every primitive defines a field f(p) in [0, 1]: 1 deep inside, falling
 * smoothly to 0 at and beyond its surface (a soft "inside-ness"), so that
 * primitives combine by a smooth union and the cloud model can threshold and
 * displace the field (Ebert 2003, ch. 9: implicit macro shape). */
#ifndef WISP_SHAPE_H
#define WISP_SHAPE_H

#include <stddef.h>
#include "vec.h"
#include "wisp/wisp.h"

/* Depth of the soft rim as a fraction of the primitive's size (shape.c). */
#define SHAPE_SOFT_WIDTH 0.3f

struct shape_kind;

typedef struct shape_prim {
    const struct shape_kind *kind;
    wisp_primitive_type type;     /* the kind's index in shape_kinds[] */
    vec3 center, radii, min, max; /* radii: sphere radius in all three; min, max:
                                     where the field is non-zero */
    float radius, rounding, strength;
} shape_prim;

/* One key of a primitive in a scene file: the wisp_primitive field of the
 * same name it fills, with its default and range (per component). */
typedef struct shape_key {
    const char *name;   /* "center": the scene file's key and the field */
    size_t offset;      /* offsetof(wisp_primitive, <field>) */
    int components;     /* 1: a number, 3: an [x, y, z] vector */
    double def;         /* each component's default */
    double min, max;    /* each component's range */
    int min_open;       /* 1: min itself is refused (a radius > 0) */
    const char *unit;   /* what the range is in, for messages ("metres") */
    const char *help;   /* one line */
} shape_key;

#define SHAPE_MAX_KEYS 6

/* Where a primitive's field can exceed e = smooth01(x_e), for the cloud's
 * conservative culling (density_cloud_cull.c): SHAPE_CORE_NONE nowhere,
 * SHAPE_CORE_BOX inside [lo, hi], SHAPE_CORE_ROUND inside the ellipsoid of
 * radii rho * radii about the centre. */
enum { SHAPE_CORE_NONE, SHAPE_CORE_BOX, SHAPE_CORE_ROUND };
typedef struct shape_core {
    vec3 lo, hi; /* SHAPE_CORE_BOX */
    float rho;   /* SHAPE_CORE_ROUND */
} shape_core;

/* One row of the primitive table: a kind in its own file (shape_<name>.c),
 * listed once in shape_kinds[] (shape.c).  The scene reader takes its name
 * and keys from the row, the API validates by it, the cloud model reads
 * its field, the faces list it through wisp_primitive_kind_*. */
typedef struct shape_kind {
    const char *name;  /* the scene file's "type" */
    const char *title; /* "Sphere" */
    const char *help;  /* one line */
    int nkeys;
    shape_key keys[SHAPE_MAX_KEYS];
    /* What the key ranges cannot check (one key against another), and the
     * shape_prim of a primitive whose keys are in range: centre, radii,
     * radius (the smallest half size), min and max (the box outside which
     * the field is 0) and strength (1 unless the kind has one).  On error
     * writes the message into err, *key the key it is about (NULL: the
     * primitive as a whole), and returns 0. */
    int (*prepare)(const wisp_primitive *in, shape_prim *out, char *err, size_t errlen,
                   const char **key);
    /* The box outside which the field is 0, in double from the public
     * values (the scene reader bounds a volume by the union of these). */
    void (*extent)(const wisp_primitive *in, double lo[3], double hi[3]);
    /* The field at p, in [0, 1]. */
    float (*field)(const shape_prim *s, vec3 p);
    /* Optional: the kind's unclamped additive term (blobs).  The terms of
     * every additive primitive sum, clamped to [0, 1], before joining the
     * others; one of negative strength only carves (it adds no support). */
    float (*term)(const shape_prim *s, vec3 p);
    /* Optional: where the field (or, additive, the term) exceeds e =
     * smooth01(x_e) (additive: the term's share of e, share), shrunk by at
     * most the fraction slack for rounding; returns SHAPE_CORE_*.  NULL:
     * the whole box min..max. */
    int (*core)(const shape_prim *s, float x_e, double share, float slack, shape_core *out);
} shape_kind;

/* Every kind, in the order of wisp_primitive_type (the public index). */
extern const shape_kind *const shape_kinds[];
extern const size_t shape_kind_count;
/* The kind called name, or NULL. */
const shape_kind *shape_kind_find(const char *name);
/* The kind of public type t, or NULL for a type beyond the table. */
const shape_kind *shape_kind_at(wisp_primitive_type t);

/* The smoothstep every kind's rim uses: 0 below 0, 1 above 1, 3x^2 - 2x^3
 * between. */
static inline float shape_smooth01(float x)
{
    if (x <= 0.0f)
        return 0.0f;
    if (x >= 1.0f)
        return 1.0f;
    return x * x * (3.0f - 2.0f * x);
}

/* The public primitive's key values (each component checked finite and in
 * its range), then the kind's prepare; returns 0 (and writes why into err,
 * "sphere: radius 0 must be finite and > 0") when the primitive is
 * degenerate or its type is not a row. */
int shape_prim_from_public(const wisp_primitive *in, shape_prim *out, char *err, size_t errlen);
/* The primitive's field at p, in [0, 1]: 1 deep inside, smoothly to exactly
 * 0 at the surface (each kind's file gives its formula). */
float shape_prim_field(const shape_prim *s, vec3 p);
/* Axis-aligned bounds of where the field is non-zero. */
aabb shape_prim_bounds(const shape_prim *s);
/* Whether the primitive adds support to a union (a negative additive term
 * only carves). */
static inline int shape_prim_supports(const shape_prim *s)
{
    return !(s->kind->term && s->strength < 0.0f);
}

/* The smooth union of n fields (blobs sum their strength-weighted terms,
 * other primitives join by a smooth maximum), clamped to [0, 1]. */
float shape_union_field(const shape_prim *prims, size_t n, vec3 p);
aabb shape_union_bounds(const shape_prim *prims, size_t n);

/* Volume bounding shape: 1 inside, 0 outside; edge_distance is the distance
 * from p to the bounding shape's surface (>= 0 inside), used by falloffs.
 * Outside it is minus the distance to the shape.  WISP_BOUNDS_SPHERE is the
 * sphere centred in b with radius half of b's smallest side. */
int shape_bounds_inside(wisp_bounds_shape shape, aabb b, vec3 p);
float shape_bounds_edge_distance(wisp_bounds_shape shape, aabb b, vec3 p);
/* The widest vertical column about the bounds' centre that fits in them: its
 * radius (the smaller horizontal half-width of a box, the sphere's radius). */
float shape_bounds_column_radius(wisp_bounds_shape shape, aabb b);
/* Squared horizontal distance from p to the bounds' vertical centre axis. */
float shape_bounds_axis_distance2(aabb b, vec3 p);
/* Distance from p to the bounds' top or bottom (the nearer; for a sphere,
 * to its surface): the column's ends. */
float shape_bounds_cap_distance(wisp_bounds_shape shape, aabb b, vec3 p);

#endif
