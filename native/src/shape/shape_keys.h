/* shape_keys.h: what the primitive kinds share: the key rows (shape.h's
 * shape_key) typed once, and the round kinds' field and core
 * (shape_sphere.c), which the ellipsoid reuses. */
#ifndef WISP_SHAPE_KEYS_H
#define WISP_SHAPE_KEYS_H

#include <math.h>
#include <stddef.h>

#include "shape.h"

#define SHAPE_KEY_CENTER                                                                      \
    {"center", offsetof(wisp_primitive, center), 3, 0.0, -INFINITY, INFINITY, 0, "metres",   \
     "the centre"}
#define SHAPE_KEY_RADIUS                                                                      \
    {"radius", offsetof(wisp_primitive, radius), 1, 1.0, 0.0, INFINITY, 1, "metres",         \
     "the radius"}

/* centre -/+ radius on every axis (sphere, blob) */
void shape_radius_extent(const wisp_primitive *in, double lo[3], double hi[3]);
float shape_round_field(const shape_prim *s, vec3 p);
int shape_round_core(const shape_prim *s, float x_e, double share, float slack, shape_core *out);

#endif
