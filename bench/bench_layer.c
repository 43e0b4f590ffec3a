/* bench_layer.c: a 10 km x 10 km cloud layer (coverage 0.3, base 1500 m,
 * top 4000 m) rendered at 160 x 90 from below the base, with empty-space
 * skipping on and off ("march.skip"), the other settings equal.  Prints
 * for each the density reads (wisp_render_stats.density_samples, the same
 * count for any thread count and load) and the median wall time of 5
 * renders, and the ratios off / on, which are the figures to read on a
 * shared machine (bench/README.md).  The images must agree (mean absolute
 * difference printed): skipping only steps over boxes whose density bound
 * is 0.
 *
 *   bench_layer [runs]          (default 5) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wisp/wisp.h"

static const char *scene_fmt =
    "{\"camera\": {\"type\": \"perspective\", \"position\": [0, -6000, 300], \"look_at\": [0, 0, 2600], "
    "\"fov\": 70},"
    " \"image\": {\"width\": 160, \"height\": 90, \"spp\": 1},"
    " \"background\": [0.3, 0.42, 0.68],"
    " \"lights\": [{\"type\": \"directional\", \"direction\": [-0.8, 0.4, -0.45], \"color\": [3, 3, 3]}],"
    " \"volumes\": [{\"name\": \"sky\", \"model\": \"cloud_layer\","
    "   \"bounds\": {\"min\": [-5000, -5000, 1500], \"max\": [5000, 5000, 4000]},"
    "   \"params\": {\"coverage\": 0.3, \"seed\": 3, \"density\": 0.02}}],"
    " \"march\": {\"integrator\": \"exact\", \"skip\": %s, \"shadows\": \"rays\"}}";

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 5;
    if (runs < 1 || runs > 100)
        runs = 5;
    wisp_context *ctx;
    if (wisp_context_create(&ctx))
        return 1;
    wisp_scene *sc[2];
    char json[2048];
    for (int s = 0; s < 2; s++) {
        snprintf(json, sizeof json, scene_fmt, s ? "true" : "false");
        if (wisp_scene_parse(ctx, json, NULL, "bench_layer", &sc[s])) {
            fprintf(stderr, "bench_layer: %s\n", wisp_context_last_error(ctx));
            return 1;
        }
    }
    double t[2][100];
    uint64_t reads[2] = {0, 0};
    wisp_image *img[2] = {NULL, NULL};
    for (int r = 0; r < runs; r++)
        for (int s = 0; s < 2; s++) { /* round-robin: off, on, off, on, ... */
            wisp_render_stats st;
            wisp_image *im = NULL;
            if (wisp_render_with_stats(sc[s], NULL, NULL, NULL, &im, &st)) {
                fprintf(stderr, "bench_layer: %s\n", wisp_context_last_error(ctx));
                return 1;
            }
            t[s][r] = st.seconds;
            reads[s] = st.density_samples;
            if (!img[s])
                img[s] = im;
            else
                wisp_image_destroy(im);
        }
    double med[2];
    for (int s = 0; s < 2; s++) {
        qsort(t[s], (size_t)runs, sizeof(double), cmp_double);
        med[s] = t[s][runs / 2];
    }
    const float *a = wisp_image_pixels_const(img[0]), *b = wisp_image_pixels_const(img[1]);
    size_t n = (size_t)wisp_image_width(img[0]) * (size_t)wisp_image_height(img[0]) * 3;
    double mae = 0;
    for (size_t i = 0; i < n; i++)
        mae += a[i] > b[i] ? a[i] - b[i] : b[i] - a[i];
    mae /= (double)n;
    printf("cloud layer 10 km x 10 km, coverage 0.3, 160x90, %d runs, %d threads\n", runs,
           wisp_context_threads(ctx));
    printf("  skip off: %12llu density reads, median %.3f s\n", (unsigned long long)reads[0], med[0]);
    printf("  skip on:  %12llu density reads, median %.3f s\n", (unsigned long long)reads[1], med[1]);
    printf("  off / on: reads %.2fx, time %.2fx; images differ by MAE %.5f\n",
           (double)reads[0] / (double)(reads[1] ? reads[1] : 1), med[0] / med[1], mae);
    for (int s = 0; s < 2; s++) {
        wisp_image_destroy(img[s]);
        wisp_scene_destroy(sc[s]);
    }
    wisp_context_destroy(ctx);
    return 0;
}
