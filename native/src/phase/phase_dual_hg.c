/* phase_dual_hg.c: two Henyey-Greenstein lobes, a forward one and a back
 * one, blended by a weight: k = (1 - w) HG(g) + w HG(g_back).  Clouds
 * scatter strongly forward (the silver lining) with a weak glory-like
 * back lobe; one lobe cannot show both (Nishita et al. 1996; Hillaire
 * 2016, "Physically Based Sky, Atmosphere and Cloud Rendering in
 * Frostbite", 5.2.3). */
#include <math.h>

#include "phase.h"

static float clamp_g(float g) { return fmaxf(-0.999f, fminf(0.999f, g)); }

/* c[0], c[1]: the lobes' g inside (-0.999, 0.999); c[2]: the weight */
static void dual_prepare(phase_fn *f)
{
    f->c[0] = clamp_g(f->p[0]);
    f->c[1] = clamp_g(f->p[1]);
    f->c[2] = f->p[2];
}

static float dual_eval(const phase_fn *f, float alpha)
{
    return (1.0f - f->c[2]) * phase_hg_eval(f->c[0], alpha) + f->c[2] * phase_hg_eval(f->c[1], alpha);
}

static float dual_sample(const phase_fn *f, rng_stream *r)
{
    float pick = rng_01(r);
    return phase_hg_sample_alpha(pick < f->c[2] ? f->c[1] : f->c[0], rng_01(r));
}

static float dual_mean_cosine(const phase_fn *f) { return (1.0f - f->c[2]) * f->c[0] + f->c[2] * f->c[1]; }

const phase_kind phase_dual_hg = {
    .name = "dual_hg", .title = "dual-lobe Henyey-Greenstein",
    .help = "(1 - weight) HG(g) + weight HG(g_back): a forward and a back lobe",
    .pov_type = 0, .nparams = 3,
    .params = {{"g", 0.8f, -1.0f, 1.0f, 1, 1, "", "the forward lobe's eccentricity"},
               {"g_back", -0.3f, -1.0f, 1.0f, 1, 1, "", "the back lobe's eccentricity"},
               {"weight", 0.2f, 0.0f, 1.0f, 0, 0, "", "the back lobe's share"}},
    .prepare = dual_prepare, .eval = dual_eval, .sample_alpha = dual_sample,
    .mean_cosine = dual_mean_cosine,
};
