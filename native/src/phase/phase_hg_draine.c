/* phase_hg_draine.c: Mie scattering by cloud and fog water droplets of one
 * diameter, as the blend of Henyey-Greenstein and Draine's phase function
 * fitted by Jendersie and d'Eon (SIGGRAPH 2023 Talks, "An Approximate Mie
 * Scattering Function for Fog and Cloud Rendering"):
 *   k = (1 - w_D) HG(g_HG) + w_D D(g_D, a),
 *   D(g, a) = HG(g) (1 + a alpha^2) / (1 + a (1 + 2 g^2) / 3)   (Draine 2003),
 * with g_HG, g_D, a and w_D the paper's fits to the droplet diameter d in
 * micrometres, for 1.5 <= d < 5 and 5 <= d <= 50.  D is normalised because
 * HG's second moment <alpha^2> is (1 + 2 g^2) / 3. */
#include <math.h>

#include "phase.h"

/* c[0] g_HG, c[1] g_D, c[2] a, c[3] w_D */
static void draine_prepare(phase_fn *f)
{
    double d = f->p[0], ghg, gd, a, wd;
    if (d >= 5.0) {
        ghg = exp(-0.0990567 / (d - 1.67154));
        gd = exp(-2.20679 / (d + 3.91029) - 0.428934);
        a = exp(3.62489 - 8.29288 / (d + 5.52825));
        wd = exp(-0.599085 / (d - 0.641583) - 0.665888);
    } else {
        double ld = log(d), lld = log(ld);
        ghg = 0.0604931 * lld + 0.940256;
        gd = 0.500411 - 0.081287 / (-2.0 * ld + tan(ld) + 1.27551);
        a = 7.30354 * ld + 6.31675;
        wd = 0.026914 * (ld - cos(5.68947 * (lld - 0.0292149))) + 0.376475;
    }
    f->c[0] = (float)fmin(ghg, 0.999);
    f->c[1] = (float)fmin(gd, 0.999);
    f->c[2] = (float)a;
    f->c[3] = (float)wd;
}

static float draine_lobe(float g, float a, float alpha)
{
    return phase_hg_eval(g, alpha) * (1.0f + a * alpha * alpha) / (1.0f + a * (1.0f + 2.0f * g * g) / 3.0f);
}

static float draine_eval(const phase_fn *f, float alpha)
{
    return (1.0f - f->c[3]) * phase_hg_eval(f->c[0], alpha) + f->c[3] * draine_lobe(f->c[1], f->c[2], alpha);
}

static float draine_sample(const phase_fn *f, rng_stream *r)
{
    if (rng_01(r) >= f->c[3])
        return phase_hg_sample_alpha(f->c[0], rng_01(r));
    /* Draine's lobe by rejection: propose HG(g_D), accept with
     * (1 + a alpha^2) / (1 + a), at least 1/3 of proposals on average */
    float g = f->c[1], a = f->c[2], alpha = 0.0f;
    for (int i = 0; i < 64; i++) {
        alpha = phase_hg_sample_alpha(g, rng_01(r));
        if (rng_01(r) * (1.0f + a) <= 1.0f + a * alpha * alpha)
            break;
    }
    return alpha;
}

static float draine_mean_cosine(const phase_fn *f)
{
    /* <alpha> of D from HG's moments g, (1 + 2 g^2) / 3, g (3 + 2 g^2) / 5 */
    float g = f->c[1], a = f->c[2];
    float md = g * (1.0f + a * (3.0f + 2.0f * g * g) / 5.0f) / (1.0f + a * (1.0f + 2.0f * g * g) / 3.0f);
    return (1.0f - f->c[3]) * f->c[0] + f->c[3] * md;
}

const phase_kind phase_hg_draine = {
    .name = "hg_draine", .title = "water droplets (HG + Draine)",
    .help = "Mie scattering by water droplets, Jendersie and d'Eon 2023's HG + Draine fit",
    .pov_type = 0, .nparams = 1,
    .params = {{"diameter", 20.0f, 1.5f, 50.0f, 0, 0, "um", "droplet diameter, within the fit's range (fog 2-10, clouds 10-30)"}},
    .prepare = draine_prepare, .eval = draine_eval, .sample_alpha = draine_sample,
    .mean_cosine = draine_mean_cosine,
};
