/* vec.h: small 3-vector math used by every layer (header only). */
#ifndef WISP_VEC_H
#define WISP_VEC_H

#include <math.h>

typedef struct vec3 {
    float x, y, z;
} vec3;

static inline vec3 v3(float x, float y, float z) { vec3 r = {x, y, z}; return r; }
static inline vec3 v3_add(vec3 a, vec3 b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline vec3 v3_sub(vec3 a, vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline vec3 v3_mul(vec3 a, vec3 b) { return v3(a.x * b.x, a.y * b.y, a.z * b.z); }
static inline vec3 v3_scale(vec3 a, float s) { return v3(a.x * s, a.y * s, a.z * s); }
static inline vec3 v3_madd(vec3 a, vec3 b, float s) { return v3(a.x + b.x * s, a.y + b.y * s, a.z + b.z * s); }
static inline float v3_dot(vec3 a, vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline vec3 v3_cross(vec3 a, vec3 b)
{
    return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline float v3_len(vec3 a) { return sqrtf(v3_dot(a, a)); }
static inline vec3 v3_norm(vec3 a)
{
    float l = v3_len(a);
    return l > 0.0f ? v3_scale(a, 1.0f / l) : a;
}
static inline vec3 v3_min(vec3 a, vec3 b) { return v3(fminf(a.x, b.x), fminf(a.y, b.y), fminf(a.z, b.z)); }
static inline vec3 v3_max(vec3 a, vec3 b) { return v3(fmaxf(a.x, b.x), fmaxf(a.y, b.y), fmaxf(a.z, b.z)); }
/* x clamped to [lo, hi], NaN to lo: fminf(fmaxf(x, lo), hi), written as
 * compares because without -ffinite-math-only GCC calls libm for fminf and
 * fmaxf, a function call per coordinate in the marcher's hottest loops. */
static inline float clampf(float x, float lo, float hi) { return x > lo ? (x < hi ? x : hi) : lo; }
/* fmaxf(a, b) for every input (a NaN loses to a number) but the sign of a
 * zero result, by compares, for the same reason. */
static inline float maxf(float a, float b) { return a > b || b != b ? a : b; }
/* The largest coordinate: fmaxf(v.x, fmaxf(v.y, v.z)). */
static inline float v3_max_coord(vec3 v) { return maxf(v.x, maxf(v.y, v.z)); }
/* The cell of grid coordinate f among n >= 1 cells: floor(f) clamped to
 * [0, n - 1], clamped in float before the conversion, so that a point far
 * outside the grid (or a NaN, which scenes of extreme values reach) cannot
 * overflow int; NaN gives cell 0. */
static inline int cell_index(float f, int n) { return !(f >= 1.0f) ? 0 : f >= (float)n ? n - 1 : (int)f; }
static inline float v3_get(vec3 a, int axis) { return axis == 0 ? a.x : axis == 1 ? a.y : a.z; }
static inline vec3 v3_from_d(const double d[3]) { return v3((float)d[0], (float)d[1], (float)d[2]); }

/* The unit vector at angle acos(cos_theta) from the unit vector d and
 * azimuth phi around it, in an orthonormal frame around d (Duff et al.
 * 2017, "Building an Orthonormal Basis, Revisited"). */
static inline vec3 v3_around(vec3 d, float cos_theta, float phi)
{
    float s = sqrtf(fmaxf(0.0f, 1.0f - cos_theta * cos_theta));
    float sign = copysignf(1.0f, d.z);
    float a = -1.0f / (sign + d.z), b = d.x * d.y * a;
    vec3 t1 = v3(1.0f + sign * d.x * d.x * a, sign * b, -sign * d.x);
    vec3 t2 = v3(b, sign + d.y * d.y * a, -d.y);
    vec3 w = v3_add(v3_scale(t1, s * cosf(phi)), v3_scale(t2, s * sinf(phi)));
    return v3_norm(v3_madd(w, d, cos_theta));
}

/* An axis-aligned box. */
typedef struct aabb {
    vec3 min, max;
} aabb;

/* Ray-box slab test: the parameter interval [*t0, *t1] of o + t d inside the
 * box, clipped to [tmin, tmax]; returns 0 when the ray misses. */
static inline int aabb_intersect(aabb b, vec3 o, vec3 d, float tmin, float tmax, float *t0, float *t1)
{
    for (int a = 0; a < 3; a++) {
        float oa = v3_get(o, a), da = v3_get(d, a);
        float lo = v3_get(b.min, a), hi = v3_get(b.max, a);
        if (da == 0.0f) {
            if (oa < lo || oa > hi)
                return 0;
            continue;
        }
        float inv = 1.0f / da;
        float ta = (lo - oa) * inv, tb = (hi - oa) * inv;
        if (ta > tb) { float s = ta; ta = tb; tb = s; }
        if (ta > tmin) tmin = ta;
        if (tb < tmax) tmax = tb;
        if (tmin > tmax)
            return 0;
    }
    *t0 = tmin;
    *t1 = tmax;
    return 1;
}

#endif
