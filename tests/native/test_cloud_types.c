/* test_cloud_types.c: the cloud-shape generator, through a scene's
 * "shape": {"generate": TYPE, "seed": S} at the type's default size, baked
 * over the bounds the scene gives it (64 voxels across, voxels about
 * cubic).  For every type and seeds 1-3:
 * - the same seed gives the same primitives and the same bake, bit for bit;
 * - another seed gives another cloud: over each cloud's own bounds (fitted
 *   to it, so a rescaled twin would bake to the same voxels) at least 30%
 *   of the cloudy voxels of the two differ;
 * - width / height (the extents of the cloudy voxels, the wider horizontal
 *   axis) and the height profile fall in the ranges docs/models.md states
 *   for the type (the table `want` below);
 * - the base is flat: every thick column (at least a quarter of the
 *   thickest column's density sum) whose cloud starts in the lower quarter
 *   of the cloud's height (not under an anvil) starts at the first or
 *   second voxel above the base plane (flat within one voxel), but for at
 *   most 1 in 100 (isolated columns where the noise opens a hole at the
 *   base).
 * The profile is the mass centroid's height over the cloud's height (zc)
 * and the largest cloudy area in the top quarter of the height over the
 * largest at any height (top), which tells an anvil (top near the widest)
 * from a dome. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "wisp/wisp.h"

static wisp_context *ctx;

typedef struct want {
    const char *type;
    double wh_lo, wh_hi;   /* width / height */
    double zc_lo, zc_hi;   /* centroid height / height */
    double top_lo, top_hi; /* area at 0.9 h / largest area */
} want;

static const want wants[] = {
    {"cumulus_humilis", 2.0, 5.0, 0.2, 0.5, 0.0, 0.5},
    {"cumulus_mediocris", 0.8, 2.0, 0.2, 0.5, 0.0, 0.5},
    {"cumulus_congestus", 0.5, 1.1, 0.2, 0.5, 0.0, 0.5},
    {"stratocumulus", 6.0, 40.0, 0.2, 0.6, 0.0, 0.8},
    {"altocumulus", 6.0, 40.0, 0.2, 0.6, 0.0, 0.8},
    {"cumulonimbus", 0.7, 1.6, 0.4, 0.8, 0.5, 1.0},
};

typedef struct baked {
    wisp_grid *g;
    size_t n[3];
    double mn[3], mx[3], base_z;
} baked;

static int bake_type(const char *type, int seed, const size_t *dims, baked *b)
{
    char json[512];
    snprintf(json, sizeof json,
             "{\"volumes\": [{\"name\": \"c\", \"model\": \"cloud\", \"shape\": {\"generate\": \"%s\", "
             "\"seed\": %d, \"center\": [100, -50, 800]}}]}",
             type, seed);
    wisp_scene *s = NULL;
    memset(b, 0, sizeof *b);
    CHECK_OK(ctx, wisp_scene_parse(ctx, json, NULL, "cloud_types", &s));
    if (!s)
        return 0;
    const wisp_volume *v = wisp_scene_volume(s, 0);
    wisp_volume_get_bounds(v, b->mn, b->mx);
    double base = 0;
    CHECK_OK(ctx, wisp_volume_get_param(v, "base", &base));
    b->base_z = b->mn[2] + base * (b->mx[2] - b->mn[2]);
    CHECK_NEAR(b->base_z, 800.0, 1e-3 * (b->mx[2] - b->mn[2]));
    double w = b->mx[0] - b->mn[0], d = b->mx[1] - b->mn[1], h = b->mx[2] - b->mn[2];
    double vox = (w > d ? w : d) / 64.0;
    b->n[0] = (size_t)(w / vox + 0.5);
    b->n[1] = (size_t)(d / vox + 0.5);
    b->n[2] = (size_t)(h / vox + 0.5);
    if (b->n[2] < 24)
        b->n[2] = 24;
    if (dims)
        memcpy(b->n, dims, sizeof b->n);
    CHECK_OK(ctx, wisp_bake(v, b->n[0], b->n[1], b->n[2], 0.0, NULL, NULL, &b->g));
    wisp_scene_destroy(s);
    return b->g != NULL;
}

static void measure(const want *wt, const baked *b, int seed)
{
    const size_t nx = b->n[0], ny = b->n[1], nz = b->n[2];
    const float *a = wisp_grid_data_const(b->g);
    const double hx = (b->mx[0] - b->mn[0]) / nx, hy = (b->mx[1] - b->mn[1]) / ny,
                 hz = (b->mx[2] - b->mn[2]) / nz;
    size_t lo[3] = {nx, ny, nz}, hi[3] = {0, 0, 0};
    double mass = 0, mz = 0;
    size_t *area = calloc(nz, sizeof *area);
    double *col = calloc(nx * ny, sizeof *col);
    for (size_t k = 0; k < nz; k++)
        for (size_t j = 0; j < ny; j++)
            for (size_t i = 0; i < nx; i++) {
                float d = a[(k * ny + j) * nx + i];
                if (!(d > 0.0f))
                    continue;
                size_t c[3] = {i, j, k};
                for (int q = 0; q < 3; q++) {
                    lo[q] = c[q] < lo[q] ? c[q] : lo[q];
                    hi[q] = c[q] > hi[q] ? c[q] : hi[q];
                }
                mass += d;
                mz += d * (b->mn[2] + (k + 0.5) * hz);
                area[k]++;
                col[j * nx + i] += d;
            }
    CHECK(mass > 0);
    if (!(mass > 0)) {
        free(area);
        free(col);
        return;
    }
    const double width = fmax((hi[0] - lo[0] + 1) * hx, (hi[1] - lo[1] + 1) * hy);
    const double height = (hi[2] - lo[2] + 1) * hz;
    const double zlo = b->mn[2] + lo[2] * hz;
    const double zc = (mz / mass - zlo) / height;
    size_t amax = 0;
    for (size_t k = 0; k < nz; k++)
        amax = area[k] > amax ? area[k] : amax;
    size_t atop = 0;
    for (size_t k = lo[2] + (size_t)(0.75 * (hi[2] - lo[2] + 1)); k <= hi[2]; k++)
        atop = area[k] > atop ? area[k] : atop;
    const double top = (double)atop / (double)amax;
    /* flat base: every thick column (at least a quarter of the thickest
     * column's density sum) whose cloud starts in the lower quarter of the
     * cloud (not under an anvil) starts at the first or second voxel above
     * the base plane: flat within one voxel of the lowest possible */
    const double zfirst = b->mn[2] + (floor((b->base_z - b->mn[2]) / hz - 0.5) + 1.5) * hz;
    double cmax = 0;
    for (size_t c = 0; c < nx * ny; c++)
        cmax = col[c] > cmax ? col[c] : cmax;
    size_t cols = 0, off = 0;
    double worst = 0;
    for (size_t j = 0; j < ny; j++)
        for (size_t i = 0; i < nx; i++) {
            if (col[j * nx + i] < 0.25 * cmax)
                continue;
            for (size_t k = 0; k < nz; k++)
                if (a[(k * ny + j) * nx + i] > 0.0f) {
                    double zk = b->mn[2] + (k + 0.5) * hz;
                    if (zk - b->base_z > 0.25 * height)
                        break;
                    cols++;
                    worst = fmax(worst, (zk - zfirst) / hz);
                    off += !(zk >= zfirst - 1e-6 * hz && zk <= zfirst + hz * (1 + 1e-6));
                    break;
                }
        }
    printf("%-18s seed %d: %zu x %zu x %zu voxels, w/h %.2f, zc %.2f, top %.2f, base: %zu columns, "
           "%zu start higher, the highest %.2f voxels above the first\n",
           wt->type, seed, nx, ny, nz, width / height, zc, top, cols, off, worst);
    CHECK(width / height >= wt->wh_lo && width / height <= wt->wh_hi);
    CHECK(zc >= wt->zc_lo && zc <= wt->zc_hi);
    CHECK(top >= wt->top_lo && top <= wt->top_hi);
    CHECK(cols > 0 && off <= cols / 100);
    free(area);
    free(col);
}

static void test_type(const want *wt)
{
    baked b[3];
    for (int s = 0; s < 3; s++) {
        /* the primitives: twice the same */
        size_t n1 = 0, n2 = 0;
        wisp_cloud_type_info info = {.size = sizeof info};
        size_t ti = 0;
        while (ti < wisp_cloud_type_count() && wisp_cloud_type_get_info(ti, &info) == WISP_STATUS_OK &&
               strcmp(info.name, wt->type))
            ti++;
        CHECK(ti < wisp_cloud_type_count());
        wisp_primitive p1[256], p2[256];
        memset(p1, 0, sizeof p1);
        memset(p2, 0, sizeof p2);
        CHECK_OK(ctx, wisp_cloud_generate(wt->type, (uint32_t)(s + 1), info.default_size, NULL, p1, 256, &n1));
        CHECK_OK(ctx, wisp_cloud_generate(wt->type, (uint32_t)(s + 1), info.default_size, NULL, p2, 256, &n2));
        CHECK(n1 == n2 && n1 > 0 && n1 <= 256 && memcmp(p1, p2, sizeof p1) == 0);
        if (!bake_type(wt->type, s + 1, s ? b[0].n : NULL, &b[s]))
            continue;
        measure(wt, &b[s], s + 1);
    }
    /* the bake again: the same bits */
    baked again;
    if (b[0].g && bake_type(wt->type, 1, b[0].n, &again)) {
        size_t n = b[0].n[0] * b[0].n[1] * b[0].n[2];
        CHECK(memcmp(wisp_grid_data_const(b[0].g), wisp_grid_data_const(again.g), n * sizeof(float)) == 0);
        wisp_grid_destroy(again.g);
    }
    for (int s = 1; s < 3; s++) {
        if (!b[0].g || !b[s].g)
            continue;
        const float *x = wisp_grid_data_const(b[0].g), *y = wisp_grid_data_const(b[s].g);
        size_t n = b[0].n[0] * b[0].n[1] * b[0].n[2], either = 0, one = 0;
        for (size_t i = 0; i < n; i++) {
            int cx = x[i] > 0.0f, cy = y[i] > 0.0f;
            either += cx | cy;
            one += cx ^ cy;
        }
        printf("%-18s seeds 1, %d: %.0f%% of the cloudy voxels differ\n", wt->type, s + 1,
               100.0 * one / (double)either);
        CHECK(one >= 0.3 * either);
    }
    for (int s = 0; s < 3; s++)
        wisp_grid_destroy(b[s].g);
}

static void test_bad(void)
{
    const double good[3] = {100, 100, 50}, bad[3] = {100, 0, 50};
    size_t n = 0;
    CHECK(wisp_cloud_generate("cumulus_tallus", 1, good, NULL, NULL, 0, &n) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_cloud_generate("altocumulus", 1, bad, NULL, NULL, 0, &n) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK_OK(ctx, wisp_cloud_generate("cumulus_humilis", 1, good, NULL, NULL, 0, &n));
    CHECK(n > 0);
}

/* The look a generated shape is rendered with: the closed form from the
 * type's billow (docs/models.md: b = billow h, frequency 2 / b,
 * displacement 0.3 b, density 30 / b; to 1e-12 relative, a few roundings
 * of doubles), and a scene file's generated cloud gets exactly those and
 * the base wisp_cloud_type_base gives for its bounds. */
static void test_look(void)
{
    double f = 0, d = 0, rho = 0;
    CHECK_OK(ctx, wisp_cloud_type_params("cumulus_humilis", NULL, &f, &d, &rho));
    /* 1200 x 1200 x 400 m, billow 0.6: b = 240 m */
    CHECK_NEAR(f, 2.0 / 240.0, 1e-12 * f);
    CHECK_NEAR(d, 72.0, 1e-12 * d);
    CHECK_NEAR(rho, 0.125, 1e-12 * rho);
    const double size[3] = {500, 300, 2000};
    CHECK_OK(ctx, wisp_cloud_type_params("cumulonimbus", size, &f, NULL, &rho));
    CHECK_NEAR(f, 2.0 / 200.0, 1e-12 * f); /* billow 0.1 of 2000 m */
    CHECK_NEAR(rho, 30.0 / 200.0, 1e-12 * rho);
    const double bad[3] = {100, 100, 0};
    CHECK(wisp_cloud_type_params("cumulus_tallus", NULL, &f, &d, &rho) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_cloud_type_params("altocumulus", bad, &f, &d, &rho) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_cloud_type_base(5.0, 0.0, 20.0) == 0.25);
    CHECK(wisp_cloud_type_base(-1.0, 0.0, 20.0) == 0.0);
    CHECK(wisp_cloud_type_base(20.0, 0.0, 20.0) == 0.0);
    CHECK(wisp_cloud_type_base(1.0, 2.0, 2.0) == 0.0);

    const char *json = "{\"volumes\": [{\"name\": \"c\", \"model\": \"cloud\", \"shape\": "
                       "{\"generate\": \"stratocumulus\", \"seed\": 7, \"size\": [900, 800, 300], "
                       "\"center\": [0, 0, 40]}}]}";
    wisp_scene *s = NULL;
    CHECK_OK(ctx, wisp_scene_parse(ctx, json, NULL, "look", &s));
    if (!s)
        return;
    const wisp_volume *v = wisp_scene_volume(s, 0);
    const double sz[3] = {900, 800, 300};
    CHECK_OK(ctx, wisp_cloud_type_params("stratocumulus", sz, &f, &d, &rho));
    double got[4] = {0}, mn[3], mx[3];
    CHECK_OK(ctx, wisp_volume_get_param(v, "frequency", &got[0]));
    CHECK_OK(ctx, wisp_volume_get_param(v, "displacement", &got[1]));
    CHECK_OK(ctx, wisp_volume_get_param(v, "density", &got[2]));
    CHECK_OK(ctx, wisp_volume_get_param(v, "base", &got[3]));
    wisp_volume_get_bounds(v, mn, mx);
    CHECK(got[0] == f && got[1] == d && got[2] == rho);
    CHECK(got[3] == wisp_cloud_type_base(40.0, mn[2], mx[2]) && got[3] > 0.0);
    wisp_scene_destroy(s);
}

int main(void)
{
    wisp_context_create(&ctx);
    CHECK(wisp_cloud_type_count() == sizeof wants / sizeof wants[0]);
    for (size_t i = 0; i < sizeof wants / sizeof wants[0]; i++)
        test_type(&wants[i]);
    test_bad();
    test_look();
    wisp_context_destroy(ctx);
    return check_summary();
}
