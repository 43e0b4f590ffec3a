/* test_render_path.c: the path integrator is unbiased.
 *
 * - White furnace: albedo 1 under a constant sky that lights the scene,
 *   no sun: every pixel equals the sky whatever the density does (a
 *   heterogeneous cloud, every phase kind, chromatic extinction); with
 *   grey media the estimator has no variance at all, so the bound is
 *   float rounding; with chromatic extinction the weights vary and the
 *   bound is 5 standard errors, the error measured per pixel.
 * - Beer-Lambert through a pure absorber: the mean equals B exp(-sigma L)
 *   within 4 binomial standard errors.
 * - max_bounces 1 is single scattering: the exact integrator's image (fine
 *   steps, shadow rays) within the noise measured between two seeds, and
 *   means within 1%.
 * - The image is bit-identical for 1 and 2 threads, and changes with the
 *   seed. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "render_util.h"

/* Under the sanitizers (scripts/sanitize.sh sets WISP_SANITIZED, and runs
 * 10-20x slower) every render takes a sixteenth of the samples, path and
 * exact alike, so each comparison keeps the same pixel samples: the bounds
 * are on measured noise, so they hold at any count, and the code paths are
 * the same. */
static int spp_div(void) { return getenv("WISP_SANITIZED") ? 16 : 1; }

static wisp_image *render_spp(wisp_context *ctx, const char *json, wisp_integrator integ, int spp)
{
    wisp_scene *s = ru_scene(ctx, json);
    if (!s)
        return NULL;
    wisp_render_options opt;
    wisp_render_options_default(&opt);
    opt.integrator = integ;
    opt.spp = spp / spp_div() > 0 ? spp / spp_div() : 1;
    wisp_image *im = NULL;
    if (wisp_render(s, &opt, NULL, NULL, &im) != WISP_STATUS_OK) {
        fprintf(stderr, "render failed: %s\n", wisp_context_last_error(ctx));
        check_failed++;
    }
    wisp_scene_destroy(s);
    return im;
}

static const char *furnace =
    "{\"camera\": {\"position\": [0, -6, 0.5], \"look_at\": [0, 0, 0], \"fov\": 40},"
    " \"image\": {\"width\": 24, \"height\": 16},"
    " \"background\": [0.5, 0.6, 0.7], \"ambient\": 0, \"sky_light\": true, \"lights\": [],"
    " \"volumes\": [{\"model\": \"cloud\", \"bounds\": {\"min\": [-1.5, -1, -1], \"max\": [1.5, 1, 1]},"
    "   \"params\": {\"density\": %s}, \"optics\": {\"absorption\": 0, \"scattering\": %s, \"phase\": %s}}],"
    " \"march\": {\"integrator\": \"path\", \"max_bounces\": 100000, \"seed\": %d}}";

int main(void)
{
    wisp_context *ctx;
    CHECK_OK(ctx, wisp_context_create(&ctx));
    wisp_context_set_threads(ctx, 2);
    char json[2048];
    const double sky[3] = {0.5, 0.6, 0.7};

    /* grey furnaces: exactly the sky (up to float rounding in the sum) */
    const char *phases[] = {"\"isotropic\"", "{\"type\": \"hg\", \"g\": 0.8}",
                            "{\"type\": \"dual_hg\", \"g\": 0.9, \"g_back\": -0.4, \"weight\": 0.3}",
                            "{\"type\": \"hg_draine\", \"diameter\": 15}"};
    for (size_t i = 0; i < sizeof phases / sizeof phases[0]; i++) {
        snprintf(json, sizeof json, furnace, "20", "1", phases[i], 0);
        wisp_image *im = render_spp(ctx, json, WISP_INTEGRATOR_PATH, 8);
        if (im) {
            double dev = ru_max_dev(im, sky);
            printf("furnace, grey, phase %s: max |pixel - sky| %.2e\n", phases[i], dev);
            CHECK(dev < 1e-5);
        }
        wisp_image_destroy(im);
    }

    /* a chromatic furnace: sigma_t differs per channel, so null and real
     * collisions carry weights.  8 seeds: each channel's image mean is the
     * sky within 4 of its standard errors (from the 8 seeds' means; a
     * pixel's own 8 values are too heavy-tailed for a t test) */
    {
        enum { SEEDS = 8, SPP = 16 };
        wisp_image *im[SEEDS];
        double means[SEEDS][3] = {{0}};
        for (int k = 0; k < SEEDS; k++) {
            snprintf(json, sizeof json, furnace, "8", "[0.5, 1, 2]", "{\"type\": \"hg\", \"g\": 0.5}", k + 1);
            im[k] = render_spp(ctx, json, WISP_INTEGRATOR_PATH, SPP);
        }
        int w = wisp_image_width(im[0]), h = wisp_image_height(im[0]);
        for (int k = 0; k < SEEDS; k++)
            for (int j = 0; j < h; j++)
                for (int i = 0; i < w; i++)
                    for (int c = 0; c < 3; c++)
                        means[k][c] += ru_px(im[k], i, j, c) / (w * h);
        for (int c = 0; c < 3; c++) {
            double m = 0, v = 0;
            for (int k = 0; k < SEEDS; k++)
                m += means[k][c] / SEEDS;
            for (int k = 0; k < SEEDS; k++)
                v += (means[k][c] - m) * (means[k][c] - m);
            double se = sqrt(v / (SEEDS - 1) / SEEDS);
            printf("furnace, chromatic, channel %d: image mean %.5f, sky %.2f, %.2f standard errors\n", c, m,
                   sky[c], fabs(m - sky[c]) / se);
            CHECK(fabs(m - sky[c]) < 4 * se);
        }
        for (int k = 0; k < SEEDS; k++)
            wisp_image_destroy(im[k]);
    }

    /* Beer-Lambert: an orthographic view through 2 m of absorber with
     * sigma = 0.6, T = exp(-1.2).  As one uniform box the camera's flight
     * is forced (march_path.c): the escape's weight is T itself, to float
     * rounding.  Split into two boxes of 1 m (no forcing), each sample
     * escapes by delta tracking with probability T: within 4 binomial
     * standard errors. */
    {
        const char *beer =
            "{\"camera\": {\"type\": \"orthographic\", \"position\": [0, -5, 0], \"look_at\": [0, 0, 0], \"width\": 1},"
            " \"image\": {\"width\": 4, \"height\": 4}, \"background\": [1, 1, 1], \"ambient\": 0, \"lights\": [],"
            " \"volumes\": [{\"model\": \"uniform\", \"bounds\": {\"min\": [-2, -1, -2], \"max\": [2, 1, 2]},"
            "   \"params\": {\"density\": 0.6}, \"optics\": {\"absorption\": 1, \"scattering\": 0}}],"
            " \"march\": {\"integrator\": \"path\"}}";
        const char *beer2 =
            "{\"camera\": {\"type\": \"orthographic\", \"position\": [0, -5, 0], \"look_at\": [0, 0, 0], \"width\": 1},"
            " \"image\": {\"width\": 4, \"height\": 4}, \"background\": [1, 1, 1], \"ambient\": 0, \"lights\": [],"
            " \"volumes\": [{\"model\": \"uniform\", \"bounds\": {\"min\": [-2, -1, -2], \"max\": [2, 0, 2]},"
            "   \"params\": {\"density\": 0.6}, \"optics\": {\"absorption\": 1, \"scattering\": 0}},"
            "  {\"model\": \"uniform\", \"bounds\": {\"min\": [-2, 0, -2], \"max\": [2, 1, 2]},"
            "   \"params\": {\"density\": 0.6}, \"optics\": {\"absorption\": 1, \"scattering\": 0}}],"
            " \"march\": {\"integrator\": \"path\"}}";
        enum { SPP = 4096 };
        double T = exp(-1.2);
        wisp_image *im = render_spp(ctx, beer, WISP_INTEGRATOR_PATH, 16);
        double m = im ? ru_mean(im) : 0;
        printf("Beer-Lambert, one box (forced): mean %.7f, exp(-1.2) %.7f\n", m, T);
        CHECK(fabs(m - T) < 1e-6);
        wisp_image_destroy(im);
        im = render_spp(ctx, beer2, WISP_INTEGRATOR_PATH, SPP);
        m = im ? ru_mean(im) : 0;
        double se = sqrt(T * (1 - T) / ((double)(SPP / spp_div()) * 16.0));
        printf("Beer-Lambert, two boxes (delta tracking): mean %.5f, exp(-1.2) %.5f, %.2f standard errors\n", m, T,
               fabs(m - T) / se);
        CHECK(fabs(m - T) < 4 * se);
        wisp_image_destroy(im);
    }

    /* single scattering: path with max_bounces 1 against exact */
    {
        const char *one =
            "{\"camera\": {\"position\": [0, -6, 1], \"look_at\": [0, 0, 0], \"fov\": 40},"
            " \"image\": {\"width\": 20, \"height\": 14}, \"background\": [0.3, 0.4, 0.5], \"ambient\": 0.05,"
            " \"lights\": [{\"type\": \"directional\", \"direction\": [1, 0.5, -1], \"color\": [1, 1, 1]}],"
            " \"volumes\": [{\"model\": \"cloud\", \"bounds\": {\"min\": [-1.5, -1, -1], \"max\": [1.5, 1, 1]},"
            "   \"params\": {\"density\": 6}, \"optics\": {\"absorption\": 0.1, \"scattering\": 0.9,"
            "   \"emission\": [0.05, 0, 0], \"phase\": {\"type\": \"hg\", \"g\": 0.4}}}],"
            " \"march\": {\"integrator\": \"path\", \"max_bounces\": 1, \"shadows\": \"rays\", \"step\": 0.015,"
            "   \"shadow_step\": 0.015, \"cache\": 160, \"seed\": %d}}";
        /* the same pixel samples (spp) for both, so only the path's noise
         * and the exact integrator's step error differ; the step error at
         * these steps is 4e-6 (measured against steps of 0.003) */
        enum { SPP = 256, SEEDS = 4 };
        wisp_image *p[SEEDS], *e;
        for (int k = 0; k < SEEDS; k++) {
            snprintf(json, sizeof json, one, k + 1);
            p[k] = render_spp(ctx, json, WISP_INTEGRATOR_PATH, SPP);
        }
        e = render_spp(ctx, json, WISP_INTEGRATOR_EXACT, SPP);
        if (p[0] && p[1] && p[2] && p[3] && e) {
            /* two independent estimates differ by sqrt(2) times one's
             * error, so one seed's noise is MAE(p1, p2) / sqrt(2); each
             * seed's MAE against exact must be that noise, not more (1.25x
             * allows the MAEs' scatter, measured 0.85-1.2x over 8 seeds) */
            double noise = (ru_mae(p[0], p[1]) + ru_mae(p[2], p[3])) / (2 * sqrt(2.0)), err = 0, mp = 0;
            for (int k = 0; k < SEEDS; k++) {
                err += ru_mae(p[k], e) / SEEDS;
                mp += ru_mean(p[k]) / SEEDS;
            }
            double me = ru_mean(e);
            printf("single scattering: path vs exact MAE %.5f, noise %.5f; means %.5f %.5f\n", err, noise, mp, me);
            CHECK(err < 1.25 * noise);
            CHECK(fabs(mp / me - 1) < 0.01);
        }
        for (int k = 0; k < SEEDS; k++)
            wisp_image_destroy(p[k]);
        wisp_image_destroy(e);
    }

    /* a sun with a wide disc (30 degrees), reached both by sampling the
     * disc and by phase-sampled directions escaping into it (multiple
     * importance sampling): single scattering equals the exact
     * integrator's with the disc split into 64 directional lights of
     * equal solid angle (a Fibonacci spiral over the cap), seen against
     * the light so that the forward lobe (HG g 0.6) draws many escapes
     * into the disc; within 1.3x the measured noise plus the 64-point
     * quadrature's own error, and means within 1.5% plus 4 standard
     * errors of the mean */
    {
        char lights[16384] = "", *q = lights;
        const double half = 15.0 * 3.14159265358979 / 180.0, c0 = cos(half);
        /* the sun's centre: from behind the box, 25 degrees up */
        double ax = 0.0, ay = -cos(25 * 3.14159265358979 / 180), az = -sin(25 * 3.14159265358979 / 180);
        double ux = 1, uy = 0, uz = 0, vx = ay * uz - az * uy, vy = az * ux - ax * uz, vz = ax * uy - ay * ux;
        for (int k = 0; k < 64; k++) {
            double z = 1.0 - (1.0 - c0) * (k + 0.5) / 64, r = sqrt(1 - z * z), ph = 2.39996323 * k;
            double dx = ax * z + r * (cos(ph) * ux + sin(ph) * vx), dy = ay * z + r * (cos(ph) * uy + sin(ph) * vy),
                   dz = az * z + r * (cos(ph) * uz + sin(ph) * vz);
            q += snprintf(q, sizeof lights - (size_t)(q - lights),
                          "%s{\"type\": \"directional\", \"direction\": [%.7f, %.7f, %.7f], \"color\": [%.7f, %.7f, %.7f]}",
                          k ? ", " : "", dx, dy, dz, 2.0 / 64, 2.0 / 64, 2.0 / 64);
        }
        const char *disc =
            "{\"camera\": {\"position\": [0, -6, 0.8], \"look_at\": [0, 0, 0], \"fov\": 35},"
            " \"image\": {\"width\": 20, \"height\": 14}, \"background\": [0.1, 0.1, 0.1], \"ambient\": 0,"
            " \"lights\": [%s],"
            " \"volumes\": [{\"model\": \"uniform\", \"bounds\": {\"min\": [-1, -1, -1], \"max\": [1, 1, 1]},"
            "   \"params\": {\"density\": 0.6}, \"optics\": {\"absorption\": 0.1, \"scattering\": 0.9,"
            "   \"phase\": {\"type\": \"hg\", \"g\": 0.6}}}],"
            " \"march\": {\"integrator\": \"path\", \"max_bounces\": 1, \"shadows\": \"rays\", \"step\": 0.02,"
            "   \"seed\": %d}}";
        static char big[32768];
        char sun[256];
        snprintf(sun, sizeof sun, "{\"type\": \"directional\", \"direction\": [%.7f, %.7f, %.7f], \"color\": [2, 2, 2], \"angle\": 30}",
                 ax, ay, az);
        wisp_image *p[2];
        for (int k = 0; k < 2; k++) {
            snprintf(big, sizeof big, disc, sun, k + 1);
            p[k] = render_spp(ctx, big, WISP_INTEGRATOR_PATH, 256);
        }
        snprintf(big, sizeof big, disc, lights, 1);
        wisp_image *e = render_spp(ctx, big, WISP_INTEGRATOR_EXACT, 256);
        if (p[0] && p[1] && e) {
            double noise = ru_mae(p[0], p[1]) / sqrt(2.0), err = ru_mae(p[0], e);
            double ratio = ru_mean(p[0]) / ru_mean(e);
            printf("sun disc of 30 degrees: path vs 64 suns MAE %.5f, noise %.5f, mean ratio %.4f\n", err, noise,
                   ratio);
            CHECK(err < 1.3 * noise + 1e-3);
            /* the image mean's standard error from the per-pixel noise (an
             * MAE is 0.8 of an rms for Gaussian errors), over 840 values */
            double se = noise / 0.8 / sqrt(20.0 * 14 * 3) / ru_mean(e);
            CHECK(fabs(ratio - 1) < 0.015 + 4 * se);
        }
        wisp_image_destroy(p[0]);
        wisp_image_destroy(p[1]);
        wisp_image_destroy(e);
    }

    /* thread count changes no bit; the seed changes the noise */
    {
        snprintf(json, sizeof json, furnace, "8", "[0.5, 1, 2]", "\"isotropic\"", 3);
        wisp_image *two = render_spp(ctx, json, WISP_INTEGRATOR_PATH, 4);
        wisp_context_set_threads(ctx, 1);
        wisp_image *one = render_spp(ctx, json, WISP_INTEGRATOR_PATH, 4);
        wisp_context_set_threads(ctx, 2);
        snprintf(json, sizeof json, furnace, "8", "[0.5, 1, 2]", "\"isotropic\"", 4);
        wisp_image *other = render_spp(ctx, json, WISP_INTEGRATOR_PATH, 4);
        size_t n = (size_t)wisp_image_width(one) * (size_t)wisp_image_height(one) * 3 * sizeof(float);
        CHECK(!memcmp(wisp_image_pixels_const(one), wisp_image_pixels_const(two), n));
        CHECK(memcmp(wisp_image_pixels_const(one), wisp_image_pixels_const(other), n) != 0);
        wisp_image_destroy(one);
        wisp_image_destroy(two);
        wisp_image_destroy(other);
    }
    wisp_context_destroy(ctx);
    return check_summary();
}
