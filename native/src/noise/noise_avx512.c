/* noise_avx512.c: layer 1, improved noise's batch kernels for AVX-512 F, BW
 * and VBMI (noise_kernels.h): over chunks, over a single point's octaves
 * (16 lanes, and 8 lanes with AVX-512VL) and over whole fractal sums.  Every
 * function carries its target attribute, so the file builds for any x86-64;
 * noise_tables_init selects these kernels only where the CPU has all four
 * extensions.
 *
 * The kernel performs improved_core_g's float operations again, on 16
 * lanes, with no gathers: the 256 bytes of perm sit in four registers and
 * vpermi2b looks up 64 bytes at a time (two 128-byte halves, picked by bit
 * 7 of the index).  Each 32-bit lane
 * carries four byte indices, so a point's 14 reads cost 4 lookups:
 * [X, X+1], then [A, A+1, B, B+1], then [AA, AA+1, AB, AB+1] and
 * [BA, BA+1, BB, BB+1], with the additions done bytewise.  Bytewise sums
 * wrap modulo 256, which changes nothing: perm[i + 256] = perm[i].  The
 * gradient columns are 16-entry vpermps tables indexed by the hash's low
 * 4 bits, the rows of grad02_table. */
#include "noise_kernels.h"

#if NOISE_HAVE_AVX2
#include "noise_avx2_inline.h"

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

/* wrap_coord on each lane (see AVX2_WRAP for why it is a macro) */
#define AVX512_WRAP(x, y, z)                                                                \
    do {                                                                                    \
        float wl_[48];                                                                      \
        _mm512_storeu_ps(wl_, x);                                                           \
        _mm512_storeu_ps(wl_ + 16, y);                                                      \
        _mm512_storeu_ps(wl_ + 32, z);                                                      \
        noise_wrap_lanes(wl_, 48);                                                                \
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
__attribute__((target(AVX512VL_TARGET))) float noise_avx512_improved_fractal1_vl(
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
    return octave_lane_sum(lv, n, frac, gain, absval);
}

_Static_assert(NOISE_CHUNK == 16, "the AVX-512 chunk kernel is one 16-lane vector");

__attribute__((target(AVX512_TARGET))) void noise_avx512_improved_chunk(CHUNK_ARGS)
{
    perm512 p = avx512_perm(t);
    _mm512_storeu_ps(out, avx512_improved(&p, _mm512_loadu_ps(x), _mm512_loadu_ps(y),
                                          _mm512_loadu_ps(z)));
}

__attribute__((target(AVX512_TARGET))) float noise_avx512_improved_fractal1(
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
    return octave_lane_sum(lv, n, frac, gain, absval);
}

__attribute__((target(AVX512_TARGET))) void noise_avx512_improved_fractal_batch(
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
