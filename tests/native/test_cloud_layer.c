/* test_cloud_layer.c: the cloud_layer model.  The covered fraction of the
 * area (columns holding any density, on a 96 x 96 grid of columns sampled
 * at 48 heights) is within 0.05 of `coverage` at 0.2, 0.5 and 0.8 for two
 * seeds; a bake is the same bits for 1 and 2 threads, baking or committing
 * (the maps are made in parallel at commit); the seed changes the
 * layer; max_density is 0 only where every sampled point reads 0 (the
 * bound empty-space skipping relies on), and it finds empty boxes in the
 * gaps (skipping sees them); base >= top is refused at commit. */
#include <string.h>

#include "check.h"
#include "density.h"
#include "wisp/wisp.h"

static wisp_context *ctx;

static wisp_volume *layer(double coverage, double seed, double wind)
{
    wisp_volume *v = NULL;
    CHECK_OK(ctx, wisp_volume_create(ctx, "cloud_layer", &v));
    const double mn[3] = {-5000, -5000, 1500}, mx[3] = {5000, 5000, 4000};
    CHECK_OK(ctx, wisp_volume_set_bounds(v, mn, mx, WISP_BOUNDS_BOX));
    CHECK_OK(ctx, wisp_volume_set_param(v, "coverage", coverage));
    CHECK_OK(ctx, wisp_volume_set_param(v, "seed", seed));
    CHECK_OK(ctx, wisp_volume_set_param(v, "wind_x", wind));
    CHECK_OK(ctx, wisp_volume_set_param(v, "map_resolution", 256));
    CHECK_OK(ctx, wisp_volume_commit(v));
    return v;
}

static double covered_fraction(const wisp_volume *v, double t)
{
    enum { N = 96, NZ = 48 };
    size_t covered = 0;
    for (int j = 0; j < N; j++)
        for (int i = 0; i < N; i++) {
            double x = -5000 + 10000 * (i + 0.5) / N, y = -5000 + 10000 * (j + 0.5) / N;
            for (int k = 0; k < NZ; k++)
                if (wisp_volume_density(v, x, y, 1500 + 2500 * (k + 0.5) / NZ, t) > 0.0f) {
                    covered++;
                    break;
                }
        }
    return (double)covered / (N * N);
}

static void test_coverage(void)
{
    const double cov[3] = {0.2, 0.5, 0.8};
    for (int s = 0; s < 2; s++)
        for (int c = 0; c < 3; c++) {
            wisp_volume *v = layer(cov[c], 7 + 11 * s, 10);
            double f = covered_fraction(v, 0.0);
            printf("coverage %.1f seed %d: covered fraction %.4f\n", cov[c], 7 + 11 * s, f);
            CHECK_NEAR(f, cov[c], 0.05);
            if (c == 1) { /* the wind moves the clouds, the maps tile: the fraction holds */
                double f2 = covered_fraction(v, 120.0);
                printf("  after 120 s of 10 m/s wind: %.4f\n", f2);
                CHECK_NEAR(f2, cov[c], 0.05);
            }
            wisp_volume_destroy(v);
        }
}

static void test_threads_and_seed(void)
{
    /* the maps are made with the context's threads at commit: commit
     * under 1 and 2 threads, bake under the other count */
    CHECK_OK(ctx, wisp_context_set_threads(ctx, 2));
    wisp_volume *v2 = layer(0.5, 3, 10);
    CHECK_OK(ctx, wisp_context_set_threads(ctx, 1));
    wisp_volume *v = layer(0.5, 3, 10), *w = layer(0.5, 4, 10);
    const size_t n = 48, voxels = n * n * 24;
    wisp_grid *g[3] = {NULL, NULL, NULL};
    for (int t = 0; t < 2; t++) {
        CHECK_OK(ctx, wisp_context_set_threads(ctx, t + 1));
        CHECK_OK(ctx, wisp_bake(v, n, n, 24, 30.0, NULL, NULL, &g[t]));
    }
    CHECK_OK(ctx, wisp_bake(w, n, n, 24, 30.0, NULL, NULL, &g[2]));
    wisp_grid *g2 = NULL;
    CHECK_OK(ctx, wisp_context_set_threads(ctx, 1));
    CHECK_OK(ctx, wisp_bake(v2, n, n, 24, 30.0, NULL, NULL, &g2));
    if (g[1] && g2)
        CHECK(memcmp(wisp_grid_data_const(g2), wisp_grid_data_const(g[1]), voxels * sizeof(float)) == 0);
    wisp_grid_destroy(g2);
    wisp_volume_destroy(v2);
    if (g[0] && g[1] && g[2]) {
        const float *a = wisp_grid_data_const(g[0]), *b = wisp_grid_data_const(g[2]);
        CHECK(memcmp(a, wisp_grid_data_const(g[1]), voxels * sizeof(float)) == 0);
        size_t nonzero = 0, differ = 0;
        for (size_t i = 0; i < voxels; i++) {
            nonzero += a[i] > 0.0f;
            differ += (a[i] > 0.0f) != (b[i] > 0.0f);
        }
        /* another seed: another sky, most cloudy voxels moved */
        CHECK(nonzero > voxels / 50);
        CHECK(differ > nonzero / 2);
        printf("bake: %zu of %zu voxels cloudy; seed 4 differs in cloudiness at %zu\n", nonzero,
               voxels, differ);
    }
    for (int t = 0; t < 3; t++)
        wisp_grid_destroy(g[t]);
    wisp_volume_destroy(v);
    wisp_volume_destroy(w);
}

/* Boxes of 400 m x 400 m x 250 m over the layer, at t = 0 and 60 s: where
 * max_density says 0, 5^3 points in the box read 0; some boxes are 0. */
static void test_bound(void)
{
    wisp_volume *v = layer(0.3, 5, 15);
    size_t empty = 0, boxes = 0, wrong = 0;
    for (int ti = 0; ti < 2; ti++) {
        float t = 60.0f * ti;
        for (int k = 0; k < 10; k++)
            for (int j = 0; j < 25; j++)
                for (int i = 0; i < 25; i++) {
                    aabb b = {v3(-5000 + 400 * i, -5000 + 400 * j, 1500 + 250 * k),
                              v3(-4600 + 400 * i, -4600 + 400 * j, 1750 + 250 * k)};
                    boxes++;
                    if (v->model->max_density(v, b, t) > 0.0f)
                        continue;
                    empty++;
                    for (int q = 0; q < 125; q++) {
                        vec3 p = v3(b.min.x + 400 * (q % 5) / 4.0f, b.min.y + 400 * (q / 5 % 5) / 4.0f,
                                    b.min.z + 250 * (q / 25) / 4.0f);
                        wrong += wisp_volume_density(v, p.x, p.y, p.z, t) > 0.0f;
                    }
                }
    }
    printf("max_density: %zu of %zu boxes provably empty\n", empty, boxes);
    CHECK(wrong == 0);
    CHECK(empty > boxes / 2); /* coverage 0.3 and heights above the profiles: mostly empty */
    wisp_volume_destroy(v);
}

static void test_base_top(void)
{
    wisp_volume *v = NULL;
    CHECK_OK(ctx, wisp_volume_create(ctx, "cloud_layer", &v));
    CHECK_OK(ctx, wisp_volume_set_param(v, "base", 3000));
    CHECK_OK(ctx, wisp_volume_set_param(v, "top", 3000));
    CHECK(wisp_volume_commit(v) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "not above base") != NULL);
    wisp_volume_destroy(v);
}

int main(void)
{
    wisp_context_create(&ctx);
    test_coverage();
    test_threads_and_seed();
    test_bound();
    test_base_top();
    wisp_context_destroy(ctx);
    return check_summary();
}
