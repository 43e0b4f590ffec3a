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
    desc->form = WISP_GARDNER_PERIODIC;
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

/* Gardner's texture as Peachey's cloud-plane shader builds it (Texturing and
 * Modeling, ch. 2): a sum of per-term products of offset cosines,
 *   T(s,t) = sum_i a_i (o + cos(2 pi u_i s + px_i)) (o + cos(2 pi v_i t + py_i))
 * with o = 1/2 and a_i = 0.5^i: each factor's amplitude is 0.707 of the one
 * before, as in Peachey's shader.  The frequencies grow by irregular ratios,
 * different on each axis: u_0 = frequency, v_0 = (21/23) frequency,
 * u_(i+1) = u_i (1.9 + 0.1 i), v_(i+1) = v_i (2.2 - 0.08 i), so no two terms
 * share a period.  Each axis's phase follows the other coordinate at the
 * previous term's frequency, as Peachey's xphase and yphase do:
 *   px_(i+1) = sx_(i+1) + 0.45 pi cos(2 pi v_i t)
 *   py_(i+1) = sy_(i+1) + 0.55 pi cos(2 pi u_i s)
 * sx_i, sy_i being the seed's phases.  The first term, which carries half the
 * field's variance, would still repeat at its period 1/u_0 along s (its phase
 * depends on t only): it follows a term below it, u_(-1) = u_0 / 1.8,
 * v_(-1) = v_0 / 2.3, on both coordinates,
 *   px_0 = sx_0 + 0.45 pi cos(2 pi v_(-1) t) + 0.5 pi cos(2 pi u_(-1) s)
 *   py_0 = sy_0 + 0.55 pi cos(2 pi u_(-1) s) + 0.5 pi cos(2 pi v_(-1) t)
 * which bends its lattice of puffs out of line.  T / A (A = sum a_i) lies in
 * [-3/4, 9/4]; (T / A + 3/4) / 3 maps it to [0, 1]. */
static float gardner_field_peachey(const wisp_gardner_desc *d, float s, float t, int terms)
{
    const float w = 2.0f * TEX_PI;
    float sum = 0.0f, amp = 1.0f, total = 0.0f;
    float u = d->frequency, v = d->frequency * (21.0f / 23.0f);
    const float cs = cosf(w * (u / 1.8f) * s), ct = cosf(w * (v / 2.3f) * t);
    float phx = seed_phase(d->seed, 0, 0) + 0.45f * TEX_PI * ct + 0.5f * TEX_PI * cs;
    float phy = seed_phase(d->seed, 1, 0) + 0.55f * TEX_PI * cs + 0.5f * TEX_PI * ct;
    for (int i = 0; i < terms; i++) {
        float fx = 0.5f + cosf(w * u * s + phx);
        float fy = 0.5f + cosf(w * v * t + phy);
        sum += amp * fx * fy;
        total += amp;
        phx = seed_phase(d->seed, 0, i + 1) + 0.45f * TEX_PI * cosf(w * v * t);
        phy = seed_phase(d->seed, 1, i + 1) + 0.55f * TEX_PI * cosf(w * u * s);
        u *= 1.9f + 0.1f * (float)i;
        v *= 2.2f - 0.08f * (float)i;
        amp *= 0.5f;
    }
    return (sum / total + 0.75f) * (1.0f / 3.0f);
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

/* The Peachey field's quantiles Q(k/20), k = 0..20, for 1 to 7 terms and for
 * 8 or more (rows 8 to 16 agree to 0.002), each the mean over seeds 0, 1, 5,
 * 7, 12345 and 4000000000 of 250,000 points spread over 97 periods of the
 * first term (the seeds agree to 0.007 for one term, 0.003 for more). */
static const float peachey_quantile[8][21] = {
    {0.000f, 0.0432f, 0.0825f, 0.1181f, 0.1498f, 0.1777f, 0.2021f, 0.2230f, 0.2396f, 0.2509f, 0.2638f,
     0.2808f, 0.3012f, 0.3246f, 0.3710f, 0.4383f, 0.5188f, 0.6135f, 0.7251f, 0.8526f, 1.000f}, /* 1 term */
    {0.000f, 0.1056f, 0.1403f, 0.1674f, 0.1889f, 0.2076f, 0.2245f, 0.2403f, 0.2554f, 0.2714f, 0.2894f,
     0.3106f, 0.3363f, 0.3656f, 0.3983f, 0.4348f, 0.4766f, 0.5298f, 0.6010f, 0.6853f, 1.000f}, /* 2 terms */
    {0.000f, 0.1294f, 0.1619f, 0.1858f, 0.2049f, 0.2217f, 0.2371f, 0.2518f, 0.2668f, 0.2827f, 0.3000f,
     0.3191f, 0.3403f, 0.3641f, 0.3911f, 0.4226f, 0.4592f, 0.5054f, 0.5644f, 0.6375f, 1.000f}, /* 3 terms */
    {0.000f, 0.1411f, 0.1719f, 0.1944f, 0.2126f, 0.2284f, 0.2430f, 0.2573f, 0.2716f, 0.2867f, 0.3030f,
     0.3208f, 0.3405f, 0.3627f, 0.3880f, 0.4172f, 0.4515f, 0.4946f, 0.5493f, 0.6181f, 1.000f}, /* 4 terms */
    {0.000f, 0.1468f, 0.1768f, 0.1985f, 0.2163f, 0.2316f, 0.2459f, 0.2597f, 0.2737f, 0.2883f, 0.3041f,
     0.3214f, 0.3404f, 0.3619f, 0.3864f, 0.4146f, 0.4478f, 0.4895f, 0.5425f, 0.6093f, 1.000f}, /* 5 terms */
    {0.000f, 0.1497f, 0.1792f, 0.2006f, 0.2181f, 0.2332f, 0.2472f, 0.2609f, 0.2747f, 0.2891f, 0.3046f,
     0.3216f, 0.3403f, 0.3614f, 0.3856f, 0.4133f, 0.4460f, 0.4870f, 0.5392f, 0.6048f, 1.000f}, /* 6 terms */
    {0.000f, 0.1511f, 0.1804f, 0.2017f, 0.2189f, 0.2340f, 0.2479f, 0.2614f, 0.2752f, 0.2894f, 0.3048f,
     0.3217f, 0.3403f, 0.3612f, 0.3852f, 0.4127f, 0.4451f, 0.4858f, 0.5375f, 0.6028f, 1.000f}, /* 7 terms */
    {0.000f, 0.1519f, 0.1810f, 0.2022f, 0.2194f, 0.2344f, 0.2483f, 0.2617f, 0.2754f, 0.2896f, 0.3049f,
     0.3217f, 0.3402f, 0.3611f, 0.3850f, 0.4124f, 0.4447f, 0.4852f, 0.5367f, 0.6017f, 1.000f}, /* 8 terms */
};

static float gardner_threshold(const float quantile[21], float coverage, float w)
{
    float u = (1.0f - coverage) * 20.0f;
    int k = (int)u;
    if (k >= 20)
        return 1.0f + w;
    float q0 = k == 0 ? -w : quantile[k];
    float q1 = k + 1 == 20 ? 1.0f + w : quantile[k + 1];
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
    const int peachey = desc->form == WISP_GARDNER_PEACHEY;
    float field = peachey ? gardner_field_peachey(desc, s, t, terms) : gardner_field(desc, s, t, terms);
    /* Soft edge half-width: from 0.2 (sharpness 0) down to 0.01 (sharpness 1). */
    float w = 0.2f - 0.19f * sharp;
    float thr = gardner_threshold(peachey ? peachey_quantile[terms < 8 ? terms - 1 : 7] : gardner_quantile, cov, w);
    float c = smoothstepf(thr - w, thr + w, field);
    for (int k = 0; k < 3; k++)
        rgb_out[k] = desc->sky[k] + c * (desc->cloud[k] - desc->sky[k]);
}
