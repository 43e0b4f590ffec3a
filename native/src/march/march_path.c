/* march_path.c: the path integrator (march_path.h): delta tracking for
 * free flights, ratio tracking for transmittance, next-event estimation of
 * every light, phase-function sampling, Russian roulette. */
#include "march_path.h"

#include <math.h>

#include "context.h"
#include "sky.h"
#include "solid.h"

#define PATH_PI 3.14159265f

wisp_status march_path_prepare(march_ctx *mc)
{
    for (size_t v = 0; v < mc->volume_count; v++) {
        march_volume *mv = &mc->volumes[v];
        float scale = v3_max_coord(mv->extinction);
        /* a volume that only emits still needs collisions to count its light */
        if (!(scale > 0.0f))
            scale = 1.0f;
        if (!march_majorant_build(&mv->maj, mv->vol, &mv->cache, mv->local, scale, mc->time))
            return wisp_fail(mc->scene->ctx, WISP_STATUS_OUT_OF_MEMORY, "render: out of memory");
    }
    return WISP_STATUS_OK;
}

/* A density read on a shadow ray (march_majorant_transmittance). */
typedef struct shadow_read {
    const march_ctx *mc;
    march_scratch *sc;
    const march_volume *mv;
    vec3 p, dir;
} shadow_read;

static float shadow_density(void *user, float s)
{
    const shadow_read *q = user;
    return march_path_density(q->mc, q->sc, q->mv, v3_madd(q->p, q->dir, s));
}

/* Transmittance from p along unit dir over (0, dist) through the volumes
 * that shadow volume a's scattering (for_solid: those that shadow solids
 * by their density): residual ratio tracking (march_majorant.h), the
 * product of each volume's own.  The control part is exact, so the
 * estimate is the true transmittance where the density is known to be
 * constant, not the 0-or-1 of ratio tracking against a tight majorant. */
static vec3 transmittance(const march_ctx *mc, march_scratch *sc, vec3 p, vec3 dir, float dist,
                          int a, int for_solid, rng_stream *r)
{
    vec3 T = v3(1, 1, 1);
    for (size_t w = 0; w < mc->volume_count; w++) {
        const march_volume *mv = &mc->volumes[w];
        if (for_solid ? mv->shadow != SHADOW_DENSITY : !march_volume_shadows(mc, w, (size_t)a))
            continue;
        vec3 o = p, d = dir;
        march_volume_ray(mv, &o, &d);
        shadow_read q = {mc, sc, mv, p, dir};
        if (!march_majorant_transmittance(&mv->maj, o, d, 0.0f, dist, mv->extinction, r, shadow_density, &q, &T))
            return T;
    }
    return T;
}

/* A direction towards light L from p, drawn over the sun's disc when it
 * has an angular diameter; its intensity and distance. */
static vec3 light_sample(const march_light *L, vec3 p, rng_stream *r, float *dist, vec3 *intensity)
{
    vec3 to_light;
    march_light_geometry(L, p, &to_light, dist, intensity);
    if (L->type == LIGHT_DIRECTIONAL && L->cos_half_angle < 1.0f) {
        /* uniform over the cone's solid angle */
        float c = 1.0f - rng_01(r) * (1.0f - L->cos_half_angle);
        to_light = v3_around(to_light, c, 2.0f * PATH_PI * rng_01(r));
    } else {
        (void)rng_01(r), (void)rng_01(r); /* the same stream layout for every light */
    }
    return to_light;
}

/* The density of light l's direction sampling over its disc, per
 * steradian; 0 for a light that is a point or a single direction. */
static float disc_pdf(const march_light *L)
{
    return L->type == LIGHT_DIRECTIONAL && L->cos_half_angle < 1.0f && !L->volumes_only
               ? 1.0f / (2.0f * PATH_PI * (1.0f - L->cos_half_angle))
               : 0.0f;
}

/* A sun with a disc is reached two ways, by sampling the disc and by a
 * phase-sampled direction that escapes into it; multiple importance
 * sampling (Veach and Guibas 1995, the balance heuristic) weights each, so
 * a sharp forward lobe (a droplet's, k ~ 10^4) seen near the sun is found
 * by the phase instead of as fireflies of the disc's samples.  Returns the
 * disc sampling's weight; 1 without shadows (the escape then never counts
 * the sun) or for a light without a disc. */
static float sun_weight(const march_ctx *mc, const march_light *L, const phase_fn *f, float alpha)
{
    float pl = disc_pdf(L);
    if (!(pl > 0.0f) || !mc->shadows)
        return 1.0f;
    return pl / (pl + phase_pdf(f, alpha));
}

/* Whether a light has a disc that an escaping path can meet. */
static int any_disc(const march_ctx *mc)
{
    for (size_t l = 0; l < mc->light_count; l++)
        if (disc_pdf(&mc->lights[l]) > 0.0f && mc->shadows)
            return 1;
    return 0;
}

/* What a path escaping along d after a scattering whose phase drew d with
 * density pdf sees of the suns' discs: their radiance (4 pi I over the
 * disc's solid angle, in k's units), times the phase sampling's weight. */
static vec3 sun_discs(const march_ctx *mc, vec3 d, float pdf)
{
    vec3 sum = v3(0, 0, 0);
    if (!mc->shadows)
        return sum;
    for (size_t l = 0; l < mc->light_count; l++) {
        const march_light *L = &mc->lights[l];
        float pl = disc_pdf(L);
        if (!(pl > 0.0f) || v3_dot(d, L->to_light) < L->cos_half_angle)
            continue;
        sum = v3_madd(sum, L->color, 4.0f * PATH_PI * pl * (pdf / (pl + pdf)));
    }
    return sum;
}

/* The lights' single scattering at p for volume a seen along d, per unit
 * sigma_s: sum_l k(alpha_l) I_l T_l. */
static vec3 direct_light(const march_ctx *mc, march_scratch *sc, vec3 p, vec3 d, int a, rng_stream *r)
{
    const wisp_scene *s = mc->scene;
    const march_volume *mv = &mc->volumes[a];
    vec3 sum = v3(0, 0, 0);
    for (size_t l = 0; l < mc->light_count; l++) {
        float dist;
        vec3 I;
        vec3 to_light = light_sample(&mc->lights[l], p, r, &dist, &I);
        if (!(v3_max_coord(I) > 0.0f) || mc->lights[l].volumes_only)
            continue;
        if (mc->shadows) {
            sc->count.shadow_rays++;
            if (s->solid_count && solids_occlude(s->solids, s->solid_count, p, to_light, 0.0f, dist))
                continue;
            I = v3_mul(I, transmittance(mc, sc, p, to_light, dist, a, 0, r));
        }
        float alpha = v3_dot(to_light, d);
        sum = v3_madd(sum, I, phase_eval(&mv->phase, alpha) * sun_weight(mc, &mc->lights[l], &mv->phase, alpha));
    }
    return sum;
}

/* A solid's finish at the hit, its lights attenuated by ratio tracking. */
static vec3 shade_solid(const march_ctx *mc, march_scratch *sc, const solid_hit *hit, vec3 o, vec3 d,
                        rng_stream *r)
{
    const wisp_scene *s = mc->scene;
    vec3 p = v3_madd(o, d, hit->t), n = hit->normal;
    float scale = 1.0f + fmaxf(fabsf(p.x), fmaxf(fabsf(p.y), fabsf(p.z)));
    vec3 q = v3_madd(p, n, 1e-4f * scale); /* off the surface: no self-shadowing acne */
    for (size_t l = 0; l < mc->light_count; l++) {
        float dist;
        vec3 I;
        vec3 to_light = light_sample(&mc->lights[l], q, r, &dist, &I);
        sc->to_light[l] = to_light;
        if (mc->lights[l].volumes_only) {
            sc->light_at[l] = v3(0, 0, 0);
            continue;
        }
        if (mc->shadows && v3_dot(n, to_light) > 0.0f) {
            sc->count.shadow_rays++;
            int blocked = s->solid_count && solids_occlude(s->solids, s->solid_count, q, to_light, 0.0f, dist);
            for (size_t w = 0; w < mc->volume_count && !blocked; w++) {
                float a, b;
                const march_volume *mv = &mc->volumes[w];
                /* figure 3.4 left: the bounding box casts a hard shadow */
                blocked = mv->shadow == SHADOW_BOUNDS &&
                          march_volume_hit(mv, q, to_light, 0.0f, dist, &a, &b) && b >= a;
            }
            I = blocked ? v3(0, 0, 0) : v3_mul(I, transmittance(mc, sc, q, to_light, dist, 0, 1, r));
        }
        sc->light_at[l] = I;
    }
    return solid_shade(&s->solids[hit->index], p, n, d, s->ambient, sc->to_light, sc->light_at,
                       mc->light_count);
}

/* Gives r the coordinates dims [d0, d0 + n) of ld's group g. */
static void give_ld(rng_stream *r, path_ld *ld, int g, int d0, int n)
{
    rng_give(r, path_ld_group(ld, g) + d0, n);
}

/* A path between events: at a scattering in volume `volume` whose new
 * direction is still to draw (volume >= 0), or about to fly from o along d. */
typedef struct path_state {
    vec3 o, d, beta;
    int volume;
    int bounces;
    /* after the last scattering the path still flies, to meet the sky, a
     * sun's disc or a solid unscattered: a real collision then ends it, and
     * the volumes' sources along the way (light scattered once more) are
     * not counted */
    int last;
    float pdf;        /* the phase's density of the direction d was drawn with */
    size_t nulls;
    int flight_group; /* the group of the next free flight's samples; -1: random */
} path_state;

/* What a path leaving along st->d after st->bounces scatterings sees,
 * per unit weight: the background (seen by a camera, or as the sky light)
 * and the suns' discs. */
static vec3 escape_light(const march_ctx *mc, const path_state *st, int flags)
{
    const wisp_scene *s = mc->scene;
    const int lights = !(flags & PATH_NO_LIGHTS);
    vec3 e = v3(0, 0, 0);
    if ((st->bounces == 0 && (flags & PATH_BACKGROUND)) || (st->bounces > 0 && lights && s->sky_light))
        e = sky_radiance(&s->background, st->d);
    if (st->bounces > 0 && lights)
        e = v3_add(e, sun_discs(mc, st->d, st->pdf));
    return e;
}

/* Whether camera paths force their collisions (forced_flight). */
static int forced_flights(const march_ctx *mc)
{
    if (mc->volume_count != 1 || mc->scene->solid_count)
        return 0;
    const march_majorant *m = &mc->volumes[0].maj;
    return m->cell && m->n[0] == 1 && m->n[1] == 1 && m->n[2] == 1 && m->cell[0] > 0.0f;
}

/* A camera path's free flight, forced to collide (the forced collisions
 * of neutron transport; Lux and Koblinger 1991, "Monte Carlo Particle
 * Transport Methods"), where that is cheap and exact: in the
 * one volume of a scene without solids whose majorant is one cell (a
 * uniform density), the chance p = 1 - exp(-mu l) of a tentative collision
 * on the chord l is known.  The escape's light (the sky light, a sun's
 * disc) is counted now with weight 1 - p, and the collision is drawn from
 * the exponential cut to the chord with weight p: no path ends by leaving a
 * small or thin volume, so each carries on collecting light at lower
 * weight, and Russian roulette ends the dim ones.  The first collision
 * goes to sc->path_s as march_path_flight's would.  Returns 0 when the
 * chord is empty (the escape then took the whole weight). */
static int forced_flight(const march_ctx *mc, march_scratch *sc, path_state *st, rng_stream *r, int flags,
                         vec3 *L)
{
    const march_volume *mv = &mc->volumes[0];
    const march_majorant *m = &mv->maj;
    march_walk *w = &sc->path_walk[0];
    vec3 o = st->o, d = st->d;
    march_volume_ray(mv, &o, &d);
    int in = march_majorant_walk(m, o, d, 0.0f, INFINITY, w);
    /* the chord's majorant optical depth (one cell) and 1 - exp(-tau),
     * its first terms where the difference would lose its digits */
    float tau = in ? m->scale * m->cell[0] * (w->b - w->t) : 0.0f;
    float p = tau < 1e-3f ? tau * (1.0f - 0.5f * tau) : 1.0f - expf(-tau);
    *L = v3_add(*L, v3_mul(st->beta, v3_scale(escape_light(mc, st, flags), 1.0f - p)));
    if (!(p > 0.0f))
        return 0;
    /* the optical depth to the collision, exponential cut to (0, tau):
     * -log(1 - u p) */
    float x = rng_01(r) * p;
    if (!march_majorant_step(m, w, x < 1e-3f ? x * (1.0f + 0.5f * x) : -logf(1.0f - x), &sc->path_s[0],
                             &sc->path_mu[0]))
        return 0;
    st->beta = v3_scale(st->beta, p);
    return 1;
}

vec3 march_path(const march_ctx *mc, march_scratch *sc, vec3 o0, vec3 d0, rng_stream *r, int flags,
                path_ld *ld)
{
    const wisp_scene *s = mc->scene;
    const int lights = !(flags & PATH_NO_LIGHTS);
    const int force = ld && forced_flights(mc);
    path_state st = {o0, d0, v3(1, 1, 1), -1, 0, 0, 0.0f, 0, ld ? 0 : -1};
    vec3 L = v3(0, 0, 0);
    for (;;) {
        if (st.volume >= 0) {
            const march_volume *mv = &mc->volumes[st.volume];
            if (ld && st.bounces <= PATH_LD_BOUNCES) {
                give_ld(r, ld, 2 * st.bounces, 0, 2);
                st.flight_group = 2 * st.bounces;
            }
            vec3 nd = phase_sample(&mv->phase, st.d, r);
            st.pdf = phase_pdf(&mv->phase, v3_dot(nd, st.d));
            /* k / (4 pi pdf): 1 for the normalised phases */
            st.beta = v3_scale(st.beta, mv->phase.mean);
            st.d = nd;
            st.volume = -1;
            if (!march_path_roulette(&st.beta, r))
                return L;
        }
        if (st.flight_group >= 0) {
            give_ld(r, ld, st.flight_group, 2, 2);
            st.flight_group = -1;
        }
        vec3 o = st.o, d = st.d;
        solid_hit hit;
        int has_hit = 0;
        if (force && !st.last) {
            if (!forced_flight(mc, sc, &st, r, flags, &L))
                return L;
        } else
            march_path_flight(mc, sc, o, d, r, &hit, &has_hit);
        path_event e;
        while (march_path_next_event(mc, sc, o, d, &e)) {
            int a = e.volume;
            const march_volume *mv = &mc->volumes[a];
            vec3 p = e.p;
            vec3 ss = v3_scale(mv->scattering, e.density);
            /* sources, counted at every tentative collision (the collision
             * estimator: E[sum of w eps / mu] = integral of T eps) */
            vec3 eps = mv->emitter ? emitter_radiance(mv->emitter, e.density) : v3_scale(mv->emission, e.density);
            vec3 src = v3_add(eps, v3_mul(ss, s->ambient));
            if (!st.last)
                L = v3_add(L, v3_scale(v3_mul(st.beta, src), 1.0f / e.mu));
            int ev = march_path_event(mv, &e, rng_01(r), &st.beta);
            if (ev == PATH_STOP)
                return L;
            if (ev == PATH_NULL) {
                if (++st.nulls >= PATH_MAX_NULLS)
                    return L;
                if (!march_path_collision_next(mv, &sc->path_walk[a], r, &sc->path_s[a], &sc->path_mu[a]))
                    sc->path_s[a] = -1.0f;
                continue;
            }
            if (st.last)
                return L;
            st.bounces++;
            if (ld && st.bounces <= PATH_LD_BOUNCES && mc->light_count && mc->lights[0].cos_half_angle < 1.0f)
                give_ld(r, ld, 2 * st.bounces - 1, 0, 2); /* the first light's disc */
            if (lights)
                L = v3_add(L, v3_mul(st.beta, direct_light(mc, sc, p, d, a, r)));
            if (st.bounces >= mc->max_bounces) {
                if (!(lights && (s->sky_light || any_disc(mc))) && !s->solid_count)
                    return L;
                st.last = 1;
            }
            st.o = p;
            st.volume = a;
            break;
        }
        if (st.volume < 0) {
            if (has_hit)
                return v3_add(L, v3_mul(st.beta, shade_solid(mc, sc, &hit, o, d, r)));
            return v3_add(L, v3_mul(st.beta, escape_light(mc, &st, flags)));
        }
    }
}
