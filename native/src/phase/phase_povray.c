/* phase_povray.c: POV-Ray 3.7's five phase functions, with POV-Ray's own
 * constants (POVRAY.md 3.2; no 1/(4 pi)): isotropic, Mie hazy and murky
 * (Nishita et al.'s approximations), Rayleigh and Henyey-Greenstein. */
#include <math.h>

#include "phase.h"

static float iso_eval(const phase_fn *f, float alpha)
{
    (void)f;
    (void)alpha;
    return 1.0f;
}

static float iso_sample(const phase_fn *f, rng_stream *r)
{
    (void)f;
    return 2.0f * rng_01(r) - 1.0f;
}

const phase_kind phase_isotropic = {
    .name = "isotropic", .title = "isotropic", .help = "the same in every direction (k = 1)",
    .pov_type = 1, .eval = iso_eval, .sample_alpha = iso_sample,
};

static float hazy_eval(const phase_fn *f, float alpha)
{
    (void)f;
    float h = 0.5f * (1.0f + alpha), h2 = h * h, h4 = h2 * h2;
    return 0.576655375f * (1.0f + 9.0f * h4 * h4);
}

const phase_kind phase_mie_hazy = {
    .name = "mie_hazy", .title = "Mie hazy",
    .help = "POV-Ray's hazy atmosphere: 0.577 (1 + 9 ((1 + alpha) / 2)^8)",
    .pov_type = 2, .eval = hazy_eval,
};

static float murky_eval(const phase_fn *f, float alpha)
{
    (void)f;
    float h = 0.5f * (1.0f + alpha);
    float h2 = h * h, h4 = h2 * h2, h8 = h4 * h4, h16 = h8 * h8;
    return 0.495714547f * (1.0f + 50.0f * h16 * h16);
}

const phase_kind phase_mie_murky = {
    .name = "mie_murky", .title = "Mie murky",
    .help = "POV-Ray's murky atmosphere: 0.496 (1 + 50 ((1 + alpha) / 2)^32)",
    .pov_type = 3, .eval = murky_eval,
};

static float rayleigh_eval(const phase_fn *f, float alpha)
{
    (void)f;
    return 0.799372013f * (1.0f + alpha * alpha);
}

const phase_kind phase_rayleigh = {
    .name = "rayleigh", .title = "Rayleigh",
    .help = "POV-Ray's Rayleigh scattering: 0.799 (1 + alpha^2)",
    .pov_type = 4, .eval = rayleigh_eval,
};

/* c[0]: g kept inside (-0.999, 0.999), where the formula stays finite */
static void hg_prepare(phase_fn *f)
{
    f->c[0] = isfinite(f->p[0]) ? fmaxf(-0.999f, fminf(0.999f, f->p[0])) : 0.0f;
}

/* POV-Ray's own arithmetic, so that wisp and POV-Ray agree to the bit
 * where they can (the lobes of phase_dual_hg.c and phase_hg_draine.c use
 * phase_hg_eval's better-conditioned form) */
static float hg_eval(const phase_fn *f, float alpha)
{
    float g = f->c[0], den = 1.0f + g * g - 2.0f * g * alpha;
    return (1.0f - g * g) / (den * sqrtf(den));
}

static float hg_sample(const phase_fn *f, rng_stream *r) { return phase_hg_sample_alpha(f->c[0], rng_01(r)); }

const phase_kind phase_hg = {
    .name = "hg", .title = "Henyey-Greenstein",
    .help = "Henyey and Greenstein 1941: (1 - g^2) / (1 + g^2 - 2 g alpha)^1.5",
    .pov_type = 5, .nparams = 1,
    .params = {{"g", 0.3f, -1.0f, 1.0f, 1, 1, "", "eccentricity: > 0 forward, < 0 backward"}},
    .prepare = hg_prepare, .eval = hg_eval, .sample_alpha = hg_sample,
};
