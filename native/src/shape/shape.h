/* shape.h: layer 2, implicit macro shapes for the cloud model and bounding
 * shapes for volumes.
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

typedef struct shape_prim {
    wisp_primitive_type type;
    vec3 center, radii, min, max; /* radii: sphere radius in all three */
    float radius, rounding, strength;
} shape_prim;

/* From the public description; returns 0 (and writes why into err) if the
 * primitive is degenerate (radius <= 0, min >= max, NaN...). */
int shape_prim_from_public(const wisp_primitive *in, shape_prim *out, char *err, size_t errlen);
/* The primitive's field at p, in [0, 1]: 1 deep inside, smoothly to exactly
 * 0 at the surface; the soft rim is the outer 0.3 of the radius (sphere,
 * ellipsoid) or of the half smallest side (box).  A blob is its Wyvill term
 * strength (1 - r^2/R^2)^3 clamped to [0, 1].  shape.c gives the formulas. */
float shape_prim_field(const shape_prim *s, vec3 p);
/* Axis-aligned bounds of where the field is non-zero. */
aabb shape_prim_bounds(const shape_prim *s);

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
