/* texture2d.c: layer 2, the thesis's 2D procedural textures (section 2.2):
 * the checker of figure 2.1 and Gardner's sine-sum clouds of figure 2.2. */
#include "texture2d.h"

#include <math.h>
#include <stdint.h>

#define TEX_PI 3.14159265358979323846f

static void copy3(float o[3], const float c[3])
{
    o[0] = c[0];
    o[1] = c[1];
    o[2] = c[2];
}

/* Figure 2.1, the thesis's TileTexture: colour 1 where floor(n s) + floor(n t)
 * is even.  floor (not the thesis's (int) cast, which truncates towards 0)
 * keeps the pattern regular across s = 0 and t = 0.  The parity is taken in
 * double so that large n s cannot overflow an int. */
void texture2d_checker(float s, float t, float n, const float c1[3], const float c2[3],
                          float rgb_out[3])
{
    if (!rgb_out)
        return;
    if (!c1 || !c2) {
        rgb_out[0] = rgb_out[1] = rgb_out[2] = 0.0f;
        return;
    }
    double sum = floor((double)n * (double)s) + floor((double)n * (double)t);
    if (!isfinite(sum)) {
        copy3(rgb_out, c1);
        return;
    }
    double half = sum * 0.5;
    copy3(rgb_out, floor(half) == half ? c1 : c2);
}

void texture2d_gardner_default(wisp_gardner_desc *desc)
{
    if (!desc)
        return;
    desc->seed = 0;
    desc->terms = 7;
    desc->frequency = 2.0f;
    desc->coverage = 0.5f;
    desc->sharpness = 0.4f;
    desc->sky[0] = 0.32f;
    desc->sky[1] = 0.52f;
    desc->sky[2] = 0.86f;
    desc->cloud[0] = desc->cloud[1] = desc->cloud[2] = 1.0f;
}

/* A 32-bit avalanche mix, for the seed's phase offsets. */
static uint32_t tex_mix32(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

/* A phase in [0, 2 pi) for term i of axis a, from the seed.  Seed 0 gives
 * phases of 0. */
static float seed_phase(uint32_t seed, int axis, int i)
{
    if (seed == 0)
        return 0.0f;
    uint32_t h = tex_mix32(tex_mix32(seed) ^ (uint32_t)(axis * 64 + i + 1) * 0x9e3779b9U);
    return (float)(h >> 8) * (2.0f * TEX_PI / 16777216.0f);
}

static float smoothstepf(float e0, float e1, float x)
{
    if (x <= e0)
        return 0.0f;
    if (x >= e1)
        return 1.0f;
    float u = (x - e0) / (e1 - e0);
    return u * u * (3.0f - 2.0f * u);
}

static float clamp01(float x) { return x < 0.0f ? 0.0f : x > 1.0f ? 1.0f : x; }

/* Gardner's (1985) cloud texture as Peachey presents it (Texturing and
 * Modeling, ch. 2, spectral synthesis): a product of two sums of sines,
 *   X(s,t) = sum_i a_i sin(2 pi f_i s + px_i + (pi/2) sin(pi f_i t))
 *   Y(s,t) = sum_i a_i sin(2 pi f_i t + py_i + (pi/2) sin(pi f_i s))
 * with a_i = 2^-i and f_i = frequency 2^i: each axis's phase shift depends on
 * the other coordinate (Gardner's PX_i, PY_i), which breaks the grid of a
 * plain product of sines into irregular puffs.  px_i, py_i are the seed's
 * phases.  The field T = (1 + X/A)(1 + Y/A)/4, A = sum a_i, lies in [0, 1];
 * a smoothstep of width set by sharpness, centred on a threshold set by
 * coverage, gives the cloud fraction that blends sky into cloud. */
static float gardner_field(const wisp_gardner_desc *d, float s, float t, int terms)
{
    float x = 0.0f, y = 0.0f, amp = 1.0f, total = 0.0f, f = d->frequency;
    for (int i = 0; i < terms; i++) {
        float phx = seed_phase(d->seed, 0, i) + 0.5f * TEX_PI * sinf(TEX_PI * f * t);
        float phy = seed_phase(d->seed, 1, i) + 0.5f * TEX_PI * sinf(TEX_PI * f * s);
        x += amp * sinf(2.0f * TEX_PI * f * s + phx);
        y += amp * sinf(2.0f * TEX_PI * f * t + phy);
        total += amp;
        amp *= 0.5f;
        f *= 2.0f;
    }
    return (1.0f + x / total) * (1.0f + y / total) * 0.25f;
}

/* The field's quantiles Q(k/20), k = 0..20, measured over 160,000 points for
 * 3 to 16 terms and several seeds (they agree to about 0.02; one term is more
 * spread out).  Clouds cover the sky where the field exceeds Q(1 - coverage),
 * so the covered fraction is close to coverage.  The ends are moved out by
 * the edge half-width w so that coverage 0 gives no cloud and 1 all cloud. */
static const float gardner_quantile[21] = {
    0.000f, 0.050f, 0.072f, 0.090f, 0.108f, 0.124f, 0.142f, 0.161f, 0.180f, 0.199f, 0.218f,
    0.238f, 0.261f, 0.285f, 0.313f, 0.345f, 0.383f, 0.428f, 0.481f, 0.555f, 1.000f,
};

static float gardner_threshold(float coverage, float w)
{
    float u = (1.0f - coverage) * 20.0f;
    int k = (int)u;
    if (k >= 20)
        return 1.0f + w;
    float q0 = k == 0 ? -w : gardner_quantile[k];
    float q1 = k + 1 == 20 ? 1.0f + w : gardner_quantile[k + 1];
    return q0 + (u - (float)k) * (q1 - q0);
}

void texture2d_gardner(const wisp_gardner_desc *desc, float s, float t, float rgb_out[3])
{
    if (!rgb_out)
        return;
    wisp_gardner_desc def;
    if (!desc) {
        texture2d_gardner_default(&def);
        desc = &def;
    }
    int terms = desc->terms < 1 ? 1 : desc->terms > 16 ? 16 : desc->terms;
    float cov = isfinite(desc->coverage) ? clamp01(desc->coverage) : 0.5f;
    float sharp = isfinite(desc->sharpness) ? clamp01(desc->sharpness) : 0.4f;
    if (!isfinite(s))
        s = 0.0f;
    if (!isfinite(t))
        t = 0.0f;
    float field = gardner_field(desc, s, t, terms);
    /* Soft edge half-width: from 0.2 (sharpness 0) down to 0.01 (sharpness 1). */
    float w = 0.2f - 0.19f * sharp;
    float thr = gardner_threshold(cov, w);
    float c = smoothstepf(thr - w, thr + w, field);
    for (int k = 0; k < 3; k++)
        rgb_out[k] = desc->sky[k] + c * (desc->cloud[k] - desc->sky[k]);
}
