/* fuzz_params.c: the volume and noise API driven by random names and values.
 *
 * The input is a little program: its first byte picks a density model, then
 * each record (an opcode byte and its operands) sets a parameter by table
 * index or by an arbitrary name, with raw IEEE doubles or edge values (min,
 * max, just outside them, NaN, infinities), sets bounds, adds primitives,
 * sets a grid, or makes a noise object from a random descriptor.  Finally the
 * volume is committed, probed, baked tiny, and a bake is cancelled at a
 * point the input chooses.  Contracts checked (wisp.h):
 *   - set_param succeeds only for a known name and a finite value inside the
 *     table's [min, max], and get_param then reads back what was set;
 *   - setters fail after commit;
 *   - density is >= 0 and finite; a cancelled bake returns CANCELLED and no
 *     grid;
 *   - noise: the batch form equals the single-point form bit for bit, values
 *     are finite, turbulence is >= 0. */
#include "fuzz_common.h"

#include <float.h>

typedef struct reader {
    const uint8_t *p;
    size_t n;
} reader;

static unsigned rd_byte(reader *r)
{
    if (!r->n)
        return 0;
    r->n--;
    return *r->p++;
}

static double rd_raw(reader *r)
{
    uint64_t u = 0;
    for (int i = 0; i < 8; i++)
        u = u << 8 | rd_byte(r);
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

static const double edge_values[] = {
    0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 3.0, 16.0, 17.0, 64.0, 100.0, 1e-300, -1e-300,
    1e300, -1e300, 65535.0, 1e9, 4294967296.0, -2147483649.0, DBL_MIN, DBL_MAX, -DBL_MAX,
    9007199254740993.0, 0.1, 1e-7, NAN, INFINITY, -INFINITY};
#define EDGE_COUNT (sizeof edge_values / sizeof edge_values[0])

/* A value: an edge value, a raw double, or relative to a table row. */
static double rd_value(reader *r, const wisp_param_info *info)
{
    unsigned k = rd_byte(r);
    if (k < 128)
        return edge_values[k % EDGE_COUNT];
    if (k < 192)
        return rd_raw(r);
    if (!info)
        return (double)(int8_t)rd_byte(r);
    double span = info->max_value - info->min_value;
    switch (k % 8) {
    case 0: return info->min_value;
    case 1: return info->max_value;
    case 2: return info->default_value;
    case 3: return nextafter(info->min_value, -INFINITY);
    case 4: return nextafter(info->max_value, INFINITY);
    case 5: return info->min_value + span * (rd_byte(r) / 255.0);
    case 6: return info->min_value + 0.5;
    default: return info->max_value - 0.5;
    }
}

static bool cancel_after(void *user, double done)
{
    (void)done;
    int *left = user;
    return (*left)-- > 0;
}

static void fuzz_noise(reader *r)
{
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK)
        return;
    wisp_noise_desc d;
    wisp_noise_desc_default(&d);
    d.basis = (wisp_noise_basis)(rd_byte(r) % 6);      /* 5: out of range */
    d.fractal = (wisp_noise_fractal)(rd_byte(r) % 4);  /* 3: out of range */
    d.seed = (uint32_t)rd_byte(r) << 24 | rd_byte(r);
    d.octaves = (float)rd_value(r, NULL);
    d.lacunarity = (float)rd_value(r, NULL);
    d.gain = (float)rd_value(r, NULL);
    wisp_noise *nz = NULL;
    wisp_status s = wisp_noise_create(ctx, &d, &nz);
    FUZZ_ASSERT_MESSAGE(ctx, s);
    if (s == WISP_STATUS_OK) {
        FUZZ_ASSERT(d.octaves > 0 && d.octaves <= 16);
        float x[4], y[4], z[4], out[4];
        for (int i = 0; i < 4; i++) {
            x[i] = (float)rd_value(r, NULL);
            y[i] = (float)(i * 0.37);
            z[i] = (float)rd_value(r, NULL);
            if (!isfinite(x[i]) || fabsf(x[i]) > 1e6f)
                x[i] = 0.25f;
            if (!isfinite(z[i]) || fabsf(z[i]) > 1e6f)
                z[i] = -3.5f;
        }
        wisp_noise_eval_batch(nz, 4, x, y, z, out);
        for (int i = 0; i < 4; i++) {
            float one = wisp_noise_eval(nz, x[i], y[i], z[i]);
            FUZZ_ASSERT(memcmp(&one, &out[i], sizeof one) == 0);
            FUZZ_ASSERT(isfinite(one));
            if (d.fractal == WISP_FRACTAL_TURBULENCE || d.fractal == WISP_FRACTAL_TURBULENCE_ROTATED)
                FUZZ_ASSERT(one >= 0.0f);
        }
    }
    wisp_noise_destroy(nz);
    wisp_context_destroy(ctx);
}

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_limit_memory();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    reader r = {data, size};
    size_t models = wisp_model_count();
    FUZZ_ASSERT(models >= 4);
    const char *model = wisp_model_name(rd_byte(&r) % models);
    FUZZ_ASSERT(model != NULL);
    size_t count = 0;
    FUZZ_ASSERT(wisp_model_param_count(model, &count) == WISP_STATUS_OK);

    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK)
        return 0;
    wisp_context_set_threads(ctx, 1);
    wisp_volume *v = NULL;
    if (wisp_volume_create(ctx, model, &v) != WISP_STATUS_OK) {
        wisp_context_destroy(ctx);
        return 0;
    }
    for (int ops = 0; r.n && ops < 64; ops++) {
        unsigned op = rd_byte(&r) % 7;
        if (op <= 1 && count) {
            wisp_param_info info = {.size = sizeof info};
            FUZZ_ASSERT(wisp_model_param_info(model, rd_byte(&r) % count, &info) == WISP_STATUS_OK);
            double val = op == 0 ? rd_raw(&r) : rd_value(&r, &info);
            wisp_status s = wisp_volume_set_param(v, info.name, val);
            FUZZ_ASSERT_MESSAGE(ctx, s);
            if (s == WISP_STATUS_OK) {
                FUZZ_ASSERT(isfinite(val) && val >= info.min_value && val <= info.max_value);
                double back = NAN;
                FUZZ_ASSERT(wisp_volume_get_param(v, info.name, &back) == WISP_STATUS_OK);
                FUZZ_ASSERT(back >= info.min_value && back <= info.max_value);
                if (info.type == WISP_PARAM_FLOAT)
                    FUZZ_ASSERT(back == val);
            }
        } else if (op == 2) {
            char name[24];
            size_t len = rd_byte(&r) % (sizeof name);
            for (size_t i = 0; i < len; i++)
                name[i] = (char)rd_byte(&r);
            name[len] = '\0';
            wisp_status s = wisp_volume_set_param(v, name, rd_value(&r, NULL));
            FUZZ_ASSERT_MESSAGE(ctx, s);
            if (s == WISP_STATUS_OK) {
                size_t i;
                wisp_param_info info = {.size = sizeof info};
                for (i = 0; i < count; i++)
                    if (wisp_model_param_info(model, i, &info) == WISP_STATUS_OK && !strcmp(info.name, name))
                        break;
                FUZZ_ASSERT(i < count); /* only table names are accepted */
            }
        } else if (op == 3) {
            double lo[3], hi[3];
            for (int a = 0; a < 3; a++) {
                lo[a] = rd_value(&r, NULL);
                hi[a] = rd_value(&r, NULL);
            }
            wisp_status s = wisp_volume_set_bounds(v, lo, hi, (wisp_bounds_shape)(rd_byte(&r) % 3));
            FUZZ_ASSERT_MESSAGE(ctx, s);
            if (s == WISP_STATUS_OK)
                for (int a = 0; a < 3; a++)
                    FUZZ_ASSERT(isfinite(lo[a]) && isfinite(hi[a]) && lo[a] < hi[a]);
        } else if (op == 4) {
            wisp_primitive p;
            memset(&p, 0, sizeof p);
            p.size = sizeof p;
            p.type = (wisp_primitive_type)(rd_byte(&r) % 5);
            for (int a = 0; a < 3; a++) {
                p.center[a] = rd_value(&r, NULL);
                p.radii[a] = rd_value(&r, NULL);
                p.min[a] = rd_value(&r, NULL);
                p.max[a] = rd_value(&r, NULL);
            }
            p.radius = rd_value(&r, NULL);
            p.rounding = rd_value(&r, NULL);
            p.strength = rd_value(&r, NULL);
            size_t before = wisp_volume_primitive_count(v);
            wisp_status s = wisp_volume_add_primitive(v, &p);
            FUZZ_ASSERT_MESSAGE(ctx, s);
            FUZZ_ASSERT(wisp_volume_primitive_count(v) == before + (s == WISP_STATUS_OK));
        } else if (op == 5) {
            size_t nx = 1 + rd_byte(&r) % 4, ny = 1 + rd_byte(&r) % 4, nz = 1 + rd_byte(&r) % 4;
            float g[64];
            for (size_t i = 0; i < nx * ny * nz; i++)
                g[i] = (float)rd_value(&r, NULL);
            wisp_status s = wisp_volume_set_grid(v, nx, ny, nz, g);
            FUZZ_ASSERT_MESSAGE(ctx, s);
        } else {
            fuzz_noise(&r);
        }
    }
    wisp_status c = wisp_volume_commit(v);
    FUZZ_ASSERT_MESSAGE(ctx, c);
    fuzz_log(ctx, "commit", c);
    if (c == WISP_STATUS_OK) {
        wisp_param_info first = {.size = sizeof first};
        if (count && wisp_model_param_info(model, 0, &first) == WISP_STATUS_OK)
            FUZZ_ASSERT(wisp_volume_set_param(v, first.name, first.default_value) != WISP_STATUS_OK);
        fuzz_probe_volume(ctx, v, 0.0);
        double lo[3], hi[3];
        wisp_volume_get_bounds(v, lo, hi);
        fuzz_check_density(v, 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]),
                           (double)(int8_t)rd_byte(&r));
        int left = (int)(rd_byte(&r) % 4);
        wisp_grid *g = NULL;
        wisp_status b = wisp_bake(v, 4, 3, 2, 0.0, cancel_after, &left, &g);
        FUZZ_ASSERT_MESSAGE(ctx, b);
        FUZZ_ASSERT(b == WISP_STATUS_OK || b == WISP_STATUS_CANCELLED);
        FUZZ_ASSERT((b == WISP_STATUS_OK) == (g != NULL));
        wisp_grid_destroy(g);
    }
    wisp_volume_destroy(v);
    wisp_context_destroy(ctx);
    return 0;
}
