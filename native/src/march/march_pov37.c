/* march_pov37.c: POV-Ray 3.7.0.10 media method 3, sample for sample
 * (POVRAY.md 3.4, read from source/backend/interior/media.cpp of
 * POV-Ray/povray at tag v3.7.0.10 and checked against its renders).
 *
 * The camera ray is split at every container surface (here: every volume's
 * bounding box) and at the first solid; in each segment the media of every
 * container the ray is inside combine.  A segment of length D is cut into K =
 * intervals parts of length ds = D / K.  In each interval, with
 * n = max(2, floor(samples/2) + 1) and base parameters t_j = j / (n + 1),
 * j = 0..n (the last 1/(n+1) of the interval is never sampled), a sample at
 * t gives C(t) = S ds and O(t) = sigma_t ds, and
 *   (R_j, Q_j) = REC(t_{j-1}, t_j, depth = aa_level - 1),
 *   te = sum_j R_j exp(-(1/n) sum_{k<j} Q_k),  od = sum_j Q_j;
 * intervals and segments combine in ray order:
 *   L += T te / n,  T *= exp(-od / n),
 * and the pixel is L + T B.  REC(a, b) evaluates the midpoint m; at depth
 * <= 0 it returns (C_a + C_m + C_b) / 3; otherwise each half whose |dC|_1
 * exceeds aa_threshold recurses (weight 1/2) and the others take
 * C_a/3 + C_m/6 (left) and C_m/6 + C_b/3 (right); O follows C's branches.
 * Shadow rays use the same scheme with C = 0, so they never refine:
 * od = sum_j (O_{j-1} + O_m + O_j) / 3 per interval, and, as in POV-Ray,
 * only on the parts that end at a container surface (a point light inside a
 * volume is not shadowed by it).  No termination and no
 * jitter (POV-Ray's jitter depends on thread scheduling).
 *
 * Arithmetic is in double, as POV-Ray's. */
#include <math.h>

#include "march.h"
#include "sky.h"

typedef struct pov_interval {
    vec3 o, d;       /* the camera ray */
    double base, ds; /* interval start (ray parameter) and length */
    int na;          /* active volumes (sc->active) */
} pov_interval;

/* C and O at interval parameter t (a single point, for REC's midpoints). */
static void pov_sample(const march_ctx *mc, march_scratch *sc, const pov_interval *iv, double t,
                       double C[3], double O[3])
{
    float rt = (float)(iv->base + t * iv->ds);
    vec3 p = v3_madd(iv->o, iv->d, rt);
    int nonzero = 0;
    for (int a = 0; a < iv->na; a++) {
        march_density(mc, sc, &mc->volumes[sc->active[a]], 1, &p.x, &p.y, &p.z, &sc->dact[a]);
        nonzero |= sc->dact[a] > 0.0f;
    }
    if (!nonzero) {
        C[0] = C[1] = C[2] = O[0] = O[1] = O[2] = 0.0;
        return;
    }
    vec3 st, S;
    march_source(mc, sc, p, iv->d, sc->active, iv->na, sc->dact, &st, &S);
    C[0] = S.x * iv->ds;
    C[1] = S.y * iv->ds;
    C[2] = S.z * iv->ds;
    O[0] = st.x * iv->ds;
    O[1] = st.y * iv->ds;
    O[2] = st.z * iv->ds;
}

static double l1(const double a[3], const double b[3])
{
    return fabs(a[0] - b[0]) + fabs(a[1] - b[1]) + fabs(a[2] - b[2]);
}

static void rec(const march_ctx *mc, march_scratch *sc, const pov_interval *iv, double a, double b,
                const double Ca[3], const double Oa[3], const double Cb[3], const double Ob[3],
                int depth, double R[3], double Q[3])
{
    double m = 0.5 * (a + b), Cm[3], Om[3];
    pov_sample(mc, sc, iv, m, Cm, Om);
    if (depth <= 0) {
        for (int c = 0; c < 3; c++) {
            R[c] = (Ca[c] + Cm[c] + Cb[c]) / 3.0;
            Q[c] = (Oa[c] + Om[c] + Ob[c]) / 3.0;
        }
        return;
    }
    double Rl[3], Ql[3], Rr[3], Qr[3];
    if (l1(Ca, Cm) > mc->pov_threshold) {
        rec(mc, sc, iv, a, m, Ca, Oa, Cm, Om, depth - 1, Rl, Ql);
        for (int c = 0; c < 3; c++) {
            Rl[c] *= 0.5;
            Ql[c] *= 0.5;
        }
    } else {
        for (int c = 0; c < 3; c++) {
            Rl[c] = Ca[c] / 3.0 + Cm[c] / 6.0;
            Ql[c] = Oa[c] / 3.0 + Om[c] / 6.0;
        }
    }
    if (l1(Cm, Cb) > mc->pov_threshold) {
        rec(mc, sc, iv, m, b, Cm, Om, Cb, Ob, depth - 1, Rr, Qr);
        for (int c = 0; c < 3; c++) {
            Rr[c] *= 0.5;
            Qr[c] *= 0.5;
        }
    } else {
        for (int c = 0; c < 3; c++) {
            Rr[c] = Cm[c] / 6.0 + Cb[c] / 3.0;
            Qr[c] = Om[c] / 6.0 + Ob[c] / 3.0;
        }
    }
    for (int c = 0; c < 3; c++) {
        R[c] = Rl[c] + Rr[c];
        Q[c] = Ql[c] + Qr[c];
    }
}

/* C and O at the interval's n + 1 base points, densities batched. */
static void pov_base_points(const march_ctx *mc, march_scratch *sc, const pov_interval *iv)
{
    int n = mc->pov_n;
    double h = 1.0 / (n + 1);
    for (int j0 = 0; j0 <= n; j0 += MARCH_CHUNK) {
        int cn = n + 1 - j0 < MARCH_CHUNK ? n + 1 - j0 : MARCH_CHUNK;
        for (int i = 0; i < cn; i++) {
            float rt = (float)(iv->base + (j0 + i) * h * iv->ds);
            sc->x[i] = iv->o.x + iv->d.x * rt;
            sc->y[i] = iv->o.y + iv->d.y * rt;
            sc->z[i] = iv->o.z + iv->d.z * rt;
        }
        for (int a = 0; a < iv->na; a++)
            march_density(mc, sc, &mc->volumes[sc->active[a]], (size_t)cn, sc->x, sc->y, sc->z,
                          sc->dens + (size_t)a * MARCH_CHUNK);
        for (int i = 0; i < cn; i++) {
            double *C = sc->pov_c + 3 * (j0 + i), *O = sc->pov_o + 3 * (j0 + i);
            int nonzero = 0;
            for (int a = 0; a < iv->na; a++) {
                sc->dact[a] = sc->dens[(size_t)a * MARCH_CHUNK + i];
                nonzero |= sc->dact[a] > 0.0f;
            }
            if (!nonzero) {
                C[0] = C[1] = C[2] = O[0] = O[1] = O[2] = 0.0;
                continue;
            }
            vec3 st, S;
            march_source(mc, sc, v3(sc->x[i], sc->y[i], sc->z[i]), iv->d, sc->active, iv->na,
                         sc->dact, &st, &S);
            C[0] = S.x * iv->ds;
            C[1] = S.y * iv->ds;
            C[2] = S.z * iv->ds;
            O[0] = st.x * iv->ds;
            O[1] = st.y * iv->ds;
            O[2] = st.z * iv->ds;
        }
    }
}

vec3 march_ray_pov37(const march_ctx *mc, march_scratch *sc, vec3 o, vec3 d)
{
    const wisp_scene *s = mc->scene;
    solid_hit hit;
    int has_hit = s->solid_count && solids_first_hit(s->solids, s->solid_count, o, d, 0.0f, INFINITY, &hit);
    float tend = has_hit ? hit.t : INFINITY;
    size_t nb = march_intervals(mc, o, d, 0.0f, tend, NULL, sc->t0, sc->t1, sc->breaks);
    double L[3] = {0, 0, 0}, T[3] = {1, 1, 1};
    int n = mc->pov_n, K = mc->pov_intervals;
    double h = 1.0 / (n + 1);
    for (size_t k = 0; k + 1 < nb; k++) {
        double a = sc->breaks[k], b = sc->breaks[k + 1];
        if (!(b > a))
            continue;
        pov_interval iv = {o, d, 0.0, (b - a) / K, 0};
        iv.na = march_active_at(mc, sc->t0, sc->t1, (float)(0.5 * (a + b)), sc->active);
        if (iv.na == 0)
            continue;
        for (int i = 0; i < K; i++) {
            iv.base = a + i * iv.ds;
            pov_base_points(mc, sc, &iv);
            double te[3] = {0, 0, 0}, od[3] = {0, 0, 0};
            for (int j = 1; j <= n; j++) {
                double R[3], Q[3];
                rec(mc, sc, &iv, (j - 1) * h, j * h, sc->pov_c + 3 * (j - 1), sc->pov_o + 3 * (j - 1),
                    sc->pov_c + 3 * j, sc->pov_o + 3 * j, mc->pov_depth, R, Q);
                for (int c = 0; c < 3; c++) {
                    te[c] += R[c] * exp(-od[c] / n);
                    od[c] += Q[c];
                }
            }
            for (int c = 0; c < 3; c++) {
                L[c] += T[c] * te[c] / n;
                T[c] *= exp(-od[c] / n);
            }
        }
    }
    vec3 behind = has_hit ? march_shade_solid(mc, sc, &hit, o, d) : sky_radiance(&s->background, d);
    return v3((float)(L[0] + T[0] * behind.x), (float)(L[1] + T[1] * behind.y),
              (float)(L[2] + T[2] * behind.z));
}

void march_shadow_depth_pov37(const march_ctx *mc, march_scratch *sc, vec3 p, vec3 to_light,
                              float dist, const int *need)
{
    for (size_t w = 0; w < mc->volume_count; w++)
        sc->od[w] = v3(0, 0, 0);
    size_t nb = march_intervals(mc, p, to_light, 0.0f, dist, need, sc->st0, sc->st1, sc->sbreaks);
    int n = mc->pov_n, K = mc->pov_intervals;
    double h = 1.0 / (n + 1);
    /* Points of one interval in order: t_0, m_1, t_1, m_2, ..., t_n (2n + 1);
     * Q_j = (O(t_{j-1}) + O(m_j) + O(t_j)) / 3, so the weights are 1/3 at
     * the ends, 2/3 at interior base points and 1/3 at midpoints. */
    int npts = 2 * n + 1;
    for (size_t k = 0; k + 1 < nb; k++) {
        double a = sc->sbreaks[k], b = sc->sbreaks[k + 1];
        if (!(b > a))
            continue;
        /* POV-Ray attenuates a shadow ray by container media only at the
         * container surfaces it crosses (TracePointLightShadowRay ->
         * ComputeShadowColour, render/trace.cpp): the stretch after the last
         * crossing, up to a point light, is left alone (only atmospheric
         * media, with media_attenuation, touch it).  So a point light inside
         * a container does not shadow its own media.  Segments ending at the
         * light rather than at a box face are skipped. */
        if (isfinite(dist) && b >= (double)dist)
            continue;
        int na = march_active_at(mc, sc->st0, sc->st1, (float)(0.5 * (a + b)), sc->sactive);
        double ds = (b - a) / K;
        for (int i = 0; i < K; i++) {
            double base = a + i * ds;
            for (int v = 0; v < na; v++) {
                const march_volume *mv = &mc->volumes[sc->sactive[v]];
                double sum = 0.0;
                for (int q0 = 0; q0 < npts; q0 += MARCH_CHUNK) {
                    int cn = npts - q0 < MARCH_CHUNK ? npts - q0 : MARCH_CHUNK;
                    for (int q = 0; q < cn; q++) {
                        float rt = (float)(base + 0.5 * (q0 + q) * h * ds);
                        sc->sx[q] = p.x + to_light.x * rt;
                        sc->sy[q] = p.y + to_light.y * rt;
                        sc->sz[q] = p.z + to_light.z * rt;
                    }
                    march_density(mc, sc, mv, (size_t)cn, sc->sx, sc->sy, sc->sz, sc->sdens);
                    for (int q = 0; q < cn; q++) {
                        int idx = q0 + q;
                        double wgt = (idx & 1) ? 1.0 / 3.0
                                     : (idx == 0 || idx == npts - 1) ? 1.0 / 3.0 : 2.0 / 3.0;
                        sum += wgt * sc->sdens[q];
                    }
                }
                /* od_i / n with O = sigma_t ds */
                double f = sum * ds / n;
                vec3 *od = &sc->od[sc->sactive[v]];
                od->x += (float)(f * mv->extinction.x);
                od->y += (float)(f * mv->extinction.y);
                od->z += (float)(f * mv->extinction.z);
            }
        }
    }
}
