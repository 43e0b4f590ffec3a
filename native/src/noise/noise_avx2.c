/* noise_avx2.c: layer 1, the AVX2 batch kernels (noise_kernels.h): improved
 * noise's intrinsics kernel (noise_avx2_inline.h) over arrays of points,
 * over a single point's octaves, over whole fractal sums and over a grid,
 * and the portable cores of Perlin 1985 and the lattice compiled for AVX2,
 * which GCC vectorises.  Every function carries target("avx2") (no FMA: the
 * bits stay the portable C's), so the file builds for any x86-64 and the
 * dispatch calls it only where the CPU has AVX2. */
#include "noise_kernels.h"

#if NOISE_HAVE_AVX2
#include "noise_avx2_inline.h"

/* The portable cores, vectorised by the compiler for this target. */
#define DEFINE_CHUNK_AVX2(NAME, CORE, COUNT)                                                \
    __attribute__((target("avx2"))) void NAME(CHUNK_ARGS) { NOISE_CHUNK_LOOP(CORE, COUNT); }
DEFINE_CHUNK_AVX2(noise_avx2_perlin1985_chunk, perlin1985_core, NOISE_CHUNK)
DEFINE_CHUNK_AVX2(noise_avx2_lattice_chunk, lattice_core, NOISE_CHUNK)
DEFINE_CHUNK_AVX2(noise_avx2_lattice_oct8, lattice_core, 8)

/* Lanes i0 .. i0 + 7 of the arrays (those past n read as 0). */
AVX2_INLINE void avx2_load_block(const float *x, const float *y, const float *z, size_t n,
                                 size_t i0, __m256 *px, __m256 *py, __m256 *pz)
{
    if (n - i0 >= 8) {
        *px = _mm256_loadu_ps(x + i0);
        *py = _mm256_loadu_ps(y + i0);
        *pz = _mm256_loadu_ps(z + i0);
        return;
    }
    float a[3][8] = {{0}};
    memcpy(a[0], x + i0, (n - i0) * sizeof(float));
    memcpy(a[1], y + i0, (n - i0) * sizeof(float));
    memcpy(a[2], z + i0, (n - i0) * sizeof(float));
    *px = _mm256_loadu_ps(a[0]);
    *py = _mm256_loadu_ps(a[1]);
    *pz = _mm256_loadu_ps(a[2]);
}

/* The lanes' hash4 entries into q (lanes already wrapped). */
#define AVX2_ROWS(t, px, py, pz, q)                                                         \
    do {                                                                                    \
        int32_t X_[8], zy_[8];                                                              \
        __m256i zyv_;                                                                       \
        _mm256_storeu_si256((__m256i *)(void *)X_, avx2_cell(px, py, pz, &zyv_));           \
        _mm256_storeu_si256((__m256i *)(void *)zy_, zyv_);                                  \
        noise_rows_lanes(t, X_, zy_, q);                                                    \
    } while (0)

/* avx2_improved_rows on the lanes and the hash4 entries of q. */
AVX2_INLINE __m256 avx2_improved_from(__m256 px, __m256 py, __m256 pz, uint16_t q[2][8])
{
    return avx2_improved_rows(px, py, pz, avx2_load_u16(q[0]), avx2_load_u16(q[1]));
}

/* noise_basis_batch for improved noise, 8 points a step, software
 * pipelined: the table reads of step k + 1 (scalar, noise_rows_lanes) are
 * issued next to the float part of step k (vector), so the two sides of
 * the core work at once. */
__attribute__((target("avx2"))) void noise_avx2_improved_batch(const noise_tables *t, size_t n,
                                                              const float *x, const float *y,
                                                              const float *z, float *out)
{
    if (n == 0)
        return;
    uint16_t q[2][2][8];
    __m256 cx, cy, cz;
    avx2_load_block(x, y, z, n, 0, &cx, &cy, &cz);
    if (avx2_needs_wrap(cx, cy, cz))
        AVX2_WRAP(cx, cy, cz);
    AVX2_ROWS(t, cx, cy, cz, q[0]);
    for (size_t i0 = 0, k = 0; i0 < n; i0 += 8, k ^= 1) {
        __m256 nx = cx, ny = cy, nz = cz;
        if (n - i0 > 8) {
            avx2_load_block(x, y, z, n, i0 + 8, &nx, &ny, &nz);
            if (avx2_needs_wrap(nx, ny, nz))
                AVX2_WRAP(nx, ny, nz);
            AVX2_ROWS(t, nx, ny, nz, q[k ^ 1]);
        }
        __m256 v = avx2_improved_from(cx, cy, cz, q[k]);
        if (n - i0 >= 8) {
            _mm256_storeu_ps(out + i0, v);
        } else {
            float s[8];
            _mm256_storeu_ps(s, v);
            memcpy(out + i0, s, (n - i0) * sizeof(float));
        }
        cx = nx, cy = ny, cz = nz;
    }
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
    return octave_lane_sum(lv, n, frac, gain, absval);
}

/* The octaves a pipelined fractal takes at most (the API allows 16 and a
 * fractional one); more go through the plain loop. */
#define AVX2_MAX_OCTAVES 32

/* fractal_batch for improved noise, one octave of 8 points a step, without
 * pipelining: for more than AVX2_MAX_OCTAVES octaves. */
AVX2_INLINE void avx2_fractal_plain(const noise_tables *t, int absval, size_t n, const float *x,
                                    const float *y, const float *z, int no, float frac,
                                    float lacunarity, float gain, float *out)
{
    const __m256 absmask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
    for (size_t i0 = 0; i0 < n; i0 += 8) {
        size_t m = n - i0 < 8 ? n - i0 : 8;
        __m256 x0, y0, z0;
        avx2_load_block(x, y, z, n, i0, &x0, &y0, &z0);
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
        for (size_t l = 0; l < m; l++)
            out[i0 + l] = finite_or_max(s[l]);
    }
}

/* Whether no octave of a block needs wrap_coord: every lane's |c| below
 * lim, 2^23 / (the largest frequency), so |c freq| < 2^24 even after
 * rounding (false for non-finite lanes). */
AVX2_INLINE int avx2_block_in_range(__m256 x, __m256 y, __m256 z, __m256i lim_bits)
{
    const __m256i abs = _mm256_set1_epi32(0x7fffffff);
    __m256i m = _mm256_max_epu32(_mm256_and_si256(_mm256_castps_si256(x), abs),
                                 _mm256_and_si256(_mm256_castps_si256(y), abs));
    m = _mm256_max_epu32(m, _mm256_and_si256(_mm256_castps_si256(z), abs));
    return _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(m, lim_bits))) == 0;
}

/* fractal_batch for improved noise: 8 points a step, the octaves of a
 * block on the same registers, the sums as the single-point loop takes
 * them: sum += amp v, and (frac amp) v for a fractional last octave.
 * Pipelined over the stream of (block, octave) steps as
 * noise_avx2_improved_batch is over points: the next step's table reads go
 * next to this step's float part. */
__attribute__((target("avx2"))) void noise_avx2_improved_fractal_batch(
    const noise_tables *t, int absval, size_t n, const float *x, const float *y, const float *z,
    int no, float frac, float lacunarity, float gain, float *out)
{
    const int count = no + (frac > 0.0f);
    if (count > AVX2_MAX_OCTAVES) {
        avx2_fractal_plain(t, absval, n, x, y, z, no, frac, lacunarity, gain, out);
        return;
    }
    if (n == 0)
        return;
    if (count == 0) {
        memset(out, 0, n * sizeof *out);
        return;
    }
    /* fractal_k's frequencies and weights, by the same products */
    float freq[AVX2_MAX_OCTAVES], wt[AVX2_MAX_OCTAVES], fmax = 1.0f;
    {
        float amp = 1.0f, f = 1.0f;
        for (int o = 0; o < count; o++) {
            freq[o] = f;
            wt[o] = o < no ? amp : frac * amp;
            fmax = f > fmax ? f : fmax;
            amp *= gain;
            f *= lacunarity;
        }
    }
    float lim = 8388608.0f / fmax; /* 0 (no fast path) when fmax is inf */
    int32_t lim_i;
    memcpy(&lim_i, &lim, sizeof lim_i);
    const __m256i lim_bits = _mm256_set1_epi32(lim_i);
    const __m256 absmask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));

    uint16_t q[2][2][8];
    size_t i0 = 0;
    int o = 0, k = 0;
    __m256 x0, y0, z0, cx, cy, cz, sum = _mm256_setzero_ps();
    avx2_load_block(x, y, z, n, 0, &x0, &y0, &z0);
    int fast = avx2_block_in_range(x0, y0, z0, lim_bits);
    {
        __m256 f = _mm256_set1_ps(freq[0]);
        cx = _mm256_mul_ps(x0, f), cy = _mm256_mul_ps(y0, f), cz = _mm256_mul_ps(z0, f);
        if (!fast && avx2_needs_wrap(cx, cy, cz))
            AVX2_WRAP(cx, cy, cz);
        AVX2_ROWS(t, cx, cy, cz, q[0]);
    }
    for (;;) {
        size_t ni0 = i0;
        int on = o + 1;
        if (on == count)
            ni0 = i0 + 8, on = 0;
        const int more = ni0 < n;
        __m256 nx0 = x0, ny0 = y0, nz0 = z0, nx = cx, ny = cy, nz = cz;
        int nfast = fast;
        if (more) {
            if (ni0 != i0) {
                avx2_load_block(x, y, z, n, ni0, &nx0, &ny0, &nz0);
                nfast = avx2_block_in_range(nx0, ny0, nz0, lim_bits);
            }
            __m256 f = _mm256_set1_ps(freq[on]);
            nx = _mm256_mul_ps(nx0, f), ny = _mm256_mul_ps(ny0, f), nz = _mm256_mul_ps(nz0, f);
            if (!nfast && avx2_needs_wrap(nx, ny, nz))
                AVX2_WRAP(nx, ny, nz);
            AVX2_ROWS(t, nx, ny, nz, q[k ^ 1]);
        }
        __m256 v = avx2_improved_from(cx, cy, cz, q[k]);
        if (absval)
            v = _mm256_and_ps(v, absmask);
        sum = _mm256_add_ps(sum, _mm256_mul_ps(_mm256_set1_ps(wt[o]), v));
        if (o == count - 1) {
            const __m256 finite = _mm256_cmp_ps(_mm256_and_ps(sum, absmask),
                                                _mm256_set1_ps(FLT_MAX), _CMP_LE_OQ);
            if (n - i0 >= 8 && _mm256_movemask_ps(finite) == 0xff) {
                _mm256_storeu_ps(out + i0, sum);
            } else {
                float s[8];
                _mm256_storeu_ps(s, sum);
                size_t m = n - i0 < 8 ? n - i0 : 8;
                for (size_t l = 0; l < m; l++)
                    out[i0 + l] = finite_or_max(s[l]);
            }
            sum = _mm256_setzero_ps();
        }
        if (!more)
            break;
        i0 = ni0, o = on, k ^= 1;
        x0 = nx0, y0 = ny0, z0 = nz0, fast = nfast;
        cx = nx, cy = ny, cz = nz;
    }
}

/* Scalar avx2_axis_of for one coordinate, broadcast: the same operations
 * (floorf is vroundps's floor), with the cell index (int)floor & 255. */
AVX2_INLINE avx2_axis avx2_axis_scalar(float c, int *cell)
{
    float fl = floorf(c), f = c - (fl + 0.0f);
    *cell = (int)fl & 255;
    avx2_axis r = {_mm256_set1_ps(fade_quintic(f)), _mm256_set1_ps(f * 2.0f),
                   _mm256_set1_ps((f - 1.0f) * 2.0f)};
    return r;
}

/* noise_fractal_grid for improved noise (noise_kernels.h).  Columns go in
 * tiles of AVX2_GRID_TILE: the x parts of every octave (cell, fade, doubled
 * offsets) are computed once per tile, the y and z parts once per row and
 * octave, so a step computes only the gradients and lerps; the table reads
 * are pipelined one step ahead as in noise_avx2_improved_fractal_batch. */
#define AVX2_GRID_TILE 64
__attribute__((target("avx2"))) void noise_avx2_improved_grid(
    const noise_tables *t, int mode, const float origin[3], const float step[3], size_t nx,
    size_t ny, size_t nz, int no, float frac, float lacunarity, float gain, float *out)
{
    const int count = mode == 0 ? 1 : no + (frac > 0.0f);
    if (count > AVX2_MAX_OCTAVES || count == 0)
        return; /* the caller does not send these here */
    float freq[AVX2_MAX_OCTAVES], wt[AVX2_MAX_OCTAVES];
    {
        float amp = 1.0f, f = 1.0f;
        for (int o = 0; o < count; o++) {
            freq[o] = f;
            wt[o] = o < no ? amp : frac * amp;
            amp *= gain;
            f *= lacunarity;
        }
    }
    const __m256 absmask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
    const __m256 lane = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
    /* the x parts of a tile, per octave and column */
    int32_t cX[AVX2_MAX_OCTAVES][AVX2_GRID_TILE];
    float cw[AVX2_MAX_OCTAVES][AVX2_GRID_TILE], ca[AVX2_MAX_OCTAVES][AVX2_GRID_TILE],
        cb[AVX2_MAX_OCTAVES][AVX2_GRID_TILE];
    for (size_t x0 = 0; x0 < nx; x0 += AVX2_GRID_TILE) {
        const size_t tw = nx - x0 < AVX2_GRID_TILE ? nx - x0 : AVX2_GRID_TILE;
        const int steps = (int)((tw + 7) / 8);
        for (int s = 0; s < steps; s++) {
            /* origin + (float)i step; lanes past the tile compute a point
             * whose values are not stored */
            __m256 fi = _mm256_add_ps(_mm256_set1_ps((float)(x0 + 8 * (size_t)s)), lane);
            __m256 xs = _mm256_add_ps(_mm256_set1_ps(origin[0]),
                                      _mm256_mul_ps(fi, _mm256_set1_ps(step[0])));
            for (int o = 0; o < count; o++) {
                __m256 px = mode == 0 ? xs : _mm256_mul_ps(xs, _mm256_set1_ps(freq[o]));
                __m256 f;
                __m256i X = _mm256_and_si256(avx2_floor_split(px, &f), _mm256_set1_epi32(255));
                avx2_axis a = avx2_axis_of(px);
                _mm256_storeu_si256((__m256i *)(void *)&cX[o][8 * s], X);
                _mm256_storeu_ps(&cw[o][8 * s], a.w);
                _mm256_storeu_ps(&ca[o][8 * s], a.a);
                _mm256_storeu_ps(&cb[o][8 * s], a.b);
            }
        }
        for (size_t k = 0; k < nz; k++) {
            const float zk = origin[2] + (float)k * step[2];
            for (size_t j = 0; j < ny; j++) {
                const float yj = origin[1] + (float)j * step[1];
                float *row = out + (k * ny + j) * nx + x0;
                avx2_axis ya[AVX2_MAX_OCTAVES], za[AVX2_MAX_OCTAVES];
                const uint16_t *h4[AVX2_MAX_OCTAVES];
                for (int o = 0; o < count; o++) {
                    const float f = mode == 0 ? 1.0f : freq[o];
                    int Y, Z;
                    ya[o] = avx2_axis_scalar(mode == 0 ? yj : yj * f, &Y);
                    za[o] = avx2_axis_scalar(mode == 0 ? zk : zk * f, &Z);
                    h4[o] = t->hash4 + ((size_t)Z << 9) + (size_t)Y;
                }
                float sum[AVX2_GRID_TILE];
                uint16_t q[2][2][8];
                /* the stream of steps, octave by octave, one ahead */
                int o = 0, s = 0, kq = 0;
#define AVX2_GRID_ROWS(O, S, Q)                                                             \
    for (int l = 0; l < 8; l++) {                                                           \
        const uint8_t *p_ = t->perm + cX[O][8 * (S) + l];                                   \
        (Q)[0][l] = h4[O][p_[0]];                                                           \
        (Q)[1][l] = h4[O][p_[1]];                                                           \
    }
                AVX2_GRID_ROWS(0, 0, q[0]);
                for (;;) {
                    int on = o, sn = s + 1;
                    if (sn == steps)
                        on = o + 1, sn = 0;
                    const int more = on < count;
                    if (more)
                        AVX2_GRID_ROWS(on, sn, q[kq ^ 1]);
                    avx2_axis xa = {_mm256_loadu_ps(&cw[o][8 * s]), _mm256_loadu_ps(&ca[o][8 * s]),
                                    _mm256_loadu_ps(&cb[o][8 * s])};
                    __m256 v = avx2_improved_parts(xa, ya[o], za[o], avx2_load_u16(q[kq][0]),
                                                   avx2_load_u16(q[kq][1]));
                    if (mode == 0) {
                        _mm256_storeu_ps(&sum[8 * s], v);
                    } else {
                        if (mode == 2)
                            v = _mm256_and_ps(v, absmask);
                        __m256 acc = o == 0 ? _mm256_setzero_ps() : _mm256_loadu_ps(&sum[8 * s]);
                        acc = _mm256_add_ps(acc, _mm256_mul_ps(_mm256_set1_ps(wt[o]), v));
                        _mm256_storeu_ps(&sum[8 * s], acc);
                    }
                    if (!more)
                        break;
                    o = on, s = sn, kq ^= 1;
                }
#undef AVX2_GRID_ROWS
                if (mode == 0) {
                    memcpy(row, sum, tw * sizeof *row);
                } else {
                    for (size_t i = 0; i < tw; i++)
                        row[i] = finite_or_max(sum[i]);
                }
            }
        }
    }
}
#endif
