/* phase.h: the phase functions, one table with a row per kind.
 *
 * A phase function k(alpha) says how much of the light arriving at a point
 * leaves in each direction; alpha is the cosine of the scattering angle,
 * the dot product of the direction towards the light and the view
 * direction (alpha = +1 looking into the light: forward scattering).
 * k follows POV-Ray (POVRAY.md 3.2): no 1/(4 pi), so isotropic k = 1 and
 * the light a sample scatters towards the eye is sigma_s k I.  The
 * probability density over the sphere is k / (4 pi mean), mean the average
 * of k over the sphere: 1 for the normalised kinds; POV-Ray's Rayleigh and
 * Mie formulas are not normalised (their mean is 1.07 to 1.25), and wisp
 * keeps them as POV-Ray has them.
 *
 * Each kind lives in its own file (phase_povray.c, phase_dual_hg.c,
 * phase_hg_draine.c) as one phase_kind, and phase_kinds[] in phase.c lists
 * them: the scene reader, the POV-Ray export, the integrators and the
 * public API (wisp_phase_*) read that table and nothing else.  Adding a
 * kind is one file plus one row (docs/architecture.md shows how).
 *
 * Thread safety: a prepared phase_fn is read-only and may be evaluated and
 * sampled from any number of threads. */
#ifndef WISP_PHASE_H
#define WISP_PHASE_H

#include <stddef.h>

#include "rng.h"
#include "vec.h"

/* Parameters a kind has at most. */
#define PHASE_PARAMS 3
/* Derived constants a kind's prepare() may keep. */
#define PHASE_CONSTANTS 8

/* One parameter of a kind: the JSON key, its default and range. */
typedef struct phase_param {
    const char *name;
    float def, min, max;
    int min_open, max_open; /* the bound itself is outside the range */
    const char *unit;       /* "" when unitless */
    const char *help;
} phase_param;

struct phase_fn;

typedef struct phase_kind {
    const char *name;  /* scene files, the API, Blender: "hg" */
    const char *title; /* people: "Henyey-Greenstein" */
    const char *help;  /* one line, with the source of the formula */
    /* POV-Ray's scattering type 1..5 (POVRAY.md 3.2); 0 when POV-Ray has
     * none: the export and the pov37 integrator then use Henyey-Greenstein
     * with the same mean cosine (phase_pov_equivalent). */
    int pov_type;
    int nparams;
    phase_param params[PHASE_PARAMS];
    /* Derived constants from f->p into f->c; NULL: none. */
    void (*prepare)(struct phase_fn *f);
    /* k(alpha), POV-Ray's normalisation. */
    float (*eval)(const struct phase_fn *f, float alpha);
    /* Draws alpha with density proportional to k (the kind is then
     * normalised: mean 1); NULL: phase.c samples by rejection against the
     * kind's maximum, for any eval. */
    float (*sample_alpha)(const struct phase_fn *f, rng_stream *r);
    /* The mean cosine <alpha> in closed form; NULL: by quadrature
     * (phase_mean_cosine). */
    float (*mean_cosine)(const struct phase_fn *f);
} phase_kind;

/* A phase function ready to use: its kind and parameters, prepared. */
typedef struct phase_fn {
    const phase_kind *kind;
    float p[PHASE_PARAMS]; /* in the order of kind->params */
    float c[PHASE_CONSTANTS];
    float mean;            /* average of k over the sphere */
    float kmax;            /* max of k over alpha (rejection sampling) */
} phase_fn;

/* The table: phase_kinds[0] is isotropic, the default. */
extern const phase_kind *const phase_kinds[];
extern const size_t phase_kind_count;

/* The kind named name, or NULL. */
const phase_kind *phase_kind_find(const char *name);
/* The index of kind in phase_kinds[]. */
size_t phase_kind_index(const phase_kind *kind);

/* Fills f with kind at its parameters' defaults (not prepared). */
void phase_init(phase_fn *f, const phase_kind *kind);
/* Whether v lies in parameter pr's range. */
int phase_param_ok(const phase_param *pr, float v);
/* Derives f's constants, mean and kmax; parameters must be in range. */
void phase_prepare(phase_fn *f);

/* k(alpha). */
static inline float phase_eval(const phase_fn *f, float alpha) { return f->kind->eval(f, alpha); }
/* The density of direction alpha per steradian: k / (4 pi mean). */
float phase_pdf(const phase_fn *f, float alpha);
/* A direction drawn with density phase_pdf around the unit view direction
 * d (alpha = dot(result, d)). */
vec3 phase_sample(const phase_fn *f, vec3 d, rng_stream *r);
/* A cosine alpha drawn with density proportional to k. */
float phase_sample_alpha(const phase_fn *f, rng_stream *r);

/* <alpha>, the mean cosine of the scattering angle: the kind's own, g for
 * Henyey-Greenstein, else by quadrature. */
float phase_mean_cosine(const phase_fn *f);
/* POV-Ray's stand-in for f: f itself for POV-Ray's kinds, else
 * Henyey-Greenstein with f's mean cosine (prepared). */
void phase_pov_equivalent(const phase_fn *f, phase_fn *out);

/* The kinds, each defined in its own file. */
extern const phase_kind phase_isotropic, phase_mie_hazy, phase_mie_murky, phase_rayleigh, phase_hg,
    phase_dual_hg, phase_hg_draine;

/* Henyey-Greenstein lobes (normalised: mean 1), shared by the kinds built
 * from them. */
float phase_hg_eval(float g, float alpha);
float phase_hg_sample_alpha(float g, float u);

#endif
