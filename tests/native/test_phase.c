/* test_phase.c: every row of the phase table against closed forms: the
 * normalisation (the mean of k over the sphere), Henyey-Greenstein's
 * formula, the mean cosines the POV-Ray export stands in with, and a
 * chi-square test of each kind's direction sampling against its density;
 * plus the public table (wisp_phase_*). */
#include <math.h>
#include <string.h>

#include "check.h"
#include "phase.h"
#include "wisp/wisp.h"

#define PI 3.14159265358979323846

/* Integral of k(alpha) alpha^n over alpha in [lo, hi], by Simpson's rule
 * on alpha = hi - (hi - lo) t^4, t in [0, 1] uniform: the nodes crowd
 * towards hi, where the forward lobes peak (Henyey-Greenstein at g = 0.998
 * is 1e6 tall and 1e-6 wide at alpha = 1; the t^4 grid puts nodes 1e-20
 * apart there). */
static double integral(const phase_fn *f, int n, double lo, double hi, int N)
{
    double h = 1.0 / N, s = 0.0;
    for (int i = 0; i <= N; i++) {
        double t = i * h, a = hi - (hi - lo) * t * t * t * t;
        double w = i == 0 || i == N ? 1.0 : i % 2 ? 4.0 : 2.0;
        s += w * phase_eval(f, (float)a) * pow(a, n) * 4.0 * (hi - lo) * t * t * t;
    }
    return s * h / 3.0;
}

/* (1/2) integral over [-1, 1] of k alpha^n: the mean (n = 0) and the
 * mean cosine (n = 1). */
static double moment(const phase_fn *f, int n) { return 0.5 * integral(f, n, -1.0, 1.0, 200000); }

static void prepared(phase_fn *f, const phase_kind *k, const float *p)
{
    phase_init(f, k);
    for (int i = 0; p && i < k->nparams; i++)
        f->p[i] = p[i];
    phase_prepare(f);
}

/* Chi-square of n sampled directions around a fixed view direction,
 * binned by their cosine with it, against phase_pdf integrated over each
 * bin; bins with fewer than 20 expected are merged into their neighbour.
 * Returns the Wilson-Hilferty z of the statistic (about N(0, 1) when the
 * sampling follows the density). */
static double chi_square_z(const phase_fn *f, unsigned seed)
{
    enum { BINS = 64, N = 200000 };
    double count[BINS] = {0}, expect[BINS];
    vec3 d = v3_norm(v3(0.3f, -0.5f, 0.8f));
    rng_stream r = rng_stream_at(seed, 7, 0, 1, 0);
    for (int i = 0; i < N; i++) {
        vec3 w = phase_sample(f, d, &r);
        CHECK(fabsf(v3_len(w) - 1.0f) < 1e-5f);
        float a = clampf(v3_dot(w, d), -1.0f, 1.0f);
        int b = (int)((a + 1.0f) * 0.5f * BINS);
        count[b < BINS ? b : BINS - 1]++;
    }
    for (int b = 0; b < BINS; b++) {
        /* the bin's share: (1/2) integral of k / mean over its alpha range */
        double lo = -1.0 + 2.0 * b / BINS;
        expect[b] = N * 0.5 * integral(f, 0, lo, lo + 2.0 / BINS, 4000) / f->mean;
    }
    double chi = 0.0, e = 0.0, c = 0.0;
    int dof = -1;
    for (int b = 0; b < BINS; b++) {
        e += expect[b];
        c += count[b];
        if (e >= 20.0 || b == BINS - 1) {
            chi += (c - e) * (c - e) / e;
            dof++;
            e = c = 0.0;
        }
    }
    double k = dof;
    return (cbrt(chi / k) - (1.0 - 2.0 / (9.0 * k))) / sqrt(2.0 / (9.0 * k));
}

int main(void)
{
    /* POV-Ray's own constants are not normalised: their means in closed
     * form, (1/2) integral of the polynomial over alpha */
    phase_fn f;
    prepared(&f, &phase_isotropic, NULL);
    CHECK_NEAR(f.mean, 1.0, 1e-6);
    prepared(&f, &phase_mie_hazy, NULL);
    CHECK_NEAR(f.mean, 0.576655375 * (1.0 + 9.0 / 9.0), 1e-5);
    prepared(&f, &phase_mie_murky, NULL);
    CHECK_NEAR(f.mean, 0.495714547 * (1.0 + 50.0 / 33.0), 1e-5);
    prepared(&f, &phase_rayleigh, NULL);
    CHECK_NEAR(f.mean, 0.799372013 * (4.0 / 3.0), 1e-5);

    /* Henyey-Greenstein is the formula, and the normalised kinds have mean
     * 1 and the mean cosine they report */
    float g = 0.3f;
    prepared(&f, &phase_hg, &g);
    for (float a = -1.0f; a <= 1.0f; a += 0.125f)
        CHECK_NEAR(phase_eval(&f, a), (1.0 - 0.09) / pow(1.09 - 0.6 * a, 1.5), 1e-5);
    struct { const phase_kind *k; float p[3]; double mean_cos; } norm[] = {
        {&phase_hg, {0.3f}, 0.3},
        {&phase_hg, {-0.7f}, -0.7},
        {&phase_hg, {0.95f}, 0.95},
        {&phase_dual_hg, {0.8f, -0.3f, 0.2f}, 0.8 * 0.8 - 0.3 * 0.2},
        {&phase_dual_hg, {0.5f, -0.5f, 1.0f}, -0.5},
        {&phase_hg_draine, {2.0f}, NAN},
        {&phase_hg_draine, {5.0f}, NAN},
        {&phase_hg_draine, {20.0f}, NAN},
        {&phase_hg_draine, {50.0f}, NAN},
    };
    for (size_t i = 0; i < sizeof norm / sizeof norm[0]; i++) {
        prepared(&f, norm[i].k, norm[i].p);
        double m0 = moment(&f, 0), m1 = moment(&f, 1);
        printf("%-10s p0 %-5g: mean %.6f, mean cosine %.6f (reported %.6f)\n", norm[i].k->name,
               norm[i].p[0], m0, m1, norm[i].k->mean_cosine ? norm[i].k->mean_cosine(&f) : m1);
        CHECK_NEAR(m0, 1.0, 2e-4);
        if (!isnan(norm[i].mean_cos))
            CHECK_NEAR(m1, norm[i].mean_cos, 2e-4);
        if (norm[i].k->mean_cosine)
            CHECK_NEAR(norm[i].k->mean_cosine(&f), m1, 2e-4);
    }
    /* cloud droplets scatter strongly forward: the fit's mean cosine for
     * 10-30 um droplets is that of Mie theory for water, about 0.85 */
    float d20 = 20.0f;
    prepared(&f, &phase_hg_draine, &d20);
    CHECK(phase_hg_draine.mean_cosine(&f) > 0.8f && phase_hg_draine.mean_cosine(&f) < 0.9f);

    /* Sampling follows the density, for every kind (z < 4.5: a false alarm
     * once in 3 * 10^5 runs), with two seeds; and a deliberately wrong
     * density is caught */
    struct { const phase_kind *k; float p[3]; } kinds[] = {
        {&phase_isotropic, {0}},       {&phase_mie_hazy, {0}},  {&phase_mie_murky, {0}},
        {&phase_rayleigh, {0}},        {&phase_hg, {0.3f}},     {&phase_hg, {-0.9f}},
        {&phase_dual_hg, {0.8f, -0.3f, 0.2f}}, {&phase_hg_draine, {3.0f}}, {&phase_hg_draine, {20.0f}},
    };
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++) {
        prepared(&f, kinds[i].k, kinds[i].p);
        for (unsigned seed = 1; seed <= 2; seed++) {
            double z = chi_square_z(&f, seed);
            printf("chi-square %-10s p0 %-5g seed %u: z %.2f\n", kinds[i].k->name, kinds[i].p[0], seed, z);
            CHECK(z < 4.5);
        }
    }
    /* a sampler that draws g = 0.4 against g = 0.3's density (closed-form
     * CDF) fails by far: the test can see a wrong sampler */
    float g3 = 0.3f;
    prepared(&f, &phase_hg, &g3);
    phase_fn mixed = f;
    mixed.c[0] = 0.4f;
    {
        double zs = 0.0;
        enum { BINS = 64, N = 200000 };
        double count[BINS] = {0};
        vec3 d = v3(0, 0, 1);
        rng_stream r = rng_stream_at(9, 9, 0, 1, 0);
        for (int i = 0; i < N; i++) {
            float a = v3_dot(phase_sample(&mixed, d, &r), d);
            int b = (int)((a + 1.0f) * 0.5f * BINS);
            count[b < BINS ? b : BINS - 1]++;
        }
        for (int b = 0; b < BINS; b++) {
            double lo = -1.0 + 2.0 * b / BINS, hi = lo + 2.0 / BINS;
            /* HG's CDF in alpha, closed form */
            double gg = 0.3, F_hi = (1 - gg * gg) / (2 * gg) * (1 / sqrt(1 + gg * gg - 2 * gg * hi) - 1 / (1 + gg));
            double F_lo = (1 - gg * gg) / (2 * gg) * (1 / sqrt(1 + gg * gg - 2 * gg * lo) - 1 / (1 + gg));
            double e = N * (F_hi - F_lo);
            zs += (count[b] - e) * (count[b] - e) / e;
        }
        printf("chi-square of g 0.4 samples against g 0.3: %.0f on 63 degrees of freedom\n", zs);
        CHECK(zs > 1000.0);
    }

    /* POV-Ray's stand-in for a kind it lacks: Henyey-Greenstein with the
     * same mean cosine; its own kinds unchanged */
    float dual[3] = {0.8f, -0.3f, 0.2f};
    phase_fn pov;
    prepared(&f, &phase_dual_hg, dual);
    phase_pov_equivalent(&f, &pov);
    CHECK(pov.kind == &phase_hg);
    CHECK_NEAR(pov.p[0], 0.58, 1e-6);
    prepared(&f, &phase_rayleigh, NULL);
    phase_pov_equivalent(&f, &pov);
    CHECK(pov.kind == &phase_rayleigh);

    /* the public table is phase.h's */
    CHECK(wisp_phase_count() == phase_kind_count);
    for (size_t i = 0; i < wisp_phase_count(); i++) {
        wisp_phase_info info = {.size = sizeof info};
        CHECK(wisp_phase_get_info(i, &info) == WISP_STATUS_OK);
        CHECK(!strcmp(info.name, phase_kinds[i]->name) && info.pov_type == phase_kinds[i]->pov_type);
        CHECK(info.param_count == (size_t)phase_kinds[i]->nparams);
    }
    wisp_phase_info small = {.size = sizeof small - 1};
    CHECK(wisp_phase_get_info(0, &small) == WISP_STATUS_INVALID_ARGUMENT);
    size_t ihg = phase_kind_index(&phase_hg);
    wisp_param_info pi = {.size = sizeof pi};
    CHECK(wisp_phase_param_info(ihg, 0, &pi) == WISP_STATUS_OK && !strcmp(pi.name, "g") &&
          pi.default_value == (double)0.3f);
    CHECK(wisp_phase_param_info(ihg, 1, &pi) == WISP_STATUS_INVALID_ARGUMENT);
    double k, gp = 0.5;
    CHECK(wisp_phase_eval(ihg, &gp, 1, 1.0, &k) == WISP_STATUS_OK);
    CHECK_NEAR(k, 0.75 / pow(0.25, 1.5), 1e-4);
    gp = 1.0;
    CHECK(wisp_phase_eval(ihg, &gp, 1, 0.0, &k) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_phase_eval(ihg, NULL, 0, 0.0, &k) == WISP_STATUS_INVALID_ARGUMENT);
    return check_summary();
}
