/* noise.h: layer 1, seeded gradient, value-lattice and cellular noise, fBm and
 * turbulence.  Everything here is pure: tables are built once from a seed and
 * then only read, so any number of threads may evaluate at once. */
#ifndef WISP_NOISE_H
#define WISP_NOISE_H

#include <stddef.h>
#include <stdint.h>
#include "vec.h"
#include "wisp/wisp.h"

/* Ebert's lattice size (thesis 3.2.2): period 64.  A build may define
 * another power of two (the fuzz build uses 8, so that a noise table costs
 * no megabyte of set-up per committed volume); the noise then differs. */
#ifndef NOISE_LATTICE_N
#define NOISE_LATTICE_N 64
#endif

/* Per-seed tables shared by every basis. */
typedef struct noise_tables {
    uint32_t seed;
    uint8_t perm[512];                       /* permutation, duplicated */
    /* Zero padding right after perm, so the AVX2 kernel
     * may read perm[i], perm[i + 1] (and two bytes it ignores) as one 32-bit
     * word for any i <= 511: one gather fetches both of a pair. */
    uint8_t perm_tail[4];
    float grad85[256][3];                    /* Perlin 1985 unit gradients */
    float lattice[NOISE_LATTICE_N * NOISE_LATTICE_N * NOISE_LATTICE_N]; /* values in [-1,1] */
    /* perm widened to 32 bits, so the batch kernels gather
     * words rather than bytes. */
    int32_t perm32[512];
    /* The last two levels of improved noise's hashing as one table of
     * gradient rows: for Z in 0..255 and A in 0..510, hash4[Z * 512 + A]
     * holds in its four nibbles, low first, the rows (& 15) of
     * perm[perm[A] + Z], perm[perm[A] + Z + 1], perm[perm[A + 1] + Z] and
     * perm[perm[A + 1] + Z + 1] (A = 511: 0).  With A = perm[X] + Y and B =
     * perm[X + 1] + Y, a point's eight corner gradients are the nibbles of
     * hash4[Z * 512 + A] and hash4[Z * 512 + B]: the AVX2 kernels read 3
     * table entries per point instead of 14 (256 KB, within the L2 cache).
     * Shared by every table of the seed (noise_hash4.h).  NULL when
     * noise_tables_init was told improved noise is not used, or when its
     * memory could not be had; the AVX2 improved kernels then give way to
     * the portable ones, and nothing else reads it. */
    const uint16_t *hash4;
    /* Which batch kernels run: NOISE_SIMD_AVX512 or
     * NOISE_SIMD_AVX2 when the CPU has them, else NOISE_SIMD_BASE (portable C: SSE2 on x86-64).  Set by
     * noise_tables_init; WISP_NOISE_SIMD=0 in the environment forces BASE.
     * Every level gives the same bits; tests lower it to check that. */
    int simd;
} noise_tables;

#define NOISE_SIMD_BASE 0
#define NOISE_SIMD_AVX2 1
/* AVX-512 F+BW+VBMI+VL: improved noise looks perm up in
 * registers instead of gathering; the other bases run their AVX2 kernels.
 * WISP_NOISE_SIMD=1 caps the level at AVX2. */
#define NOISE_SIMD_AVX512 2

/* Builds every table deterministically from seed.  improved says whether
 * improved noise will be evaluated: if not, hash4 is left NULL (it costs a
 * 256 KB build for a seed not yet cached), and improved noise, should it
 * be asked for anyway, runs on the portable kernels with the same bits.
 * Each init is paired with one noise_tables_release, which gives back the
 * shared hash4. */
void noise_tables_init(noise_tables *t, uint32_t seed, int improved);
void noise_tables_release(noise_tables *t);

float noise_improved(const noise_tables *t, vec3 p);   /* Perlin 2002 */
float noise_perlin1985(const noise_tables *t, vec3 p); /* Perlin 1985 */
float noise_lattice(const noise_tables *t, vec3 p);    /* Ebert value lattice, trilinear */
float noise_worley_f1(const noise_tables *t, vec3 p);
float noise_worley_f2f1(const noise_tables *t, vec3 p);

/* The bases' names in wisp_noise_basis order ("improved", "perlin1985",
 * "lattice", "worley_f1", "worley_f2f1"), NULL-terminated: the choices of
 * the models' "basis" parameter. */
extern const char *const noise_basis_names[];

/* The basis selected by b. */
float noise_basis_eval(const noise_tables *t, wisp_noise_basis b, vec3 p);

/* Fractal sums (Texturing and Modeling ch. 2 and 6).  A fractional last
 * octave is weighted by the fraction. */
float noise_fbm(const noise_tables *t, wisp_noise_basis b, vec3 p, float octaves,
                float lacunarity, float gain);
float noise_turbulence(const noise_tables *t, wisp_noise_basis b, vec3 p, float octaves,
                       float lacunarity, float gain);

/* Batch forms, bit-identical per point to the single-point forms above. */
void noise_fbm_batch(const noise_tables *t, wisp_noise_basis b, size_t n, const float *x,
                     const float *y, const float *z, float octaves, float lacunarity, float gain,
                     float *out);
void noise_turbulence_batch(const noise_tables *t, wisp_noise_basis b, size_t n, const float *x,
                            const float *y, const float *z, float octaves, float lacunarity,
                            float gain, float *out);
void noise_basis_batch(const noise_tables *t, wisp_noise_basis b, size_t n, const float *x,
                       const float *y, const float *z, float *out);

/* The grid form (noise_grid.c): the basis (f = WISP_FRACTAL_NONE), fBm or
 * turbulence at the nx * ny * nz points origin + (float)i step on each axis
 * (one multiply, one add, in float), out[(k ny + j) nx + i]; each value is
 * bit-identical to the batch form's at that point.  f must be one of those
 * three (not a rotated sum). */
void noise_fractal_grid(const noise_tables *t, wisp_noise_basis b, wisp_noise_fractal f,
                        const float origin[3], const float step[3], size_t nx, size_t ny,
                        size_t nz, float octaves, float lacunarity, float gain, float *out);

/* Rotated fractal sums (noise_rotated.c), the models' noise: as noise_fbm
 * and noise_turbulence (sum gain^i g(p_i), a fractional last octave
 * weighted by its fraction) except that each octave's point is the
 * previous one scaled by lacunarity, then turned by a fixed rotation and
 * shifted:
 *   p_0 = R p + o,  p_{i+1} = R (lacunarity p_i) + o.
 * Lattice bases crease along their cell faces; with lacunarity 2 the faces
 * of every octave coincide and line up with the world axes, which shows as
 * a grid in renders and axis-aligned bakes.  The rotation (about the axis
 * (1, 2, 3)/sqrt(14) by 0.9 rad) spreads those creases out (Texturing and
 * Modeling ch. 16: rotate octaves to hide lattice artefacts).  No clamp:
 * the models' ranges keep the sums finite (wisp_noise_eval clamps). */
float noise_fbm_rotated(const noise_tables *t, wisp_noise_basis b, vec3 p, float octaves,
                        float lacunarity, float gain);
float noise_turbulence_rotated(const noise_tables *t, wisp_noise_basis b, vec3 p,
                               float octaves, float lacunarity, float gain);
/* Batch forms over n points as coordinate arrays: octave by octave over
 * chunks of points, the basis through noise_basis_batch's vectorised
 * kernels; the same bits per point as the single-point forms. */
void noise_fbm_rotated_batch(const noise_tables *t, wisp_noise_basis b, size_t n,
                             const float *x, const float *y, const float *z, float octaves,
                             float lacunarity, float gain, float *out);
void noise_turbulence_rotated_batch(const noise_tables *t, wisp_noise_basis b, size_t n,
                                    const float *x, const float *y, const float *z,
                                    float octaves, float lacunarity, float gain, float *out);

/* The basis, fBm or turbulence as f selects; the same bits as
 * the specific functions above.  This is what wisp_noise_eval computes. */
float noise_fractal_eval(const noise_tables *t, wisp_noise_basis b, wisp_noise_fractal f, vec3 p,
                         float octaves, float lacunarity, float gain);

/* For tests: row hash & 15 of improved noise's 16 edge gradients,
 * as the kernels compute it from the bits of the hash. */
void noise_grad02_row(int hash, float g[3]);

/* The public handle. */
struct wisp_noise {
    wisp_noise_desc desc;
    noise_tables tables;
};

#endif
