/* march.h: layer 5, ray marching through the scene's volumes.
 *
 * One camera ray at a time: march_ray() (the "exact" integrator, march_exact.c)
 * and march_ray_pov37() (POV-Ray 3.7.0.10 media method 3, march_pov37.c)
 * return the radiance arriving along the ray, including the solid it stops
 * at or the background.  Both share the optical model of ARCHITECTURE.md:
 * per volume m with density d_m, sigma_t = sum d_m (A_m + x_m S_m),
 * epsilon = sum d_m E_m, sigma_s,m = d_m S_m; overlapping volumes add their
 * coefficients and average their phase functions (POVRAY.md 3.1, 3.2).
 *
 * The source term at a sample p seen along unit direction d is
 *   S(p) = epsilon + sum_m sigma_s,m (ambient + k(alpha_l) sum_l I_l,m(p)),
 * k the plain average of the phase functions of every volume containing p,
 * alpha_l = dot(unit p->light, d), and I_l,m the light l reaching p for the
 * scattering of volume m: its colour and fade, zero behind a solid, times
 * exp(-optical depth) of every volume on the way that shadows m (all volumes
 * whose shadow is not "none", and m itself only if self_shadow is on).
 *
 * A volume's emission grid (fire, emitter.h) is marched as one more volume
 * after the scene's, with its own bounds: epsilon there is
 * emitter_radiance() of its density, and it has no extinction, no
 * scattering and casts no shadow.  The exact integrator leaves it out of
 * the phase average (it does not scatter); pov37 counts it, as POV-Ray
 * counts every media present.
 *
 * Light at a sample comes from march_light_in(): a shadow ray per light,
 * or, when the context has a shadow lookup (shadow tables, shadow_table.h), the
 * lookup instead; nothing else in the marcher knows which.
 *
 * Thread safety: a march_ctx is read-only after march_ctx_init and shared
 * by all threads; each thread owns one march_scratch (all per-sample memory,
 * allocated once per render, never per sample). */
#ifndef WISP_MARCH_H
#define WISP_MARCH_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "march_cache.h"
#include "march_majorant.h"
#include "march_skip.h"
#include "scene.h"
#include "solid.h"
#include "vec.h"
#include "xform.h"

/* View samples (and shadow samples) whose densities are evaluated in one
 * density_batch call. */
#define MARCH_CHUNK 16

/* The multiple-scattering light grid of a volume (march_msgrid.h). */
typedef struct march_msgrid {
    vec3 *node;    /* n[0] n[1] n[2] values of J, x fastest; NULL: none */
    vec3 *flux;    /* the same count of F, the first moment of the grey part */
    int n[3];      /* nodes per axis, >= 2 */
    vec3 origin;   /* node (0, 0, 0): the bounds' min corner */
    vec3 inv_h;    /* node spacings per metre */
} march_msgrid;

typedef struct march_volume {
    const wisp_volume *vol;
    aabb box;             /* the world box around the volume: density is 0 outside */
    aabb local;           /* the bounds in the volume's own frame: box when not xf */
    int xf;               /* the volume has a transform (xform.h) */
    float to_local[12];   /* xf: local from world, rows of 3x4 */
    vec3 extinction;      /* A + x S: sigma_t per unit density */
    vec3 scattering;      /* S */
    vec3 emission;        /* E */
    int scatters;         /* any channel of S > 0 */
    phase_fn phase;       /* prepared; POV-Ray's stand-in for pov37 (phase.h) */
    int self_shadow;
    volume_shadow shadow;
    float step;           /* exact integrator: view step (metres) */
    float shadow_step;    /* exact integrator: shadow-ray step (metres) */
    march_skip skip;      /* empty cells (march_skip.h); skip.empty NULL: none */
    march_cache cache;    /* baked density (march_cache.h); cache.node NULL: the model */
    march_majorant maj;   /* path integrator: density bounds per cell (march_path.h) */
    march_msgrid ms;      /* exact: multiply scattered light (march_msgrid.h) */
    float mean_cosine;    /* the phase's <alpha>, for the grid's anisotropy */
    float sky_g;          /* exact: the Henyey-Greenstein g the sky directions scatter by */
    /* an emission grid's volume (scene_volume.emission): emits
     * emitter_radiance(emitter, density), nothing else; NULL: E above */
    const scene_emitter *emitter;
} march_volume;

typedef struct march_light {
    light_type type;
    vec3 to_light;  /* directional: unit vector towards the light */
    vec3 position;  /* point */
    vec3 color;
    float fade_distance, fade_power;
    float cos_half_angle; /* directional: cos of half the angular diameter (1: a point) */
    int volumes_only;     /* a direction of the sky light: lights volumes, not solids */
} march_light;

/* Directions the exact integrator samples the sky light in (scene
 * sky_light): a Fibonacci sphere of as many directional lights, each
 * carrying the background's radiance there over its share of the sphere. */
#define MARCH_SKY_DIRECTIONS 16

/* Light transmittance lookup replacing a shadow ray: the transmittance of
 * light `light` at p for the scattering of volume `volume` (solids and the
 * volumes that shadow it included).  Returns 0 to fall back to a ray. */
typedef int (*march_shadow_lookup_fn)(const void *user, size_t light, size_t volume, vec3 p,
                                      vec3 *transmittance);

typedef struct march_ctx {
    const wisp_scene *scene;
    march_volume *volumes;
    size_t volume_count;
    march_light *lights;
    size_t light_count;
    wisp_integrator integrator; /* EXACT, POV37 or PATH */
    int max_bounces;            /* path: scattering events on a path at most */
    unsigned seed;              /* path: the scene's march.seed */
    int msgrid;                 /* exact: the volumes' ms grids are built and read */
    float time;                 /* passed to every density */
    float termination;          /* exact: stop below this transmittance (every channel) */
    int jitter;                 /* exact: jittered first step */
    int shadows;                /* 0: lights are never attenuated or occluded */
    /* pov37 (POVRAY.md 3.4) */
    int pov_intervals;          /* K */
    int pov_n;                  /* n = max(2, floor(samples / 2) + 1) */
    int pov_depth;              /* aa_level - 1 */
    double pov_threshold;       /* aa_threshold */
    march_shadow_lookup_fn shadow_lookup; /* NULL: shadow rays */
    const void *shadow_user;
} march_ctx;

typedef struct march_counters {
    uint64_t shadow_rays;
    uint64_t density_samples;
    uint64_t skipped_samples; /* of density_samples, those in empty cells (not evaluated) */
} march_counters;

typedef struct march_scratch {
    float *x, *y, *z;      /* MARCH_CHUNK positions on the view ray */
    float *sx, *sy, *sz;   /* MARCH_CHUNK positions on a shadow ray */
    float *dens;           /* volume_count * MARCH_CHUNK densities (view chunk) */
    float *sdens;          /* MARCH_CHUNK densities (shadow chunk) */
    float *dact;           /* volume_count: densities of the active volumes at one sample */
    /* view ray: per volume interval, sorted end points, active volumes */
    float *t0, *t1, *breaks;
    int *active;
    /* shadow ray: the same, kept apart because shadow rays start mid-view-ray */
    float *st0, *st1, *sbreaks;
    int *sactive;
    int *need;             /* volume_count: flags for the shadow ray */
    vec3 *od;              /* volume_count: optical depth along a shadow ray */
    vec3 *light_in;        /* volume_count: light arriving for each active volume */
    vec3 *to_light, *light_at; /* light_count: for shading a solid */
    double *pov_c, *pov_o; /* pov37: C and O (3 each) at an interval's n + 1 base points */
    float *path_s, *path_mu; /* path: volume_count pending tentative collisions, their majorants */
    march_walk *path_walk;   /* path: each volume's walk of its majorant cells along the flight */
    march_counters count;
    /* scratch sits in an array, one per thread: this keeps a thread's
     * counters, written as it marches, off the cache line that holds the
     * next thread's pointers (false sharing) */
    char pad[64];
} march_scratch;

/* Prepares the marcher for scene with the given integrator (EXACT or
 * POV37) and time.  Returns WISP_STATUS_OUT_OF_MEMORY on allocation
 * failure (message on the scene's context). */
wisp_status march_ctx_init(march_ctx *mc, const wisp_scene *scene, wisp_integrator integrator,
                           float time);
void march_ctx_release(march_ctx *mc);
/* Bakes the density caches (march_cache.h) of the volumes that want one,
 * at march.cache's resolution, and rebuilds their empty-cell grids from the
 * caches; in parallel (the context's threads).  progress is polled for a
 * cancel.  Called once after march_ctx_init; without it every density comes
 * from the models.  Returns CANCELLED or OUT_OF_MEMORY (message on the
 * scene's context). */
wisp_status march_ctx_cache(march_ctx *mc, wisp_progress_fn progress, void *user);
/* The cache resolution march_ctx_cache uses for volume v: voxels along the
 * longest side, 0 for none. */
int march_cache_res(const march_ctx *mc, size_t v);
/* Per-thread scratch; returns 0 on allocation failure. */
int march_scratch_init(march_scratch *sc, const march_ctx *mc);
void march_scratch_release(march_scratch *sc);

/* Radiance along the camera ray from o in unit direction d.  u in (0, 1] is
 * the jittered first step: the step grid starts with a step of u times the
 * step length (1 without jitter: equal steps). */
vec3 march_ray(const march_ctx *mc, march_scratch *sc, vec3 o, vec3 d, float u);
/* The same by POV-Ray 3.7.0.10 media method 3 (march_pov37.c). */
vec3 march_ray_pov37(const march_ctx *mc, march_scratch *sc, vec3 o, vec3 d);

/* ---- shared by march.c and march_pov37.c ---- */

/* The ray o + t d in volume mv's own frame: the same t reaches the same
 * point (affine maps keep the parameter), so t stays a world distance. */
static inline void march_volume_ray(const march_volume *mv, vec3 *o, vec3 *d)
{
    if (mv->xf) {
        *o = xform_point(mv->to_local, *o);
        *d = xform_vector(mv->to_local, *d);
    }
}

/* The interval [*t0, *t1] of the ray inside volume mv (its transformed
 * bounds: an oriented box), clipped to [tmin, tmax]; 0 when it misses. */
static inline int march_volume_hit(const march_volume *mv, vec3 o, vec3 d, float tmin, float tmax,
                                   float *t0, float *t1)
{
    if (!mv->xf)
        return aabb_intersect(mv->box, o, d, tmin, tmax, t0, t1);
    march_volume_ray(mv, &o, &d);
    return aabb_intersect(mv->local, o, d, tmin, tmax, t0, t1);
}

/* Density of volume mv at n points (x, y, z), batched; NaN and negative
 * values become 0, infinities are clamped (nothing non-finite enters the
 * integrals).  Points in empty cells of mv->skip get 0 without a model
 * call (the same value the model would give, march_skip.h).  A volume with
 * a cache reads the cache instead of the model (march_cache.h).  The
 * points are world points; a transformed volume takes them into its own
 * frame first (where its skip cells and cache lie), and a point beyond its
 * oriented box by more than 1e-4 of a side reads 0. */
void march_density(const march_ctx *mc, march_scratch *sc, const march_volume *mv, size_t n,
                   const float *x, const float *y, const float *z, float *out);

/* Collects the volumes whose bounds the ray (o, d) crosses within
 * [tmin, tmax] into t0/t1 (t0 > t1 when missed) and the sorted interval
 * end points into breaks; only volumes with sel[v] set if sel != NULL.
 * Returns the number of end points. */
size_t march_intervals(const march_ctx *mc, vec3 o, vec3 d, float tmin, float tmax,
                       const int *sel, float *t0, float *t1, float *breaks);
/* Fills active[] with the volumes whose interval [t0, t1] contains the ray
 * parameter t; returns how many. */
int march_active_at(const march_ctx *mc, const float *t0, const float *t1, float t, int *active);

/* Whether volume w attenuates the light that volume a scatters (w == a:
 * a's self_shadow; otherwise w's shadow is not "none"). */
int march_volume_shadows(const march_ctx *mc, size_t w, size_t a);

/* Direction towards light l from p, distance to it (INFINITY for
 * directional) and its intensity there (colour times POV-Ray fade). */
void march_light_geometry(const march_light *L, vec3 p, vec3 *to_light, float *dist, vec3 *intensity);

/* The source S and extinction sigma_t at a sample p on a ray of unit
 * direction d, inside the nact volumes act[] with densities dens[a]. */
void march_source(const march_ctx *mc, march_scratch *sc, vec3 p, vec3 d, const int *act,
                  int nact, const float *dens, vec3 *sigma_t, vec3 *source);

/* Optical depth per volume (sc->od[w], for volumes with need[w]) along the
 * shadow ray from p towards the light over (0, dist): midpoint steps of
 * shadow_step (exact), or POV-Ray's method 3 with C = 0 (pov37). */
void march_shadow_depth(const march_ctx *mc, march_scratch *sc, vec3 p, vec3 to_light, float dist,
                        const int *need);
void march_shadow_depth_pov37(const march_ctx *mc, march_scratch *sc, vec3 p, vec3 to_light,
                              float dist, const int *need);

/* Shades the solid the ray (o, d) hit: lights occluded by solids and
 * shadowed by volumes (density: transmittance along the shadow ray;
 * bounds: a hard shadow of the bounding box; none). */
vec3 march_shade_solid(const march_ctx *mc, march_scratch *sc, const solid_hit *hit, vec3 o, vec3 d);

/* Steps in one segment at most: a guard against absurd step settings.
 * 2^16 is 512 times finer than the auto step, and keeps one pixel to tens
 * of milliseconds, which is what bounds how fast Ctrl-C takes effect.  A
 * build may lower it (the fuzz build does, tests/fuzz/CMakeLists.txt). */
#ifndef MARCH_MAX_STEPS
#define MARCH_MAX_STEPS (1u << 16)
#endif

/* Steps of about step in len: 1 to MARCH_MAX_STEPS, reckoned in float, as
 * len / step may be inf or NaN (a point light 1e30 m away) and casting that
 * to an integer is undefined. */
static inline size_t march_step_count(float len, float step)
{
    float n = ceilf(len / step);
    return n >= (float)MARCH_MAX_STEPS ? MARCH_MAX_STEPS : n >= 1.0f ? (size_t)n : 1;
}

#endif
