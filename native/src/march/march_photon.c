/* march_photon.c: light tracing (march_photon.h): photons from the lights,
 * delta tracking and spectral tracking's weights as the camera paths of
 * march_path.c, phase sampling, and Russian roulette on every weight below
 * 1 after PATH_RR_BOUNCES scatterings. */
#include "march_photon.h"

#include <math.h>
#include <stdlib.h>

#include "march_path.h"
#include "sky.h"

#define PHOTON_PI 3.14159265f

static float grey(vec3 v) { return (v.x + v.y + v.z) * (1.0f / 3.0f); }

int march_photon_usable(const march_ctx *mc)
{
    if (!mc->shadows)
        return 0;
    for (size_t a = 0; a < mc->volume_count; a++) {
        if (!mc->volumes[a].scatters)
            continue;
        for (size_t w = 0; w < mc->volume_count; w++)
            if (!mc->volumes[w].emitter && !march_volume_shadows(mc, w, a))
                return 0;
    }
    return 1;
}

/* The solid angle a point light at c sends photons into (the cone around
 * the bounding sphere, or the whole sphere from inside it) and the cone's
 * cosine. */
static float point_cone(const march_photon_lights *pl, vec3 c, float *cos_max)
{
    float dc = v3_len(v3_sub(pl->centre, c));
    if (!(dc > pl->radius * 1.001f) || !isfinite(dc)) {
        *cos_max = -1.0f;
        return 4.0f * PHOTON_PI;
    }
    float s = pl->radius / dc;
    *cos_max = sqrtf(fmaxf(0.0f, 1.0f - s * s));
    return 2.0f * PHOTON_PI * (1.0f - *cos_max);
}

int march_photon_lights_init(march_photon_lights *pl, const march_ctx *mc)
{
    pl->count = (int)mc->light_count + 1;
    pl->cdf = calloc((size_t)pl->count + 1, sizeof *pl->cdf);
    if (!pl->cdf)
        return 0;
    aabb u = {v3(INFINITY, INFINITY, INFINITY), v3(-INFINITY, -INFINITY, -INFINITY)};
    int any = 0;
    for (size_t v = 0; v < mc->volume_count; v++)
        if (mc->volumes[v].scatters) {
            u.min = v3_min(u.min, mc->volumes[v].box.min);
            u.max = v3_max(u.max, mc->volumes[v].box.max);
            any = 1;
        }
    pl->power = 0.0f;
    if (!any)
        return 1;
    pl->box = u;
    pl->centre = v3_scale(v3_add(u.min, u.max), 0.5f);
    pl->radius = fmaxf(0.5f * v3_len(v3_sub(u.max, u.min)), 1e-6f);
    if (!isfinite(pl->radius) || !isfinite(pl->centre.x + pl->centre.y + pl->centre.z))
        return 1;
    /* estimates of each emitter's power towards the volumes, for drawing
     * photons among them: a light's 4 pi I (a point light's at the
     * sphere's centre) times the bounding sphere's disc; the sky's 4 pi B
     * times the disc, B the mean radiance over a Fibonacci sphere of
     * directions */
    float disc = PHOTON_PI * pl->radius * pl->radius, sum = 0.0f;
    for (size_t l = 0; l < mc->light_count; l++) {
        const march_light *L = &mc->lights[l];
        float P = 0.0f;
        if (!L->volumes_only) {
            vec3 to, I;
            float dist;
            march_light_geometry(L, pl->centre, &to, &dist, &I);
            P = 4.0f * PHOTON_PI * disc * fmaxf(0.0f, grey(I));
        }
        pl->cdf[l + 1] = sum += isfinite(P) ? P : 0.0f;
    }
    float sky = 0.0f;
    if (mc->scene->sky_light) {
        const int n = 64;
        for (int i = 0; i < n; i++) {
            float z = 1.0f - (2.0f * (float)i + 1.0f) / (float)n, r = sqrtf(fmaxf(0.0f, 1.0f - z * z));
            float phi = 2.39996323f * (float)i;
            sky += fmaxf(0.0f, grey(sky_radiance(&mc->scene->background, v3(r * cosf(phi), r * sinf(phi), z))));
        }
        sky *= 4.0f * PHOTON_PI * disc / (float)n;
    }
    pl->cdf[pl->count] = sum += isfinite(sky) ? sky : 0.0f;
    if (!(sum > 0.0f) || !isfinite(sum))
        return 1;
    for (int l = 1; l <= pl->count; l++)
        pl->cdf[l] /= sum;
    pl->power = sum;
    return 1;
}

void march_photon_lights_release(march_photon_lights *pl)
{
    free(pl->cdf);
    pl->cdf = NULL;
}

/* A point where a photon travelling along t enters the volumes' box,
 * uniform over the box's projection (a face by its projected area, then a
 * point on it), set back by the bounding sphere's diameter; *area gets the
 * projected area. */
static vec3 box_origin(const march_photon_lights *pl, vec3 t, rng_stream *r, float *area)
{
    vec3 lo = pl->box.min, hi = pl->box.max, e = v3_sub(hi, lo);
    float fa[3] = {fabsf(t.x) * e.y * e.z, fabsf(t.y) * e.x * e.z, fabsf(t.z) * e.x * e.y};
    *area = fa[0] + fa[1] + fa[2];
    float u = rng_01(r) * *area, v = rng_01(r);
    int f = u < fa[0] ? 0 : u < fa[0] + fa[1] ? 1 : 2;
    float w = (f == 0 ? u : f == 1 ? u - fa[0] : u - fa[0] - fa[1]) / (fa[f] > 0.0f ? fa[f] : 1.0f);
    w = clampf(w, 0.0f, 1.0f);
    float c[3] = {lo.x, lo.y, lo.z}, ext[3] = {e.x, e.y, e.z}, tv[3] = {t.x, t.y, t.z};
    int a1 = (f + 1) % 3, a2 = (f + 2) % 3;
    /* the face the photon enters by: the low one when it travels up the axis */
    c[f] = tv[f] >= 0.0f ? c[f] : c[f] + ext[f];
    c[a1] += w * ext[a1];
    c[a2] += v * ext[a2];
    return v3_madd(v3(c[0], c[1], c[2]), t, -2.0f * pl->radius);
}

void march_photon_trace(const march_ctx *mc, march_scratch *sc, const march_photon_lights *pl, long n,
                        rng_stream *r, march_photon_track_fn track, void *user)
{
    const wisp_scene *s = mc->scene;
    if (!(pl->power > 0.0f))
        return;
    /* the emitter, by its share of the power */
    float u = rng_01(r);
    int l = 0;
    while (l < pl->count - 1 && u >= pl->cdf[l + 1])
        l++;
    float prob = pl->cdf[l + 1] - pl->cdf[l];
    if (!(prob > 0.0f))
        return;
    float share = 1.0f / ((float)n * prob);
    const march_light *L = l < (int)mc->light_count ? &mc->lights[l] : NULL;
    vec3 o, t, w0 = v3(0, 0, 0);
    float cone = 0.0f; /* a point light's solid angle; its power is set at the first collision */
    if (L && L->type == LIGHT_POINT) {
        float cmax;
        cone = point_cone(pl, L->position, &cmax);
        vec3 axis = v3_sub(pl->centre, L->position);
        float al = v3_len(axis);
        axis = al > 0.0f && isfinite(al) ? v3_scale(axis, 1.0f / al) : v3(0, 0, 1);
        float c = 1.0f - rng_01(r) * (1.0f - cmax);
        t = v3_around(axis, c, 2.0f * PHOTON_PI * rng_01(r));
        o = L->position;
    } else {
        vec3 from;
        if (L) {
            from = L->to_light;
            if (L->cos_half_angle < 1.0f)
                from = v3_around(from, 1.0f - rng_01(r) * (1.0f - L->cos_half_angle), 2.0f * PHOTON_PI * rng_01(r));
            w0 = v3_scale(L->color, 4.0f * PHOTON_PI * share);
        } else {
            float z = 1.0f - 2.0f * rng_01(r), phi = 2.0f * PHOTON_PI * rng_01(r);
            float rr = sqrtf(fmaxf(0.0f, 1.0f - z * z));
            from = v3(rr * cosf(phi), rr * sinf(phi), z);
            w0 = v3_scale(sky_radiance(&s->background, from), 4.0f * PHOTON_PI * share);
        }
        t = v3_scale(from, -1.0f);
        float area;
        o = box_origin(pl, t, r, &area);
        w0 = v3_scale(w0, area);
        /* a solid between the light and the photon's start casts its shadow too */
        if (s->solid_count && solids_occlude(s->solids, s->solid_count, o, from, 0.0f, INFINITY))
            return;
        if (!(v3_max_coord(w0) > 0.0f))
            return;
    }

    vec3 beta = v3(1, 1, 1);
    int bounces = 0;
    size_t nulls = 0;
    for (;;) {
        /* a solid absorbs the photon: its flight just ends there */
        march_path_flight(mc, sc, o, t, r, NULL, NULL);
        int scattered = 0;
        path_event e;
        while (march_path_next_event(mc, sc, o, t, &e)) {
            const march_volume *mv = &mc->volumes[e.volume];
            if (bounces > 0 && e.density > 0.0f)
                track(user, e.volume, e.p, t, e.density, v3_scale(v3_mul(w0, beta), 1.0f / e.mu));
            int ev = march_path_event(mv, &e, rng_01(r), &beta);
            if (ev == PATH_STOP)
                return;
            if (ev == PATH_NULL) {
                if (++nulls >= PATH_MAX_NULLS)
                    return;
                if (!march_path_collision_next(mv, &sc->path_walk[e.volume], r, &sc->path_s[e.volume],
                                               &sc->path_mu[e.volume]))
                    sc->path_s[e.volume] = -1.0f;
                continue;
            }
            if (bounces >= mc->max_bounces)
                return;
            if (bounces == 0 && L && L->type == LIGHT_POINT) {
                /* the photons of a point light cross a sphere of radius d
                 * around it at cone / (n prob d^2) per unit area */
                vec3 to, I;
                float dist;
                march_light_geometry(L, e.p, &to, &dist, &I);
                w0 = v3_scale(I, 4.0f * PHOTON_PI * cone * dist * dist * share);
                if (!(v3_max_coord(w0) > 0.0f) || !isfinite(v3_max_coord(w0)))
                    return;
            }
            bounces++;
            vec3 nt = phase_sample(&mv->phase, t, r);
            beta = v3_scale(beta, mv->phase.mean);
            o = e.p;
            t = nt;
            scattered = 1;
            break;
        }
        if (!scattered)
            return;
        if (bounces >= PATH_RR_BOUNCES) {
            float q = fminf(1.0f, v3_max_coord(beta));
            if (rng_01(r) >= q)
                return;
            beta = v3_scale(beta, 1.0f / q);
        }
    }
}
