/* density_cloud.c: model "cloud", Ebert's volumetric cloud (Ebert et al.,
 * Texturing and Modeling, 3rd ed. 2003, ch. 9 "Volumetric Cloud Modeling
 * with Implicit Functions"; Perry 2007, ch. 4): a bounding shape (the
 * volume's bounds), an implicit macro shape inside it (the volume's
 * primitives joined by shape_union_field) and a noise micro shape.
 *
 * With n = frequency (p - wind t) the noise coordinates:
 *   D = (fBm(n + o_x + evolve t e_y), fBm(n + o_y + evolve t e_z),
 *        fBm(n + o_z + evolve t e_x))        three decorrelated fBm values,
 *                                            each |D_i| <= A = sum gain^i
 *                                            (Worley bases: minus A/2, so
 *                                            they displace both ways)
 *   q = p + displacement D                   micro shape: the macro field is
 *                                            read at a turbulently displaced
 *                                            point (billows at the surface)
 *   f = field(q)                             in [0, 1], 1 deep inside
 *   th = threshold - (coverage - 0.5)        coverage > 0.5 grows the cloud
 *   S = smoothstep(max(0, th - softness), th + softness, f)
 *   W = min(1, 2 turbulence(2 n) / A)        Perlin turbulence, mean ~0.45
 *   d = density S (1 - w + w W),  w = wispiness (1 - S/2)
 *                                            wisps: turbulence thins the
 *                                            density, most at the soft edge
 *   d *= smoothstep(z_b, z_b + 0.05 H, p_z)  flat cumulus base at z_b =
 *                                            zmin + base H (base = 0: off)
 * and 0 outside the bounding shape.  Since |q - p| <= displacement A per
 * axis (3.5 A for Worley) and the field is 0 outside the primitives' boxes,
 * d is exactly 0 outside those boxes grown by that much: that test skips
 * the noise.  It is made per primitive (density_cloud_cull.c: each support
 * grown by that much, round primitives as exact Minkowski sums with the
 * cube of displacements), both for points (cloud_prepare) and for the boxes
 * of max_density, which empty-space skipping asks per coarse cell: on
 * examples/default.json 26.2% of its 32 x 20 x 21 cells are provably empty
 * (none with the union box alone), and a 256^3 bake takes about 9% less
 * CPU.  The supports are also shrunk to where a primitive can lift the
 * union field above the band's bottom th_lo (cloud_build_reaches), and a
 * coarse grid of cell classes answers most points without the per-reach
 * tests.  The culled points read 0 either way, so no value changes.
 * A cloud with no primitives uses one ellipsoid centred across the bounds,
 * its radii 0.7 of the half sizes across and 0.5 of the half height,
 * sitting low (centre at 40% of the height), so the default cloud on the
 * default bounds [-1,1]^3 is a cumulus puff with a flat base, clear of the
 * bounds' faces. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "density.h"
#include "density_cloud_cull.h"
#include "density_util.h"

enum {
    CP_DENSITY,
    CP_SEED,
    CP_BASIS,
    CP_FREQUENCY,
    CP_OCTAVES,
    CP_LACUNARITY,
    CP_GAIN,
    CP_DISPLACEMENT,
    CP_THRESHOLD,
    CP_SOFTNESS,
    CP_COVERAGE,
    CP_WISPINESS,
    CP_BASE,
    CP_WIND_X,
    CP_WIND_Y,
    CP_WIND_Z,
    CP_EVOLVE,
    CP_COUNT
};

static const density_param_row cloud_params[CP_COUNT] = {
    [CP_DENSITY] = {"density", WISP_PARAM_FLOAT, 10.0, 0.0, 1e6, "1/m",
                    "density of the cloud's core"},
    DENSITY_NOISE_ROWS(CP_, "cloud", 0.0, "", "noise", "surface"),
    [CP_DISPLACEMENT] = {"displacement", WISP_PARAM_FLOAT, 0.3, 0.0, 1e4, "m",
                         "how far noise displaces the macro shape per unit of fBm (billow size)"},
    [CP_THRESHOLD] = {"threshold", WISP_PARAM_FLOAT, 0.5, 0.0, 1.0, "",
                      "macro-field level of the cloud's surface (field 1 inside, 0 outside)"},
    [CP_SOFTNESS] = {"softness", WISP_PARAM_FLOAT, 0.4, 0.0, 1.0, "",
                     "half-width in field units of the soft band around the threshold"},
    [CP_COVERAGE] = {"coverage", WISP_PARAM_FLOAT, 0.5, 0.0, 1.0, "",
                     "grows (> 0.5) or shrinks (< 0.5) the cloud by shifting the threshold"},
    [CP_WISPINESS] = {"wispiness", WISP_PARAM_FLOAT, 0.7, 0.0, 1.0, "",
                      "how much turbulence thins the density into wisps, most at the edges"},
    [CP_BASE] = {"base", WISP_PARAM_FLOAT, 0.2, 0.0, 1.0, "",
                 "height of the flat cloud base as a fraction of the bounds' height (0: off)"},
    [CP_WIND_X] = {"wind_x", WISP_PARAM_FLOAT, 0.2, -1e3, 1e3, "m/s",
                   "x velocity at which the noise drifts through the macro shape"},
    [CP_WIND_Y] = {"wind_y", WISP_PARAM_FLOAT, 0.0, -1e3, 1e3, "m/s", "y velocity of the drift"},
    [CP_WIND_Z] = {"wind_z", WISP_PARAM_FLOAT, 0.0, -1e3, 1e3, "m/s", "z velocity of the drift"},
    [CP_EVOLVE] = {"evolve", WISP_PARAM_FLOAT, 0.1, -1e3, 1e3, "1/s",
                   "rate at which the billows change shape, in noise cells per second"},
};

/* Offsets that decorrelate the three displacement components (any values
 * far apart in noise cells; not multiples of a period). */
static const vec3 off_x = {0.0f, 0.0f, 0.0f};
static const vec3 off_y = {31.416f, -17.32f, 9.87f};
static const vec3 off_z = {-23.71f, 11.09f, 27.18f};

static wisp_status cloud_commit(wisp_volume *v, char *err, size_t errlen)
{
    cloud_state *s = malloc(sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory for the cloud noise tables");
        return WISP_STATUS_OUT_OF_MEMORY;
    }
    s->basis = (wisp_noise_basis)(int)v->params[CP_BASIS];
    noise_tables_init(&s->noise, (uint32_t)v->params[CP_SEED], s->basis == WISP_NOISE_IMPROVED);
    s->amplitude = density_octave_amplitude(density_param(v, CP_OCTAVES), density_param(v, CP_GAIN));
    aabb b = v->bounds;
    vec3 half = v3_scale(v3_sub(b.max, b.min), 0.5f);
    const density_prims *pl = density_prims_of(v);
    if (pl->count > 0) {
        s->prims = pl->items;
        s->prim_count = pl->count;
    } else {
        wisp_primitive e = {0};
        e.type = WISP_PRIM_ELLIPSOID;
        e.center[0] = 0.5 * ((double)b.min.x + b.max.x);
        e.center[1] = 0.5 * ((double)b.min.y + b.max.y);
        e.center[2] = (double)b.min.z + 0.8 * half.z;
        e.radii[0] = 0.7 * half.x;
        e.radii[1] = 0.7 * half.y;
        e.radii[2] = 0.5 * half.z;
        if (!shape_prim_from_public(&e, &s->fallback, err, errlen)) {
            noise_tables_release(&s->noise);
            free(s);
            return WISP_STATUS_INVALID_ARGUMENT;
        }
        s->prims = &s->fallback;
        s->prim_count = 1;
    }
    /* Gradient and lattice bases lie in [-1, 1], so |D_i| <= A.  Worley
     * distances lie in [0, 2 sqrt(3)) for the 3x3x3 search (F2 - F1 too):
     * centred by A/2 they are bounded by 3.5 A. */
    const int worley = s->basis == WISP_NOISE_WORLEY_F1 || s->basis == WISP_NOISE_WORLEY_F2F1;
    s->d_offset = worley ? 0.5f * s->amplitude : 0.0f;
    s->d_bound = (worley ? 3.5f : 1.0f) * s->amplitude;
    float grow = density_param(v, CP_DISPLACEMENT) * s->d_bound;
    aabb r = shape_union_bounds(s->prims, s->prim_count);
    r.min = v3_sub(r.min, v3(grow, grow, grow));
    r.max = v3_add(r.max, v3(grow, grow, grow));
    s->reach = r;
    s->tight = 1;
    float height = b.max.z - b.min.z;
    s->base_z = b.min.z + density_param(v, CP_BASE) * height;
    s->base_band = 0.05f * height;
    float th = density_param(v, CP_THRESHOLD) - (density_param(v, CP_COVERAGE) - 0.5f);
    float soft = density_param(v, CP_SOFTNESS);
    s->th_lo = fmaxf(0.0f, th - soft);
    /* Keep f = 0 (outside every primitive) at density 0 whatever the
     * coverage: the band's top stays above its bottom. */
    s->th_hi = fmaxf(s->th_lo + 1e-6f, th + soft);
    if (!cloud_build_reaches(s, v->bounds, grow)) {
        snprintf(err, errlen, "out of memory for the cloud's %zu primitive reaches", s->prim_count);
        noise_tables_release(&s->noise);
        free(s);
        return WISP_STATUS_OUT_OF_MEMORY;
    }
    cloud_build_cells(s, v->bounds);
    v->state = s;
    return WISP_STATUS_OK;
}

static void cloud_release(wisp_volume *v)
{
    cloud_state *s = v->state;
    if (s) {
        noise_tables_release(&s->noise);
        free(s->reaches);
        free(s->cells);
    }
    free(v->state);
    v->state = NULL;
}

/* Per-point part before the noise: false where the density is 0 for sure
 * (outside the reach or the bounding shape, under the base); else the base
 * factor and the noise coordinates n. */
static inline int cloud_prepare(const wisp_volume *v, const cloud_state *s, vec3 p, float t,
                                float *base_out, vec3 *n_out)
{
    const aabb r = s->reach;
    if (p.x < r.min.x || p.y < r.min.y || p.z < r.min.z || p.x > r.max.x || p.y > r.max.y ||
        p.z > r.max.z)
        return 0;
    if (!shape_bounds_inside(v->bounds_shape, v->bounds, p))
        return 0;
    const float base = density_param(v, CP_BASE);
    float base_factor = 1.0f;
    if (base > 0.0f) {
        base_factor = density_smoothstep(s->base_z, s->base_z + s->base_band, p.z);
        if (base_factor <= 0.0f)
            return 0;
    }
    if (s->tight && !cloud_point_reached(s, p))
        return 0;
    const float freq = density_param(v, CP_FREQUENCY);
    vec3 wind = v3(density_param(v, CP_WIND_X), density_param(v, CP_WIND_Y),
                   density_param(v, CP_WIND_Z));
    *n_out = v3_scale(v3_madd(p, wind, -t), freq);
    *base_out = base_factor;
    return 1;
}

/* The three fBm points (the decorrelated displacement components). */
static inline void cloud_fbm_points(const wisp_volume *v, vec3 n, float t, vec3 *dx, vec3 *dy,
                                    vec3 *dz)
{
    float ev = density_param(v, CP_EVOLVE) * t;
    *dx = v3_add(v3_add(n, off_x), v3(0.0f, ev, 0.0f));
    *dy = v3_add(v3_add(n, off_y), v3(0.0f, 0.0f, ev));
    *dz = v3_add(v3_add(n, off_z), v3(ev, 0.0f, 0.0f));
}

/* The smoothstep S of the displaced macro field; false when the density is
 * 0 (f at or below the band). */
static inline int cloud_shape(const wisp_volume *v, const cloud_state *s, vec3 p, float fx,
                              float fy, float fz, float *S_out)
{
    vec3 D = v3(fx - s->d_offset, fy - s->d_offset, fz - s->d_offset);
    vec3 q = v3_madd(p, D, density_param(v, CP_DISPLACEMENT));
    float f = shape_union_field(s->prims, s->prim_count, q);
    if (f <= s->th_lo)
        return 0;
    *S_out = density_smoothstep(s->th_lo, s->th_hi, f);
    return 1;
}

/* The density from S, the base factor and (when wispiness > 0) the
 * turbulence at 2 n. */
static inline float cloud_finish(const wisp_volume *v, const cloud_state *s, float S,
                                 float base_factor, float turb)
{
    float wisp = 1.0f;
    const float wispiness = density_param(v, CP_WISPINESS);
    if (wispiness > 0.0f) {
        float W = fminf(1.0f, 2.0f * turb / s->amplitude);
        float w = wispiness * (1.0f - 0.5f * S);
        wisp = 1.0f - w + w * W;
    }
    float d = density_param(v, CP_DENSITY) * S * wisp * base_factor;
    return density_sanitize(d);
}

static float cloud_density(const wisp_volume *v, vec3 p, float t)
{
    const cloud_state *s = v->state;
    float base_factor, S;
    vec3 n, dx, dy, dz;
    if (!cloud_prepare(v, s, p, t, &base_factor, &n))
        return 0.0f;
    const float oct = density_param(v, CP_OCTAVES), lac = density_param(v, CP_LACUNARITY),
                gain = density_param(v, CP_GAIN);
    cloud_fbm_points(v, n, t, &dx, &dy, &dz);
    if (!cloud_shape(v, s, p, noise_fbm_rotated(&s->noise, s->basis, dx, oct, lac, gain),
                     noise_fbm_rotated(&s->noise, s->basis, dy, oct, lac, gain),
                     noise_fbm_rotated(&s->noise, s->basis, dz, oct, lac, gain), &S))
        return 0.0f;
    float turb = 0.0f;
    if (density_param(v, CP_WISPINESS) > 0.0f) /* the fourth fractal sum only when it is used */
        turb = noise_turbulence_rotated(&s->noise, s->basis, v3_scale(n, 2.0f), oct, lac, gain);
    return cloud_finish(v, s, S, base_factor, turb);
}

/* cloud_density over n points: scalar passes that cull and gather, the
 * three fBm sums and the turbulence each in one vectorised batch over the
 * surviving points; the same bits as cloud_density. */
static void cloud_density_batch(const wisp_volume *v, size_t n, const float *x, const float *y,
                                const float *z, float t, float *out)
{
    enum { C = DENSITY_CHUNK };
    const cloud_state *s = v->state;
    const float oct = density_param(v, CP_OCTAVES), lac = density_param(v, CP_LACUNARITY),
                gain = density_param(v, CP_GAIN);
    const int wispy = density_param(v, CP_WISPINESS) > 0.0f;
    size_t idx[C];
    float base[C], nx[C], ny[C], nz[C], S[C];
    float px[3][C], py[3][C], pz[3][C], f[3][C];
    for (size_t i0 = 0; i0 < n; i0 += C) {
        const size_t m = n - i0 < C ? n - i0 : C;
        size_t k = 0;
        for (size_t i = i0; i < i0 + m; i++) {
            vec3 nn, d[3];
            out[i] = 0.0f;
            if (!cloud_prepare(v, s, v3(x[i], y[i], z[i]), t, &base[k], &nn))
                continue;
            cloud_fbm_points(v, nn, t, &d[0], &d[1], &d[2]);
            for (int c = 0; c < 3; c++) {
                px[c][k] = d[c].x;
                py[c][k] = d[c].y;
                pz[c][k] = d[c].z;
            }
            idx[k] = i;
            nx[k] = nn.x;
            ny[k] = nn.y;
            nz[k] = nn.z;
            k++;
        }
        if (k == 0)
            continue;
        for (int c = 0; c < 3; c++)
            noise_fbm_rotated_batch(&s->noise, s->basis, k, px[c], py[c], pz[c], oct, lac, gain, f[c]);
        /* Keep the points inside the band, compacted in place (j2 <= j). */
        size_t k2 = 0;
        for (size_t j = 0; j < k; j++) {
            size_t i = idx[j];
            float Sj;
            if (!cloud_shape(v, s, v3(x[i], y[i], z[i]), f[0][j], f[1][j], f[2][j], &Sj))
                continue;
            idx[k2] = i;
            base[k2] = base[j];
            S[k2] = Sj;
            /* turbulence at v3_scale(n, 2) */
            nx[k2] = nx[j] * 2.0f;
            ny[k2] = ny[j] * 2.0f;
            nz[k2] = nz[j] * 2.0f;
            k2++;
        }
        float *turb = f[0]; /* reused: the fBm values are consumed */
        if (wispy && k2 > 0)
            noise_turbulence_rotated_batch(&s->noise, s->basis, k2, nx, ny, nz, oct, lac, gain, turb);
        for (size_t j = 0; j < k2; j++)
            out[idx[j]] = cloud_finish(v, s, S[j], base[j], wispy ? turb[j] : 0.0f);
    }
}

/* 0 where cloud_prepare culls every point of the box: outside the union
 * reach, outside the bounding shape, at or under the cloud's base (p_z <=
 * z_b gives the base factor 0 exactly), or clear of every primitive's reach.
 * Elsewhere density times the largest base factor in the box (S and the
 * wisp factor are <= 1). */
static float cloud_max(const wisp_volume *v, aabb box, float t)
{
    (void)t;
    const cloud_state *s = v->state;
    aabb r = s->reach;
    if (box.max.x < r.min.x || box.min.x > r.max.x || box.max.y < r.min.y ||
        box.min.y > r.max.y || box.max.z < r.min.z || box.min.z > r.max.z)
        return 0.0f;
    const aabb b = v->bounds;
    if (box.max.x < b.min.x || box.min.x > b.max.x || box.max.y < b.min.y ||
        box.min.y > b.max.y || box.max.z < b.min.z || box.min.z > b.max.z)
        return 0.0f;
    if (v->bounds_shape == WISP_BOUNDS_SPHERE) {
        /* shape_bounds_inside's sphere: centre c, radius half the smallest
         * side; the box's nearest point must be within it (1e-3 slack for
         * the rounding of either side's sum). */
        vec3 c = v3_scale(v3_add(b.min, b.max), 0.5f);
        vec3 h = v3_scale(v3_sub(b.max, b.min), 0.5f);
        float rad = fminf(h.x, fminf(h.y, h.z)) * (1.0f + CLOUD_REACH_SLACK);
        float gx = cloud_gap(c.x, box.min.x, box.max.x), gy = cloud_gap(c.y, box.min.y, box.max.y),
              gz = cloud_gap(c.z, box.min.z, box.max.z);
        if (gx * gx + gy * gy + gz * gz > rad * rad)
            return 0.0f;
    }
    float base_factor = 1.0f;
    if (density_param(v, CP_BASE) > 0.0f) {
        if (box.max.z <= s->base_z)
            return 0.0f;
        if (box.max.z < s->base_z + s->base_band)
            base_factor = fminf(1.0f, density_smoothstep(s->base_z, s->base_z + s->base_band,
                                                         box.max.z) * (1.0f + CLOUD_REACH_SLACK));
    }
    if (s->tight && !cloud_reaches_meet(s, box.min, box.max))
        return 0.0f;
    return density_param(v, CP_DENSITY) * base_factor;
}

extern const density_model density_cloud_model;

void density_cloud_set_tight(wisp_volume *v, int tight)
{
    if (v->model == &density_cloud_model && v->state)
        ((cloud_state *)v->state)->tight = tight != 0;
}

static const char *const *const cloud_choices[CP_COUNT] = {DENSITY_NOISE_CHOICES(CP_)};

const density_model density_cloud_model = {
    .name = "cloud",
    .help = "Ebert's cumulus: implicit macro shape from primitives, displaced by noise, wispy",
    .params = cloud_params,
    .param_count = CP_COUNT,
    .param_choices = cloud_choices,
    .flags = DENSITY_TAKES_PRIMITIVES | DENSITY_CACHEABLE,
    .commit = cloud_commit,
    .release = cloud_release,
    .create = density_prims_create,
    .destroy = density_prims_destroy,
    .prims = density_prims_of,
    .density = cloud_density,
    .density_batch = cloud_density_batch,
    .max_density = cloud_max,
};
