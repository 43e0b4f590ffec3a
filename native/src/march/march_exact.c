/* march_exact.c: the exact integrator, march_ray (march.h; Hillaire 2016,
 * "Physically Based Sky, Atmosphere and Cloud Rendering in Frostbite",
 * energy-conserving integration), on march.c's shared core: the ray is
 * cut at every volume boundary into segments with a constant set of volumes;
 * each segment into n equal steps of length ds <= step, the whole grid
 * shifted by the jitter u in [0, 1) (a first step of u ds).  A sample at the
 * middle of each step gives sigma_t and the source S, taken constant over
 * the step and integrated analytically:
 *   L += T S (1 - exp(-sigma_t ds)) / sigma_t   (S ds when sigma_t -> 0)
 *   T *= exp(-sigma_t ds)
 * so constant media are exact for any step and brightness does not drift
 * with the step size.  The march stops when every channel of T falls below
 * `termination` (the rest of the ray is then taken as the last sample's
 * medium continuing, see below), at the first solid (shaded and attenuated
 * by T) or leaves to the background. */
#include "march.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "context.h"
#include "density.h"
#include "march_msgrid.h"
#include "sky.h"

/* Live runs of one view-ray segment that empty-space skipping tracks; a
 * segment with more is marched whole. */
#define MARCH_RUNS 64

static float absorb_integral(float st, float ds)
{
    /* (1 - exp(-st ds)) / st, and its limit ds as st -> 0 */
    float x = st * ds;
    return x > 1e-5f ? -expm1f(-x) / st : ds * (1.0f - 0.5f * x);
}

vec3 march_ray(const march_ctx *mc, march_scratch *sc, vec3 o, vec3 d, float u)
{
    const wisp_scene *s = mc->scene;
    solid_hit hit;
    int has_hit = s->solid_count && solids_first_hit(s->solids, s->solid_count, o, d, 0.0f, INFINITY, &hit);
    float tend = has_hit ? hit.t : INFINITY;
    size_t nb = march_intervals(mc, o, d, 0.0f, tend, NULL, sc->t0, sc->t1, sc->breaks);
    vec3 L = v3(0, 0, 0), T = v3(1, 1, 1);
    for (size_t k = 0; k + 1 < nb; k++) {
        float a = sc->breaks[k], b = sc->breaks[k + 1];
        if (!(b > a))
            continue;
        int na = march_active_at(mc, sc->t0, sc->t1, 0.5f * (a + b), sc->active);
        if (na == 0)
            continue;
        float step = INFINITY;
        for (int i = 0; i < na; i++)
            step = fminf(step, mc->volumes[sc->active[i]].step);
        size_t n = march_step_count(b - a, step);
        float ds = (b - a) / (float)n;
        /* Step k covers [a + (k - 1 + u) ds, a + (k + u) ds] clipped to the
         * segment (k = 0..n): the first step is the jittered fraction u of a
         * step; every sample sits at the middle of its step, so the rule stays
         * second-order for any u. */
        size_t nsteps = n + 1;
        /* Empty-space skipping along the ray: with one volume here and its
         * empty-cell grid, only the steps whose samples can fall in live
         * cells are visited.  A sample in an empty cell reads 0 and adds
         * nothing (the `continue` below), so leaving it out changes no
         * bit; the rest keep their step index, position and order. */
        size_t kr0[MARCH_RUNS], kr1[MARCH_RUNS];
        int nruns = 1;
        kr0[0] = 0;
        kr1[0] = nsteps;
        const march_skip *sk = na == 1 ? &mc->volumes[sc->active[0]].skip : NULL;
        if (sk && sk->empty) {
            float r0[MARCH_RUNS], r1[MARCH_RUNS];
            vec3 lo_ = o, ld_ = d;
            march_volume_ray(&mc->volumes[sc->active[0]], &lo_, &ld_);
            int m = march_skip_live_runs(sk, lo_, ld_, a, b, r0, r1, MARCH_RUNS);
            if (m >= 0) {
                nruns = 0;
                for (int r = 0; r < m; r++) {
                    /* sample k's midpoint lies in [a + (k - 1 + u) ds, a + (k + u) ds] */
                    float klo = floorf((r0[r] - a) / ds - u) - 1.0f;
                    float khi = ceilf((r1[r] - a) / ds - u + 1.0f) + 2.0f;
                    size_t k0 = klo > 0.0f ? (size_t)klo : 0;
                    size_t k1 = khi < (float)nsteps ? (size_t)khi : nsteps;
                    if (k1 <= k0)
                        continue;
                    if (nruns > 0 && k0 <= kr1[nruns - 1]) {
                        if (k1 > kr1[nruns - 1])
                            kr1[nruns - 1] = k1;
                    } else {
                        kr0[nruns] = k0;
                        kr1[nruns] = k1;
                        nruns++;
                    }
                }
            }
        }
        float len[MARCH_CHUNK];
        for (int run = 0; run < nruns; run++) {
            for (size_t c0 = kr0[run]; c0 < kr1[run]; c0 += MARCH_CHUNK) {
                size_t cn = kr1[run] - c0 < MARCH_CHUNK ? kr1[run] - c0 : MARCH_CHUNK;
                for (size_t i = 0; i < cn; i++) {
                    float kf = (float)(c0 + i);
                    float lo = a + (kf - 1.0f + u) * ds, hi = a + (kf + u) * ds;
                    lo = lo > a ? lo : a; /* fmaxf, fminf: finite here */
                    hi = hi < b ? hi : b;
                    len[i] = hi > lo ? hi - lo : 0.0f;
                    float t = 0.5f * (lo + hi);
                    sc->x[i] = o.x + d.x * t;
                    sc->y[i] = o.y + d.y * t;
                    sc->z[i] = o.z + d.z * t;
                }
                for (int ai = 0; ai < na; ai++)
                    march_density(mc, sc, &mc->volumes[sc->active[ai]], cn, sc->x, sc->y, sc->z,
                                  sc->dens + (size_t)ai * MARCH_CHUNK);
                for (size_t i = 0; i < cn; i++) {
                    int nonzero = 0;
                    for (int ai = 0; ai < na; ai++) {
                        sc->dact[ai] = sc->dens[(size_t)ai * MARCH_CHUNK + i];
                        nonzero |= sc->dact[ai] > 0.0f;
                    }
                    if (!nonzero || len[i] <= 0.0f)
                        continue; /* empty space inside the bounds: nothing to add */
                    vec3 st, S;
                    march_source(mc, sc, v3(sc->x[i], sc->y[i], sc->z[i]), d, sc->active, na,
                                 sc->dact, &st, &S);
                    float h = len[i];
                    if (st.x == st.y && st.y == st.z) {
                        /* grey extinction (the usual case): one exp, not three;
                         * the same function of the same input, so the same bits */
                        float ai = absorb_integral(st.x, h), e = expf(-st.x * h);
                        L = v3(L.x + T.x * S.x * ai, L.y + T.y * S.y * ai, L.z + T.z * S.z * ai);
                        T = v3(T.x * e, T.y * e, T.z * e);
                    } else {
                        L.x += T.x * S.x * absorb_integral(st.x, h);
                        L.y += T.y * S.y * absorb_integral(st.y, h);
                        L.z += T.z * S.z * absorb_integral(st.z, h);
                        T = v3(T.x * expf(-st.x * h), T.y * expf(-st.y * h), T.z * expf(-st.z * h));
                    }
                    if (T.x < mc->termination && T.y < mc->termination && T.z < mc->termination) {
                        /* Early termination: the rest of the ray is taken as the
                         * same medium continuing without end, which adds
                         * T S / sigma_t (the integral of T S exp(-sigma_t s) to
                         * infinity) and hides what lies behind.  Exact for
                         * optically thick homogeneous media; otherwise off by
                         * less than `termination` times the larger of S/sigma_t
                         * and the background. */
                        L.x += st.x > 0.0f ? T.x * S.x / st.x : 0.0f;
                        L.y += st.y > 0.0f ? T.y * S.y / st.y : 0.0f;
                        L.z += st.z > 0.0f ? T.z * S.z / st.z : 0.0f;
                        return L;
                    }
                }
            }
        }
    }
    vec3 behind = has_hit ? march_shade_solid(mc, sc, &hit, o, d) : sky_radiance(&s->background, d);
    return v3_add(L, v3_mul(T, behind));
}
