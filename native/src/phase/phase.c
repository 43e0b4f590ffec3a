/* phase.c: the table of phase-function kinds and what every kind shares:
 * defaults, ranges, the mean and maximum of k found numerically, the
 * density, direction sampling (the kind's own sampler, or rejection
 * against its maximum) and POV-Ray's stand-in for kinds POV-Ray lacks. */
#include "phase.h"

#include <math.h>
#include <string.h>

/* One row per kind; the order is the public index (wisp_phase_*) and
 * isotropic, the default, comes first. */
const phase_kind *const phase_kinds[] = {
    &phase_isotropic, &phase_mie_hazy, &phase_mie_murky, &phase_rayleigh,
    &phase_hg,        &phase_dual_hg,  &phase_hg_draine,
};
const size_t phase_kind_count = sizeof phase_kinds / sizeof phase_kinds[0];

#define PHASE_PI 3.14159265358979323846
/* Simpson intervals over alpha in [-1, 1] for the mean and maximum of a
 * kind without its own sampler: POV-Ray's Mie murky, the sharpest of them,
 * ((1 + alpha) / 2)^32, is integrated to 1e-9 relative.  (A build may
 * lower it: the fuzz build uses 64, which changes only the values.) */
#ifndef PHASE_QUAD
#define PHASE_QUAD 4096
#endif
/* Rejection tries before giving up on a sample (POV-Ray's Mie murky, the
 * worst case, accepts 5% of them: 1000 failures in a row have probability
 * 1e-22). */
#define PHASE_TRIES 1000

const phase_kind *phase_kind_find(const char *name)
{
    for (size_t i = 0; i < phase_kind_count; i++)
        if (!strcmp(phase_kinds[i]->name, name))
            return phase_kinds[i];
    return NULL;
}

size_t phase_kind_index(const phase_kind *kind)
{
    for (size_t i = 0; i < phase_kind_count; i++)
        if (phase_kinds[i] == kind)
            return i;
    return 0;
}

void phase_init(phase_fn *f, const phase_kind *kind)
{
    memset(f, 0, sizeof *f);
    f->kind = kind;
    for (int i = 0; i < kind->nparams; i++)
        f->p[i] = kind->params[i].def;
}

int phase_param_ok(const phase_param *pr, float v)
{
    if (!isfinite(v))
        return 0;
    if (pr->min_open ? !(v > pr->min) : !(v >= pr->min))
        return 0;
    return pr->max_open ? v < pr->max : v <= pr->max;
}

void phase_prepare(phase_fn *f)
{
    if (f->kind->prepare)
        f->kind->prepare(f);
    if (f->kind->sample_alpha) {
        f->mean = 1.0f;
        f->kmax = fmaxf(phase_eval(f, -1.0f), phase_eval(f, 1.0f));
        return;
    }
    double sum = 0.0, kmax = 0.0, h = 2.0 / PHASE_QUAD;
    for (int i = 0; i <= PHASE_QUAD; i++) {
        double k = phase_eval(f, (float)(-1.0 + i * h));
        sum += k * (i == 0 || i == PHASE_QUAD ? 1.0 : i % 2 ? 4.0 : 2.0);
        kmax = k > kmax ? k : kmax;
    }
    f->mean = (float)(0.5 * sum * h / 3.0); /* (1/2) integral of k over alpha */
    f->kmax = (float)(kmax * (1.0 + 1e-6));
}

float phase_pdf(const phase_fn *f, float alpha)
{
    return phase_eval(f, alpha) / (float)(4.0 * PHASE_PI * f->mean);
}

float phase_sample_alpha(const phase_fn *f, rng_stream *r)
{
    if (f->kind->sample_alpha)
        return f->kind->sample_alpha(f, r);
    float alpha = 0.0f;
    for (int i = 0; i < PHASE_TRIES; i++) {
        alpha = 2.0f * rng_01(r) - 1.0f;
        if (rng_01(r) * f->kmax <= phase_eval(f, alpha))
            break;
    }
    return alpha;
}

vec3 phase_sample(const phase_fn *f, vec3 d, rng_stream *r)
{
    float alpha = clampf(phase_sample_alpha(f, r), -1.0f, 1.0f);
    float phi = (float)(2.0 * PHASE_PI) * rng_01(r);
    return v3_around(d, alpha, phi);
}

float phase_mean_cosine(const phase_fn *f)
{
    if (f->kind->mean_cosine)
        return f->kind->mean_cosine(f);
    if (f->kind == &phase_hg)
        return f->c[0];
    double sum = 0.0, h = 2.0 / PHASE_QUAD;
    for (int i = 0; i <= PHASE_QUAD; i++) {
        double a = -1.0 + i * h;
        sum += a * phase_eval(f, (float)a) * (i == 0 || i == PHASE_QUAD ? 1.0 : i % 2 ? 4.0 : 2.0);
    }
    return (float)(0.5 * sum * h / 3.0 / f->mean);
}

void phase_pov_equivalent(const phase_fn *f, phase_fn *out)
{
    if (f->kind->pov_type > 0) {
        *out = *f;
        return;
    }
    phase_init(out, &phase_hg);
    out->p[0] = phase_mean_cosine(f);
    phase_prepare(out);
}

float phase_hg_eval(float g, float alpha)
{
    /* 1 + g^2 - 2 g alpha as (1 - g)^2 + 2 g (1 - alpha): no cancellation
     * in the sharp forward lobes of cloud droplets (g > 0.99), where the
     * first form loses a few per cent in float */
    float den = (1.0f - g) * (1.0f - g) + 2.0f * g * (1.0f - alpha);
    return (1.0f - g) * (1.0f + g) / (den * sqrtf(den));
}

float phase_hg_sample_alpha(float g, float u)
{
    /* the inverse of the Henyey-Greenstein CDF in alpha */
    if (fabsf(g) < 1e-3f)
        return 2.0f * u - 1.0f;
    float q = (1.0f - g * g) / (1.0f - g + 2.0f * g * u);
    return clampf((1.0f + g * g - q * q) / (2.0f * g), -1.0f, 1.0f);
}
