/* density_util.h: helpers shared by the density models (density.c). */
#ifndef WISP_DENSITY_UTIL_H
#define WISP_DENSITY_UTIL_H

#include <stddef.h>
#include "density.h"

#define DENSITY_PI 3.14159265358979323846

/* Hermite smoothstep: 0 below e0, 1 above e1, 3u^2 - 2u^3 between; a step
 * at e0 when e1 <= e0. */
static inline float density_smoothstep(float e0, float e1, float x)
{
    if (e1 <= e0)
        return x >= e0 ? 1.0f : 0.0f;
    float u = (x - e0) / (e1 - e0);
    if (u <= 0.0f)
        return 0.0f;
    if (u >= 1.0f)
        return 1.0f;
    return u * u * (3.0f - 2.0f * u);
}

/* The sum of the octave amplitudes of noise_fbm/noise_turbulence:
 * sum_{i<n} gain^i + frac * gain^n, n = floor(octaves).  |fBm| and
 * turbulence never exceed it times the basis's largest |value| (1). */
float density_octave_amplitude(float octaves, float gain);

/* The noise rows the noise-driven models share, typed once: seed, basis,
 * frequency, octaves, lacunarity and gain, as designated initialisers
 * [P##SEED] ... [P##GAIN] of the model's enum prefix P.  thing names what
 * the seed makes ("gas"), basis_default is the model's basis,
 * octaves_what and rough say what the octaves sum and what a higher gain
 * roughens. */
#define DENSITY_NOISE_ROWS(P, thing, basis_default, basis_note, octaves_what, rough)            \
    [P##SEED] = {"seed", WISP_PARAM_INT, 0.0, 0.0, 4294967295.0, "",                            \
                 "noise seed: each seed gives a different, reproducible " thing},               \
    [P##BASIS] = {"basis", WISP_PARAM_ENUM, basis_default, 0.0, 4.0, "",                         \
                  "noise basis: improved (Perlin 2002), perlin1985, lattice (Ebert's 64^3 value "\
                  "lattice" basis_note "), worley_f1, worley_f2f1 (Worley F1, F2-F1)"},          \
    [P##FREQUENCY] = {"frequency", WISP_PARAM_FLOAT, 2.0, 0.0, 1e4, "1/m",                       \
                      "noise frequency: noise cells per metre in the first octave"},             \
    [P##OCTAVES] = {"octaves", WISP_PARAM_FLOAT, 5.0, 1.0, 16.0, "",                             \
                    octaves_what " octaves; a fractional last octave is blended in"},            \
    [P##LACUNARITY] = {"lacunarity", WISP_PARAM_FLOAT, 2.0, 1.0, 8.0, "",                        \
                       "frequency ratio between octaves"},                                       \
    [P##GAIN] = {"gain", WISP_PARAM_FLOAT, 0.5, 0.05, 1.0, "",                                   \
                 "amplitude ratio between octaves (higher: rougher " rough ")"}

/* The choices of DENSITY_NOISE_ROWS's enum row, for a model's
 * param_choices: [P##BASIS] = the noise bases' names. */
#define DENSITY_NOISE_CHOICES(P) [P##BASIS] = noise_basis_names

/* Points per chunk of the models' batch paths (stack arrays). */
#define DENSITY_CHUNK 64

/* Maps a non-negative value to a finite float >= 0 (NaN and negatives to
 * 0, +inf to FLT_MAX), the contract of density(). */
float density_sanitize(float d);

/* The default batch: density() per point, so the results are the same bits. */
void density_batch_by_points(const wisp_volume *v, size_t n, const float *x, const float *y,
                             const float *z, float t, float *out);

/* For tests: turns the cloud model's per-primitive culling (in the
 * density and in max_density) off (0) or on (1, what commit sets) on a
 * committed cloud volume, so tests can compare it with the union-box cull
 * alone.  Does nothing for other models. */
void density_cloud_set_tight(wisp_volume *v, int tight);

#endif
