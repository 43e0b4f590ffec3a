/* noise_kernels.h: layer 1, private: the per-point noise kernels shared by
 * the single-point forms (noise.c), the batch dispatch (noise_batch.c) and
 * the instruction-set files (noise_avx2.c, noise_avx512.c), and the entry
 * points of those files.
 *
 * Every kernel is static inline and forced inline, so each file that calls
 * one gets its own copy, compiled for that file's (or that function's)
 * target: the single-point path, the portable batch loops and the AVX2
 * batch loops run the same float operations in the same order.  Contraction
 * into FMA must stay off for that: GCC does not contract in ISO C mode,
 * which the build uses, and clang honours the pragma below; no target here
 * enables FMA. */
#ifndef WISP_NOISE_KERNELS_H
#define WISP_NOISE_KERNELS_H

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "noise.h"

#define NOISE_INLINE static inline __attribute__((always_inline))

/* The instruction-set files have code on x86 with GCC or clang; elsewhere
 * only the portable kernels exist and noise_tables.simd stays BASE. */
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define NOISE_HAVE_AVX2 1
#else
#define NOISE_HAVE_AVX2 0
#endif

#ifdef __clang__
#pragma STDC FP_CONTRACT OFF
#endif

/* ---- helpers ----------------------------------------------------------- */

/* Coordinates beyond 2^24 carry no fraction in float; reducing them modulo
 * 2^24 (a multiple of every period used here: 256 and 64) keeps the integer
 * conversion in range and the periodic bases unchanged.  Non-finite input
 * maps to 0 so that no basis ever returns NaN. */
static inline float wrap_coord(float x)
{
    if (fabsf(x) < 16777216.0f)
        return x;
    if (!isfinite(x))
        return 0.0f;
    return fmodf(x, 16777216.0f);
}

/* floor for |x| < 2^24, as int, and the fraction x - floor(x) in [0, 1). */
NOISE_INLINE int floor_split(float x, float *frac)
{
    int i = (int)x;
    i -= (float)i > x; /* branch-free, so the batch loops vectorise */
    *frac = x - (float)i;
    return i;
}

NOISE_INLINE float lerpf(float t, float a, float b) { return a + t * (b - a); }

/* ---- Perlin 2002 ------------------------------------------------------- */

NOISE_INLINE float fade_quintic(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

/* The 12 cube-edge gradients of Perlin's reference, indexed by hash & 15
 * (four repeated to fill 16), as a table: his branchy grad() computes
 * (+-u) + (+-v) with u, v two of x, y, z; the dot product with a 0 entry
 * gives the same value and no branch mispredictions. */
/* The rows of that table, h = hash & 15:
 *   (1,1,0) (-1,1,0) (1,-1,0) (-1,-1,0) (1,0,1) (-1,0,1) (1,0,-1) (-1,0,-1)
 *   (0,1,1) (0,-1,1) (0,1,-1) (0,-1,-1) (1,1,0) (0,-1,1) (-1,1,0) (0,-1,-1)
 * computed from the bits of h with integer compares and selects rather than
 * looked up, so a batch kernel needs no gathers for them (tests/native/
 * test_batch_simd.c checks the formulas against the rows).  The dot product
 * is then formed exactly as with the table: g_x x + g_y y + g_z z, zero
 * components included. */
/* c ? a : b for c in {0, 1}, without a branch (branches would stop GCC
 * from vectorising the batch loop). */
NOISE_INLINE int select_i(int c, int a, int b) { return b ^ ((a ^ b) & -c); }

NOISE_INLINE void grad02_vec(int hash, float g[3])
{
    int h = hash & 15;
    int sx = 1 - 2 * (h & 1), sy = 1 - (h & 2); /* +-1 from bit 0, bit 1 */
    int gx = select_i(h < 8, sx, select_i((h & 13) == 12, sy, 0));
    int gy = select_i(h < 4, sy, select_i(h < 8, 0, sx));
    int gz = select_i(h < 4, 0, select_i(h < 12, sy, (h & 1) * sy));
    g[0] = (float)gx;
    g[1] = (float)gy;
    g[2] = (float)gz;
}

/* The same rows as a table, for the single-point path (a scalar load is
 * cheaper there than the bit arithmetic; the values are the same). */
static const float grad02_table[16][3] = {
    {1, 1, 0},  {-1, 1, 0},  {1, -1, 0}, {-1, -1, 0}, {1, 0, 1},  {-1, 0, 1},
    {1, 0, -1}, {-1, 0, -1}, {0, 1, 1},  {0, -1, 1},  {0, 1, -1}, {0, -1, -1},
    {1, 1, 0},  {0, -1, 1},  {-1, 1, 0}, {0, -1, -1},
};

/* The gradient dot product; lanes != 0 (a constant) computes the gradient
 * from the hash bits for the vectorised loops, else it is looked up. */
NOISE_INLINE float grad02(int lanes, int hash, float x, float y, float z)
{
    float g[3];
    if (lanes) {
        grad02_vec(hash, g);
    } else {
        const float *r = grad02_table[hash & 15];
        g[0] = r[0];
        g[1] = r[1];
        g[2] = r[2];
    }
    return g[0] * x + g[1] * y + g[2] * z;
}

/* Clamp to [-1, 1]; for the finite values the kernels produce this is
 * fminf(1, fmaxf(-1, n)) bit for bit, and it vectorises (fminf does not
 * without -ffast-math because of its NaN rule). */
NOISE_INLINE float clamp_unit(float n) { return n < -1.0f ? -1.0f : n > 1.0f ? 1.0f : n; }

/* Improved noise at a point already reduced by wrap_coord. */
NOISE_INLINE float improved_core_g(int lanes, const noise_tables *t, float x, float y, float z)
{
    float fx, fy, fz;
    int X = floor_split(x, &fx) & 255, Y = floor_split(y, &fy) & 255, Z = floor_split(z, &fz) & 255;
    float u = fade_quintic(fx), v = fade_quintic(fy), w = fade_quintic(fz);
    const int32_t *p = t->perm32;
    int A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z;
    int B = p[X + 1] + Y, BA = p[B] + Z, BB = p[B + 1] + Z;
    float n = lerpf(w,
                    lerpf(v, lerpf(u, grad02(lanes, p[AA], fx, fy, fz), grad02(lanes, p[BA], fx - 1, fy, fz)),
                          lerpf(u, grad02(lanes, p[AB], fx, fy - 1, fz), grad02(lanes, p[BB], fx - 1, fy - 1, fz))),
                    lerpf(v,
                          lerpf(u, grad02(lanes, p[AA + 1], fx, fy, fz - 1),
                                grad02(lanes, p[BA + 1], fx - 1, fy, fz - 1)),
                          lerpf(u, grad02(lanes, p[AB + 1], fx, fy - 1, fz - 1),
                                grad02(lanes, p[BB + 1], fx - 1, fy - 1, fz - 1))));
    /* The edge gradients have length sqrt 2, and the sum can exceed 1
     * slightly (1.02 found by hill climbing); the API promises [-1, 1]. */
    return clamp_unit(n);
}

NOISE_INLINE float improved_core(const noise_tables *t, float x, float y, float z)
{
    return improved_core_g(0, t, x, y, z);
}

NOISE_INLINE float improved_core_lanes(const noise_tables *t, float x, float y, float z)
{
    return improved_core_g(1, t, x, y, z);
}

static inline float improved_k(const noise_tables *t, float x, float y, float z)
{
    return improved_core(t, wrap_coord(x), wrap_coord(y), wrap_coord(z));
}

/* ---- Perlin 1985 ------------------------------------------------------- */

NOISE_INLINE float scurve(float t) { return t * t * (3.0f - 2.0f * t); }

NOISE_INLINE float grad85(const noise_tables *t, int hash, float x, float y, float z)
{
    const float *g = t->grad85[hash];
    return g[0] * x + g[1] * y + g[2] * z;
}

NOISE_INLINE float perlin1985_core(const noise_tables *t, float x, float y, float z)
{
    float fx, fy, fz;
    int X = floor_split(x, &fx) & 255, Y = floor_split(y, &fy) & 255, Z = floor_split(z, &fz) & 255;
    float u = scurve(fx), v = scurve(fy), w = scurve(fz);
    const int32_t *p = t->perm32;
    int A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z;
    int B = p[X + 1] + Y, BA = p[B] + Z, BB = p[B + 1] + Z;
    return lerpf(w,
                 lerpf(v, lerpf(u, grad85(t, p[AA], fx, fy, fz), grad85(t, p[BA], fx - 1, fy, fz)),
                       lerpf(u, grad85(t, p[AB], fx, fy - 1, fz),
                             grad85(t, p[BB], fx - 1, fy - 1, fz))),
                 lerpf(v,
                       lerpf(u, grad85(t, p[AA + 1], fx, fy, fz - 1),
                             grad85(t, p[BA + 1], fx - 1, fy, fz - 1)),
                       lerpf(u, grad85(t, p[AB + 1], fx, fy - 1, fz - 1),
                             grad85(t, p[BB + 1], fx - 1, fy - 1, fz - 1))));
}

static inline float perlin1985_k(const noise_tables *t, float x, float y, float z)
{
    return perlin1985_core(t, wrap_coord(x), wrap_coord(y), wrap_coord(z));
}

/* ---- Ebert's value lattice --------------------------------------------- */

#define LAT_MASK (NOISE_LATTICE_N - 1)
#define LAT_IDX(i, j, k) ((i) + NOISE_LATTICE_N * ((j) + NOISE_LATTICE_N * (k)))

/* Trilinear interpolation of the 64^3 table, indices taken modulo 64 (the
 * & works for negative ints in two's complement), so the function has
 * period exactly 64 and equals the table value at integer points (the
 * fraction is then 0 and a + 0 * (b - a) == a exactly). */
NOISE_INLINE float lattice_core(const noise_tables *t, float x, float y, float z)
{
    float fx, fy, fz;
    int ix = floor_split(x, &fx), iy = floor_split(y, &fy), iz = floor_split(z, &fz);
    int i0 = ix & LAT_MASK, i1 = (ix + 1) & LAT_MASK;
    int j0 = iy & LAT_MASK, j1 = (iy + 1) & LAT_MASK;
    int k0 = iz & LAT_MASK, k1 = (iz + 1) & LAT_MASK;
    const float *L = t->lattice;
    float c00 = lerpf(fx, L[LAT_IDX(i0, j0, k0)], L[LAT_IDX(i1, j0, k0)]);
    float c10 = lerpf(fx, L[LAT_IDX(i0, j1, k0)], L[LAT_IDX(i1, j1, k0)]);
    float c01 = lerpf(fx, L[LAT_IDX(i0, j0, k1)], L[LAT_IDX(i1, j0, k1)]);
    float c11 = lerpf(fx, L[LAT_IDX(i0, j1, k1)], L[LAT_IDX(i1, j1, k1)]);
    return lerpf(fz, lerpf(fy, c00, c10), lerpf(fy, c01, c11));
}

static inline float lattice_k(const noise_tables *t, float x, float y, float z)
{
    return lattice_core(t, wrap_coord(x), wrap_coord(y), wrap_coord(z));
}

/* A sum that overflowed (extreme, valid gains) made finite: +-FLT_MAX, and
 * NaN (inf - inf) as 0. */
NOISE_INLINE float finite_or_max(float s)
{
    if (!(fabsf(s) <= FLT_MAX))
        s = isnan(s) ? 0.0f : copysignf(FLT_MAX, s);
    return s;
}

/* The fractal sum of octaves already evaluated, one per lane: lv[i] is
 * octave i's basis value (lv[n] the fractional last octave's when frac >
 * 0), added term for term in the order of the single-point fractal so the
 * bits are its bits; absval sums |v| (turbulence). */
NOISE_INLINE float octave_lane_sum(const float *lv, int n, float frac, float gain, int absval)
{
    float sum = 0.0f, amp = 1.0f;
    for (int i = 0; i < n; i++) {
        sum += amp * (absval ? fabsf(lv[i]) : lv[i]);
        amp *= gain;
    }
    if (frac > 0.0f)
        sum += frac * amp * (absval ? fabsf(lv[n]) : lv[n]);
    return finite_or_max(sum);
}

/* ---- chunks -------------------------------------------------------------
 *
 * The batch forms work on chunks of NOISE_CHUNK points held as three
 * coordinate arrays (structure of arrays), already reduced by wrap_coord.
 * A chunk kernel runs a core over the lanes with no branches and no calls,
 * which GCC vectorises (8 lanes with AVX2, 4 with SSE2). */
#define NOISE_CHUNK 16

#define CHUNK_ARGS                                                                          \
    const noise_tables *t, const float *restrict x, const float *restrict y,                \
        const float *restrict z, float *restrict out

/* The loop of a chunk kernel over CORE, to be instantiated once per target. */
#define NOISE_CHUNK_LOOP(CORE, COUNT)                                                       \
    for (int i = 0; i < (COUNT); i++)                                                       \
        out[i] = CORE(t, x[i], y[i], z[i])

/* wrap_coord on each of n floats, out of line (the rare slow path of the
 * intrinsics kernels, noise.c). */
void noise_wrap_lanes(float *a, int n);

#if NOISE_HAVE_AVX2
/* noise_avx2.c: chunk kernels (NOISE_CHUNK lanes; lattice_oct8: 8 lanes),
 * improved noise over n points (coordinates not yet wrapped), its
 * single-point fractal (its at most 8 octaves as lanes)
 * and its fractal over arrays (absval selects turbulence; no = whole
 * octaves, frac = the fractional last one).  Call only when
 * noise_tables.simd >= NOISE_SIMD_AVX2. */
void noise_avx2_improved_batch(const noise_tables *t, size_t n, const float *x, const float *y,
                               const float *z, float *out);
void noise_avx2_perlin1985_chunk(CHUNK_ARGS);
void noise_avx2_lattice_chunk(CHUNK_ARGS);
void noise_avx2_lattice_oct8(CHUNK_ARGS);
float noise_avx2_improved_fractal1(const noise_tables *t, int absval, float x, float y, float z,
                                   int no, float frac, float lacunarity, float gain);
void noise_avx2_improved_fractal_batch(const noise_tables *t, int absval, size_t n,
                                       const float *x, const float *y, const float *z, int no,
                                       float frac, float lacunarity, float gain, float *out);
/* noise_fractal_grid's improved noise (mode 0 the basis, 1 fBm, 2
 * turbulence) for at most 32 octaves, on a box whose every coordinate
 * times every octave's frequency lies within (-2^24, 2^24), so nothing
 * needs wrap_coord (noise_grid.c checks). */
void noise_avx2_improved_grid(const noise_tables *t, int mode, const float origin[3],
                              const float step[3], size_t nx, size_t ny, size_t nz, int no,
                              float frac, float lacunarity, float gain, float *out);

/* noise_avx512.c: the same for improved noise on AVX-512 F+BW+VBMI (16
 * lanes; fractal1 for at most 16 octaves) and AVX-512VL (fractal1_vl: 8
 * lanes, at most 8 octaves).  Call only when noise_tables.simd ==
 * NOISE_SIMD_AVX512. */
void noise_avx512_improved_chunk(CHUNK_ARGS);
float noise_avx512_improved_fractal1(const noise_tables *t, int absval, float x, float y,
                                     float z, int no, float frac, float lacunarity, float gain);
float noise_avx512_improved_fractal1_vl(const noise_tables *t, int absval, float x, float y,
                                        float z, int no, float frac, float lacunarity,
                                        float gain);
void noise_avx512_improved_fractal_batch(const noise_tables *t, int absval, size_t n,
                                         const float *x, const float *y, const float *z, int no,
                                         float frac, float lacunarity, float gain, float *out);
#endif

#endif
