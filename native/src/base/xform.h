/* xform.h: affine transforms of 3-space, the placement of a volume's own
 * frame (its bounds, primitives and density) in the world.
 *
 * A transform is the 4x4 matrix M, row-major, whose last row is 0 0 0 1:
 * world = M local.  It is kept in double (as set) and in float for the
 * samplers, together with its inverse (local = M^-1 world).  The marcher
 * takes a ray o + t d into the local frame as M^-1 o + t (L^-1 d), L the
 * linear part: the same t on both sides, so intervals, steps and optical
 * depths found in the local frame are world distances along a unit d.
 *
 * The zero-initialised xform is the identity with `active` 0: code that
 * sees `active` 0 does exactly what it did before transforms existed, so
 * a volume without one keeps every bit. */
#ifndef WISP_XFORM_H
#define WISP_XFORM_H

#include <stddef.h>

#include "vec.h"

typedef struct xform {
    int active;       /* 0: the identity (nothing to apply) */
    double m[16];     /* world from local, row-major; valid when active */
    double inv[16];   /* local from world */
    float f[12];      /* m's first three rows in float */
    float fi[12];     /* inv's first three rows in float */
} xform;

/* Sets *x from the row-major 4x4 matrix m (world from local).  Refuses,
 * with a message in err naming the entry or property, a NaN or infinite
 * entry, a magnitude above 1e30, a last row other than 0 0 0 1 (a
 * projective, e.g. frustum, matrix is not affine), and a singular linear
 * part: |det L| below 1e-12 times the product of its column lengths (a
 * scale of 0, or columns that are (nearly) parallel).  The identity
 * matrix gives active 0.  Returns 1 on success, 0 with *x unchanged. */
int xform_from_matrix(xform *x, const double m[16], char *err, size_t errlen);

/* The row-major matrix T R S: scale s per axis, then rotate r (degrees)
 * about x, then y, then z, in the world's fixed axes (R = Rz Ry Rx, which is
 * Blender's XYZ Euler), then translate by t.  Any argument may be NULL
 * (no translation, rotation or scale). */
void xform_compose(const double t[3], const double r_deg[3], const double s[3], double m[16]);

/* The 4x4 identity. */
void xform_identity_matrix(double m[16]);

/* Applies the float forward (world from local) or inverse matrix. */
static inline vec3 xform_point(const float *a, vec3 p)
{
    return v3(a[0] * p.x + a[1] * p.y + a[2] * p.z + a[3],
              a[4] * p.x + a[5] * p.y + a[6] * p.z + a[7],
              a[8] * p.x + a[9] * p.y + a[10] * p.z + a[11]);
}
static inline vec3 xform_vector(const float *a, vec3 d)
{
    return v3(a[0] * d.x + a[1] * d.y + a[2] * d.z, a[4] * d.x + a[5] * d.y + a[6] * d.z,
              a[8] * d.x + a[9] * d.y + a[10] * d.z);
}

/* The world axis-aligned box around the local box b placed by x (its eight
 * corners, in double, then rounded outwards to float); b itself when x is
 * not active. */
aabb xform_world_box(const xform *x, aabb b);

#endif
