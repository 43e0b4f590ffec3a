/* test_pov_export.c: wisp_export_pov through the public API: option
 * defaults and validation, file names (frames), the half-voxel placement of
 * a baked grid read back from the .pov text (POVRAY.md 2: interpolate 1's
 * sample k sits at k/N of the cube, which must be wisp's voxel centre), the
 * df3 contents against wisp_bake, and cancellation leaving no files. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "grid.h"
#include "pov_export.h"
#include "wisp/wisp.h"

static const char *SCENE =
    "{\"image\": {\"width\": 40, \"height\": 30},"
    " \"camera\": {\"type\": \"orthographic\", \"position\": [0, -5, 0], \"look_at\": [0, 0, 0],"
    "  \"width\": 3},"
    " \"lights\": [],"
    " \"volumes\": [{\"name\": \"puff\", \"model\": \"gas\", \"params\": {\"density\": 2, \"seed\": 1},"
    "  \"bounds\": {\"min\": [-1, -0.5, -0.25], \"max\": [1, 0.5, 0.25]},"
    "  \"optics\": {\"absorption\": 0.5, \"scattering\": 0}}]}";

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    if (b)
        b[n] = 0;
    fclose(f);
    return b;
}

static int count_files(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)))
        if (e->d_name[0] != '.')
            n++;
    if (d)
        closedir(d);
    return n;
}

static bool cancel_at_half(void *user, double done)
{
    (void)user;
    return done < 0.5;
}

int main(void)
{
    wisp_context *ctx = NULL;
    CHECK_OK(ctx, wisp_context_create(&ctx));
    wisp_context_set_threads(ctx, 2);

    wisp_pov_options opt;
    wisp_pov_options_default(&opt);
    CHECK(opt.res == 64 && opt.bits == 16 && opt.frame == -1 && opt.time == 0.0);
    CHECK(opt.width == 0 && opt.height == 0);

    /* Grid size: res voxels along the longest side, the rest in proportion. */
    size_t n[3];
    const double lo[3] = {-1, -0.5, -0.25}, hi[3] = {1, 0.5, 0.25};
    grid_dims_for_res(lo, hi, 10, n);
    CHECK(n[0] == 10 && n[1] == 5 && n[2] == 3);

    wisp_scene *scene = NULL;
    CHECK_OK(ctx, wisp_scene_parse(ctx, SCENE, NULL, "test.json", &scene));
    if (!scene)
        return check_summary();

    char dir[] = "/tmp/wisp-pov-export-XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char pov[256], df3[256];
    snprintf(pov, sizeof pov, "%s/scene.pov", dir);

    /* Bad options name themselves. */
    opt.bits = 12;
    CHECK(wisp_export_pov(scene, pov, &opt, NULL, NULL) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "bits") != NULL);
    wisp_pov_options_default(&opt);
    opt.frame = 10000;
    CHECK(wisp_export_pov(scene, pov, &opt, NULL, NULL) == WISP_STATUS_INVALID_ARGUMENT);
    opt.frame = -1;
    opt.res = 0;
    CHECK(wisp_export_pov(scene, pov, &opt, NULL, NULL) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(count_files(dir) == 0);

    /* Cancelled half way: nothing written. */
    wisp_pov_options_default(&opt);
    opt.res = 20;
    CHECK(wisp_export_pov(scene, pov, &opt, cancel_at_half, NULL) == WISP_STATUS_CANCELLED);
    CHECK(count_files(dir) == 0);

    /* Frame 7: the df3 name carries _0007. */
    opt.frame = 7;
    CHECK_OK(ctx, wisp_export_pov(scene, pov, &opt, NULL, NULL));
    snprintf(df3, sizeof df3, "%s/scene_puff_0007.df3", dir);
    CHECK(access(df3, R_OK) == 0);
    CHECK(count_files(dir) == 2);

    /* The df3 is the bake: the voxel-centre grid of wisp_bake, padded by 2,
     * with the largest integer standing for the grid's maximum. */
    wisp_grid *exported = NULL, *baked = NULL;
    CHECK_OK(ctx, wisp_grid_read_df3(ctx, df3, &exported));
    CHECK_OK(ctx, wisp_bake(wisp_scene_volume(scene, 0), 20, 10, 5, 0.0, NULL, NULL, &baked));
    if (exported && baked) {
        size_t d[3];
        wisp_grid_dims(exported, d);
        CHECK(d[0] == 24 && d[1] == 14 && d[2] == 9);
        const float *e = wisp_grid_data_const(exported), *b = wisp_grid_data_const(baked);
        float bmax = 0.0f;
        for (size_t i = 0; i < 20 * 10 * 5; i++)
            bmax = b[i] > bmax ? b[i] : bmax;
        double worst = 0.0, pad_sum = 0.0;
        for (size_t z = 0; z < d[2]; z++)
            for (size_t y = 0; y < d[1]; y++)
                for (size_t x = 0; x < d[0]; x++) {
                    float v = e[x + d[0] * (y + d[1] * z)];
                    if (x < 2 || y < 2 || z < 2 || x >= 22 || y >= 12 || z >= 7) {
                        pad_sum += v;
                        continue;
                    }
                    double want = b[(x - 2) + 20 * ((y - 2) + 10 * (z - 2))] / bmax;
                    double err = fabs(v - want);
                    worst = err > worst ? err : worst;
                }
        CHECK(pad_sum == 0.0);
        CHECK(worst <= 0.5 / 65535.0 + 1e-7); /* 16-bit rounding */
        CHECK(bmax > 0.0f);

        /* The .pov: the density cube's scale and shift put POV-Ray's sample
         * 2 + i (at (2 + i)/N of the cube) on voxel centre (i + 0.5)/n of
         * the box, per axis (the .pov writes <x, z, y>). */
        char *text = slurp(pov);
        CHECK(text != NULL);
        const char *at = text ? strstr(text, "interpolate 1") : NULL;
        double sc[3] = {0}, tr[3] = {0};
        const char *ps = at ? strstr(at, "        scale <") : NULL;
        const char *pt = at ? strstr(at, "        translate <") : NULL;
        CHECK(ps && pt && sscanf(ps, " scale <%lf, %lf, %lf>", &sc[0], &sc[2], &sc[1]) == 3 &&
              sscanf(pt, " translate <%lf, %lf, %lf>", &tr[0], &tr[2], &tr[1]) == 3);
        const size_t nn[3] = {20, 10, 5}, NN[3] = {24, 14, 9};
        for (int a = 0; a < 3; a++) {
            for (size_t i = 0; i < nn[a]; i += nn[a] - 1) {
                double pov_sample = (double)(i + 2) / (double)NN[a] * sc[a] + tr[a];
                CHECK_NEAR(pov_sample, ((double)i + 0.5) / (double)nn[a], 1e-8);
            }
        }
        /* absorption = wisp's 0.5 times the scale (the grid maximum). */
        const char *pa = text ? strstr(text, "absorption rgb ") : NULL;
        double absorb = 0.0;
        CHECK(pa && sscanf(pa, "absorption rgb %lf", &absorb) == 1);
        CHECK_NEAR(absorb, 0.5 * bmax, 1e-6 * bmax);
        free(text);
    }
    wisp_grid_destroy(exported);
    wisp_grid_destroy(baked);

    /* Without a frame: no suffix. */
    opt.frame = -1;
    CHECK_OK(ctx, wisp_export_pov(scene, pov, &opt, NULL, NULL));
    snprintf(df3, sizeof df3, "%s/scene_puff.df3", dir);
    CHECK(access(df3, R_OK) == 0);
    CHECK(count_files(dir) == 3);

    /* Clean up. */
    remove(df3);
    snprintf(df3, sizeof df3, "%s/scene_puff_0007.df3", dir);
    remove(df3);
    remove(pov);
    rmdir(dir);
    wisp_scene_destroy(scene);
    wisp_context_destroy(ctx);
    return check_summary();
}
