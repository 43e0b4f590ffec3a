/* noise_avx2_inline.h: layer 1, private: improved noise on 8 AVX2 lanes as
 * static inline intrinsics, for noise_avx2.c and for the 8-lane parts of
 * noise_avx512.c.  Include only on x86 with GCC or clang (NOISE_HAVE_AVX2).
 *
 * The kernel is improved_core_g on 8 lanes, written out so that every lane performs the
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
#ifndef WISP_NOISE_AVX2_INLINE_H
#define WISP_NOISE_AVX2_INLINE_H

#include <immintrin.h>

#include "noise_kernels.h"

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

/* wrap_coord on the lanes of three vectors, through noise_wrap_lanes (the
 * rare slow path).  The vectors go through unaligned stores and loads here:
 * a pointer to a vector local would ask the caller's frame for the vector's
 * alignment, which AddressSanitizer's instrumented frames do not give a
 * 512-bit vector (the aligned load in a pointer-taking version faulted under
 * ASan). */
#define AVX2_WRAP(x, y, z)                                                                  \
    do {                                                                                    \
        float wl_[24];                                                                      \
        _mm256_storeu_ps(wl_, x);                                                           \
        _mm256_storeu_ps(wl_ + 8, y);                                                       \
        _mm256_storeu_ps(wl_ + 16, z);                                                      \
        noise_wrap_lanes(wl_, 24);                                                                \
        x = _mm256_loadu_ps(wl_);                                                           \
        y = _mm256_loadu_ps(wl_ + 8);                                                       \
        z = _mm256_loadu_ps(wl_ + 16);                                                      \
    } while (0)


#endif
