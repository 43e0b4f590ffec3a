/* density_cloud_cull.h: the cloud model's conservative culling
 * (density_cloud_cull.c): per primitive, the region of points whose
 * displaced point can reach the primitive's support, and a coarse grid of
 * cell classes over the bounds, so that most empty points skip the noise.
 * The culled points read 0 either way, so no value changes.  Private to
 * the cloud model (density_cloud.c). */
#ifndef WISP_DENSITY_CLOUD_CULL_H
#define WISP_DENSITY_CLOUD_CULL_H

#include "density.h"

/* Where one primitive's field can be non-zero at a displaced point q = p +
 * displacement D, as a region of p: q lies in the primitive's support (its
 * box; for spheres, ellipsoids and blobs the ellipsoid of its radii) and
 * |q - p| <= g per axis, with g = displacement * d_bound.  So p is in the
 * box grown by g and, for the round kinds, the ellipsoid "grown" by the
 * cube of half-side g: the per-axis clamp max(|p - c| - g, 0) is the
 * nearest point of that cube in the ellipsoid's scaled metric (the metric
 * is separable), so sum (max(|p_a - c_a| - g, 0) / r_a)^2 < 1 is exact. */
typedef struct cloud_reach {
    aabb box;     /* the support's box grown by g */
    vec3 center;
    vec3 inv_r;   /* 1 / radii, the radii grown by CLOUD_REACH_SLACK; 0: box only */
    float g;      /* the growth, margins included */
} cloud_reach;

/* Safety margins for float rounding: g grows by a relative 1e-4 plus a few
 * ulps of the coordinates (the displaced point q is rounded, the fractal
 * sums can exceed A by a few ulps), and the ellipsoids' radii by 1e-3.  Both
 * are far above any rounding error and cost < 0.1% of the reach. */
#define CLOUD_REACH_REL 1e-4f
#define CLOUD_REACH_ULPS 16.0f
#define CLOUD_REACH_SLACK 1e-3f

typedef struct cloud_state {
    noise_tables noise;
    wisp_noise_basis basis;
    float amplitude;    /* A */
    float d_offset;     /* subtracted from each D_i: centres the Worley bases (>= 0) */
    float d_bound;      /* |D_i - d_offset| never exceeds this */
    const shape_prim *prims;
    size_t prim_count;
    shape_prim fallback; /* the default ellipsoid when there are no primitives */
    aabb reach;          /* where d can be non-zero: primitive boxes grown by displacement A */
    cloud_reach *reaches; /* per primitive with support: its own reach (tighter) */
    size_t reach_count;
    int tight;           /* 1: cull with reaches too (the default); 0: the union box only */
    unsigned char *cells; /* CLOUD_CELL_* per cell over the bounds (NULL: none) */
    int cn[3];
    vec3 corigin, cinv;  /* bounds.min; cells per metre */
    float base_z, base_band;
    float th_lo, th_hi;  /* smoothstep edges */
} cloud_state;

/* Distance from x to [lo, hi] along one axis (0 inside). */
static inline float cloud_gap(float x, float lo, float hi)
{
    return x < lo ? lo - x : x > hi ? x - hi : 0.0f;
}

/* Whether the box [lo, hi] (a point when lo = hi) meets reach c. */
static inline int cloud_reach_meets(const cloud_reach *c, vec3 lo, vec3 hi)
{
    if (hi.x < c->box.min.x || hi.y < c->box.min.y || hi.z < c->box.min.z ||
        lo.x > c->box.max.x || lo.y > c->box.max.y || lo.z > c->box.max.z)
        return 0;
    if (c->inv_r.x == 0.0f)
        return 1;
    /* (ternaries, not fmaxf: without -ffinite-math-only fmaxf is a call) */
    float ex = cloud_gap(c->center.x, lo.x, hi.x) - c->g;
    float ey = cloud_gap(c->center.y, lo.y, hi.y) - c->g;
    float ez = cloud_gap(c->center.z, lo.z, hi.z) - c->g;
    ex = ex > 0.0f ? ex * c->inv_r.x : 0.0f;
    ey = ey > 0.0f ? ey * c->inv_r.y : 0.0f;
    ez = ez > 0.0f ? ez * c->inv_r.z : 0.0f;
    return ex * ex + ey * ey + ez * ez < 1.0f;
}

/* Whether the box [lo, hi] meets any primitive's reach: if not, the
 * density is 0 at every point of it. */
static inline int cloud_reaches_meet(const cloud_state *s, vec3 lo, vec3 hi)
{
    for (size_t i = 0; i < s->reach_count; i++)
        if (cloud_reach_meets(&s->reaches[i], lo, hi))
            return 1;
    return 0;
}

/* A coarse grid over the bounds classifies cells once per commit so that
 * most points skip the per-reach tests: CLOUD_CELL_CLEAR cells meet no
 * reach (every point in them reads 0), CLOUD_CELL_COVERED cells lie inside
 * one reach (no point in them is culled), CLOUD_CELL_MIXED cells ask the
 * reaches.  Cells are classified grown by 1% of a cell, since a point is
 * mapped to a cell by a float product and floor that may be off by a
 * rounding error at a cell face.  A reach is convex (a Minkowski sum of
 * convex sets), so it holds a box when it holds the box's 8 corners.
 * A build may define a smaller CLOUD_CELLS (the fuzz build does, to commit
 * clouds in microseconds); the classes stay exact at any count. */
#ifndef CLOUD_CELLS
#define CLOUD_CELLS 32
#endif
enum { CLOUD_CELL_CLEAR, CLOUD_CELL_COVERED, CLOUD_CELL_MIXED };

/* Whether the point p (inside the bounds) may have density: its cell's
 * class, the reaches for a mixed cell. */
static inline int cloud_point_reached(const cloud_state *s, vec3 p)
{
    if (!s->cells)
        return cloud_reaches_meet(s, p, p);
    int i = cell_index((p.x - s->corigin.x) * s->cinv.x, s->cn[0]);
    int j = cell_index((p.y - s->corigin.y) * s->cinv.y, s->cn[1]);
    int k = cell_index((p.z - s->corigin.z) * s->cinv.z, s->cn[2]);
    unsigned char c = s->cells[((size_t)k * (size_t)s->cn[1] + (size_t)j) * (size_t)s->cn[0] + (size_t)i];
    if (c == CLOUD_CELL_MIXED)
        return cloud_reaches_meet(s, p, p);
    return c == CLOUD_CELL_COVERED;
}

/* One reach per primitive with support into s->reaches, each shrunk to
 * where the primitive can lift the union field above s->th_lo and grown by
 * grow (density_cloud_cull.c gives the argument); 0 on allocation
 * failure. */
int cloud_build_reaches(cloud_state *s, aabb bounds, float grow);
/* s->cells over the bounds b (NULL when the bounds are degenerate or the
 * allocation fails: every point then asks the reaches). */
void cloud_build_cells(cloud_state *s, aabb b);

#endif
