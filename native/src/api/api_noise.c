/* api_noise.c: the API boundary for noise objects (wisp.h, "Noise").  It
 * validates the description and builds the per-seed tables once; evaluation
 * then only reads them, so a noise object may be used from many threads. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "context.h"
#include "noise.h"
#include "struct_size.h"

#define NOISE_MAX_OCTAVES 16.0f

void wisp_noise_desc_default(wisp_noise_desc *desc)
{
    if (!desc)
        return;
    desc->size = sizeof *desc;
    desc->basis = WISP_NOISE_IMPROVED;
    desc->fractal = WISP_FRACTAL_NONE;
    desc->seed = 0;
    desc->octaves = 6.0f;
    desc->lacunarity = 2.0f;
    desc->gain = 0.5f;
}

/* Checks every field; the message names the field and the rule broken. */
static wisp_status noise_desc_check(wisp_context *ctx, const wisp_noise_desc *d)
{
    switch (d->basis) {
    case WISP_NOISE_IMPROVED:
    case WISP_NOISE_PERLIN1985:
    case WISP_NOISE_LATTICE:
    case WISP_NOISE_WORLEY_F1:
    case WISP_NOISE_WORLEY_F2F1: break;
    default:
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "noise desc: basis: %d is not a wisp_noise_basis (0..4)", (int)d->basis);
    }
    switch (d->fractal) {
    case WISP_FRACTAL_NONE:
    case WISP_FRACTAL_FBM:
    case WISP_FRACTAL_TURBULENCE:
    case WISP_FRACTAL_FBM_ROTATED:
    case WISP_FRACTAL_TURBULENCE_ROTATED: break;
    default:
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "noise desc: fractal: %d is not a wisp_noise_fractal (0..4)",
                         (int)d->fractal);
    }
    if (!(d->octaves > 0.0f && d->octaves <= NOISE_MAX_OCTAVES))
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "noise desc: octaves: %g is outside (0, 16]", (double)d->octaves);
    if (!(isfinite(d->lacunarity) && d->lacunarity > 0.0f))
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "noise desc: lacunarity: %g must be finite and > 0",
                         (double)d->lacunarity);
    if (!(isfinite(d->gain) && d->gain > 0.0f))
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "noise desc: gain: %g must be finite and > 0", (double)d->gain);
    return WISP_STATUS_OK;
}

wisp_status wisp_noise_create(wisp_context *ctx, const wisp_noise_desc *desc, wisp_noise **out)
{
    if (!out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "wisp_noise_create: out is NULL");
    *out = NULL;
    if (!desc)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "wisp_noise_create: desc is NULL");
    wisp_noise_desc d;
    wisp_noise_desc_default(&d);
    wisp_status s = struct_size_read(ctx, "wisp_noise_desc", &d, sizeof d, desc, sizeof d);
    if (s != WISP_STATUS_OK)
        return s;
    desc = &d;
    s = noise_desc_check(ctx, desc);
    if (s != WISP_STATUS_OK)
        return s;
    wisp_noise *n = malloc(sizeof *n);
    if (!n)
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY,
                         "wisp_noise_create: cannot allocate %zu bytes of noise tables",
                         sizeof *n);
    n->desc = *desc;
    noise_tables_init(&n->tables, desc->seed, desc->basis == WISP_NOISE_IMPROVED);
    *out = n;
    return WISP_STATUS_OK;
}

void wisp_noise_destroy(wisp_noise *noise)
{
    if (noise)
        noise_tables_release(&noise->tables);
    free(noise);
}

/* Extreme gains (valid, if absurd) overflow a sum: kept finite, as the
 * unrotated sums keep theirs. */
static float finite_sum(float s)
{
    if (!(fabsf(s) <= FLT_MAX))
        s = isnan(s) ? 0.0f : copysignf(FLT_MAX, s);
    return s;
}

float wisp_noise_eval(const wisp_noise *noise, float x, float y, float z)
{
    if (!noise)
        return 0.0f;
    const wisp_noise_desc *d = &noise->desc;
    if (d->fractal == WISP_FRACTAL_FBM_ROTATED || d->fractal == WISP_FRACTAL_TURBULENCE_ROTATED) {
        /* non-finite coordinates read as 0 before the rotation mixes them */
        vec3 p = v3(isfinite(x) ? x : 0.0f, isfinite(y) ? y : 0.0f, isfinite(z) ? z : 0.0f);
        return finite_sum(noise_fractal_eval(&noise->tables, d->basis, d->fractal, p, d->octaves,
                                             d->lacunarity, d->gain));
    }
    return noise_fractal_eval(&noise->tables, d->basis, d->fractal, v3(x, y, z), d->octaves,
                              d->lacunarity, d->gain);
}

void wisp_noise_eval_batch(const wisp_noise *noise, size_t n, const float *x, const float *y,
                           const float *z, float *out)
{
    if (!out)
        return;
    if (!noise || !x || !y || !z) {
        for (size_t i = 0; i < n; i++)
            out[i] = 0.0f;
        return;
    }
    const wisp_noise_desc *d = &noise->desc;
    switch (d->fractal) {
    case WISP_FRACTAL_FBM:
        noise_fbm_batch(&noise->tables, d->basis, n, x, y, z, d->octaves, d->lacunarity, d->gain,
                        out);
        return;
    case WISP_FRACTAL_TURBULENCE:
        noise_turbulence_batch(&noise->tables, d->basis, n, x, y, z, d->octaves, d->lacunarity,
                               d->gain, out);
        return;
    case WISP_FRACTAL_FBM_ROTATED:
    case WISP_FRACTAL_TURBULENCE_ROTATED:
        /* one point at a time: the same bits as wisp_noise_eval, with its
         * handling of non-finite coordinates */
        for (size_t i = 0; i < n; i++)
            out[i] = wisp_noise_eval(noise, x[i], y[i], z[i]);
        return;
    case WISP_FRACTAL_NONE: break;
    }
    noise_basis_batch(&noise->tables, d->basis, n, x, y, z, out);
}

/* Points per wisp_noise_eval_batch call of the rotated sums' grid rows. */
#define GRID_ROW_CHUNK 256

wisp_status wisp_noise_eval_grid(const wisp_noise *noise, const float origin[3],
                                 const float step[3], size_t nx, size_t ny, size_t nz, float *out)
{
    if (!noise || !origin || !step || !out)
        return WISP_STATUS_INVALID_ARGUMENT;
    if (ny != 0 && nx > SIZE_MAX / ny)
        return WISP_STATUS_INVALID_ARGUMENT;
    if (nz != 0 && nx * ny > SIZE_MAX / nz)
        return WISP_STATUS_INVALID_ARGUMENT;
    const wisp_noise_desc *d = &noise->desc;
    if (d->fractal != WISP_FRACTAL_FBM_ROTATED && d->fractal != WISP_FRACTAL_TURBULENCE_ROTATED) {
        noise_fractal_grid(&noise->tables, d->basis, d->fractal, origin, step, nx, ny, nz,
                           d->octaves, d->lacunarity, d->gain, out);
        return WISP_STATUS_OK;
    }
    /* the rotated sums: their batch form row by row, at the same points */
    float xs[GRID_ROW_CHUNK], ys[GRID_ROW_CHUNK], zs[GRID_ROW_CHUNK];
    for (size_t k = 0; k < nz; k++)
        for (size_t j = 0; j < ny; j++)
            for (size_t i0 = 0; i0 < nx; i0 += GRID_ROW_CHUNK) {
                const size_t m = nx - i0 < GRID_ROW_CHUNK ? nx - i0 : GRID_ROW_CHUNK;
                for (size_t i = 0; i < m; i++) {
                    xs[i] = origin[0] + (float)(i0 + i) * step[0];
                    ys[i] = origin[1] + (float)j * step[1];
                    zs[i] = origin[2] + (float)k * step[2];
                }
                wisp_noise_eval_batch(noise, m, xs, ys, zs, out + (k * ny + j) * nx + i0);
            }
    return WISP_STATUS_OK;
}
