/* density_gas.c: model "gas", Ebert's steam (Ebert et al., Texturing and
 * Modeling, 3rd ed. 2003, ch. 7 "Procedural Modeling of Gases" and ch. 8
 * "Animating Solid Spaces"; Perry 2007, ch. 3).
 *
 * With q the point relative to the centre of the bounds, turned about the
 * vertical axis by -swirl t and moved down by rise_speed t (so the pattern
 * rises and turns, ch. 8), and n = frequency q:
 *   T = turbulence(n) = sum_i gain^i |noise(lacunarity^i n)|   (64^3 value
 *       lattice by default, the thesis's exact choice, 3.2.2)
 *   g = min(1, 2 T / A), A = sum_i gain^i, so g has a mean near 0.5
 *   veins (vein_amplitude > 0): g *= 0.5 + 0.5 sin(vein_frequency (q_x +
 *       vein_amplitude g)), Perlin's marble applied to the gas (thesis 3.2.2)
 *   d = density * g^power                        (power = "thickness")
 *       * (1 - exp(-(e' / edge_falloff)^2))      e = distance to the edge of
 *                                                 the bounding box/sphere,
 *                                                 e' = e (1 + edge_noise (2 g - 1))
 *                                                 roughened by the turbulence
 *                                                 (g before the veins), as
 *                                                 Ebert's steam_slab1 adds
 *                                                 noise to its distance ramp;
 *                                                 squared: a linear onset at
 *                                                 the edge still shows the
 *                                                 box's faces in renders
 *       * (1 - rise_dissipation (exp(h) - 1)/(e - 1))  h = height in the
 *                                                 bounds, 0 at the bottom, 1
 *                                                 at the top (Ebert's steam_slab
 *                                                 ramp towards the top)
 * and 0 outside the bounds.  edge_falloff = 0 or rise_dissipation = 0 turn
 * those factors off.
 *
 * Ebert's own steam (steam_slab1, ch. 7) is reached by the parameters
 * appended to the table, whose defaults keep the form above:
 *   falloff 1: the falloff is from the column's vertical axis instead of the
 *       box's faces (gas_column_falloff), the column widening from
 *       base_width of its top radius at the bottom;
 *   veins 1: directionless veins, g *= (1 + sin(5 pi g0)) / 2;
 *   turbulence_scale: Ebert's density_max inside the power,
 *       density (turbulence_scale g)^power;
 *   rise_start, rise_noise: the dissipation begins at rise_start of the
 *       height, and the height it reads is moved by rise_noise (2 g0 - 1).
 * docs/models.md gives the formulas and the differences from Ebert. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "density.h"
#include "density_util.h"

enum {
    GP_DENSITY,
    GP_SEED,
    GP_BASIS,
    GP_FREQUENCY,
    GP_OCTAVES,
    GP_LACUNARITY,
    GP_GAIN,
    GP_POWER,
    GP_VEIN_FREQUENCY,
    GP_VEIN_AMPLITUDE,
    GP_EDGE_FALLOFF,
    GP_EDGE_NOISE,
    GP_RISE_DISSIPATION,
    GP_RISE_SPEED,
    GP_SWIRL,
    GP_FALLOFF,
    GP_BASE_WIDTH,
    GP_VEINS,
    GP_TURBULENCE_SCALE,
    GP_RISE_START,
    GP_RISE_NOISE,
    GP_COUNT
};

static const density_param_row gas_params[GP_COUNT] = {
    [GP_DENSITY] = {"density", WISP_PARAM_FLOAT, 8.0, 0.0, 1e6, "1/m",
                    "overall density scale: the densest gas has this density (times "
                    "turbulence_scale^power when turbulence_scale > 1)"},
    DENSITY_NOISE_ROWS(GP_, "gas", 2.0, ", thesis", "turbulence", "gas"),
    [GP_POWER] = {"power", WISP_PARAM_FLOAT, 3.0, 0.05, 20.0, "",
                  "exponent on the turbulence: higher gives thinner, more separated wisps"},
    [GP_VEIN_FREQUENCY] = {"vein_frequency", WISP_PARAM_FLOAT, 4.0, 0.0, 1e4, "rad/m",
                           "angular frequency along x of the sine veins"},
    [GP_VEIN_AMPLITUDE] = {"vein_amplitude", WISP_PARAM_FLOAT, 0.0, 0.0, 100.0, "m",
                           "how far turbulence swirls the sine veins (0: no veins)"},
    [GP_EDGE_FALLOFF] = {"edge_falloff", WISP_PARAM_FLOAT, 0.5, 0.0, 1e6, "m",
                         "distance over which density falls (as 1 - exp(-(e/L)^2)) to 0 at "
                         "the edge of the bounds (0: off)"},
    [GP_EDGE_NOISE] = {"edge_noise", WISP_PARAM_FLOAT, 0.6, 0.0, 1.0, "",
                       "how much the turbulence roughens the edge falloff (0: a clean falloff "
                       "parallel to the faces)"},
    [GP_RISE_DISSIPATION] = {"rise_dissipation", WISP_PARAM_FLOAT, 0.8, 0.0, 1.0, "",
                             "fraction of the density lost from the bottom to the top of the "
                             "bounds (0: off)"},
    [GP_RISE_SPEED] = {"rise_speed", WISP_PARAM_FLOAT, 0.3, -1e3, 1e3, "m/s",
                       "speed at which the gas pattern rises with time"},
    [GP_SWIRL] = {"swirl", WISP_PARAM_FLOAT, 0.2, -100.0, 100.0, "rad/s",
                  "rate at which the gas pattern turns about the vertical axis with time"},
    [GP_FALLOFF] = {"falloff", WISP_PARAM_INT, 0.0, 0.0, 1.0, "",
                    "edge falloff from: 0 the nearest face of the bounds (a box), 1 the column's "
                    "vertical axis (Ebert's steam_slab1: squared radial distance)"},
    [GP_BASE_WIDTH] = {"base_width", WISP_PARAM_FLOAT, 1.0, 0.05, 1.0, "",
                       "falloff 1: the column's radius at the bottom of the bounds as a fraction "
                       "of its radius at the top (1: a straight column)"},
    [GP_VEINS] = {"veins", WISP_PARAM_INT, 0.0, 0.0, 1.0, "",
                  "0 directed veins (a sine along x, on when vein_amplitude > 0), 1 Ebert's "
                  "directionless veins (1 + sin(5 pi T))/2"},
    [GP_TURBULENCE_SCALE] = {"turbulence_scale", WISP_PARAM_FLOAT, 1.0, 0.0, 10.0, "",
                             "Ebert's density_max, inside the power: density (scale T)^power"},
    [GP_RISE_START] = {"rise_start", WISP_PARAM_FLOAT, 0.0, 0.0, 0.95, "",
                       "fraction of the bounds' height above the bottom at which rise "
                       "dissipation begins"},
    [GP_RISE_NOISE] = {"rise_noise", WISP_PARAM_FLOAT, 0.0, 0.0, 1.0, "",
                       "how far, as a fraction of the bounds' height, the turbulence moves the "
                       "rise dissipation up and down (0: a level ramp)"},
};

typedef struct gas_state {
    noise_tables noise;
    wisp_noise_basis basis;
    float amplitude; /* A: sum of the octave amplitudes */
    vec3 centre;
    float z0, inv_height;
    float column_radius; /* falloff 1: the column's radius at the top */
} gas_state;

static wisp_status gas_commit(wisp_volume *v, char *err, size_t errlen)
{
    gas_state *s = malloc(sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory for the gas noise tables");
        return WISP_STATUS_OUT_OF_MEMORY;
    }
    s->basis = (wisp_noise_basis)(int)v->params[GP_BASIS];
    noise_tables_init(&s->noise, (uint32_t)v->params[GP_SEED], s->basis == WISP_NOISE_IMPROVED);
    s->amplitude = density_octave_amplitude(density_param(v, GP_OCTAVES), density_param(v, GP_GAIN));
    s->centre = v3_scale(v3_add(v->bounds.min, v->bounds.max), 0.5f);
    s->z0 = v->bounds.min.z;
    s->inv_height = 1.0f / (v->bounds.max.z - v->bounds.min.z);
    s->column_radius = shape_bounds_column_radius(v->bounds_shape, v->bounds);
    v->state = s;
    return WISP_STATUS_OK;
}

static void gas_release(wisp_volume *v)
{
    gas_state *s = v->state;
    if (s)
        noise_tables_release(&s->noise);
    free(s);
    v->state = NULL;
}

/* The per-point part before the turbulence: false outside the bounds
 * (density 0); else q (the point in the pattern's frame) and n = frequency q. */
static inline int gas_prepare(const wisp_volume *v, const gas_state *s, vec3 p, float t, vec3 *q_out,
                              vec3 *n_out)
{
    if (!shape_bounds_inside(v->bounds_shape, v->bounds, p))
        return 0;
    vec3 q = v3_sub(p, s->centre);
    const float swirl = density_param(v, GP_SWIRL);
    if (swirl != 0.0f && t != 0.0f) {
        float a = -swirl * t, c = cosf(a), sn = sinf(a);
        q = v3(c * q.x - sn * q.y, sn * q.x + c * q.y, q.z);
    }
    q.z -= density_param(v, GP_RISE_SPEED) * t;
    *q_out = q;
    *n_out = v3_scale(q, density_param(v, GP_FREQUENCY));
    return 1;
}

/* The per-point part after the turbulence (the transcendental functions:
 * sinf, powf, expf stay scalar so both paths give the same bits). */
/* falloff 1, Ebert's steam_slab1: the squared horizontal distance from the
 * column's axis over the squared radius at height h, R(h) = R_top (w + (1 -
 * w) h) (w = base_width), offset by the turbulence, u = r^2 / R(h)^2 +
 * edge_noise (g - 1/2); full density for u <= u0 = (1 - k)^2, k =
 * min(1, edge_falloff / R_top) (Ebert's u0 is 1/4), falling by a smoothstep
 * to 0 at u = 1.  As the column widens its density thins by (R(0) / R(h))^2,
 * so the steam spreads over the wider section instead of growing with it.
 * The ends of the column (its top and bottom in the bounds) fall off as the
 * box falloff does, 1 - exp(-(e / edge_falloff)^2). */
static inline float gas_column_falloff(const wisp_volume *v, const gas_state *s, vec3 p, float h,
                                       float falloff, float edge_noise, float g0)
{
    const float hc = h < 0.0f ? 0.0f : h > 1.0f ? 1.0f : h;
    const float w = density_param(v, GP_BASE_WIDTH);
    const float widen = w + (1.0f - w) * hc;
    const float radius = s->column_radius * widen;
    float u = shape_bounds_axis_distance2(v->bounds, p) / (radius * radius);
    u += edge_noise * (g0 - 0.5f);
    float k = falloff / s->column_radius;
    k = k > 1.0f ? 1.0f : k;
    const float u0 = (1.0f - k) * (1.0f - k);
    float f = 1.0f - density_smoothstep(u0, 1.0f, u);
    float e = shape_bounds_cap_distance(v->bounds_shape, v->bounds, p);
    e *= 1.0f + edge_noise * (2.0f * g0 - 1.0f);
    const float c = e / falloff;
    const float spread = w / widen; /* the section grows as widen^2 */
    return f * spread * spread * (1.0f - expf(-c * c));
}

static inline float gas_finish(const wisp_volume *v, const gas_state *s, vec3 p, float qx, float turb)
{
    float g = fminf(1.0f, 2.0f * turb / s->amplitude);
    const float g0 = g;
    if ((int)density_param(v, GP_VEINS) == 1) {
        g *= 0.5f + 0.5f * sinf(15.70796327f * g0); /* 5 pi */
    } else {
        const float vein_amp = density_param(v, GP_VEIN_AMPLITUDE);
        if (vein_amp > 0.0f)
            g *= 0.5f + 0.5f * sinf(density_param(v, GP_VEIN_FREQUENCY) * (qx + vein_amp * g));
    }
    const float scale = density_param(v, GP_TURBULENCE_SCALE);
    if (scale != 1.0f)
        g *= scale;
    float d = powf(g, density_param(v, GP_POWER));
    const float falloff = density_param(v, GP_EDGE_FALLOFF);
    const float edge_noise = density_param(v, GP_EDGE_NOISE);
    float h = (p.z - s->z0) * s->inv_height;
    if (falloff > 0.0f && (int)density_param(v, GP_FALLOFF) == 1) {
        d *= gas_column_falloff(v, s, p, h, falloff, edge_noise, g0);
    } else if (falloff > 0.0f) {
        float e = shape_bounds_edge_distance(v->bounds_shape, v->bounds, p);
        e *= 1.0f + edge_noise * (2.0f * g0 - 1.0f);
        float u = e / falloff;
        d *= 1.0f - expf(-u * u);
    }
    const float rise = density_param(v, GP_RISE_DISSIPATION);
    if (rise > 0.0f) {
        const float rise_noise = density_param(v, GP_RISE_NOISE);
        const float rise_start = density_param(v, GP_RISE_START);
        if (rise_noise > 0.0f)
            h += rise_noise * (2.0f * g0 - 1.0f);
        if (rise_start > 0.0f)
            h = (h - rise_start) / (1.0f - rise_start);
        h = h < 0.0f ? 0.0f : h > 1.0f ? 1.0f : h;
        d *= 1.0f - rise * (expf(h) - 1.0f) * (float)(1.0 / (2.718281828459045 - 1.0));
    }
    return density_sanitize(density_param(v, GP_DENSITY) * d);
}

static float gas_density(const wisp_volume *v, vec3 p, float t)
{
    const gas_state *s = v->state;
    vec3 q, n;
    if (!gas_prepare(v, s, p, t, &q, &n))
        return 0.0f;
    float turb = noise_turbulence_rotated(&s->noise, s->basis, n, density_param(v, GP_OCTAVES),
                                    density_param(v, GP_LACUNARITY), density_param(v, GP_GAIN));
    return gas_finish(v, s, p, q.x, turb);
}

/* gas_density over n points: a scalar pass gathers the points inside the
 * bounds, the turbulence runs over them in one vectorised batch, and a
 * scalar pass finishes each point: the same bits as gas_density. */
static void gas_density_batch(const wisp_volume *v, size_t n, const float *x, const float *y,
                              const float *z, float t, float *out)
{
    const gas_state *s = v->state;
    size_t idx[DENSITY_CHUNK];
    float qx[DENSITY_CHUNK], nx[DENSITY_CHUNK], ny[DENSITY_CHUNK], nz[DENSITY_CHUNK],
        turb[DENSITY_CHUNK];
    for (size_t i0 = 0; i0 < n; i0 += DENSITY_CHUNK) {
        const size_t m = n - i0 < DENSITY_CHUNK ? n - i0 : DENSITY_CHUNK;
        size_t k = 0;
        for (size_t i = i0; i < i0 + m; i++) {
            vec3 q, nn;
            if (!gas_prepare(v, s, v3(x[i], y[i], z[i]), t, &q, &nn)) {
                out[i] = 0.0f;
                continue;
            }
            idx[k] = i;
            qx[k] = q.x;
            nx[k] = nn.x;
            ny[k] = nn.y;
            nz[k] = nn.z;
            k++;
        }
        if (k == 0)
            continue;
        noise_turbulence_rotated_batch(&s->noise, s->basis, k, nx, ny, nz, density_param(v, GP_OCTAVES),
                                 density_param(v, GP_LACUNARITY), density_param(v, GP_GAIN), turb);
        for (size_t j = 0; j < k; j++) {
            size_t i = idx[j];
            out[i] = gas_finish(v, s, v3(x[i], y[i], z[i]), qx[j], turb[j]);
        }
    }
}

static float gas_max(const wisp_volume *v, aabb box, float t)
{
    (void)t;
    aabb b = v->bounds;
    if (box.max.x < b.min.x || box.min.x > b.max.x || box.max.y < b.min.y ||
        box.min.y > b.max.y || box.max.z < b.min.z || box.min.z > b.max.z)
        return 0.0f;
    /* every factor but the scaled turbulence is at most 1 */
    const float scale = density_param(v, GP_TURBULENCE_SCALE);
    const float top = scale > 1.0f ? powf(scale, density_param(v, GP_POWER)) : 1.0f;
    return density_param(v, GP_DENSITY) * top;
}

static const char *const *const gas_choices[GP_COUNT] = {DENSITY_NOISE_CHOICES(GP_)};

const density_model density_gas_model = {
    .name = "gas",
    .help = "Ebert's steam: turbulence to a power, sine veins, edge falloff, rising dissipation",
    .params = gas_params,
    .param_count = GP_COUNT,
    .param_choices = gas_choices,
    .flags = DENSITY_CACHEABLE,
    .commit = gas_commit,
    .release = gas_release,
    .density = gas_density,
    .density_batch = gas_density_batch,
    .max_density = gas_max,
};
