/* test_noise_grid.c: wisp_noise_eval_grid against wisp_noise_eval_batch at
 * the same points, bit for bit.
 *
 * The grid's points are defined as origin + (float)i step per axis; the
 * test builds those points itself, evaluates them with the batch form and
 * compares every value's bits (memcmp), for every basis x fractal, on boxes
 * that exercise the grid kernel's tiles (sizes not a multiple of 8 or of
 * its 64-column tile), negative and non-cubic steps, a box far enough out
 * that the fast kernel must hand over to the row path, octaves that are
 * fractional, lacunarity other than 2, and on the portable kernels
 * (WISP_NOISE_SIMD=0) as well as the best the CPU has.  It also checks that
 * nothing is written past nx ny nz values and the invalid-argument returns. */
#define _POSIX_C_SOURCE 200809L /* setenv */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "wisp/wisp.h"

typedef struct box {
    float origin[3], step[3];
    size_t n[3];
} box;

static const box boxes[] = {
    {{-1.3f, 2.1f, 5.7f}, {0.05f, 0.05f, 0.05f}, {67, 5, 3}},      /* tiles and a tail */
    {{10.25f, -3.5f, 0.0f}, {-0.37f, 0.011f, 1.0f}, {9, 4, 2}},    /* negative, non-cubic */
    {{0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f}, {8, 3, 3}},           /* lattice points, -0 free */
    {{-0.0f, -64.0f, 63.5f}, {0.5f, 0.25f, -0.125f}, {130, 2, 2}}, /* two tiles and a bit */
    {{3.0e6f, 1.0f, -2.0f}, {0.3f, 0.3f, 0.3f}, {20, 2, 2}},       /* too far for the kernel */
    {{5.0f, 6.0f, 7.0f}, {0.1f, 0.1f, 0.1f}, {1, 1, 1}},           /* one point */
};

typedef struct params {
    float octaves, lacunarity, gain;
} params;

static const params param_sets[] = {{6.0f, 2.0f, 0.5f}, {5.5f, 1.9f, 0.6f}, {0.4f, 2.0f, 0.5f}};

/* grid == batch at the grid's points; returns the number of values that differ */
static size_t compare(const wisp_noise *nz, const box *b)
{
    const size_t nx = b->n[0], ny = b->n[1], n = b->n[0] * b->n[1] * b->n[2];
    float *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *z = malloc(n * sizeof *z);
    float *want = malloc(n * sizeof *want), *got = malloc((n + 8) * sizeof *got);
    if (!x || !y || !z || !want || !got) {
        fprintf(stderr, "test_noise_grid: out of memory\n");
        exit(1);
    }
    for (size_t k = 0; k < b->n[2]; k++)
        for (size_t j = 0; j < ny; j++)
            for (size_t i = 0; i < nx; i++) {
                size_t q = (k * ny + j) * nx + i;
                x[q] = b->origin[0] + (float)i * b->step[0];
                y[q] = b->origin[1] + (float)j * b->step[1];
                z[q] = b->origin[2] + (float)k * b->step[2];
            }
    wisp_noise_eval_batch(nz, n, x, y, z, want);
    for (size_t i = 0; i < n + 8; i++)
        got[i] = 12345.0f; /* guard values past the end must stay */
    CHECK(wisp_noise_eval_grid(nz, b->origin, b->step, b->n[0], b->n[1], b->n[2], got) ==
          WISP_STATUS_OK);
    size_t bad = 0;
    for (size_t i = 0; i < n; i++)
        if (memcmp(&got[i], &want[i], sizeof got[i]) != 0) {
            if (bad == 0)
                fprintf(stderr, "  first difference at %zu (%g, %g, %g): grid %.9g batch %.9g\n",
                        i, (double)x[i], (double)y[i], (double)z[i], (double)got[i],
                        (double)want[i]);
            bad++;
        }
    for (size_t i = n; i < n + 8; i++)
        CHECK(got[i] == 12345.0f);
    free(x), free(y), free(z), free(want), free(got);
    return bad;
}

static void run_all(wisp_context *ctx, const char *level)
{
    for (int basis = 0; basis <= WISP_NOISE_WORLEY_F2F1; basis++)
        for (int fractal = 0; fractal <= WISP_FRACTAL_TURBULENCE_ROTATED; fractal++)
            for (size_t p = 0; p < sizeof param_sets / sizeof param_sets[0]; p++) {
                wisp_noise_desc d;
                wisp_noise_desc_default(&d);
                d.basis = (wisp_noise_basis)basis;
                d.fractal = (wisp_noise_fractal)fractal;
                d.seed = 1234567u + (uint32_t)p;
                d.octaves = param_sets[p].octaves;
                d.lacunarity = param_sets[p].lacunarity;
                d.gain = param_sets[p].gain;
                wisp_noise *nz = NULL;
                CHECK_OK(ctx, wisp_noise_create(ctx, &d, &nz));
                if (!nz)
                    continue;
                for (size_t b = 0; b < sizeof boxes / sizeof boxes[0]; b++) {
                    size_t bad = compare(nz, &boxes[b]);
                    if (bad)
                        fprintf(stderr,
                                "grid != batch (%s): basis %d fractal %d params %zu box %zu: "
                                "%zu values\n",
                                level, basis, fractal, p, b, bad);
                    CHECK(bad == 0);
                }
                wisp_noise_destroy(nz);
            }
}

int main(void)
{
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK)
        return 1;
    unsetenv("WISP_NOISE_SIMD");
    run_all(ctx, "best kernels");
    setenv("WISP_NOISE_SIMD", "0", 1); /* read when the tables are built */
    run_all(ctx, "portable kernels");
    unsetenv("WISP_NOISE_SIMD");

    /* invalid arguments: a status and nothing written */
    wisp_noise_desc d;
    wisp_noise_desc_default(&d);
    wisp_noise *nz = NULL;
    CHECK_OK(ctx, wisp_noise_create(ctx, &d, &nz));
    const float o[3] = {0, 0, 0}, s[3] = {1, 1, 1};
    float out[4] = {7, 7, 7, 7};
    CHECK(wisp_noise_eval_grid(NULL, o, s, 2, 2, 1, out) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_noise_eval_grid(nz, NULL, s, 2, 2, 1, out) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_noise_eval_grid(nz, o, NULL, 2, 2, 1, out) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_noise_eval_grid(nz, o, s, 2, 2, 1, NULL) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_noise_eval_grid(nz, o, s, SIZE_MAX / 2, 3, 1, out) ==
          WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_noise_eval_grid(nz, o, s, 2, SIZE_MAX / 4, 8, out) ==
          WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_noise_eval_grid(nz, o, s, 0, 5, 5, out) == WISP_STATUS_OK); /* empty box */
    CHECK(out[0] == 7 && out[1] == 7 && out[2] == 7 && out[3] == 7);
    wisp_noise_destroy(nz);
    wisp_context_destroy(ctx);
    return check_summary();
}
