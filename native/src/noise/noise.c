/* noise.c: layer 1, the seeded noise bases and their fractal sums.
 *
 * Bases (docs/noise.md has the formulas and sources):
 * - improved: Perlin 2002, "Improving Noise" (SIGGRAPH): quintic fade
 *   6t^5 - 15t^4 + 10t^3 and 12 edge gradients picked by hash & 15.
 * - perlin1985: Perlin 1985, "An Image Synthesizer": 256 random unit
 *   gradients, cubic s-curve 3t^2 - 2t^3.
 * - lattice: Ebert's value lattice (Texturing and Modeling ch. 2/8; thesis
 *   3.2.2): a 64^3 table of random values in [-1, 1], trilinear.
 * - worley F1 and F2 - F1: Worley 1996, "A Cellular Texture Basis Function",
 *   simplified to one feature point per unit cell and a 3x3x3 search.
 * Fractals (Texturing and Modeling ch. 2 and 6): fBm = sum gain^i
 * noise(lacunarity^i p); turbulence = sum gain^i |noise(lacunarity^i p)|; a
 * fractional last octave is weighted by its fraction (Musgrave's rule).
 *
 * Determinism: every value depends only on the seed and the point.  The
 * single-point and batch forms call the same static inline kernels so they
 * perform the same float operations in the same order; improved noise's
 * intrinsics kernels (AVX2, AVX-512) spell out those same operations in that
 * order, changing only how table entries are fetched.  Contraction into FMA
 * must stay off for that (GCC does not contract in ISO C mode, which the
 * build uses; clang honours the pragma below). */
#include "noise.h"

#include <float.h>
#include <stddef.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Forced inlining: the batch kernels are compiled once per instruction set
 * (target attributes below) and must get their own copy of every helper. */
#define NOISE_INLINE static inline __attribute__((always_inline))

/* The batch kernels have AVX2 versions on x86 with GCC or clang, chosen at
 * run time (noise_tables.simd). */
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define NOISE_HAVE_AVX2 1
#else
#define NOISE_HAVE_AVX2 0
#endif

#ifdef __clang__
#pragma STDC FP_CONTRACT OFF
#endif

/* ---- seeded integer hash --------------------------------------------- */

/* A 32-bit avalanche mix (xorshift-multiply, two rounds).  Used only to
 * build tables and to place Worley feature points; never for cryptography. */
static inline uint32_t mix32(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

/* The i-th random word of the stream named by (seed, tag).  A counter-based
 * stream: word i = mix(mix(seed ^ tag) + golden * (i + 1)). */
static inline uint32_t stream_u32(uint32_t seed, uint32_t tag, uint32_t i)
{
    return mix32(mix32(seed ^ tag) + 0x9e3779b9U * (i + 1U));
}

/* A word's top 24 bits as a float in [0, 1). */
static inline float u32_to_unit(uint32_t h) { return (float)(h >> 8) * (1.0f / 16777216.0f); }

/* ---- table construction ------------------------------------------------ */

/* Ken Perlin's reference permutation (ImprovedNoise.java, 2002). */
static const uint8_t perlin_reference_perm[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225,
    140, 36,  103, 30,  69,  142, 8,   99,  37,  240, 21,  10,  23,  190, 6,   148,
    247, 120, 234, 75,  0,   26,  197, 62,  94,  252, 219, 203, 117, 35,  11,  32,
    57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136, 171, 168, 68,  175,
    74,  165, 71,  134, 139, 48,  27,  166, 77,  146, 158, 231, 83,  111, 229, 122,
    60,  211, 133, 230, 220, 105, 92,  41,  55,  46,  245, 40,  244, 102, 143, 54,
    65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,  18,  169,
    200, 196, 135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,
    52,  217, 226, 250, 124, 123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212,
    207, 206, 59,  227, 47,  16,  58,  17,  182, 189, 28,  42,  223, 183, 170, 213,
    119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,
    129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104,
    218, 246, 97,  228, 251, 34,  242, 193, 238, 210, 144, 12,  191, 179, 162, 241,
    81,  51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,  181, 199, 106, 157,
    184, 84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,
    222, 114, 67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156, 180,
};

/* Stream tags, one per table, so the tables of one seed are independent. */
enum { TAG_PERM = 0x70657231u, TAG_GRAD = 0x67726164u, TAG_LATTICE = 0x6c617474u };

void noise_tables_init(noise_tables *t, uint32_t seed)
{
    memset(t, 0, sizeof *t);
    t->seed = seed;

    /* Permutation rule (documented in docs/noise.md): seed 0 is Perlin's
     * reference permutation unchanged, so improved noise with seed 0 equals
     * the reference implementation; any other seed applies a Fisher-Yates
     * shuffle to it, for i = 255 down to 1 swapping entry i with entry
     * stream_u32(seed, TAG_PERM, 255 - i) % (i + 1). */
    uint8_t p[256];
    memcpy(p, perlin_reference_perm, sizeof p);
    if (seed != 0) {
        for (uint32_t i = 255; i >= 1; i--) {
            uint32_t j = stream_u32(seed, TAG_PERM, 255 - i) % (i + 1);
            uint8_t s = p[i];
            p[i] = p[j];
            p[j] = s;
        }
    }
    for (int i = 0; i < 256; i++)
        t->perm[i] = t->perm[i + 256] = p[i];
    for (int i = 0; i < 512; i++)
        t->perm32[i] = t->perm[i];

    /* Batch kernel level: the best the CPU runs, unless the environment
     * asks for the portable one (to compare the two end to end). */
    t->simd = NOISE_SIMD_BASE;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2"))
        t->simd = NOISE_SIMD_AVX2;
    if (t->simd == NOISE_SIMD_AVX2 && __builtin_cpu_supports("avx512f") &&
        __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vbmi") &&
        __builtin_cpu_supports("avx512vl"))
        t->simd = NOISE_SIMD_AVX512;
#endif
    const char *env = getenv("WISP_NOISE_SIMD");
    if (env && strcmp(env, "0") == 0)
        t->simd = NOISE_SIMD_BASE;
    if (env && strcmp(env, "1") == 0 && t->simd > NOISE_SIMD_AVX2)
        t->simd = NOISE_SIMD_AVX2;

    /* Perlin 1985: gradients uniform on the unit sphere, by rejection from
     * the cube [-1, 1]^3 (keep points inside the unit ball, not too close
     * to the centre, then normalise). */
    uint32_t k = 0;
    for (int g = 0; g < 256; g++) {
        for (;;) {
            float x = 2.0f * u32_to_unit(stream_u32(seed, TAG_GRAD, k++)) - 1.0f;
            float y = 2.0f * u32_to_unit(stream_u32(seed, TAG_GRAD, k++)) - 1.0f;
            float z = 2.0f * u32_to_unit(stream_u32(seed, TAG_GRAD, k++)) - 1.0f;
            float l2 = x * x + y * y + z * z;
            if (l2 > 1e-4f && l2 <= 1.0f) {
                float inv = 1.0f / sqrtf(l2);
                t->grad85[g][0] = x * inv;
                t->grad85[g][1] = y * inv;
                t->grad85[g][2] = z * inv;
                break;
            }
        }
    }

    /* Ebert's lattice: values uniform in [-1, 1]: word i of the lattice
     * stream (i = x + 64 (y + 64 z)) maps to 2 (word >> 8) / (2^24 - 1) - 1,
     * so both ends are reachable. */
    for (uint32_t i = 0; i < NOISE_LATTICE_N * NOISE_LATTICE_N * NOISE_LATTICE_N; i++) {
        uint32_t h = stream_u32(seed, TAG_LATTICE, i);
        t->lattice[i] = (float)(h >> 8) * (2.0f / 16777215.0f) - 1.0f;
    }
}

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

/* For tests: the gradient of row hash & 15. */
void noise_grad02_row(int hash, float g[3]) { grad02_vec(hash, g); }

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

/* ---- Worley cellular --------------------------------------------------- */

/* The feature point of cell (i, j, k): one per cell, at a position in the
 * cell hashed from the cell and the seed, h = mix(i A ^ mix(j B ^ mix(k C ^
 * (seed + D)))).  The offsets along x, y, z are the top 24 bits of h, h K1 and
 * h K2 (odd multipliers: three decorrelated words for the price of one
 * hash).  The nested form lets the search hoist the k and j hashes. */
#define WORLEY_A 0x8da6b343U
#define WORLEY_B 0xd8163841U
#define WORLEY_C 0xcb1ab31fU
#define WORLEY_D 0x68e31da4U /* keeps seed 0, cell 0 off mix32's fixed point 0 */

/* The nearest (f[0]) and second nearest (f[1]) Euclidean distances to the
 * feature points of the 27 cells around p. */
static inline void worley_k(const noise_tables *t, float x, float y, float z, float f[2])
{
    float fx, fy, fz;
    x = wrap_coord(x);
    y = wrap_coord(y);
    z = wrap_coord(z);
    int ix = floor_split(x, &fx), iy = floor_split(y, &fy), iz = floor_split(z, &fz);
    float d1 = 1e30f, d2 = 1e30f;
    /* Cells in the order own, lower, upper neighbour on each axis, so the
     * nearest points come first and farther cells can be skipped: a cell
     * whose box is at squared distance >= d2 from p cannot hold a point
     * nearer than the second nearest found so far (the margin keeps float
     * rounding of the point's own distance from ever mattering). */
    static const int order[3] = {0, -1, 1};
    const float gx[3] = {0.0f, fx * fx, (1.0f - fx) * (1.0f - fx)};
    const float gy[3] = {0.0f, fy * fy, (1.0f - fy) * (1.0f - fy)};
    const float gz[3] = {0.0f, fz * fz, (1.0f - fz) * (1.0f - fz)};
    for (int a = 0; a < 3; a++) {
        if (gz[a] > d2 * 1.0001f)
            continue;
        int dk = order[a];
        uint32_t hk = mix32((uint32_t)(iz + dk) * WORLEY_C ^ (t->seed + WORLEY_D));
        float ez0 = (float)dk - fz;
        for (int b = 0; b < 3; b++) {
            if (gz[a] + gy[b] > d2 * 1.0001f)
                continue;
            int dj = order[b];
            uint32_t hj = mix32((uint32_t)(iy + dj) * WORLEY_B ^ hk);
            float ey0 = (float)dj - fy;
            for (int c = 0; c < 3; c++) {
                if (gz[a] + gy[b] + gx[c] > d2 * 1.0001f)
                    continue;
                int di = order[c];
                uint32_t h = mix32((uint32_t)(ix + di) * WORLEY_A ^ hj);
                /* Feature point minus p, in the cell frame of p's cell. */
                float ex = (float)di - fx + u32_to_unit(h);
                float ey = ey0 + u32_to_unit(h * 0x9e3779b1U);
                float ez = ez0 + u32_to_unit(h * 0x85ebca77U);
                float d = ex * ex + ey * ey + ez * ez;
                if (d < d1) {
                    d2 = d1;
                    d1 = d;
                } else if (d < d2) {
                    d2 = d;
                }
            }
        }
    }
    f[0] = sqrtf(d1);
    f[1] = sqrtf(d2);
}

static inline float worley_f1_k(const noise_tables *t, float x, float y, float z)
{
    float f[2];
    worley_k(t, x, y, z, f);
    return f[0];
}

static inline float worley_f2f1_k(const noise_tables *t, float x, float y, float z)
{
    float f[2];
    worley_k(t, x, y, z, f);
    return f[1] - f[0];
}

/* ---- dispatch and fractals --------------------------------------------- */

static inline float basis_k(const noise_tables *t, wisp_noise_basis b, float x, float y, float z)
{
    switch (b) {
    case WISP_NOISE_IMPROVED: return improved_k(t, x, y, z);
    case WISP_NOISE_PERLIN1985: return perlin1985_k(t, x, y, z);
    case WISP_NOISE_LATTICE: return lattice_k(t, x, y, z);
    case WISP_NOISE_WORLEY_F1: return worley_f1_k(t, x, y, z);
    case WISP_NOISE_WORLEY_F2F1: return worley_f2f1_k(t, x, y, z);
    }
    return 0.0f;
}

/* sum_{i < n} gain^i g(lac^i p) + frac * gain^n g(lac^n p), n = floor(octaves),
 * g = noise or |noise|.  Frequency and amplitude are updated by repeated
 * multiplication (not powf) so every caller gets the same bits. */
/* A single point's octaves are independent points: with AVX2 and a
 * vectorised basis, up to 8 of them go through the batch kernel as the 8
 * lanes of one vector (defined with the kernels below).  Returns 0 when it
 * does not apply. */
static int octave_lanes(const noise_tables *t, wisp_noise_basis b, int count, float x, float y,
                        float z, float lacunarity, float *v);

#if NOISE_HAVE_AVX2
/* Improved noise's octaves the same way, on the intrinsics kernel; the
 * whole of fractal_k for at most 8 octaves. */
__attribute__((target("avx2"))) static float improved_fractal1_avx2(const noise_tables *t,
                                                                     int absval, float x, float y,
                                                                     float z, int n, float frac,
                                                                     float lacunarity, float gain);
__attribute__((target("avx512f,avx512bw,avx512vbmi"))) static float improved_fractal1_avx512(
    const noise_tables *t, int absval, float x, float y, float z, int n, float frac,
    float lacunarity, float gain);
__attribute__((target("avx512f,avx512bw,avx512vbmi,avx512vl"))) static float
improved_fractal1_avx512vl(const noise_tables *t, int absval, float x, float y, float z, int n,
                           float frac, float lacunarity, float gain);
#endif

static inline float fractal_k(const noise_tables *t, wisp_noise_basis b, int absval, float x,
                              float y, float z, float octaves, float lacunarity, float gain)
{
    int n = (int)octaves;
    float frac = octaves - (float)n;
#if NOISE_HAVE_AVX2
    if (b == WISP_NOISE_IMPROVED && t->simd == NOISE_SIMD_AVX512 && n + (frac > 0.0f) <= 8)
        return improved_fractal1_avx512vl(t, absval, x, y, z, n, frac, lacunarity, gain);
    if (b == WISP_NOISE_IMPROVED && t->simd == NOISE_SIMD_AVX512 && n + (frac > 0.0f) <= 16)
        return improved_fractal1_avx512(t, absval, x, y, z, n, frac, lacunarity, gain);
    if (b == WISP_NOISE_IMPROVED && t->simd >= NOISE_SIMD_AVX2 && n + (frac > 0.0f) <= 8)
        return improved_fractal1_avx2(t, absval, x, y, z, n, frac, lacunarity, gain);
#endif
    float lv[8];
    if (octave_lanes(t, b, n + (frac > 0.0f), x, y, z, lacunarity, lv)) {
        /* The sum below, term for term. */
        float sum = 0.0f, amp = 1.0f;
        for (int i = 0; i < n; i++) {
            sum += amp * (absval ? fabsf(lv[i]) : lv[i]);
            amp *= gain;
        }
        if (frac > 0.0f)
            sum += frac * amp * (absval ? fabsf(lv[n]) : lv[n]);
        if (!(fabsf(sum) <= FLT_MAX))
            sum = isnan(sum) ? 0.0f : copysignf(FLT_MAX, sum);
        return sum;
    }
    float sum = 0.0f, amp = 1.0f, freq = 1.0f;
    for (int i = 0; i < n; i++) {
        float v = basis_k(t, b, x * freq, y * freq, z * freq);
        sum += amp * (absval ? fabsf(v) : v);
        amp *= gain;
        freq *= lacunarity;
    }
    if (frac > 0.0f) {
        float v = basis_k(t, b, x * freq, y * freq, z * freq);
        sum += frac * amp * (absval ? fabsf(v) : v);
    }
    /* Extreme gains (valid, if absurd) overflow: keep the result finite. */
    if (!(fabsf(sum) <= FLT_MAX))
        sum = isnan(sum) ? 0.0f : copysignf(FLT_MAX, sum);
    return sum;
}

/* ---- the interface of noise.h ------------------------------------------ */

float noise_improved(const noise_tables *t, vec3 p) { return improved_k(t, p.x, p.y, p.z); }
float noise_perlin1985(const noise_tables *t, vec3 p) { return perlin1985_k(t, p.x, p.y, p.z); }
float noise_lattice(const noise_tables *t, vec3 p) { return lattice_k(t, p.x, p.y, p.z); }
float noise_worley_f1(const noise_tables *t, vec3 p) { return worley_f1_k(t, p.x, p.y, p.z); }
float noise_worley_f2f1(const noise_tables *t, vec3 p) { return worley_f2f1_k(t, p.x, p.y, p.z); }

const char *const noise_basis_names[] = {"improved", "perlin1985", "lattice", "worley_f1",
                                         "worley_f2f1", NULL};

float noise_basis_eval(const noise_tables *t, wisp_noise_basis b, vec3 p)
{
    return basis_k(t, b, p.x, p.y, p.z);
}

float noise_fbm(const noise_tables *t, wisp_noise_basis b, vec3 p, float octaves,
                float lacunarity, float gain)
{
    return fractal_k(t, b, 0, p.x, p.y, p.z, octaves, lacunarity, gain);
}

float noise_turbulence(const noise_tables *t, wisp_noise_basis b, vec3 p, float octaves,
                       float lacunarity, float gain)
{
    return fractal_k(t, b, 1, p.x, p.y, p.z, octaves, lacunarity, gain);
}

float noise_fractal_eval(const noise_tables *t, wisp_noise_basis b, wisp_noise_fractal f, vec3 p,
                         float octaves, float lacunarity, float gain)
{
#if NOISE_HAVE_AVX2
    /* fractal_k's fastest case first, one call level less on the hot path. */
    if (b == WISP_NOISE_IMPROVED && (f == WISP_FRACTAL_FBM || f == WISP_FRACTAL_TURBULENCE) &&
        t->simd == NOISE_SIMD_AVX512) {
        int n = (int)octaves;
        float frac = octaves - (float)n;
        if (n + (frac > 0.0f) <= 8)
            return improved_fractal1_avx512vl(t, f == WISP_FRACTAL_TURBULENCE, p.x, p.y, p.z, n,
                                              frac, lacunarity, gain);
    }
#endif
    switch (f) {
    case WISP_FRACTAL_FBM: return fractal_k(t, b, 0, p.x, p.y, p.z, octaves, lacunarity, gain);
    case WISP_FRACTAL_TURBULENCE:
        return fractal_k(t, b, 1, p.x, p.y, p.z, octaves, lacunarity, gain);
    case WISP_FRACTAL_FBM_ROTATED: return noise_fbm_rotated(t, b, p, octaves, lacunarity, gain);
    case WISP_FRACTAL_TURBULENCE_ROTATED:
        return noise_turbulence_rotated(t, b, p, octaves, lacunarity, gain);
    case WISP_FRACTAL_NONE: break;
    }
    return basis_k(t, b, p.x, p.y, p.z);
}

/* ---- batch kernels ------------------------------------------------------
 *
 * The batch forms work on chunks of NOISE_CHUNK points held as three
 * coordinate arrays (structure of arrays).  A chunk is first loaded into
 * local lanes, reduced by wrap_coord (a cheap test finds the rare chunk that
 * needs it), then one loop runs the basis's core over the lanes with no
 * branches and no calls: floor and fraction, fade, index arithmetic,
 * gathers from the tables and the trilinear lerps.  GCC vectorises that loop
 * (8 lanes with AVX2, 4 with SSE2).  Each core is compiled twice, for the
 * portable target and for AVX2, and noise_tables.simd picks one at run time.
 * Both perform, per lane, the float operations of the single-point form in
 * the same order, with no contraction into FMA (ISO C mode; no FMA in the
 * targets), so every path gives the same bits (tests/native/
 * test_batch_simd.c checks it on every path).  Improved noise, the basis the
 * cloud model uses, has hand-written kernels instead (below): pair gathers
 * with AVX2; with AVX-512 VBMI no gathers at all, and whole fBm sums on
 * registers in both. */

#define NOISE_CHUNK 16


#define CHUNK_ARGS                                                                          \
    const noise_tables *t, const float *restrict x, const float *restrict y,                \
        const float *restrict z, float *restrict out

#if NOISE_HAVE_AVX2
#define DEFINE_CHUNK_AVX2(NAME)                                                             \
    __attribute__((target("avx2"))) static void NAME##_avx2(CHUNK_ARGS)                     \
    {                                                                                       \
        NAME##_body(t, x, y, z, out);                                                       \
    }
#else
#define DEFINE_CHUNK_AVX2(NAME)
#endif

#define DEFINE_CHUNK_BASE(NAME, CORE)                                                       \
    NOISE_INLINE void NAME##_body(CHUNK_ARGS)                                               \
    {                                                                                       \
        for (int i = 0; i < NOISE_CHUNK; i++)                                               \
            out[i] = CORE(t, x[i], y[i], z[i]);                                             \
    }                                                                                       \
    static void NAME##_base(CHUNK_ARGS) { NAME##_body(t, x, y, z, out); }

#define DEFINE_CHUNK(NAME, CORE)                                                            \
    DEFINE_CHUNK_BASE(NAME, CORE)                                                           \
    DEFINE_CHUNK_AVX2(NAME)

/* Improved noise's AVX2 chunk is written with intrinsics (below). */
DEFINE_CHUNK_BASE(improved_chunk, improved_core_lanes)
DEFINE_CHUNK(perlin1985_chunk, perlin1985_core)
DEFINE_CHUNK(lattice_chunk, lattice_core)

/* ---- improved noise, AVX2 intrinsics -------------------------------------
 *
 * improved_core_g on 8 lanes, written out so that every lane performs the
 * scalar kernel's float operations in the same order (hence the same bits):
 * floor_split, fade_quintic, g_x x + g_y y + g_z z with the table's rows,
 * the seven lerps, clamp_unit.  What differs is only how integers are
 * fetched:
 * - perm is read as bytes with one 32-bit gather per pair: the word at byte
 *   i holds perm[i] and perm[i + 1] (perm_tail pads the last read), so the
 *   14 table reads of a point cost 7 gathers;
 * - the gradient rows come from in-register permutes (vpermps over 8 rows,
 *   picked by bit 3), not from memory: only the hash's low 4 bits matter,
 *   so a pair word needs no masking. */
#if NOISE_HAVE_AVX2
#include <immintrin.h>

#define AVX2_INLINE static inline __attribute__((target("avx2"), always_inline))

_Static_assert(offsetof(noise_tables, perm_tail) == offsetof(noise_tables, perm) + 512,
               "perm_tail must follow perm: the pair gathers read past perm[511]");

AVX2_INLINE __m256 avx2_lerp(__m256 t, __m256 a, __m256 b)
{
    return _mm256_add_ps(a, _mm256_mul_ps(t, _mm256_sub_ps(b, a)));
}

/* fade_quintic: t * t * t * (t * (t * 6 - 15) + 10), left to right. */
AVX2_INLINE __m256 avx2_fade(__m256 t)
{
    __m256 t3 = _mm256_mul_ps(_mm256_mul_ps(t, t), t);
    __m256 q = _mm256_sub_ps(_mm256_mul_ps(t, _mm256_set1_ps(6.0f)), _mm256_set1_ps(15.0f));
    q = _mm256_add_ps(_mm256_mul_ps(t, q), _mm256_set1_ps(10.0f));
    return _mm256_mul_ps(t3, q);
}

/* floor_split: i = (int)x, minus 1 where (float)i > x; frac = x - (float)i
 * ((float)(i - 1) = (float)i - 1 exactly for |x| < 2^24). */
AVX2_INLINE __m256i avx2_floor_split(__m256 x, __m256 *frac)
{
    __m256i i = _mm256_cvttps_epi32(x);
    __m256 fi = _mm256_cvtepi32_ps(i);
    __m256 gt = _mm256_cmp_ps(fi, x, _CMP_GT_OQ);
    i = _mm256_add_epi32(i, _mm256_castps_si256(gt));
    fi = _mm256_sub_ps(fi, _mm256_and_ps(gt, _mm256_set1_ps(1.0f)));
    *frac = _mm256_sub_ps(x, fi);
    return i;
}

/* grad02_table[h & 15] . (x, y, z).  Columns by rows 0-7 | 8-15:
 *   g_x: +-1 by bit 0 | 0 0 0 0 1 0 -1 0
 *   g_y: 1 1 -1 -1 0 0 0 0 | +-1 by bit 0
 *   g_z: 0 0 0 0 1 1 -1 -1 | 1 1 -1 -1 0 1 0 -1
 * (vpermps reads bits 0-2 of the index; blendv reads bit 3 moved to bit 31). */
AVX2_INLINE __m256 avx2_grad(__m256i h, __m256 x, __m256 y, __m256 z)
{
    const __m256 gxh = _mm256_setr_ps(0, 0, 0, 0, 1, 0, -1, 0);
    const __m256 gyl = _mm256_setr_ps(1, 1, -1, -1, 0, 0, 0, 0);
    const __m256 gzl = _mm256_setr_ps(0, 0, 0, 0, 1, 1, -1, -1);
    const __m256 gzh = _mm256_setr_ps(1, 1, -1, -1, 0, 1, 0, -1);
    __m256 pm = _mm256_xor_ps(_mm256_set1_ps(1.0f), _mm256_castsi256_ps(_mm256_slli_epi32(h, 31)));
    __m256 hi = _mm256_castsi256_ps(_mm256_slli_epi32(h, 28));
    __m256 gx = _mm256_blendv_ps(pm, _mm256_permutevar8x32_ps(gxh, h), hi);
    __m256 gy = _mm256_blendv_ps(_mm256_permutevar8x32_ps(gyl, h), pm, hi);
    __m256 gz = _mm256_blendv_ps(_mm256_permutevar8x32_ps(gzl, h),
                                 _mm256_permutevar8x32_ps(gzh, h), hi);
    return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(gx, x), _mm256_mul_ps(gy, y)),
                         _mm256_mul_ps(gz, z));
}

/* The pair word at byte index i: perm[i] in bits 0-7, perm[i + 1] in 8-15. */
AVX2_INLINE __m256i avx2_pair(const noise_tables *t, __m256i i)
{
    return _mm256_i32gather_epi32((const int *)(const void *)t->perm, i, 1);
}

/* improved_core on 8 wrapped lanes. */
AVX2_INLINE __m256 avx2_improved(const noise_tables *t, __m256 x, __m256 y, __m256 z)
{
    const __m256i m255 = _mm256_set1_epi32(255);
    const __m256 one = _mm256_set1_ps(1.0f);
    __m256 fx, fy, fz;
    __m256i X = _mm256_and_si256(avx2_floor_split(x, &fx), m255);
    __m256i Y = _mm256_and_si256(avx2_floor_split(y, &fy), m255);
    __m256i Z = _mm256_and_si256(avx2_floor_split(z, &fz), m255);
    __m256 u = avx2_fade(fx), v = avx2_fade(fy), w = avx2_fade(fz);
    __m256i pX = avx2_pair(t, X);
    __m256i A = _mm256_add_epi32(_mm256_and_si256(pX, m255), Y);
    __m256i B = _mm256_add_epi32(_mm256_and_si256(_mm256_srli_epi32(pX, 8), m255), Y);
    __m256i pA = avx2_pair(t, A), pB = avx2_pair(t, B);
    __m256i AA = _mm256_add_epi32(_mm256_and_si256(pA, m255), Z);
    __m256i AB = _mm256_add_epi32(_mm256_and_si256(_mm256_srli_epi32(pA, 8), m255), Z);
    __m256i BA = _mm256_add_epi32(_mm256_and_si256(pB, m255), Z);
    __m256i BB = _mm256_add_epi32(_mm256_and_si256(_mm256_srli_epi32(pB, 8), m255), Z);
    __m256i hAA = avx2_pair(t, AA), hAB = avx2_pair(t, AB);
    __m256i hBA = avx2_pair(t, BA), hBB = avx2_pair(t, BB);
    __m256 gx = _mm256_sub_ps(fx, one), gy = _mm256_sub_ps(fy, one), gz = _mm256_sub_ps(fz, one);
    __m256 n0 = avx2_lerp(v, avx2_lerp(u, avx2_grad(hAA, fx, fy, fz), avx2_grad(hBA, gx, fy, fz)),
                          avx2_lerp(u, avx2_grad(hAB, fx, gy, fz), avx2_grad(hBB, gx, gy, fz)));
    __m256 n1 = avx2_lerp(v,
                          avx2_lerp(u, avx2_grad(_mm256_srli_epi32(hAA, 8), fx, fy, gz),
                                    avx2_grad(_mm256_srli_epi32(hBA, 8), gx, fy, gz)),
                          avx2_lerp(u, avx2_grad(_mm256_srli_epi32(hAB, 8), fx, gy, gz),
                                    avx2_grad(_mm256_srli_epi32(hBB, 8), gx, gy, gz)));
    __m256 n = avx2_lerp(w, n0, n1);
    /* clamp_unit, for the finite values the kernel produces */
    return _mm256_min_ps(_mm256_max_ps(n, _mm256_set1_ps(-1.0f)), one);
}

/* Lanes not all inside (-2^24, 2^24) (or not finite) need wrap_coord. */
AVX2_INLINE int avx2_needs_wrap(__m256 x, __m256 y, __m256 z)
{
    const __m256 absmask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
    const __m256 lim = _mm256_set1_ps(16777216.0f);
    __m256 ok = _mm256_and_ps(_mm256_cmp_ps(_mm256_and_ps(x, absmask), lim, _CMP_LT_OQ),
                              _mm256_cmp_ps(_mm256_and_ps(y, absmask), lim, _CMP_LT_OQ));
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(_mm256_and_ps(z, absmask), lim, _CMP_LT_OQ));
    return _mm256_movemask_ps(ok) != 0xff;
}

/* wrap_coord on each of n lanes (the rare slow path), out of line on
 * plain floats.  The vectors go through unaligned stores and loads in the
 * caller (AVX2_WRAP, AVX512_WRAP): a pointer to a vector local would ask the
 * caller's frame for the vector's alignment, which AddressSanitizer's
 * instrumented frames do not give a 512-bit vector (the aligned load in a
 * pointer-taking version faulted under ASan). */
__attribute__((noinline)) static void wrap_lanes(float *a, int n)
{
    for (int i = 0; i < n; i++)
        a[i] = wrap_coord(a[i]);
}

#define AVX2_WRAP(x, y, z)                                                                  \
    do {                                                                                    \
        float wl_[24];                                                                      \
        _mm256_storeu_ps(wl_, x);                                                           \
        _mm256_storeu_ps(wl_ + 8, y);                                                       \
        _mm256_storeu_ps(wl_ + 16, z);                                                      \
        wrap_lanes(wl_, 24);                                                                \
        x = _mm256_loadu_ps(wl_);                                                           \
        y = _mm256_loadu_ps(wl_ + 8);                                                       \
        z = _mm256_loadu_ps(wl_ + 16);                                                      \
    } while (0)

/* The chunk kernel on already wrapped lanes (chunk_basis). */
__attribute__((target("avx2"))) static void improved_chunk_avx2(CHUNK_ARGS)
{
    for (int i = 0; i < NOISE_CHUNK; i += 8)
        _mm256_storeu_ps(out + i, avx2_improved(t, _mm256_loadu_ps(x + i), _mm256_loadu_ps(y + i),
                                                _mm256_loadu_ps(z + i)));
}

/* fractal_k for improved noise at one point, its (at most 8) octaves as the
 * lanes: lane i is the point times lacunarity^i (the repeated product). */
__attribute__((target("avx2"))) static float improved_fractal1_avx2(const noise_tables *t,
                                                                     int absval, float x, float y,
                                                                     float z, int n, float frac,
                                                                     float lacunarity, float gain)
{
    float fr[8], lv[8];
    const int count = n + (frac > 0.0f);
    float freq = 1.0f;
    for (int i = 0; i < 8; i++) {
        fr[i] = i < count ? freq : 0.0f;
        freq *= lacunarity;
    }
    __m256 f = _mm256_loadu_ps(fr);
    __m256 px = _mm256_mul_ps(_mm256_set1_ps(x), f);
    __m256 py = _mm256_mul_ps(_mm256_set1_ps(y), f);
    __m256 pz = _mm256_mul_ps(_mm256_set1_ps(z), f);
    if (avx2_needs_wrap(px, py, pz))
        AVX2_WRAP(px, py, pz);
    _mm256_storeu_ps(lv, avx2_improved(t, px, py, pz));
    float sum = 0.0f, amp = 1.0f;
    for (int i = 0; i < n; i++) {
        sum += amp * (absval ? fabsf(lv[i]) : lv[i]);
        amp *= gain;
    }
    if (frac > 0.0f)
        sum += frac * amp * (absval ? fabsf(lv[n]) : lv[n]);
    if (!(fabsf(sum) <= FLT_MAX))
        sum = isnan(sum) ? 0.0f : copysignf(FLT_MAX, sum);
    return sum;
}

/* fractal_batch for improved noise: 8 points per vector, every octave on the
 * same registers (no chunk arrays), the sums as the single-point loop takes
 * them: sum += amp v, and (frac amp) v for a fractional last octave. */
__attribute__((target("avx2"))) static void improved_fractal_batch_avx2(
    const noise_tables *t, int absval, size_t n, const float *x, const float *y, const float *z,
    int no, float frac, float lacunarity, float gain, float *out)
{
    const __m256 absmask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
    for (size_t i0 = 0; i0 < n; i0 += 8) {
        size_t m = n - i0 < 8 ? n - i0 : 8;
        __m256 x0, y0, z0;
        if (m == 8) {
            x0 = _mm256_loadu_ps(x + i0);
            y0 = _mm256_loadu_ps(y + i0);
            z0 = _mm256_loadu_ps(z + i0);
        } else {
            float a[3][8] = {{0}};
            memcpy(a[0], x + i0, m * sizeof(float));
            memcpy(a[1], y + i0, m * sizeof(float));
            memcpy(a[2], z + i0, m * sizeof(float));
            x0 = _mm256_loadu_ps(a[0]);
            y0 = _mm256_loadu_ps(a[1]);
            z0 = _mm256_loadu_ps(a[2]);
        }
        __m256 sum = _mm256_setzero_ps();
        float amp = 1.0f, freq = 1.0f;
        for (int o = 0; o <= no; o++) {
            if (o == no && !(frac > 0.0f))
                break;
            __m256 fv = _mm256_set1_ps(freq);
            __m256 px = _mm256_mul_ps(x0, fv), py = _mm256_mul_ps(y0, fv),
                   pz = _mm256_mul_ps(z0, fv);
            if (avx2_needs_wrap(px, py, pz))
                AVX2_WRAP(px, py, pz);
            __m256 v = avx2_improved(t, px, py, pz);
            if (absval)
                v = _mm256_and_ps(v, absmask);
            if (o < no) {
                sum = _mm256_add_ps(sum, _mm256_mul_ps(_mm256_set1_ps(amp), v));
                amp *= gain;
                freq *= lacunarity;
            } else {
                sum = _mm256_add_ps(sum, _mm256_mul_ps(_mm256_set1_ps(frac * amp), v));
            }
        }
        float s[8];
        _mm256_storeu_ps(s, sum);
        for (size_t l = 0; l < m; l++) {
            if (!(fabsf(s[l]) <= FLT_MAX))
                s[l] = isnan(s[l]) ? 0.0f : copysignf(FLT_MAX, s[l]);
            out[i0 + l] = s[l];
        }
    }
}
#endif

/* ---- improved noise, AVX-512 (F, BW, VBMI) intrinsics ----------------------
 *
 * The same float operations again, on 16 lanes, with no gathers: the 256
 * bytes of perm sit in four registers and vpermi2b looks up 64 bytes at a
 * time (two 128-byte halves, picked by bit 7 of the index).  Each 32-bit lane
 * carries four byte indices, so a point's 14 reads cost 4 lookups:
 * [X, X+1], then [A, A+1, B, B+1], then [AA, AA+1, AB, AB+1] and
 * [BA, BA+1, BB, BB+1], with the additions done bytewise.  Bytewise sums
 * wrap modulo 256, which changes nothing: perm[i + 256] = perm[i].  The
 * gradient columns are 16-entry vpermps tables indexed by the hash's low
 * 4 bits, the rows of grad02_table. */
#if NOISE_HAVE_AVX2
#define AVX512_TARGET "avx512f,avx512bw,avx512vbmi"
#define AVX512_INLINE static inline __attribute__((target(AVX512_TARGET), always_inline))

typedef struct perm512 {
    __m512i q[4]; /* perm[0..255] */
} perm512;

AVX512_INLINE perm512 avx512_perm(const noise_tables *t)
{
    perm512 p;
    for (int k = 0; k < 4; k++)
        p.q[k] = _mm512_loadu_si512((const void *)(t->perm + 64 * k));
    return p;
}

/* perm[b] for every byte b of idx. */
AVX512_INLINE __m512i avx512_lookup(const perm512 *p, __m512i idx)
{
    __m512i lo = _mm512_permutex2var_epi8(p->q[0], idx, p->q[1]);
    __m512i hi = _mm512_permutex2var_epi8(p->q[2], idx, p->q[3]);
    return _mm512_mask_blend_epi8(_mm512_movepi8_mask(idx), lo, hi);
}

AVX512_INLINE __m512 avx512_lerp(__m512 t, __m512 a, __m512 b)
{
    return _mm512_add_ps(a, _mm512_mul_ps(t, _mm512_sub_ps(b, a)));
}

AVX512_INLINE __m512 avx512_fade(__m512 t)
{
    __m512 t3 = _mm512_mul_ps(_mm512_mul_ps(t, t), t);
    __m512 q = _mm512_sub_ps(_mm512_mul_ps(t, _mm512_set1_ps(6.0f)), _mm512_set1_ps(15.0f));
    q = _mm512_add_ps(_mm512_mul_ps(t, q), _mm512_set1_ps(10.0f));
    return _mm512_mul_ps(t3, q);
}

/* floor_split's (float)i is floor(x) + 0 (the + 0 turns floor(-0) = -0
 * into the +0 that (float)(int)-0.0f gives), so the fraction is the same
 * x - (float)i; the shorter dependency chain matters on the single point. */
AVX512_INLINE __m512i avx512_floor_split(__m512 x, __m512 *frac)
{
    __m512 fl = _mm512_roundscale_ps(x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    *frac = _mm512_sub_ps(x, _mm512_add_ps(fl, _mm512_setzero_ps()));
    return _mm512_cvttps_epi32(fl);
}

/* g x for g in {1, -1, 0} without the multiply: with the 32-bit mask d =
 * 0x7fffffff, 0xffffffff or 0, the sign bit becomes sign(x) ^ d and the other
 * bits x & d, i.e. x, -x or 0 with the sign of x, which are exactly 1 x,
 * -1 x and 0 x (one vpternlogd: truth table 0x68 of (x, d, sign mask)). */
#define GM_P 0x7fffffff
#define GM_M -1
#define GM_0 0

AVX512_INLINE __m512 avx512_gmul(__m512i d, __m512 x)
{
    return _mm512_castsi512_ps(_mm512_ternarylogic_epi32(
        _mm512_castps_si512(x), d, _mm512_set1_epi32((int)0x80000000u), 0x68));
}

AVX512_INLINE __m512 avx512_grad(__m512i h, __m512 x, __m512 y, __m512 z)
{
    /* the columns of grad02_table as masks */
    const __m512i gx = _mm512_setr_epi32(GM_P, GM_M, GM_P, GM_M, GM_P, GM_M, GM_P, GM_M, GM_0, GM_0,
                                         GM_0, GM_0, GM_P, GM_0, GM_M, GM_0);
    const __m512i gy = _mm512_setr_epi32(GM_P, GM_P, GM_M, GM_M, GM_0, GM_0, GM_0, GM_0, GM_P, GM_M,
                                         GM_P, GM_M, GM_P, GM_M, GM_P, GM_M);
    const __m512i gz = _mm512_setr_epi32(GM_0, GM_0, GM_0, GM_0, GM_P, GM_P, GM_M, GM_M, GM_P, GM_P,
                                         GM_M, GM_M, GM_0, GM_P, GM_0, GM_M);
    return _mm512_add_ps(_mm512_add_ps(avx512_gmul(_mm512_permutexvar_epi32(h, gx), x),
                                       avx512_gmul(_mm512_permutexvar_epi32(h, gy), y)),
                         avx512_gmul(_mm512_permutexvar_epi32(h, gz), z));
}

AVX512_INLINE __m512 avx512_improved(const perm512 *p, __m512 x, __m512 y, __m512 z)
{
    /* vpshufb patterns within each 128-bit lane: byte 0 of each 32-bit lane
     * four times; bytes 0 0 1 1; bytes 2 2 3 3. */
    const __m512i bc0 = _mm512_set4_epi32(0x0c0c0c0c, 0x08080808, 0x04040404, 0x00000000);
    const __m512i s0011 = _mm512_set4_epi32(0x0d0d0c0c, 0x09090808, 0x05050404, 0x01010000);
    const __m512i s2233 = _mm512_set4_epi32(0x0f0f0e0e, 0x0b0b0a0a, 0x07070606, 0x03030202);
    const __m512i c01 = _mm512_set1_epi32(0x00000100), c0101 = _mm512_set1_epi32(0x01000100);
    const __m512 one = _mm512_set1_ps(1.0f);
    __m512 fx, fy, fz;
    __m512i X = _mm512_shuffle_epi8(avx512_floor_split(x, &fx), bc0);
    __m512i Y = _mm512_shuffle_epi8(avx512_floor_split(y, &fy), bc0);
    __m512i Z = _mm512_shuffle_epi8(avx512_floor_split(z, &fz), bc0);
    __m512 u = avx512_fade(fx), v = avx512_fade(fy), w = avx512_fade(fz);
    __m512i r1 = avx512_lookup(p, _mm512_add_epi8(X, c01));
    __m512i r2 = avx512_lookup(
        p, _mm512_add_epi8(_mm512_shuffle_epi8(r1, s0011), _mm512_add_epi8(Y, c0101)));
    __m512i zc = _mm512_add_epi8(Z, c0101);
    __m512i ha = avx512_lookup(p, _mm512_add_epi8(_mm512_shuffle_epi8(r2, s0011), zc));
    __m512i hb = avx512_lookup(p, _mm512_add_epi8(_mm512_shuffle_epi8(r2, s2233), zc));
    /* ha = [AA, AA+1, AB, AB+1], hb = [BA, BA+1, BB, BB+1], one byte each */
    __m512 gx = _mm512_sub_ps(fx, one), gy = _mm512_sub_ps(fy, one), gz = _mm512_sub_ps(fz, one);
    __m512 n0 = avx512_lerp(
        v, avx512_lerp(u, avx512_grad(ha, fx, fy, fz), avx512_grad(hb, gx, fy, fz)),
        avx512_lerp(u, avx512_grad(_mm512_srli_epi32(ha, 16), fx, gy, fz),
                    avx512_grad(_mm512_srli_epi32(hb, 16), gx, gy, fz)));
    __m512 n1 = avx512_lerp(
        v,
        avx512_lerp(u, avx512_grad(_mm512_srli_epi32(ha, 8), fx, fy, gz),
                    avx512_grad(_mm512_srli_epi32(hb, 8), gx, fy, gz)),
        avx512_lerp(u, avx512_grad(_mm512_srli_epi32(ha, 24), fx, gy, gz),
                    avx512_grad(_mm512_srli_epi32(hb, 24), gx, gy, gz)));
    __m512 n = avx512_lerp(w, n0, n1);
    return _mm512_min_ps(_mm512_max_ps(n, _mm512_set1_ps(-1.0f)), one);
}

AVX512_INLINE int avx512_needs_wrap(__m512 x, __m512 y, __m512 z)
{
    const __m512 lim = _mm512_set1_ps(16777216.0f);
    __mmask16 ok = _mm512_cmp_ps_mask(_mm512_abs_ps(x), lim, _CMP_LT_OQ) &
                   _mm512_cmp_ps_mask(_mm512_abs_ps(y), lim, _CMP_LT_OQ) &
                   _mm512_cmp_ps_mask(_mm512_abs_ps(z), lim, _CMP_LT_OQ);
    return ok != 0xffff;
}

/* wrap_coord on each lane (see wrap_lanes for why it is a macro) */
#define AVX512_WRAP(x, y, z)                                                                \
    do {                                                                                    \
        float wl_[48];                                                                      \
        _mm512_storeu_ps(wl_, x);                                                           \
        _mm512_storeu_ps(wl_ + 16, y);                                                      \
        _mm512_storeu_ps(wl_ + 32, z);                                                      \
        wrap_lanes(wl_, 48);                                                                \
        x = _mm512_loadu_ps(wl_);                                                           \
        y = _mm512_loadu_ps(wl_ + 16);                                                      \
        z = _mm512_loadu_ps(wl_ + 32);                                                      \
    } while (0)

/* The same kernel on 8 lanes (AVX-512VL forms on ymm registers), for the
 * single point's octaves: a 512-bit operation costs this CPU family two
 * 256-bit slots, and a single point rarely needs more than 8 lanes. */
#define AVX512VL_TARGET "avx512f,avx512bw,avx512vbmi,avx512vl"
#define AVX512VL_INLINE static inline __attribute__((target(AVX512VL_TARGET), always_inline))


/* perm[b] for every byte b of idx, by the 512-bit lookup (two 128-byte
 * lookups and a blend: fewer operations and a shorter chain than four
 * 64-byte ymm lookups); the upper half of the result is ignored. */
AVX512VL_INLINE __m256i avx512vl_lookup(const perm512 *p, __m256i idx)
{
    return _mm512_castsi512_si256(avx512_lookup(p, _mm512_castsi256_si512(idx)));
}

AVX512VL_INLINE __m256 avx512vl_gmul(__m256i d, __m256 x)
{
    return _mm256_castsi256_ps(_mm256_ternarylogic_epi32(
        _mm256_castps_si256(x), d, _mm256_set1_epi32((int)0x80000000u), 0x68));
}

/* avx512_grad on 8 lanes: 16-row columns as two 8-row halves (vpermi2d). */
AVX512VL_INLINE __m256 avx512vl_grad(__m256i h, __m256 x, __m256 y, __m256 z)
{
    const __m256i gxl = _mm256_setr_epi32(GM_P, GM_M, GM_P, GM_M, GM_P, GM_M, GM_P, GM_M);
    const __m256i gxh = _mm256_setr_epi32(GM_0, GM_0, GM_0, GM_0, GM_P, GM_0, GM_M, GM_0);
    const __m256i gyl = _mm256_setr_epi32(GM_P, GM_P, GM_M, GM_M, GM_0, GM_0, GM_0, GM_0);
    const __m256i gyh = _mm256_setr_epi32(GM_P, GM_M, GM_P, GM_M, GM_P, GM_M, GM_P, GM_M);
    const __m256i gzl = _mm256_setr_epi32(GM_0, GM_0, GM_0, GM_0, GM_P, GM_P, GM_M, GM_M);
    const __m256i gzh = _mm256_setr_epi32(GM_P, GM_P, GM_M, GM_M, GM_0, GM_P, GM_0, GM_M);
    return _mm256_add_ps(
        _mm256_add_ps(avx512vl_gmul(_mm256_permutex2var_epi32(gxl, h, gxh), x),
                      avx512vl_gmul(_mm256_permutex2var_epi32(gyl, h, gyh), y)),
        avx512vl_gmul(_mm256_permutex2var_epi32(gzl, h, gzh), z));
}

AVX512VL_INLINE __m256i avx512vl_floor_split(__m256 x, __m256 *frac)
{
    __m256 fl = _mm256_roundscale_ps(x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    *frac = _mm256_sub_ps(x, _mm256_add_ps(fl, _mm256_setzero_ps()));
    return _mm256_cvttps_epi32(fl);
}

AVX512VL_INLINE __m256 avx512vl_improved(const perm512 *p, __m256 x, __m256 y, __m256 z)
{
    const __m256i bc0 = _mm256_setr_epi32(0x00000000, 0x04040404, 0x08080808, 0x0c0c0c0c,
                                          0x00000000, 0x04040404, 0x08080808, 0x0c0c0c0c);
    const __m256i s0011 = _mm256_setr_epi32(0x01010000, 0x05050404, 0x09090808, 0x0d0d0c0c,
                                            0x01010000, 0x05050404, 0x09090808, 0x0d0d0c0c);
    const __m256i s2233 = _mm256_setr_epi32(0x03030202, 0x07070606, 0x0b0b0a0a, 0x0f0f0e0e,
                                            0x03030202, 0x07070606, 0x0b0b0a0a, 0x0f0f0e0e);
    const __m256i c01 = _mm256_set1_epi32(0x00000100), c0101 = _mm256_set1_epi32(0x01000100);
    const __m256 one = _mm256_set1_ps(1.0f);
    __m256 fx, fy, fz;
    __m256i X = _mm256_shuffle_epi8(avx512vl_floor_split(x, &fx), bc0);
    __m256i Y = _mm256_shuffle_epi8(avx512vl_floor_split(y, &fy), bc0);
    __m256i Z = _mm256_shuffle_epi8(avx512vl_floor_split(z, &fz), bc0);
    __m256 u = avx2_fade(fx), v = avx2_fade(fy), w = avx2_fade(fz);
    __m256i r1 = avx512vl_lookup(p, _mm256_add_epi8(X, c01));
    __m256i r2 = avx512vl_lookup(
        p, _mm256_add_epi8(_mm256_shuffle_epi8(r1, s0011), _mm256_add_epi8(Y, c0101)));
    __m256i zc = _mm256_add_epi8(Z, c0101);
    __m256i ha = avx512vl_lookup(p, _mm256_add_epi8(_mm256_shuffle_epi8(r2, s0011), zc));
    __m256i hb = avx512vl_lookup(p, _mm256_add_epi8(_mm256_shuffle_epi8(r2, s2233), zc));
    __m256 gx = _mm256_sub_ps(fx, one), gy = _mm256_sub_ps(fy, one), gz = _mm256_sub_ps(fz, one);
    __m256 n0 = avx2_lerp(
        v, avx2_lerp(u, avx512vl_grad(ha, fx, fy, fz), avx512vl_grad(hb, gx, fy, fz)),
        avx2_lerp(u, avx512vl_grad(_mm256_srli_epi32(ha, 16), fx, gy, fz),
                  avx512vl_grad(_mm256_srli_epi32(hb, 16), gx, gy, fz)));
    __m256 n1 = avx2_lerp(
        v,
        avx2_lerp(u, avx512vl_grad(_mm256_srli_epi32(ha, 8), fx, fy, gz),
                  avx512vl_grad(_mm256_srli_epi32(hb, 8), gx, fy, gz)),
        avx2_lerp(u, avx512vl_grad(_mm256_srli_epi32(ha, 24), fx, gy, gz),
                  avx512vl_grad(_mm256_srli_epi32(hb, 24), gx, gy, gz)));
    __m256 n = avx2_lerp(w, n0, n1);
    return _mm256_min_ps(_mm256_max_ps(n, _mm256_set1_ps(-1.0f)), one);
}

/* improved_fractal1 for at most 8 octaves on the 8-lane kernel. */
__attribute__((target(AVX512VL_TARGET))) static float improved_fractal1_avx512vl(
    const noise_tables *t, int absval, float x, float y, float z, int n, float frac,
    float lacunarity, float gain)
{
    const int count = n + (frac > 0.0f);
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __mmask8 used = _mm256_cmplt_epi32_mask(lane, _mm256_set1_epi32(count));
    __m256 f;
    if (lacunarity == 2.0f) {
        f = _mm256_maskz_mov_ps(used, _mm256_setr_ps(1, 2, 4, 8, 16, 32, 64, 128));
    } else {
        const __m256 l = _mm256_set1_ps(lacunarity);
        f = _mm256_maskz_mov_ps(used, _mm256_set1_ps(1.0f));
        for (int k = 1; k < count; k++)
            f = _mm256_mask_mul_ps(f, _mm256_cmpge_epi32_mask(lane, _mm256_set1_epi32(k)), f, l);
    }
    __m256 px = _mm256_mul_ps(_mm256_set1_ps(x), f);
    __m256 py = _mm256_mul_ps(_mm256_set1_ps(y), f);
    __m256 pz = _mm256_mul_ps(_mm256_set1_ps(z), f);
    if (avx2_needs_wrap(px, py, pz)) {
        float a[3][8];
        _mm256_storeu_ps(a[0], px);
        _mm256_storeu_ps(a[1], py);
        _mm256_storeu_ps(a[2], pz);
        for (int k = 0; k < 3; k++)
            for (int i = 0; i < 8; i++)
                a[k][i] = wrap_coord(a[k][i]);
        px = _mm256_loadu_ps(a[0]);
        py = _mm256_loadu_ps(a[1]);
        pz = _mm256_loadu_ps(a[2]);
    }
    float lv[8];
    perm512 p = avx512_perm(t);
    _mm256_storeu_ps(lv, avx512vl_improved(&p, px, py, pz));
    float sum = 0.0f, amp = 1.0f;
    for (int i = 0; i < n; i++) {
        sum += amp * (absval ? fabsf(lv[i]) : lv[i]);
        amp *= gain;
    }
    if (frac > 0.0f)
        sum += frac * amp * (absval ? fabsf(lv[n]) : lv[n]);
    if (!(fabsf(sum) <= FLT_MAX))
        sum = isnan(sum) ? 0.0f : copysignf(FLT_MAX, sum);
    return sum;
}

_Static_assert(NOISE_CHUNK == 16, "the AVX-512 chunk kernel is one 16-lane vector");

__attribute__((target(AVX512_TARGET))) static void improved_chunk_avx512(CHUNK_ARGS)
{
    perm512 p = avx512_perm(t);
    _mm512_storeu_ps(out, avx512_improved(&p, _mm512_loadu_ps(x), _mm512_loadu_ps(y),
                                          _mm512_loadu_ps(z)));
}

__attribute__((target(AVX512_TARGET))) static float improved_fractal1_avx512(
    const noise_tables *t, int absval, float x, float y, float z, int n, float frac,
    float lacunarity, float gain)
{
    float lv[16];
    const int count = n + (frac > 0.0f);
    /* Lane i: lacunarity multiplied in i times, one multiply per step as in
     * fractal_k (1 * l = l exactly); built in registers, since 16 scalar
     * stores read back as one vector would stall store forwarding. */
    const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    const __m512 l = _mm512_set1_ps(lacunarity);
    const __mmask16 used = _mm512_cmplt_epi32_mask(lane, _mm512_set1_epi32(count));
    __m512 f;
    if (lacunarity == 2.0f) {
        /* The default: powers of two are exact, so the products are these. */
        f = _mm512_maskz_mov_ps(used, _mm512_setr_ps(1.0f, 2.0f, 4.0f, 8.0f, 16.0f, 32.0f, 64.0f,
                                                     128.0f, 256.0f, 512.0f, 1024.0f, 2048.0f,
                                                     4096.0f, 8192.0f, 16384.0f, 32768.0f));
    } else {
        f = _mm512_maskz_mov_ps(used, _mm512_set1_ps(1.0f));
        for (int k = 1; k < count; k++)
            f = _mm512_mask_mul_ps(f, _mm512_cmpge_epi32_mask(lane, _mm512_set1_epi32(k)), f, l);
    }
    __m512 px = _mm512_mul_ps(_mm512_set1_ps(x), f);
    __m512 py = _mm512_mul_ps(_mm512_set1_ps(y), f);
    __m512 pz = _mm512_mul_ps(_mm512_set1_ps(z), f);
    if (avx512_needs_wrap(px, py, pz))
        AVX512_WRAP(px, py, pz);
    perm512 p = avx512_perm(t);
    _mm512_storeu_ps(lv, avx512_improved(&p, px, py, pz));
    float sum = 0.0f, amp = 1.0f;
    for (int i = 0; i < n; i++) {
        sum += amp * (absval ? fabsf(lv[i]) : lv[i]);
        amp *= gain;
    }
    if (frac > 0.0f)
        sum += frac * amp * (absval ? fabsf(lv[n]) : lv[n]);
    if (!(fabsf(sum) <= FLT_MAX))
        sum = isnan(sum) ? 0.0f : copysignf(FLT_MAX, sum);
    return sum;
}

__attribute__((target(AVX512_TARGET))) static void improved_fractal_batch_avx512(
    const noise_tables *t, int absval, size_t n, const float *x, const float *y, const float *z,
    int no, float frac, float lacunarity, float gain, float *out)
{
    perm512 p = avx512_perm(t);
    for (size_t i0 = 0; i0 < n; i0 += 16) {
        size_t m = n - i0 < 16 ? n - i0 : 16;
        __mmask16 k = (__mmask16)((1u << m) - 1u);
        __m512 x0 = _mm512_maskz_loadu_ps(k, x + i0);
        __m512 y0 = _mm512_maskz_loadu_ps(k, y + i0);
        __m512 z0 = _mm512_maskz_loadu_ps(k, z + i0);
        __m512 sum = _mm512_setzero_ps();
        float amp = 1.0f, freq = 1.0f;
        for (int o = 0; o <= no; o++) {
            if (o == no && !(frac > 0.0f))
                break;
            __m512 fv = _mm512_set1_ps(freq);
            __m512 px = _mm512_mul_ps(x0, fv), py = _mm512_mul_ps(y0, fv),
                   pz = _mm512_mul_ps(z0, fv);
            if (avx512_needs_wrap(px, py, pz))
                AVX512_WRAP(px, py, pz);
            __m512 v = avx512_improved(&p, px, py, pz);
            if (absval)
                v = _mm512_abs_ps(v);
            if (o < no) {
                sum = _mm512_add_ps(sum, _mm512_mul_ps(_mm512_set1_ps(amp), v));
                amp *= gain;
                freq *= lacunarity;
            } else {
                sum = _mm512_add_ps(sum, _mm512_mul_ps(_mm512_set1_ps(frac * amp), v));
            }
        }
        float s[16];
        _mm512_storeu_ps(s, sum);
        for (size_t l = 0; l < m; l++) {
            if (!(fabsf(s[l]) <= FLT_MAX))
                s[l] = isnan(s[l]) ? 0.0f : copysignf(FLT_MAX, s[l]);
            out[i0 + l] = s[l];
        }
    }
}
#endif

#if NOISE_HAVE_AVX2
#define CALL_CHUNK(NAME)                                                                    \
    (t->simd >= NOISE_SIMD_AVX2 ? NAME##_avx2(t, x, y, z, out) : NAME##_base(t, x, y, z, out))
#else
#define CALL_CHUNK(NAME) NAME##_base(t, x, y, z, out)
#endif

#if NOISE_HAVE_AVX2
#define DEFINE_OCT8(NAME, CORE)                                                             \
    __attribute__((target("avx2"))) static void NAME(CHUNK_ARGS)                            \
    {                                                                                       \
        for (int i = 0; i < 8; i++)                                                         \
            out[i] = CORE(t, x[i], y[i], z[i]);                                             \
    }
DEFINE_OCT8(lattice_oct8_avx2, lattice_core)
#endif

static int octave_lanes(const noise_tables *t, wisp_noise_basis b, int count, float x, float y,
                        float z, float lacunarity, float *v)
{
#if NOISE_HAVE_AVX2
    if (t->simd < NOISE_SIMD_AVX2 || count > 8 || b != WISP_NOISE_LATTICE)
        return 0;
    float lx[8], ly[8], lz[8], freq = 1.0f;
    for (int i = 0; i < 8; i++) {
        if (i < count) {
            /* fractal_k's frequency sequence and basis_k's wrap */
            lx[i] = wrap_coord(x * freq);
            ly[i] = wrap_coord(y * freq);
            lz[i] = wrap_coord(z * freq);
            freq *= lacunarity;
        } else {
            lx[i] = ly[i] = lz[i] = 0.0f;
        }
    }
    lattice_oct8_avx2(t, lx, ly, lz, v);
    return 1;
#else
    (void)t, (void)b, (void)count, (void)x, (void)y, (void)z, (void)lacunarity, (void)v;
    return 0;
#endif
}

/* Loads m <= NOISE_CHUNK coordinates times scale into the lanes, reduced by
 * wrap_coord as the single-point forms do; unused lanes get 0. */
static inline void load_lanes(size_t m, const float *src, float scale, float *lane)
{
    int big = 0;
    for (size_t i = 0; i < m; i++) {
        lane[i] = src[i] * scale;
        big |= !(fabsf(lane[i]) < 16777216.0f);
    }
    if (big)
        for (size_t i = 0; i < m; i++)
            lane[i] = wrap_coord(lane[i]);
    for (size_t i = m; i < NOISE_CHUNK; i++)
        lane[i] = 0.0f;
}

/* Basis b over one chunk of loaded (wrapped) lanes.  wrap_coord is the
 * identity on wrapped values, so the per-point kernels may rewrap. */
static void chunk_basis(const noise_tables *t, wisp_noise_basis b, const float *restrict x,
                        const float *restrict y, const float *restrict z, float *restrict out)
{
    switch (b) {
    case WISP_NOISE_IMPROVED:
#if NOISE_HAVE_AVX2
        if (t->simd == NOISE_SIMD_AVX512) {
            improved_chunk_avx512(t, x, y, z, out);
            return;
        }
#endif
        CALL_CHUNK(improved_chunk);
        return;
    case WISP_NOISE_PERLIN1985: CALL_CHUNK(perlin1985_chunk); return;
    case WISP_NOISE_LATTICE: CALL_CHUNK(lattice_chunk); return;
    case WISP_NOISE_WORLEY_F1:
        for (int i = 0; i < NOISE_CHUNK; i++)
            out[i] = worley_f1_k(t, x[i], y[i], z[i]);
        return;
    case WISP_NOISE_WORLEY_F2F1:
        for (int i = 0; i < NOISE_CHUNK; i++)
            out[i] = worley_f2f1_k(t, x[i], y[i], z[i]);
        return;
    }
    for (int i = 0; i < NOISE_CHUNK; i++)
        out[i] = 0.0f;
}

void noise_basis_batch(const noise_tables *t, wisp_noise_basis b, size_t n, const float *x,
                       const float *y, const float *z, float *out)
{
    float lx[NOISE_CHUNK], ly[NOISE_CHUNK], lz[NOISE_CHUNK], lv[NOISE_CHUNK];
    for (size_t i0 = 0; i0 < n; i0 += NOISE_CHUNK) {
        size_t m = n - i0 < NOISE_CHUNK ? n - i0 : NOISE_CHUNK;
        load_lanes(m, x + i0, 1.0f, lx);
        load_lanes(m, y + i0, 1.0f, ly);
        load_lanes(m, z + i0, 1.0f, lz);
        chunk_basis(t, b, lx, ly, lz, lv);
        memcpy(out + i0, lv, m * sizeof *lv);
    }
}

/* fractal_k over chunks, octave by octave: the amplitude and frequency
 * sequences do not depend on the point, and each lane's sum takes the same
 * terms in the same order as the single-point loop. */
static void fractal_batch(const noise_tables *t, wisp_noise_basis b, int absval, size_t n,
                          const float *x, const float *y, const float *z, float octaves,
                          float lacunarity, float gain, float *out)
{
    const int no = (int)octaves;
    const float frac = octaves - (float)no;
#if NOISE_HAVE_AVX2
    if (b == WISP_NOISE_IMPROVED && t->simd == NOISE_SIMD_AVX512) {
        improved_fractal_batch_avx512(t, absval, n, x, y, z, no, frac, lacunarity, gain, out);
        return;
    }
    if (b == WISP_NOISE_IMPROVED && t->simd >= NOISE_SIMD_AVX2) {
        improved_fractal_batch_avx2(t, absval, n, x, y, z, no, frac, lacunarity, gain, out);
        return;
    }
#endif
    float lx[NOISE_CHUNK], ly[NOISE_CHUNK], lz[NOISE_CHUNK], lv[NOISE_CHUNK], sum[NOISE_CHUNK];
    for (size_t i0 = 0; i0 < n; i0 += NOISE_CHUNK) {
        size_t m = n - i0 < NOISE_CHUNK ? n - i0 : NOISE_CHUNK;
        float amp = 1.0f, freq = 1.0f;
        for (int l = 0; l < NOISE_CHUNK; l++)
            sum[l] = 0.0f;
        for (int o = 0; o <= no; o++) {
            if (o == no && !(frac > 0.0f))
                break;
            load_lanes(m, x + i0, freq, lx);
            load_lanes(m, y + i0, freq, ly);
            load_lanes(m, z + i0, freq, lz);
            chunk_basis(t, b, lx, ly, lz, lv);
            if (absval)
                for (int l = 0; l < NOISE_CHUNK; l++)
                    lv[l] = fabsf(lv[l]);
            if (o < no) {
                for (int l = 0; l < NOISE_CHUNK; l++)
                    sum[l] += amp * lv[l];
                amp *= gain;
                freq *= lacunarity;
            } else {
                for (int l = 0; l < NOISE_CHUNK; l++)
                    sum[l] += frac * amp * lv[l];
            }
        }
        for (size_t l = 0; l < m; l++) {
            float s = sum[l];
            if (!(fabsf(s) <= FLT_MAX))
                s = isnan(s) ? 0.0f : copysignf(FLT_MAX, s);
            out[i0 + l] = s;
        }
    }
}

void noise_fbm_batch(const noise_tables *t, wisp_noise_basis b, size_t n, const float *x,
                     const float *y, const float *z, float octaves, float lacunarity, float gain,
                     float *out)
{
    fractal_batch(t, b, 0, n, x, y, z, octaves, lacunarity, gain, out);
}

void noise_turbulence_batch(const noise_tables *t, wisp_noise_basis b, size_t n, const float *x,
                            const float *y, const float *z, float octaves, float lacunarity,
                            float gain, float *out)
{
    fractal_batch(t, b, 1, n, x, y, z, octaves, lacunarity, gain, out);
}
