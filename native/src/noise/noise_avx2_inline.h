/* noise_avx2_inline.h: layer 1, private: improved noise on 8 AVX2 lanes as
 * static inline intrinsics, for noise_avx2.c and for the 8-lane parts of
 * noise_avx512.c.  Include only on x86 with GCC or clang (NOISE_HAVE_AVX2).
 *
 * The kernel is improved_core_g on 8 lanes, written out so that every lane
 * performs the scalar kernel's float operations in the same order (hence
 * the same bits): floor_split, fade_quintic, g_x x + g_y y + g_z z with the
 * table's rows, the seven lerps, clamp_unit.  What differs is only how
 * integers are fetched:
 * - perm[X] and perm[X + 1] come in one read (perm_tail pads the last),
 *   and the last two levels from noise_tables.hash4, whose entries hold
 *   four corners' gradient rows each, so a point's 14 table reads cost 3:
 *   as gathers (avx2_improved) or as scalar loads (noise_rows_lanes);
 * - the gradients come from in-register byte shuffles (vpshufb over the 16
 *   rows), not from memory. */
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

/* floor_split on wrapped lanes: (float)i is floor(x) + 0 (the + 0 turns
 * floor(-0) = -0 into the +0 that (float)(int)-0.0f gives), so the fraction
 * is the same x - (float)i, and i = (int)floor(x). */
AVX2_INLINE __m256i avx2_floor_split(__m256 x, __m256 *frac)
{
    __m256 fl = _mm256_round_ps(x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    *frac = _mm256_sub_ps(x, _mm256_add_ps(fl, _mm256_setzero_ps()));
    return _mm256_cvttps_epi32(fl);
}

/* grad02_table[h] . (x, y, z), given 2x, 2y, 2z, for the row h in bits
 * 24-27 of idx with bit 7 of bytes 0-2 set.  vpshufb looks up the top byte
 * of each component as a float g / 2: 0x3f (0.5), 0xbf (-0.5) or 0 (0;
 * bytes 0-2 come out 0).  (g / 2) (2 c) is exactly g c, signed zeros
 * included (doubling c in [-1, 1] is exact, and so is halving it back), so
 * the sum is the scalar kernel's g_x x + g_y y + g_z z bit for bit. */
#define GHP 0x3f
#define GHM ((char)0xbf)
AVX2_INLINE __m256 avx2_grad(__m256i idx, __m256 x2, __m256 y2, __m256 z2)
{
    /* the columns of grad02_table, rows 0-15, in each 128-bit half */
    const __m256i tx = _mm256_setr_epi8(GHP, GHM, GHP, GHM, GHP, GHM, GHP, GHM, 0, 0, 0, 0, GHP, 0, GHM, 0,
                                        GHP, GHM, GHP, GHM, GHP, GHM, GHP, GHM, 0, 0, 0, 0, GHP, 0, GHM, 0);
    const __m256i ty = _mm256_setr_epi8(GHP, GHP, GHM, GHM, 0, 0, 0, 0, GHP, GHM, GHP, GHM, GHP, GHM, GHP, GHM,
                                        GHP, GHP, GHM, GHM, 0, 0, 0, 0, GHP, GHM, GHP, GHM, GHP, GHM, GHP, GHM);
    const __m256i tz = _mm256_setr_epi8(0, 0, 0, 0, GHP, GHP, GHM, GHM, GHP, GHP, GHM, GHM, 0, GHP, 0, GHM,
                                        0, 0, 0, 0, GHP, GHP, GHM, GHM, GHP, GHP, GHM, GHM, 0, GHP, 0, GHM);
    __m256 gx = _mm256_castsi256_ps(_mm256_shuffle_epi8(tx, idx));
    __m256 gy = _mm256_castsi256_ps(_mm256_shuffle_epi8(ty, idx));
    __m256 gz = _mm256_castsi256_ps(_mm256_shuffle_epi8(tz, idx));
    return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(gx, x2), _mm256_mul_ps(gy, y2)),
                         _mm256_mul_ps(gz, z2));
}

/* avx2_grad's index for the gradient row in nibble k (0-3) of the
 * zero-extended 16-bit q: the row to bits 24-27, bit 7 set in bytes 0-2
 * (for k = 3 nothing lies above the row, so no mask is needed). */
AVX2_INLINE __m256i avx2_row(__m256i q, int k)
{
    const __m256i c = _mm256_set1_epi32(0x00808080);
    if (k == 3)
        return _mm256_or_si256(_mm256_slli_epi32(q, 12), c);
    return _mm256_or_si256(
        _mm256_and_si256(_mm256_slli_epi32(q, 24 - 4 * k), _mm256_set1_epi32(0x0f000000)), c);
}

/* The pair word at byte index i: perm[i] in bits 0-7, perm[i + 1] in 8-15. */
AVX2_INLINE __m256i avx2_pair(const noise_tables *t, __m256i i)
{
    return _mm256_i32gather_epi32((const int *)(const void *)t->perm, i, 1);
}

/* The lattice cell of wrapped lanes: X & 255, and hash4's row offset
 * (Z & 255) * 512 + (Y & 255), which A or B completes. */
AVX2_INLINE __m256i avx2_cell(__m256 x, __m256 y, __m256 z, __m256i *zy)
{
    const __m256i m255 = _mm256_set1_epi32(255);
    __m256 f;
    __m256i X = _mm256_and_si256(avx2_floor_split(x, &f), m255);
    __m256i Y = _mm256_and_si256(avx2_floor_split(y, &f), m255);
    __m256i Z = _mm256_and_si256(avx2_floor_split(z, &f), m255);
    *zy = _mm256_add_epi32(_mm256_slli_epi32(Z, 9), Y);
    return X;
}

/* The per-axis parts of improved_core's float part: the fade weight of
 * the fraction f and the doubled corner offsets 2 f and 2 (f - 1) (for
 * avx2_grad). */
typedef struct avx2_axis {
    __m256 w, a, b;
} avx2_axis;

AVX2_INLINE avx2_axis avx2_axis_of(__m256 c)
{
    const __m256 two = _mm256_set1_ps(2.0f);
    __m256 f;
    (void)avx2_floor_split(c, &f);
    avx2_axis r = {avx2_fade(f), _mm256_mul_ps(f, two),
                   _mm256_mul_ps(_mm256_sub_ps(f, _mm256_set1_ps(1.0f)), two)};
    return r;
}

/* improved_core's gradient dot products, seven lerps and clamp_unit, in
 * the scalar kernel's order, from the axis parts and the corners' gradient
 * rows as hash4 entries zero-extended to 32 bits (qa for A: AA, AA + 1,
 * AB, AB + 1; qb for B). */
AVX2_INLINE __m256 avx2_improved_parts(avx2_axis X, avx2_axis Y, avx2_axis Z, __m256i qa,
                                       __m256i qb)
{
    __m256 n0 = avx2_lerp(
        Y.w, avx2_lerp(X.w, avx2_grad(avx2_row(qa, 0), X.a, Y.a, Z.a), avx2_grad(avx2_row(qb, 0), X.b, Y.a, Z.a)),
        avx2_lerp(X.w, avx2_grad(avx2_row(qa, 2), X.a, Y.b, Z.a), avx2_grad(avx2_row(qb, 2), X.b, Y.b, Z.a)));
    __m256 n1 = avx2_lerp(
        Y.w, avx2_lerp(X.w, avx2_grad(avx2_row(qa, 1), X.a, Y.a, Z.b), avx2_grad(avx2_row(qb, 1), X.b, Y.a, Z.b)),
        avx2_lerp(X.w, avx2_grad(avx2_row(qa, 3), X.a, Y.b, Z.b), avx2_grad(avx2_row(qb, 3), X.b, Y.b, Z.b)));
    __m256 n = avx2_lerp(Z.w, n0, n1);
    /* clamp_unit, for the finite values the kernel produces */
    return _mm256_min_ps(_mm256_max_ps(n, _mm256_set1_ps(-1.0f)), _mm256_set1_ps(1.0f));
}

/* improved_core's float part on 8 wrapped lanes, given the hash4 entries
 * (see avx2_improved_parts). */
AVX2_INLINE __m256 avx2_improved_rows(__m256 x, __m256 y, __m256 z, __m256i qa, __m256i qb)
{
    return avx2_improved_parts(avx2_axis_of(x), avx2_axis_of(y), avx2_axis_of(z), qa, qb);
}

/* improved_core on 8 wrapped lanes, the table reads as gathers: the pair
 * perm[X], perm[X + 1], then the two hash4 entries. */
AVX2_INLINE __m256 avx2_improved(const noise_tables *t, __m256 x, __m256 y, __m256 z)
{
    const __m256i m255 = _mm256_set1_epi32(255);
    __m256i zy;
    __m256i pX = avx2_pair(t, avx2_cell(x, y, z, &zy));
    __m256i ia = _mm256_add_epi32(zy, _mm256_and_si256(pX, m255));
    __m256i ib = _mm256_add_epi32(zy, _mm256_and_si256(_mm256_srli_epi32(pX, 8), m255));
    /* each gather reads two entries: keep the first (avx2_row wants the
     * 16 bits zero-extended) */
    const int *rows = (const int *)(const void *)t->hash4;
    const __m256i lo16 = _mm256_set1_epi32(0xffff);
    return avx2_improved_rows(x, y, z, _mm256_and_si256(_mm256_i32gather_epi32(rows, ia, 2), lo16),
                              _mm256_and_si256(_mm256_i32gather_epi32(rows, ib, 2), lo16));
}

/* The same table reads in scalar code, for the batch loops: lane l's cell
 * (X[l], zy[l] from avx2_cell) to its two hash4 entries q[0][l] (A) and
 * q[1][l] (B).  Scalar loads run on the integer side of the core while the
 * vector units compute another step's float part, and cost fewer cycles
 * than gathers. */
NOISE_INLINE void noise_rows_lanes(const noise_tables *t, const int32_t *X, const int32_t *zy,
                                   uint16_t q[2][8])
{
    for (int l = 0; l < 8; l++) {
        const uint8_t *p = t->perm + X[l];
        const uint16_t *h = t->hash4 + zy[l];
        q[0][l] = h[p[0]];
        q[1][l] = h[p[1]];
    }
}

/* q as 8 zero-extended 32-bit lanes. */
AVX2_INLINE __m256i avx2_load_u16(const uint16_t *q)
{
    return _mm256_cvtepu16_epi32(_mm_loadu_si128((const __m128i *)(const void *)q));
}

/* Lanes not all inside (-2^24, 2^24) (or not finite) need wrap_coord. */
AVX2_INLINE int avx2_needs_wrap(__m256 x, __m256 y, __m256 z)
{
    /* |c| < 2^24 as integers on the bits without the sign (NaN and inf
     * lie above), on the largest of the three */
    const __m256i abs = _mm256_set1_epi32(0x7fffffff);
    __m256i m = _mm256_max_epu32(_mm256_and_si256(_mm256_castps_si256(x), abs),
                                 _mm256_and_si256(_mm256_castps_si256(y), abs));
    m = _mm256_max_epu32(m, _mm256_and_si256(_mm256_castps_si256(z), abs));
    __m256i big = _mm256_cmpgt_epi32(m, _mm256_set1_epi32(0x4b7fffff));
    return _mm256_movemask_ps(_mm256_castsi256_ps(big)) != 0;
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
