/* march_path.h: the path integrator, unbiased volumetric path tracing.
 *
 * The reference the single-scattering integrators and every approximation
 * are measured against (docs/rendering.md, section 2.3).  From the camera,
 * a path flies through the volumes by delta tracking against each
 * volume's majorant grid (march_majorant.h): at every tentative collision
 * the emission (and the thesis's ambient term, sigma_s ambient) is
 * counted, then it is a null collision, an absorption (the path ends) or
 * a scattering, drawn by spectral tracking (march_path.c); at a
 * scattering every light is sampled (next-event estimation: solids occlude, volumes
 * attenuate by ratio tracking), and a new direction is drawn from the
 * volume's phase function (phase.h).  Paths end after max_bounces real
 * scatterings, by Russian roulette once their weight is low
 * (march_path_roulette), at a solid (shaded with its finish and the
 * lights, transmittance by ratio tracking) or at the background, which
 * lights the volumes only when the scene's sky_light is on (Blender's
 * world); the camera always sees it.  In a scene of one uniform volume and
 * no solids a camera path never leaves: each flight is forced to collide
 * inside, the light it would have met outside counted with the chance of
 * leaving (march_path.c, forced_flight).
 *
 * Units are the other integrators': phase functions without 1/(4 pi), so
 * a light of colour I gives sigma_s k I at a single scattering, and a
 * background of radiance B gives sigma_s B (the unshadowed ambient's
 * value).  max_bounces 1 is single scattering: the exact integrator's
 * image, up to noise.
 *
 * Where volumes overlap, a real collision belongs to one of them (the one
 * whose tentative collision came first: each volume's collisions are an
 * independent Poisson process), and that volume's phase function is used,
 * not POV-Ray's average. */
#ifndef WISP_MARCH_PATH_H
#define WISP_MARCH_PATH_H

#include "march.h"
#include "rng.h"
#include "sobol.h"

/* Builds every volume's majorant grid; called after march_ctx_cache.
 * Returns OUT_OF_MEMORY (message on the scene's context). */
wisp_status march_path_prepare(march_ctx *mc);

/* The low-discrepancy samples of one camera path (sobol.h): sample index
 * of the pixel's point sets, keyed by pixel and seed.  Group 0's
 * dimensions 0 and 1 place the sample in the pixel (the caller's), 2 and 3
 * draw the first free flight and its event; at the b-th scattering (b <=
 * PATH_LD_BOUNCES) group 2b - 1 draws the sun-disc direction of the first
 * light (when it has a disc), and group 2b the phase direction (0, 1) and the next free flight
 * and event (2, 3).  Every other number comes from the path's stream. */
typedef struct path_ld {
    uint32_t index;
    uint32_t key;
    int group;      /* the group whose four coordinates u holds; -1: none */
    uint32_t u[4];
} path_ld;

/* The key of group g of a pixel's point sets. */
static inline uint32_t path_ld_key(const path_ld *ld, int g)
{
    return (uint32_t)rng_mix64(((uint64_t)ld->key << 32) ^ (uint64_t)(g + 1) * 0x9e3779b97f4a7c15ull);
}

/* Group g's coordinates of ld's point, computed once per group. */
static inline const uint32_t *path_ld_group(path_ld *ld, int g)
{
    if (ld->group != g) {
        sobol_owen4(ld->index, path_ld_key(ld, g), 4, ld->u);
        ld->group = g;
    }
    return ld->u;
}

/* Scatterings whose samples are low-discrepancy; later ones are random. */
#define PATH_LD_BOUNCES 4

/* Bounces before Russian roulette may end a photon (march_photon.c): the
 * first few carry most of a cloud's light and are always followed. */
#define PATH_RR_BOUNCES 3

/* Russian roulette on the weight beta of a path of march_path after each
 * scattering: a path whose weight's largest channel is below
 * PATH_RR_WEIGHT goes on with probability weight / PATH_RR_WEIGHT and is
 * raised to that weight, so dim paths end and bright ones are always
 * followed (of 0.1, 0.15, 0.25 and 0.5, 0.25 gave the Cycles tier's boxes
 * the least error for the time and the cumulus the same within noise,
 * docs/rendering.md 2.3).  Returns 0 when the path ends. */
#define PATH_RR_WEIGHT 0.25f
static inline int march_path_roulette(vec3 *beta, rng_stream *r)
{
    float m = v3_max_coord(*beta);
    if (!(m < PATH_RR_WEIGHT))
        return 1;
    float q = m / PATH_RR_WEIGHT;
    if (rng_01(r) >= q)
        return 0;
    *beta = v3_scale(*beta, 1.0f / q);
    return 1;
}
/* Null collisions one path draws at most (MARCH_MAX_STEPS, the marcher's
 * own guard; transmittance estimates have the same cap in
 * march_majorant_transmittance): where a majorant lies far above the
 * density it bounds (a model's max_density of 1e6 over a box that is
 * mostly empty) nearly every collision is null, and a free flight would
 * draw majorant x length of them (billions).  At the cap the path ends
 * where it is: biased, but the render ends. */
#define PATH_MAX_NULLS MARCH_MAX_STEPS

/* The first tentative collision in volume mv along o + s d, s in (0, s1),
 * starting walk w (the majorant grid lies in the volume's own frame,
 * march_volume_ray). */
static inline int march_path_collision(const march_volume *mv, vec3 o, vec3 d, float s1, rng_stream *r,
                                       march_walk *w, float *s, float *mu)
{
    march_volume_ray(mv, &o, &d);
    return march_majorant_walk(&mv->maj, o, d, 0.0f, s1, w) &&
           march_majorant_step(&mv->maj, w, -logf(1.0f - rng_01(r)), s, mu);
}

/* The tentative collision after the last one of walk w. */
static inline int march_path_collision_next(const march_volume *mv, march_walk *w, rng_stream *r, float *s,
                                            float *mu)
{
    return march_majorant_step(&mv->maj, w, -logf(1.0f - rng_01(r)), s, mu);
}

/* Volume mv's density at the world point p. */
static inline float march_path_density(const march_ctx *mc, march_scratch *sc, const march_volume *mv, vec3 p)
{
    if (!mv->xf && mv->maj.exact > 0.0f) {
        /* a density the majorant grid knows everywhere (a uniform box) */
        sc->count.density_samples++;
        return mv->maj.exact;
    }
    if (!mv->xf && mv->cache.node) {
        /* march_density's read of a cached volume, for one point: clamped
         * into the box, then the cache's trilinear blend */
        const aabb b = mv->local;
        sc->count.density_samples++;
        return march_cache_sample(&mv->cache, clampf(p.x, b.min.x, b.max.x), clampf(p.y, b.min.y, b.max.y),
                                  clampf(p.z, b.min.z, b.max.z));
    }
    float d;
    march_density(mc, sc, mv, 1, &p.x, &p.y, &p.z, &d);
    return d;
}

/* Starts a free flight along (o, d): returns the distance to the first
 * solid (INFINITY: none; *hit describes it and *has_hit says whether there
 * is one, when they are not NULL) and draws every volume's first tentative
 * collision before it into sc->path_s and sc->path_mu (path_s -1: none),
 * each volume's walk to the solid in sc->path_walk for the next ones
 * (march_path_collision_next). */
static inline float march_path_flight(const march_ctx *mc, march_scratch *sc, vec3 o, vec3 d, rng_stream *r,
                                      solid_hit *hit, int *has_hit)
{
    const wisp_scene *s = mc->scene;
    solid_hit own;
    hit = hit ? hit : &own;
    int any = s->solid_count && solids_first_hit(s->solids, s->solid_count, o, d, 0.0f, INFINITY, hit);
    if (has_hit)
        *has_hit = any;
    float tend = any ? hit->t : INFINITY;
    for (size_t v = 0; v < mc->volume_count; v++)
        if (!march_path_collision(&mc->volumes[v], o, d, tend, r, &sc->path_walk[v], &sc->path_s[v], &sc->path_mu[v]))
            sc->path_s[v] = -1.0f;
    return tend;
}

/* The next tentative collision of a flight from o along d. */
typedef struct path_event {
    int volume;     /* whose collision it is */
    float s, mu;    /* its distance along the flight and its majorant */
    vec3 p;         /* its point */
    float density;  /* the volume's density there */
} path_event;

/* Takes the pending tentative collision that comes first (sc->path_s,
 * march_path_flight) into *e and reads its density; 0 when none is left. */
static inline int march_path_next_event(const march_ctx *mc, march_scratch *sc, vec3 o, vec3 d, path_event *e)
{
    int a = -1;
    for (size_t v = 0; v < mc->volume_count; v++)
        if (sc->path_s[v] >= 0.0f && (a < 0 || sc->path_s[v] < sc->path_s[a]))
            a = (int)v;
    if (a < 0)
        return 0;
    e->volume = a;
    e->s = sc->path_s[a];
    e->mu = sc->path_mu[a];
    e->p = v3_madd(o, d, e->s);
    e->density = march_path_density(mc, sc, &mc->volumes[a], e->p);
    return 1;
}

/* A tentative collision's outcome (march_path_event). */
enum { PATH_NULL = 0, PATH_SCATTER = 1, PATH_STOP = 2 };

/* The event at collision e of volume mv for a path of weight *beta, u
 * uniform in [0, 1), by spectral tracking (Kutz et al. 2017, "Spectral and
 * Decomposition Tracking for Rendering Heterogeneous Volumes"): a
 * scattering or a null collision with probabilities by the largest
 * channel of the path weight times each coefficient, so the weights stay
 * bounded.  Absorption is not an event that ends the path but a weight:
 * each event's weight is its coefficient over mu and its probability, so
 * a grey medium's path carries 1 - sigma_a / mu per collision (the albedo
 * at a real one when mu = sigma_t), and Russian roulette ends the paths
 * that have grown dim.  This keeps the light a path finds after an
 * absorption would have ended it: fewer paths end with nothing.  Returns
 * PATH_NULL or PATH_SCATTER with *beta weighted, or PATH_STOP: a pure
 * absorber at its bound, where nothing goes on. */
static inline int march_path_event(const march_volume *mv, const path_event *e, float u, vec3 *beta)
{
    vec3 st = v3_scale(mv->extinction, e->density), ss = v3_scale(mv->scattering, e->density);
    float mu = e->mu;
    vec3 sn = v3_sub(v3(mu, mu, mu), st), bs = v3_mul(*beta, ss), bn = v3_mul(*beta, sn);
    float ws = v3_max_coord(bs), wn = maxf(0.0f, v3_max_coord(bn));
    u *= ws + wn;
    if (!(ws + wn > 0.0f))
        return PATH_STOP;
    if (u >= ws) {
        float k = (ws + wn) / (mu * wn);
        *beta = v3(beta->x * sn.x * k, beta->y * sn.y * k, beta->z * sn.z * k);
        return PATH_NULL;
    }
    float k = (ws + wn) / (mu * ws);
    *beta = v3(beta->x * ss.x * k, beta->y * ss.y * k, beta->z * ss.z * k);
    return PATH_SCATTER;
}

/* What march_path counts besides the volumes' sources (emission and the
 * thesis's ambient) and the solids it ends at. */
enum {
    PATH_BACKGROUND = 1, /* the background seen without a scattering (a camera's) */
    PATH_NO_LIGHTS = 2   /* no light sampled, no sky light, no sun disc: what
                          * the light grid's photons (march_photon.h) leave out */
};

/* One path's radiance estimate along the camera ray (o, d), random numbers
 * from r and, when ld is not NULL, the leading ones from ld's points; flags
 * of PATH_*: without PATH_BACKGROUND the background seen without a
 * scattering is left out (the multiple-scattering grid's paths,
 * march_msgrid.h).  Lights marked
 * volumes_only (the exact integrator's sky directions) are never sampled:
 * the path meets the sky itself. */
vec3 march_path(const march_ctx *mc, march_scratch *sc, vec3 o, vec3 d, rng_stream *r, int flags,
                path_ld *ld);

#endif
