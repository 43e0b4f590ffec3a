/* march_majorant.h: majorant grids for the path integrator.
 *
 * Delta and ratio tracking (Woodcock et al. 1965; Novak et al. 2014,
 * "Residual Ratio Tracking for Estimating Attenuation in Participating
 * Media") draw tentative collisions against a majorant mu >= sigma_t and
 * are unbiased for any such mu; the closer mu is to sigma_t, the fewer
 * null collisions, and a cell with mu = 0 is stepped over in one go.  So
 * each volume gets a coarse grid over its bounds (MARCH_MAJORANT_RES cells
 * along the longest side) holding an upper bound of the density in each
 * cell, and a tracker walks the cells a ray crosses (Amanatides and Woo
 * 1987), as pbrt-v4's majorant grid does.  The bound comes from the
 * density cache when the volume has one (the largest node a trilinear
 * read in the cell can touch: exact for the cache), else from the model's
 * conservative max_density hook (density.h); the lower bound likewise
 * from the smallest node, or the model's min_density hook. */
#ifndef WISP_MARCH_MAJORANT_H
#define WISP_MARCH_MAJORANT_H

#include <stddef.h>

#include "density.h"
#include "march_cache.h"
#include "rng.h"
#include "vec.h"

/* (a build may lower it: the fuzz build uses 4, as any size gives an
 * upper bound) */
#ifndef MARCH_MAJORANT_RES
#define MARCH_MAJORANT_RES 32
#endif

typedef struct march_majorant {
    float *cell;    /* n[0] n[1] n[2] density bounds, x fastest; NULL: not built */
    float *floor;   /* the same cells' lower bounds (0 where unknown) */
    int n[3];
    aabb box;       /* the volume's bounds, in its own frame */
    vec3 inv_cell;  /* cells per metre per axis */
    vec3 cell_size; /* metres per cell per axis */
    float scale;    /* sigma_t's largest channel per unit density (> 0) */
    float exact;    /* > 0: the density at every point of the box (a uniform
                     * model's bounds meet in every cell); 0: not known */
} march_majorant;

/* Builds the grid of volume v over box at time t, from cache c when it has
 * nodes, with mu = scale * bound (scale > 0: the largest channel of A + x S,
 * or any positive number for a volume that only emits).  Returns 0 only on
 * allocation failure. */
int march_majorant_build(march_majorant *m, const wisp_volume *v, const march_cache *c, aabb box,
                         float scale, float t);
void march_majorant_release(march_majorant *m);

/* A walk along the cells a ray crosses (Amanatides and Woo 1987), kept
 * between the tentative collisions of one free flight, so that each next
 * one goes on from the cell of the last instead of walking the ray's start
 * again. */
typedef struct march_walk {
    int idx[3], step[3];
    float next[3], delta[3]; /* distances to each axis's next cell boundary; per cell */
    float t, b;              /* where the walk of whole cells stands, and its end */
    int guard;
    int pending;             /* 1: the last collision's cell is not yet walked out */
    float pos, cell_end, cell_mu; /* the last collision, its cell's end and majorant */
} march_walk;

/* Starts w along o + s d over (s0, s1); 0 when the ray misses the grid's
 * box or the interval is empty.  s is the world distance when the world
 * direction has length 1, whatever |d| (a ray in a volume's own frame,
 * march_volume_ray, keeps the world parameter). */
int march_majorant_walk(const march_majorant *m, vec3 o, vec3 d, float s0, float s1, march_walk *w);

/* The tentative collision at majorant optical depth tau beyond where w
 * stands (its start, then each collision it returned): 1 with its distance
 * *s and the cell's majorant *mu (> 0), 0 when the walk ends first.  With
 * tau exponential (-log(1 - u)), delta tracking's next collision: the
 * exponential has no memory, so the walk goes on from the last. */
int march_majorant_step(const march_majorant *m, march_walk *w, float tau, float *s, float *mu);

/* Russian roulette of a transmittance estimate: once its largest channel
 * is below MARCH_RR_TRANSMITTANCE it survives with probability
 * 1 - MARCH_RR_KILL and is divided by that, so a nearly opaque shadow ray
 * costs a few more collisions instead of every one to the light, and no
 * survivor is boosted by more than 4x at a time (light tails; pbrt-v4
 * does the same). */
#define MARCH_RR_TRANSMITTANCE 0.05f
#define MARCH_RR_KILL 0.75f

/* The density at world parameter s of the ray being tracked. */
typedef float (*march_density_at)(void *user, float s);

/* Multiplies *T by an unbiased estimate of the transmittance along o + s d
 * over (s0, s1) of a volume of extinction sigma per unit density (a colour)
 * whose densities density() reads: residual ratio tracking (Novak et al.
 * 2014, "Residual Ratio Tracking for Estimating Attenuation in
 * Participating Media").  The density splits into each cell's floor, a
 * control whose optical depth is summed exactly, and the residual above
 * it, tracked by collisions against the rate scale * (bound - floor):
 *   T = exp(-sigma * floor depth) * prod (1 - sigma (density - floor) / mu).
 * Where the grid knows the density everywhere (exact > 0: a uniform box)
 * the transmittance is exp(-sigma density length), exact, with no
 * collisions; with a floor of 0 it is ratio tracking.  Roulette as above, on the running
 * estimate.  Returns 0 (and *T = 0) when the estimate ended at 0. */
int march_majorant_transmittance(const march_majorant *m, vec3 o, vec3 d, float s0, float s1, vec3 sigma,
                                 rng_stream *r, march_density_at density, void *user, vec3 *T);

#endif
