/* density_cloud_layer.c: model "cloud_layer", a sky of clouds over
 * kilometres between a base and a top altitude, after Schneider
 * ("The Real-time Volumetric Cloudscapes of Horizon Zero Dawn", SIGGRAPH
 * 2015; "Nubis", 2017) and Häggström ("Real-time rendering of volumetric
 * clouds", 2018): a 2D weather map says where there are clouds, a type map
 * which height profile they have, and 3D Perlin-Worley noise eroded by
 * Worley fBm gives them their billows.
 *
 * With the map point m = (p - wind t) in the bounds' xy, wrapped (the maps
 * tile, so clouds that drift out on one side come back on the other):
 *   w   = weather(m)                 bilinear over the map's texels
 *   cov = clamp((w - w0) / ramp, 0, 1)
 *                                    w0: procedural map, its (1 - coverage)
 *                                    quantile, so a fraction `coverage` of
 *                                    the texels is covered; a PNG map,
 *                                    1 - coverage (white always covered);
 *                                    ramp: the map's standard deviation
 *                                    (procedural), 0.15 (PNG)
 *   h   = (p_z - base) / (top - base)    0 below base or above top
 *   h'  = h (1.25 - P/2) / (0.75 (0.35 + 0.65 cov))
 *                                    thin coverage: lower clouds (domes);
 *                                    the noise P (below) lifts the tops
 *   T   = clamp(cloud_type + 3 type_variation (type(m) - 1/2), 0, 3)
 *   G   = smoothstep(a, b, h') (1 - smoothstep(c, d, h'))
 *                                    (a, b, c, d) the profile of T, blended
 *                                    between stratus, stratocumulus,
 *                                    cumulus and cumulonimbus (table below)
 *   q   = (p - wind t) / noise_scale + (0, 0, evolve t)
 *   P   = 1/2 + fBm_perlin(q) / (2 A)        in [0, 1]
 *   Wi  = 1 - min(1, fBm_worleyF1(q) / A)    inverted Worley, in [0, 1]
 *   pw  = (P + 1 - Wi) / (2 - Wi)            Perlin-Worley: Schneider's
 *                                            remap(P, Wi - 1, 1, 0, 1)
 *   S   = G pw                               the base cloud
 *   E   = 1 - min(1, fBm_worleyF1(q noise_scale / detail_scale) / A)
 *   E'  = lerp(1 - E, E, min(1, 4 h'))       wisps below, billows above
 *   d   = density sqrt(cov) max(0, (S - erosion E') / (1 - erosion E'))
 *                                            the detail erodes the shape,
 *                                            Schneider's remap(S, erosion
 *                                            E', 1, 0, 1); the coverage
 *                                            thins the edges' density (and
 *                                            lowers them, h' above) but
 *                                            leaves the shape there, so a
 *                                            covered column holds cloud
 * The maps are textures made at commit (the procedural one from tileable
 * fBm: four copies of the noise blended by bilinear weights over the map,
 * normalised by the weights' root sum of squares so the contrast holds).
 * max_density answers 0 for any box whose weather texels (every texel a
 * lookup in the box can blend, plus one for rounding) all stay at or below
 * w0, or that lies outside the heights the profiles reach, so empty-space skipping sees the gaps between clouds,
 * and a point with cov = 0 returns before any 3D noise. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "density.h"
#include "context.h"
#include "density_util.h"

enum {
    LP_DENSITY,
    LP_SEED,
    LP_COVERAGE,
    LP_BASE,
    LP_TOP,
    LP_WEATHER_SCALE,
    LP_CLOUD_TYPE,
    LP_TYPE_VARIATION,
    LP_NOISE_SCALE,
    LP_DETAIL_SCALE,
    LP_EROSION,
    LP_WIND_X,
    LP_WIND_Y,
    LP_EVOLVE,
    LP_MAP_RESOLUTION,
    LP_COUNT
};

static const density_param_row layer_params[LP_COUNT] = {
    [LP_DENSITY] = {"density", WISP_PARAM_FLOAT, 0.05, 0.0, 1e6, "1/m",
                    "density inside a cloud's core (0.05/m: an optical depth of 50 per km)"},
    [LP_SEED] = {"seed", WISP_PARAM_INT, 0.0, 0.0, 4294967295.0, "",
                 "seed of the weather map, the type map and the noise"},
    [LP_COVERAGE] = {"coverage", WISP_PARAM_FLOAT, 0.5, 0.0, 1.0, "",
                     "fraction of the area covered by cloud"},
    [LP_BASE] = {"base", WISP_PARAM_FLOAT, 1500.0, -1e5, 1e5, "m",
                 "altitude of the cloud base (z)"},
    [LP_TOP] = {"top", WISP_PARAM_FLOAT, 4000.0, -1e5, 1e5, "m",
                "altitude of the layer's top (z); the highest clouds reach it"},
    [LP_WEATHER_SCALE] = {"weather_scale", WISP_PARAM_FLOAT, 3000.0, 1.0, 1e7, "m",
                          "size of the weather map's features: how far apart cloud clusters are"},
    [LP_CLOUD_TYPE] = {"cloud_type", WISP_PARAM_FLOAT, 2.0, 0.0, 3.0, "",
                       "height profile: 0 stratus, 1 stratocumulus, 2 cumulus, 3 cumulonimbus "
                       "(fractions blend)"},
    [LP_TYPE_VARIATION] = {"type_variation", WISP_PARAM_FLOAT, 0.0, 0.0, 1.0, "",
                           "how much the type map varies the type across the region"},
    [LP_NOISE_SCALE] = {"noise_scale", WISP_PARAM_FLOAT, 1500.0, 1.0, 1e7, "m",
                        "period of the Perlin-Worley base noise (cloud size)"},
    [LP_DETAIL_SCALE] = {"detail_scale", WISP_PARAM_FLOAT, 300.0, 0.1, 1e7, "m",
                         "period of the Worley detail noise that erodes the edges"},
    [LP_EROSION] = {"erosion", WISP_PARAM_FLOAT, 0.4, 0.0, 0.95, "",
                    "how much the detail noise erodes the clouds' edges"},
    [LP_WIND_X] = {"wind_x", WISP_PARAM_FLOAT, 10.0, -1e3, 1e3, "m/s",
                   "x velocity at which the clouds drift"},
    [LP_WIND_Y] = {"wind_y", WISP_PARAM_FLOAT, 0.0, -1e3, 1e3, "m/s", "y velocity of the drift"},
    [LP_EVOLVE] = {"evolve", WISP_PARAM_FLOAT, 0.002, -1e3, 1e3, "1/s",
                   "rate at which the clouds change shape, in noise periods per second"},
    [LP_MAP_RESOLUTION] = {"map_resolution", WISP_PARAM_INT, 256.0, 16.0, 2048.0, "",
                           "texels across the procedural weather and type maps"},
};

/* Height profiles (a, b, c, d) as fractions of the layer's height: the
 * density rises from a to b and falls from c to d.  After Schneider's
 * height gradients for stratus, stratocumulus and cumulus (2015), and a
 * full-height cumulonimbus. */
static const float profiles[4][4] = {
    {0.0f, 0.02f, 0.08f, 0.14f},
    {0.0f, 0.04f, 0.2f, 0.32f},
    {0.0f, 0.04f, 0.45f, 0.7f},
    {0.0f, 0.03f, 0.85f, 1.0f},
};

#define LAYER_OCTAVES 3.0f
/* Texels across the procedural maps at most, whatever map_resolution asks
 * (a build may lower it: the fuzz build uses 32, so that a commit costs no
 * second of noise; the maps then differ). */
#ifndef LAYER_MAP_CAP
#define LAYER_MAP_CAP 2048
#endif

typedef struct layer_state {
    noise_tables noise;
    float *weather; /* nx * ny, x fastest, row 0 at min y */
    float *type;    /* same dims; NULL when type_variation = 0 */
    const float *weather_ro;
    int nx, ny;
    float map_max; /* the weather map's largest texel */
    float w0, ramp;
    float amplitude;
    float max_top; /* the highest h any profile reaches (with h' <= h / 0.35) */
} layer_state;

/* x's fraction in [0, 1]; 0 when x is not finite (a map coordinate past
 * float's range, as a drift over a region narrower than 1e-37 m gives: any
 * texel is then as good as another, and a NaN must not reach an int cast). */
static float frac01(float x)
{
    float f = x - floorf(x);
    return isfinite(f) ? f : 0.0f;
}

/* Bilinear over texel centres, wrapping. */
static float map_lookup(const float *map, int nx, int ny, float u, float v)
{
    float s = u * (float)nx - 0.5f, r = v * (float)ny - 0.5f;
    float fs = floorf(s), fr = floorf(r);
    float a = s - fs, b = r - fr;
    int i0 = ((int)fs % nx + nx) % nx, j0 = ((int)fr % ny + ny) % ny;
    int i1 = (i0 + 1) % nx, j1 = (j0 + 1) % ny;
    float v00 = map[(size_t)j0 * nx + i0], v10 = map[(size_t)j0 * nx + i1];
    float v01 = map[(size_t)j1 * nx + i0], v11 = map[(size_t)j1 * nx + i1];
    return (v00 * (1 - a) + v10 * a) * (1 - b) + (v01 * (1 - a) + v11 * a) * b;
}

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return x < y ? -1 : x > y;
}

/* Tileable 2D fBm over the unit square at `cells` noise cells across,
 * zero-mean Perlin plus half the centred inverted Worley (Perlin-Worley),
 * into map (n x n), blended from four shifted copies. */
static void make_tileable(const noise_tables *t, float cells_x, float cells_y, float z, int nx,
                          int ny, float *map, int threads)
{
    const float A = density_octave_amplitude(4.0f, 0.5f);
    /* every texel on its own: the same map for any thread count */
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            float u = ((float)i + 0.5f) / (float)nx, v = ((float)j + 0.5f) / (float)ny;
            float wsum = 0, w2 = 0;
            for (int c = 0; c < 4; c++) {
                float du = (c & 1) ? 1.0f : 0.0f, dv = (c & 2) ? 1.0f : 0.0f;
                float wt = ((c & 1) ? u : 1 - u) * ((c & 2) ? v : 1 - v);
                vec3 q = v3((u - du) * cells_x, (v - dv) * cells_y, z);
                float p = noise_fbm_rotated(t, WISP_NOISE_IMPROVED, q, 4.0f, 2.0f, 0.5f) / A;
                float wf = noise_fbm_rotated(t, WISP_NOISE_WORLEY_F1, v3_scale(q, 1.3f), 4.0f, 2.0f, 0.5f) / A;
                float n = p + 0.5f * (0.5f - fminf(1.0f, wf));
                wsum += wt * n;
                w2 += wt * wt;
            }
            map[(size_t)j * nx + i] = wsum / sqrtf(w2);
        }
}

static wisp_status layer_commit(wisp_volume *v, char *err, size_t errlen)
{
    const float base = density_param(v, LP_BASE), top = density_param(v, LP_TOP);
    if (!(base < top)) {
        snprintf(err, errlen, "top %g m is not above base %g m; the layer needs base < top",
                 (double)top, (double)base);
        return WISP_STATUS_INVALID_ARGUMENT;
    }
    const density_grid_data *map = density_grid_data_of(v);
    if (map->values && map->dims[2] != 1) {
        snprintf(err, errlen, "the weather map is %zu x %zu x %zu; a weather map is 2D (nz = 1)",
                 map->dims[0], map->dims[1], map->dims[2]);
        return WISP_STATUS_INVALID_ARGUMENT;
    }
    layer_state *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory for the cloud layer's noise tables");
        return WISP_STATUS_OUT_OF_MEMORY;
    }
    uint32_t seed = (uint32_t)v->params[LP_SEED];
    noise_tables_init(&s->noise, seed, 1);
    s->amplitude = density_octave_amplitude(LAYER_OCTAVES, 0.5f);
    const vec3 size = v3_sub(v->bounds.max, v->bounds.min);
    const float cov = density_param(v, LP_COVERAGE);
    int res = (int)v->params[LP_MAP_RESOLUTION];
    if (res > LAYER_MAP_CAP)
        res = LAYER_MAP_CAP;
    const int from_png = map->values && map->dims[0] > 0 && map->dims[1] > 0;
    if (from_png) {
        s->nx = (int)map->dims[0];
        s->ny = (int)map->dims[1];
    } else {
        /* square texels: res across the longer side */
        float longest = fmaxf(size.x, size.y);
        s->nx = (int)fmaxf(4.0f, ceilf((float)res * size.x / longest));
        s->ny = (int)fmaxf(4.0f, ceilf((float)res * size.y / longest));
    }
    size_t nt = (size_t)s->nx * (size_t)s->ny;
    const float tv = density_param(v, LP_TYPE_VARIATION);
    if (!from_png)
        s->weather = malloc(nt * sizeof(float));
    if (tv > 0.0f)
        s->type = malloc(nt * sizeof(float));
    float *sorted = from_png ? NULL : malloc(nt * sizeof(float));
    if ((!from_png && (!s->weather || !sorted)) || (tv > 0.0f && !s->type)) {
        free(sorted);
        free(s->weather);
        free(s->type);
        snprintf(err, errlen, "out of memory for the cloud layer's %d x %d maps", s->nx, s->ny);
        noise_tables_release(&s->noise);
        free(s);
        return WISP_STATUS_OUT_OF_MEMORY;
    }
    const float ws = density_param(v, LP_WEATHER_SCALE);
    const int threads = wisp_thread_count(v->ctx);
    if (from_png) {
        s->weather_ro = map->values;
        s->w0 = 1.0f - cov;
        s->ramp = 0.15f;
    } else {
        make_tileable(&s->noise, fmaxf(1.0f, roundf(size.x / ws)), fmaxf(1.0f, roundf(size.y / ws)),
                      0.37f, s->nx, s->ny, s->weather, threads);
        memcpy(sorted, s->weather, nt * sizeof(float));
        qsort(sorted, nt, sizeof(float), cmp_float);
        double mean = 0, var = 0;
        for (size_t i = 0; i < nt; i++)
            mean += sorted[i];
        mean /= (double)nt;
        for (size_t i = 0; i < nt; i++)
            var += ((double)sorted[i] - mean) * ((double)sorted[i] - mean);
        float sd = (float)sqrt(var / (double)nt);
        /* covered: w > w0 for a fraction cov of the texels */
        if (cov <= 0.0f)
            s->w0 = sorted[nt - 1] + 1.0f;
        else if (cov >= 1.0f)
            s->w0 = sorted[0] - 1.0f;
        else {
            size_t k = (size_t)floor((1.0 - (double)cov) * (double)nt);
            if (k >= nt)
                k = nt - 1;
            s->w0 = sorted[k];
        }
        s->ramp = fmaxf(1e-6f, sd);
        s->weather_ro = s->weather;
        free(sorted);
    }
    if (s->type) {
        make_tileable(&s->noise, fmaxf(1.0f, roundf(0.5f * size.x / ws)),
                      fmaxf(1.0f, roundf(0.5f * size.y / ws)), 5.71f, s->nx, s->ny, s->type, threads);
        for (size_t i = 0; i < nt; i++) /* about [0, 1] */
            s->type[i] = 0.5f + 0.5f * s->type[i];
    }
    s->map_max = -INFINITY;
    for (size_t i = 0; i < nt; i++)
        s->map_max = s->weather_ro[i] > s->map_max ? s->weather_ro[i] : s->map_max;
    /* The highest h: h <= h' < d, d of the tallest profile in reach (every
     * type when the type map varies it). */
    int ti = tv > 0.0f ? 3 : (int)ceilf(density_param(v, LP_CLOUD_TYPE));
    s->max_top = profiles[ti < 0 ? 0 : ti > 3 ? 3 : ti][3];
    v->state = s;
    return WISP_STATUS_OK;
}

static void layer_release(wisp_volume *v)
{
    layer_state *s = v->state;
    if (s) {
        noise_tables_release(&s->noise);
        free(s->weather);
        free(s->type);
    }
    free(s);
    v->state = NULL;
}

static float layer_density(const wisp_volume *v, vec3 p, float t)
{
    const layer_state *s = v->state;
    const aabb b = v->bounds;
    if (p.x < b.min.x || p.y < b.min.y || p.z < b.min.z || p.x > b.max.x || p.y > b.max.y ||
        p.z > b.max.z)
        return 0.0f;
    const float base = density_param(v, LP_BASE), top = density_param(v, LP_TOP);
    const float h = (p.z - base) / (top - base);
    if (!(h > 0.0f && h < s->max_top))
        return 0.0f;
    const float wx = density_param(v, LP_WIND_X) * t, wy = density_param(v, LP_WIND_Y) * t;
    const float mx = p.x - wx, my = p.y - wy;
    const float u = frac01((mx - b.min.x) / (b.max.x - b.min.x));
    const float vv = frac01((my - b.min.y) / (b.max.y - b.min.y));
    const float w = map_lookup(s->weather_ro, s->nx, s->ny, u, vv);
    const float cov = fminf(1.0f, (w - s->w0) / s->ramp);
    if (!(cov > 0.0f))
        return 0.0f;
    const float ns = density_param(v, LP_NOISE_SCALE);
    const vec3 q = v3(mx / ns, my / ns, p.z / ns + density_param(v, LP_EVOLVE) * t);
    const float A = s->amplitude;
    const float P = 0.5f + 0.5f * noise_fbm_rotated(&s->noise, WISP_NOISE_IMPROVED, q, LAYER_OCTAVES, 2.0f, 0.5f) / A;
    /* h' >= h (P <= 1, cov <= 1): the profile's top d bounds h */
    const float hp = h * (1.25f - 0.5f * P) / (0.35f + 0.65f * cov) * (1.0f / 0.75f);
    float T = density_param(v, LP_CLOUD_TYPE);
    if (s->type)
        T += 3.0f * density_param(v, LP_TYPE_VARIATION) * (map_lookup(s->type, s->nx, s->ny, u, vv) - 0.5f);
    T = fminf(3.0f, fmaxf(0.0f, T));
    int t0 = (int)T;
    if (t0 > 2)
        t0 = 2;
    const float f = T - (float)t0;
    float pr[4];
    for (int k = 0; k < 4; k++)
        pr[k] = profiles[t0][k] * (1.0f - f) + profiles[t0 + 1][k] * f;
    const float G = density_smoothstep(pr[0], pr[1], hp) * (1.0f - density_smoothstep(pr[2], pr[3], hp));
    if (!(G > 0.0f))
        return 0.0f;
    const float Wi = 1.0f - fminf(1.0f, noise_fbm_rotated(&s->noise, WISP_NOISE_WORLEY_F1, q, LAYER_OCTAVES, 2.0f, 0.5f) / A);
    const float S = G * (P + 1.0f - Wi) / (2.0f - Wi);
    const float er = density_param(v, LP_EROSION);
    float shape = S;
    if (er > 0.0f) {
        const vec3 qd = v3_scale(q, ns / density_param(v, LP_DETAIL_SCALE));
        const float E = 1.0f - fminf(1.0f, noise_fbm_rotated(&s->noise, WISP_NOISE_WORLEY_F1, qd, LAYER_OCTAVES, 2.0f, 0.5f) / A);
        const float mix = fminf(1.0f, 4.0f * hp);
        const float lo = er * ((1.0f - E) * (1.0f - mix) + E * mix);
        shape = fmaxf(0.0f, (S - lo) / (1.0f - lo));
    }
    const float dval = sqrtf(cov) * shape;
    return density_sanitize(density_param(v, LP_DENSITY) * dval);
}

/* 0 for a box outside the bounds, outside the heights the profiles reach,
 * or over weather texels that all stay at or below w0; else density. */
static float layer_max(const wisp_volume *v, aabb box, float t)
{
    const layer_state *s = v->state;
    const aabb b = v->bounds;
    if (box.max.x < b.min.x || box.min.x > b.max.x || box.max.y < b.min.y || box.min.y > b.max.y ||
        box.max.z < b.min.z || box.min.z > b.max.z)
        return 0.0f;
    const float base = density_param(v, LP_BASE), top = density_param(v, LP_TOP);
    const float H = top - base;
    if (box.max.z <= base || box.min.z >= base + s->max_top * H * (1.0f + 1e-4f))
        return 0.0f;
    const float dens = density_param(v, LP_DENSITY);
    const float wx = density_param(v, LP_WIND_X) * t, wy = density_param(v, LP_WIND_Y) * t;
    const float sx = (float)s->nx / (b.max.x - b.min.x), sy = (float)s->ny / (b.max.y - b.min.y);
    /* texel coordinates s = u n - 1/2, widened by a texel for rounding */
    const float s0 = (fmaxf(box.min.x, b.min.x) - wx - b.min.x) * sx - 1.5f;
    const float s1 = (fminf(box.max.x, b.max.x) - wx - b.min.x) * sx + 0.5f;
    const float r0 = (fmaxf(box.min.y, b.min.y) - wy - b.min.y) * sy - 1.5f;
    const float r1 = (fminf(box.max.y, b.max.y) - wy - b.min.y) * sy + 0.5f;
    /* beyond +-4e18 texels (or not finite) the texel index has no long: the
     * box is then answered with the bound, never wrongly empty */
    const float lim = 4.0e18f;
    if (!(fabsf(s0) < lim && fabsf(s1) < lim && fabsf(r0) < lim && fabsf(r1) < lim))
        return dens;
    const long i0 = (long)floorf(s0), i1 = (long)floorf(s1) + 1;
    const long j0 = (long)floorf(r0), j1 = (long)floorf(r1) + 1;
    if (i1 - i0 >= s->nx || j1 - j0 >= s->ny)
        return s->map_max > s->w0 ? dens : 0.0f;
    for (long j = j0; j <= j1; j++) {
        const float *row = s->weather_ro + (size_t)(((j % s->ny) + s->ny) % s->ny) * (size_t)s->nx;
        for (long i = i0; i <= i1; i++)
            if (row[((i % s->nx) + s->nx) % s->nx] > s->w0)
                return dens;
    }
    return 0.0f;
}

const density_model density_cloud_layer_model = {
    .name = "cloud_layer",
    .help = "a sky of clouds over kilometres: weather and type maps, Perlin-Worley noise "
            "eroded by Worley fBm (Schneider 2015, Nubis)",
    .params = layer_params,
    .param_count = LP_COUNT,
    .flags = DENSITY_TAKES_MAP | DENSITY_CACHEABLE | DENSITY_CACHE_ON_REQUEST,
    .commit = layer_commit,
    .release = layer_release,
    .create = density_grid_data_create,
    .destroy = density_grid_data_destroy,
    .grid_data = density_grid_data_of,
    .density = layer_density,
    .density_batch = NULL,
    .max_density = layer_max,
};
