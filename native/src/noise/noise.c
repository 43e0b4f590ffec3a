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
 * This file builds the tables, picks the batch kernels' instruction set and
 * holds the single-point forms; the kernels they share with the batch forms
 * (noise_batch.c) and with the instruction-set files (noise_avx2.c,
 * noise_avx512.c) are in noise_kernels.h.
 *
 * Determinism: every value depends only on the seed and the point.  The
 * single-point and batch forms call the same static inline kernels so they
 * perform the same float operations in the same order; improved noise's
 * intrinsics kernels (AVX2, AVX-512) spell out those same operations in that
 * order, changing only how table entries are fetched. */
#include "noise_kernels.h"
#include "noise_hash4.h"

#include <stdlib.h>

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

void noise_tables_init(noise_tables *t, uint32_t seed, int improved)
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
    t->hash4 = improved ? noise_hash4_acquire(seed, t->perm) : NULL;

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

void noise_tables_release(noise_tables *t)
{
    noise_hash4_release(t->hash4);
    t->hash4 = NULL;
}

/* ---- helpers ----------------------------------------------------------- */

void noise_wrap_lanes(float *a, int n)
{
    for (int i = 0; i < n; i++)
        a[i] = wrap_coord(a[i]);
}

/* For tests: the gradient of row hash & 15. */
void noise_grad02_row(int hash, float g[3]) { grad02_vec(hash, g); }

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

/* A single point's octaves are independent points: with AVX2 and a
 * vectorised basis, up to 8 of them go through the batch kernel as the 8
 * lanes of one vector.  Returns 0 when it does not apply. */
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
    noise_avx2_lattice_oct8(t, lx, ly, lz, v);
    return 1;
#else
    (void)t, (void)b, (void)count, (void)x, (void)y, (void)z, (void)lacunarity, (void)v;
    return 0;
#endif
}

/* sum_{i < n} gain^i g(lac^i p) + frac * gain^n g(lac^n p), n = floor(octaves),
 * g = noise or |noise|.  Frequency and amplitude are updated by repeated
 * multiplication (not powf) so every caller gets the same bits. */
static inline float fractal_k(const noise_tables *t, wisp_noise_basis b, int absval, float x,
                              float y, float z, float octaves, float lacunarity, float gain)
{
    int n = (int)octaves;
    float frac = octaves - (float)n;
#if NOISE_HAVE_AVX2
    if (b == WISP_NOISE_IMPROVED && t->simd == NOISE_SIMD_AVX512 && n + (frac > 0.0f) <= 8)
        return noise_avx512_improved_fractal1_vl(t, absval, x, y, z, n, frac, lacunarity, gain);
    if (b == WISP_NOISE_IMPROVED && t->simd == NOISE_SIMD_AVX512 && n + (frac > 0.0f) <= 16)
        return noise_avx512_improved_fractal1(t, absval, x, y, z, n, frac, lacunarity, gain);
    if (b == WISP_NOISE_IMPROVED && t->simd >= NOISE_SIMD_AVX2 && t->hash4 && n + (frac > 0.0f) <= 8)
        return noise_avx2_improved_fractal1(t, absval, x, y, z, n, frac, lacunarity, gain);
#endif
    float lv[8];
    if (octave_lanes(t, b, n + (frac > 0.0f), x, y, z, lacunarity, lv))
        return octave_lane_sum(lv, n, frac, gain, absval); /* the sum below, term for term */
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
            return noise_avx512_improved_fractal1_vl(t, f == WISP_FRACTAL_TURBULENCE, p.x, p.y, p.z, n,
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
