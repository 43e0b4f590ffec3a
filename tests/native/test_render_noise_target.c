/* test_render_noise_target.c: march.noise_target takes as many samples
 * as a pixel needs for its relative standard error to be the target, and
 * keeps the image bit-identical for any thread count.
 *
 * A sunlit heterogeneous cloud filling most of the frame, rendered by the
 * path integrator with a target of 10% and at most 1024 samples a pixel
 * (render.c: a 32-sample pilot measures each pixel's spread and fixes how
 * many further samples make its value):
 * - the noise measured between two seeds, per pixel |a - b| / sqrt(2)
 *   over the pair's mean (an estimate of each render's relative standard
 *   error), has a root mean square over the pixels the cloud covers of at
 *   most 1.25 times the target: the pilot's variance from 32 samples of a
 *   skewed path distribution is more often low than high, so some pixels
 *   take too few samples (measured 1.04 times the target; with a 16-sample
 *   pilot 1.37 at a target of 5%, which is why the pilot is 32);
 * - the render takes fewer camera rays than width x height x spp (the
 *   count from wisp_render_with_stats; measured 10%);
 * - the image mean agrees with a render taking every sample within 4
 *   standard errors of the difference (from the per-pixel variances the
 *   two seeds measure): the pilot is left out of the pixel's value, so the
 *   count does not depend on the samples averaged and the mean is unbiased;
 * - seed 1 at 1 and 2 threads gives the same bits and the same count;
 * - a tighter target (3%) takes more camera rays than 10%. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "render_util.h"

#define W 32
#define H 20
#define SPP 1024
#define TARGET 0.1

static const char *scene_fmt =
    "{\"camera\": {\"position\": [0, -6, 0.5], \"look_at\": [0, 0, 0], \"fov\": 24},"
    " \"image\": {\"width\": %d, \"height\": %d},"
    " \"background\": [0.2, 0.3, 0.5], \"ambient\": 0,"
    " \"lights\": [{\"type\": \"directional\", \"direction\": [0.4, 0.6, -0.5], \"color\": [1, 1, 1]}],"
    " \"volumes\": [{\"model\": \"cloud\", \"bounds\": {\"min\": [-1.5, -1, -1], \"max\": [1.5, 1, 1]},"
    "   \"params\": {\"density\": 6}, \"optics\": {\"absorption\": 0.02, \"scattering\": 1,"
    "   \"phase\": {\"type\": \"hg\", \"g\": 0.3}}}],"
    " \"march\": {\"integrator\": \"path\", \"max_bounces\": 64, \"seed\": %d%s}}";

static wisp_image *render(wisp_context *ctx, int seed, const char *target, uint64_t *rays)
{
    char json[2048];
    snprintf(json, sizeof json, scene_fmt, W, H, seed, target);
    wisp_scene *s = ru_scene(ctx, json);
    if (!s)
        return NULL;
    wisp_render_options opt;
    wisp_render_options_default(&opt);
    opt.spp = SPP;
    wisp_render_stats st = {.size = sizeof st};
    wisp_image *im = NULL;
    if (wisp_render_with_stats(s, &opt, NULL, NULL, &im, &st) != WISP_STATUS_OK) {
        fprintf(stderr, "render failed: %s\n", wisp_context_last_error(ctx));
        check_failed++;
    }
    *rays = st.camera_rays;
    wisp_scene_destroy(s);
    return im;
}

static double grey(const wisp_image *im, size_t k)
{
    const float *p = wisp_image_pixels_const(im) + 3 * k;
    return ((double)p[0] + p[1] + p[2]) / 3.0;
}

int main(void)
{
    wisp_context *ctx;
    CHECK_OK(ctx, wisp_context_create(&ctx));
    if (getenv("WISP_SANITIZED")) {
        printf("skipped under the sanitizers: 2 to 6 million path samples\n");
        wisp_context_destroy(ctx);
        return 0;
    }
    wisp_context_set_threads(ctx, 2);
    const char *t5 = ", \"noise_target\": 0.1";
    uint64_t r1, r2, rf1, rf2, r1t, rtight;
    wisp_image *a = render(ctx, 1, t5, &r1), *b = render(ctx, 2, t5, &r2);
    wisp_image *fa = render(ctx, 1, "", &rf1), *fb = render(ctx, 2, "", &rf2);
    wisp_context_set_threads(ctx, 1);
    wisp_image *a1 = render(ctx, 1, t5, &r1t);
    wisp_context_set_threads(ctx, 2);
    wisp_image *tight = render(ctx, 1, ", \"noise_target\": 0.03", &rtight);
    CHECK(a && b && fa && fb && a1 && tight);
    if (a && b && fa && fb && a1 && tight) {
        size_t n = (size_t)W * H, cloud = 0;
        double ss = 0, mean_t = 0, mean_f = 0, vt = 0, vf = 0;
        for (size_t k = 0; k < n; k++) {
            double ga = grey(a, k), gb = grey(b, k), m = 0.5 * (ga + gb);
            mean_t += m;
            mean_f += 0.5 * (grey(fa, k) + grey(fb, k));
            /* each pixel's variance in one render: (a - b)^2 / 2 */
            vt += 0.5 * (ga - gb) * (ga - gb);
            vf += 0.5 * (grey(fa, k) - grey(fb, k)) * (grey(fa, k) - grey(fb, k));
            /* pixels of the background alone have no noise; the cloud's do */
            if (fabs(grey(fa, k) - grey(fb, k)) > 0) {
                double e = (ga - gb) / (sqrt(2.0) * m);
                ss += e * e;
                cloud++;
            }
        }
        mean_t /= (double)n;
        mean_f /= (double)n;
        double rms = sqrt(ss / (double)(cloud ? cloud : 1));
        /* the standard error of the difference of the two pairs' image
         * means: pixels are independent, so one render's image mean has
         * variance sum(var_k) / n^2, and each side averages two renders */
        double se = sqrt((vt + vf) / 2.0) / (double)n;
        uint64_t full = (uint64_t)W * H * SPP;
        printf("target %.2f: rms relative noise over %zu cloud pixels %.4f (bound %.4f); camera rays "
               "%llu and %llu of %llu (%.1f%%); target 0.03: %llu\n",
               TARGET, cloud, rms, 1.25 * TARGET, (unsigned long long)r1, (unsigned long long)r2,
               (unsigned long long)full, 100.0 * (double)r1 / (double)full, (unsigned long long)rtight);
        printf("image mean: target %.5f, every sample %.5f, difference %.5f (bound 4 x %.5f)\n", mean_t,
               mean_f, mean_t - mean_f, se);
        CHECK(cloud > n / 4);
        CHECK(rms <= 1.25 * TARGET);
        CHECK(r1 < full && r2 < full);
        CHECK(rf1 == full);
        CHECK(rtight > r1);
        CHECK(fabs(mean_t - mean_f) <= 4 * se);
        CHECK(r1t == r1);
        CHECK(memcmp(wisp_image_pixels_const(a), wisp_image_pixels_const(a1), n * 3 * sizeof(float)) == 0);
    }
    wisp_image_destroy(a);
    wisp_image_destroy(b);
    wisp_image_destroy(fa);
    wisp_image_destroy(fb);
    wisp_image_destroy(a1);
    wisp_image_destroy(tight);
    wisp_context_destroy(ctx);
    return check_summary();
}
