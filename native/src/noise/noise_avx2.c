/* noise_avx2.c: layer 1, the AVX2 batch kernels (noise_kernels.h): improved
 * noise's intrinsics kernel (noise_avx2_inline.h) over chunks, over a single
 * point's octaves and over whole fractal sums, and the portable cores of
 * Perlin 1985 and the lattice compiled for AVX2, which GCC vectorises.
 * Every function carries target("avx2") (no FMA: the bits stay the portable
 * C's), so the file builds for any x86-64 and the dispatch calls it only
 * where the CPU has AVX2. */
#include "noise_kernels.h"

#if NOISE_HAVE_AVX2
#include "noise_avx2_inline.h"

/* The portable cores, vectorised by the compiler for this target. */
#define DEFINE_CHUNK_AVX2(NAME, CORE, COUNT)                                                \
    __attribute__((target("avx2"))) void NAME(CHUNK_ARGS) { NOISE_CHUNK_LOOP(CORE, COUNT); }
DEFINE_CHUNK_AVX2(noise_avx2_perlin1985_chunk, perlin1985_core, NOISE_CHUNK)
DEFINE_CHUNK_AVX2(noise_avx2_lattice_chunk, lattice_core, NOISE_CHUNK)
DEFINE_CHUNK_AVX2(noise_avx2_lattice_oct8, lattice_core, 8)

/* The chunk kernel on already wrapped lanes (chunk_basis). */
__attribute__((target("avx2"))) void noise_avx2_improved_chunk(CHUNK_ARGS)
{
    for (int i = 0; i < NOISE_CHUNK; i += 8)
        _mm256_storeu_ps(out + i, avx2_improved(t, _mm256_loadu_ps(x + i), _mm256_loadu_ps(y + i),
                                                _mm256_loadu_ps(z + i)));
}

/* fractal_k for improved noise at one point, its (at most 8) octaves as the
 * lanes: lane i is the point times lacunarity^i (the repeated product). */
__attribute__((target("avx2"))) float noise_avx2_improved_fractal1(const noise_tables *t,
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
__attribute__((target("avx2"))) void noise_avx2_improved_fractal_batch(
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
