/* noise_batch.c: layer 1, the batch forms of noise.h and their dispatch:
 * noise_basis_batch, noise_fbm_batch and noise_turbulence_batch over arrays
 * of points, chunk by chunk, on the kernels noise_tables.simd selects (the
 * portable C below, noise_avx2.c, noise_avx512.c).  Every level gives the
 * single-point forms' bits (noise_kernels.h says why). */
#include "noise_kernels.h"

/* The portable chunk kernels: improved noise computes its gradient rows
 * from the hash bits (improved_core_lanes), so the loop has no table
 * lookups GCC cannot vectorise. */
static void improved_chunk_base(CHUNK_ARGS) { NOISE_CHUNK_LOOP(improved_core_lanes, NOISE_CHUNK); }
static void perlin1985_chunk_base(CHUNK_ARGS) { NOISE_CHUNK_LOOP(perlin1985_core, NOISE_CHUNK); }
static void lattice_chunk_base(CHUNK_ARGS) { NOISE_CHUNK_LOOP(lattice_core, NOISE_CHUNK); }

#if NOISE_HAVE_AVX2
#define CALL_CHUNK(NAME)                                                                    \
    (t->simd >= NOISE_SIMD_AVX2 ? noise_avx2_##NAME##_chunk(t, x, y, z, out)                \
                                : NAME##_chunk_base(t, x, y, z, out))
#else
#define CALL_CHUNK(NAME) NAME##_chunk_base(t, x, y, z, out)
#endif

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
            noise_avx512_improved_chunk(t, x, y, z, out);
            return;
        }
#endif
        /* (at the AVX2 level with hash4, noise_basis_batch does not come here) */
        improved_chunk_base(t, x, y, z, out);
        return;
    case WISP_NOISE_PERLIN1985: CALL_CHUNK(perlin1985); return;
    case WISP_NOISE_LATTICE: CALL_CHUNK(lattice); return;
    case WISP_NOISE_WORLEY_F1:
        for (int i = 0; i < NOISE_CHUNK; i++)
            out[i] = noise_worley_f1(t, v3(x[i], y[i], z[i]));
        return;
    case WISP_NOISE_WORLEY_F2F1:
        for (int i = 0; i < NOISE_CHUNK; i++)
            out[i] = noise_worley_f2f1(t, v3(x[i], y[i], z[i]));
        return;
    }
    for (int i = 0; i < NOISE_CHUNK; i++)
        out[i] = 0.0f;
}

void noise_basis_batch(const noise_tables *t, wisp_noise_basis b, size_t n, const float *x,
                       const float *y, const float *z, float *out)
{
#if NOISE_HAVE_AVX2
    if (b == WISP_NOISE_IMPROVED && t->simd == NOISE_SIMD_AVX2 && t->hash4) {
        noise_avx2_improved_batch(t, n, x, y, z, out);
        return;
    }
#endif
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
        noise_avx512_improved_fractal_batch(t, absval, n, x, y, z, no, frac, lacunarity, gain, out);
        return;
    }
    if (b == WISP_NOISE_IMPROVED && t->simd == NOISE_SIMD_AVX2 && t->hash4) {
        noise_avx2_improved_fractal_batch(t, absval, n, x, y, z, no, frac, lacunarity, gain, out);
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
