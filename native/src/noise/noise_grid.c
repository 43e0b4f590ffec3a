/* noise_grid.c: layer 1, the grid form of the unrotated fractal sums
 * (noise.h, noise_fractal_grid): a box of points at a step, origin +
 * (float)i step on each axis, values x fastest.  Improved noise on the AVX2
 * level has a kernel of its own (noise_avx2.c) that computes each axis's
 * lattice parts once per column or row instead of once per point; every
 * other case runs the batch forms row by row.  Either way a value is the
 * batch form's at the same point, bit for bit. */
#include "noise_kernels.h"

/* Points per batch call of the row-by-row path (stack arrays). */
#define GRID_CHUNK 256

/* The grid coordinate origin + (float)i step, the definition both paths
 * and the batch comparison in the tests use. */
static inline float grid_coord(float origin, float step, size_t i)
{
    return origin + (float)i * step;
}

#if NOISE_HAVE_AVX2
/* Whether the AVX2 grid kernel applies: every coordinate of the box, times
 * the largest octave frequency, is within 2^23 (so below 2^24 after
 * rounding: no wrap_coord), and finite.  The coordinates are monotonic in
 * i, so the two ends of each axis bound them. */
static int grid_in_range(const float origin[3], const float step[3], const size_t n[3], int count,
                         float lacunarity)
{
    float fmax = 1.0f, f = 1.0f;
    for (int o = 0; o < count; o++) {
        fmax = f > fmax ? f : fmax;
        f *= lacunarity;
    }
    const float lim = 8388608.0f / fmax;
    for (int a = 0; a < 3; a++) {
        float c0 = fabsf(grid_coord(origin[a], step[a], 0));
        float c1 = fabsf(grid_coord(origin[a], step[a], n[a] - 1));
        if (!(c0 < lim) || !(c1 < lim))
            return 0;
    }
    return 1;
}
#endif

void noise_fractal_grid(const noise_tables *t, wisp_noise_basis b, wisp_noise_fractal f,
                        const float origin[3], const float step[3], size_t nx, size_t ny,
                        size_t nz, float octaves, float lacunarity, float gain, float *out)
{
    if (nx == 0 || ny == 0 || nz == 0)
        return;
#if NOISE_HAVE_AVX2
    const int no = (int)octaves;
    const float frac = octaves - (float)no;
    const int mode = f == WISP_FRACTAL_FBM ? 1 : f == WISP_FRACTAL_TURBULENCE ? 2 : 0;
    const int count = mode == 0 ? 1 : no + (frac > 0.0f);
    const size_t n[3] = {nx, ny, nz};
    if (b == WISP_NOISE_IMPROVED && t->simd == NOISE_SIMD_AVX2 && t->hash4 && count >= 1 && count <= 32 &&
        grid_in_range(origin, step, n, count, mode == 0 ? 1.0f : lacunarity)) {
        noise_avx2_improved_grid(t, mode, origin, step, nx, ny, nz, no, frac, lacunarity, gain,
                                 out);
        return;
    }
#endif
    float xs[GRID_CHUNK], ys[GRID_CHUNK], zs[GRID_CHUNK];
    for (size_t k = 0; k < nz; k++) {
        const float z = grid_coord(origin[2], step[2], k);
        for (size_t j = 0; j < ny; j++) {
            const float y = grid_coord(origin[1], step[1], j);
            float *row = out + (k * ny + j) * nx;
            for (size_t i0 = 0; i0 < nx; i0 += GRID_CHUNK) {
                const size_t m = nx - i0 < GRID_CHUNK ? nx - i0 : GRID_CHUNK;
                for (size_t i = 0; i < m; i++) {
                    xs[i] = grid_coord(origin[0], step[0], i0 + i);
                    ys[i] = y;
                    zs[i] = z;
                }
                if (f == WISP_FRACTAL_FBM)
                    noise_fbm_batch(t, b, m, xs, ys, zs, octaves, lacunarity, gain, row + i0);
                else if (f == WISP_FRACTAL_TURBULENCE)
                    noise_turbulence_batch(t, b, m, xs, ys, zs, octaves, lacunarity, gain,
                                           row + i0);
                else
                    noise_basis_batch(t, b, m, xs, ys, zs, row + i0);
            }
        }
    }
}
