/* noise_rotated.c: the rotated fractal sums (noise.h): fBm and turbulence
 * whose octaves are turned by a fixed rotation and shifted, the sums the
 * density models use and wisp_noise_* evaluates as
 * WISP_FRACTAL_FBM_ROTATED and WISP_FRACTAL_TURBULENCE_ROTATED. */
#include <math.h>
#include <string.h>

#include "noise.h"

/* Points per chunk of the batch forms (stack arrays). */
#define NOISE_ROTATED_CHUNK 64

/* R = rotation about (1, 2, 3)/sqrt(14) by 0.9 rad (Rodrigues' formula,
 * evaluated once and written out so every build uses the same floats), and
 * an offset that moves lattice points of successive octaves apart. */
static const float octave_rot[3][3] = {
    {0.64863783f, -0.57400305f, 0.49978942f},
    {0.68211449f, 0.72972141f, -0.04718577f},
    {-0.33762227f, 0.37152008f, 0.86486070f},
};
static const vec3 octave_offset = {0.371f, 0.613f, 0.829f};

static inline vec3 next_octave(vec3 p, float lacunarity)
{
    vec3 q = v3_scale(p, lacunarity);
    return v3(octave_rot[0][0] * q.x + octave_rot[0][1] * q.y + octave_rot[0][2] * q.z + octave_offset.x,
              octave_rot[1][0] * q.x + octave_rot[1][1] * q.y + octave_rot[1][2] * q.z + octave_offset.y,
              octave_rot[2][0] * q.x + octave_rot[2][1] * q.y + octave_rot[2][2] * q.z + octave_offset.z);
}

static inline float fractal(const noise_tables *t, wisp_noise_basis b, int absval, vec3 p,
                            float octaves, float lacunarity, float gain)
{
    int n = (int)octaves;
    float frac = octaves - (float)n;
    float sum = 0.0f, amp = 1.0f;
    p = next_octave(p, 1.0f);
    for (int i = 0; i < n; i++) {
        float v = noise_basis_eval(t, b, p);
        sum += amp * (absval ? fabsf(v) : v);
        amp *= gain;
        p = next_octave(p, lacunarity);
    }
    if (frac > 0.0f) {
        float v = noise_basis_eval(t, b, p);
        sum += frac * amp * (absval ? fabsf(v) : v);
    }
    return sum;
}

float noise_fbm_rotated(const noise_tables *t, wisp_noise_basis b, vec3 p, float octaves,
                        float lacunarity, float gain)
{
    return fractal(t, b, 0, p, octaves, lacunarity, gain);
}

float noise_turbulence_rotated(const noise_tables *t, wisp_noise_basis b, vec3 p,
                               float octaves, float lacunarity, float gain)
{
    return fractal(t, b, 1, p, octaves, lacunarity, gain);
}

/* One octave step, next_octave, on m lanes: the same operations in the
 * same order as the vec3 form. */
static inline void next_octave_lanes(size_t m, float *x, float *y, float *z, float lacunarity)
{
    for (size_t i = 0; i < m; i++) {
        float qx = x[i] * lacunarity, qy = y[i] * lacunarity, qz = z[i] * lacunarity;
        x[i] = octave_rot[0][0] * qx + octave_rot[0][1] * qy + octave_rot[0][2] * qz + octave_offset.x;
        y[i] = octave_rot[1][0] * qx + octave_rot[1][1] * qy + octave_rot[1][2] * qz + octave_offset.y;
        z[i] = octave_rot[2][0] * qx + octave_rot[2][1] * qy + octave_rot[2][2] * qz + octave_offset.z;
    }
}

/* fractal() over chunks: every lane takes the terms of its own point in the
 * order of the single-point loop (amp does not depend on the point). */
static void fractal_batch(const noise_tables *t, wisp_noise_basis b, int absval, size_t n,
                          const float *x, const float *y, const float *z, float octaves,
                          float lacunarity, float gain, float *out)
{
    const int no = (int)octaves;
    const float frac = octaves - (float)no;
    float px[NOISE_ROTATED_CHUNK], py[NOISE_ROTATED_CHUNK], pz[NOISE_ROTATED_CHUNK], v[NOISE_ROTATED_CHUNK],
        sum[NOISE_ROTATED_CHUNK];
    for (size_t i0 = 0; i0 < n; i0 += NOISE_ROTATED_CHUNK) {
        const size_t m = n - i0 < NOISE_ROTATED_CHUNK ? n - i0 : NOISE_ROTATED_CHUNK;
        memcpy(px, x + i0, m * sizeof *px);
        memcpy(py, y + i0, m * sizeof *py);
        memcpy(pz, z + i0, m * sizeof *pz);
        for (size_t l = 0; l < m; l++)
            sum[l] = 0.0f;
        float amp = 1.0f;
        next_octave_lanes(m, px, py, pz, 1.0f);
        for (int o = 0; o < no; o++) {
            noise_basis_batch(t, b, m, px, py, pz, v);
            if (absval)
                for (size_t l = 0; l < m; l++)
                    sum[l] += amp * fabsf(v[l]);
            else
                for (size_t l = 0; l < m; l++)
                    sum[l] += amp * v[l];
            amp *= gain;
            next_octave_lanes(m, px, py, pz, lacunarity);
        }
        if (frac > 0.0f) {
            noise_basis_batch(t, b, m, px, py, pz, v);
            for (size_t l = 0; l < m; l++)
                sum[l] += frac * amp * (absval ? fabsf(v[l]) : v[l]);
        }
        memcpy(out + i0, sum, m * sizeof *sum);
    }
}

void noise_fbm_rotated_batch(const noise_tables *t, wisp_noise_basis b, size_t n,
                             const float *x, const float *y, const float *z, float octaves,
                             float lacunarity, float gain, float *out)
{
    fractal_batch(t, b, 0, n, x, y, z, octaves, lacunarity, gain, out);
}

void noise_turbulence_rotated_batch(const noise_tables *t, wisp_noise_basis b, size_t n,
                                    const float *x, const float *y, const float *z,
                                    float octaves, float lacunarity, float gain, float *out)
{
    fractal_batch(t, b, 1, n, x, y, z, octaves, lacunarity, gain, out);
}
