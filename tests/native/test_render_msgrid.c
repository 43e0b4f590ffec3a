/* test_render_msgrid.c: the exact integrator's multiple-scattering grid
 * against the path integrator, its reference.
 *
 * A uniform box of optical depth 3 and albedo 0.9 (HG g = 0.3) under each
 * kind of light the grid's photons carry (march_photon.h) and each source
 * its camera paths gather: a sun from the side; a constant sky that lights
 * it (sky_light, no sun); a point light with POV-Ray's inverse-square fade;
 * a sun of 10 degrees' diameter over a ground plane, which shadows the
 * photons from below and reflects the sun into the box; and a box that
 * also emits.  The exact integrator with the grid must come within MAE
 * 0.02 of the path integrator's image (64 bounces) and within 5% of its
 * mean inside the box (the approximation's bound), the path's own noise
 * measured from two seeds and added to the bound (the reference is the
 * mean of the two); without the grid the exact integrator misses by far
 * (the test sees what the grid adds).  The grid is the same for 1 and 2
 * threads. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "render_util.h"

/* Under the sanitizers (WISP_SANITIZED, 10-20x slower) the path references
 * take a sixteenth of the samples: their noise is measured and enters the
 * bound. */
static int spp_div(void) { return getenv("WISP_SANITIZED") ? 16 : 1; }

static const char *scene =
    "{\"camera\": {\"position\": [0, -7, 1.2], \"look_at\": [0, 0, 0], \"fov\": 35},"
    " \"image\": {\"width\": 32, \"height\": 24}, \"background\": [0.4, 0.5, 0.65], \"ambient\": 0, %s"
    " \"volumes\": [{\"model\": \"uniform\", \"bounds\": {\"min\": [-1, -1, -1], \"max\": [1, 1, 1]},"
    "   \"params\": {\"density\": 1.5}, \"optics\": {\"absorption\": 0.1, \"scattering\": 0.9,"
    "   \"phase\": {\"type\": \"hg\", \"g\": 0.3}%s}}],"
    " \"march\": {\"integrator\": \"%s\", \"shadows\": \"rays\", \"seed\": %d%s}}";

static wisp_image *render(wisp_context *ctx, const char *light, const char *optics, const char *integ,
                          int seed, const char *ms, int spp)
{
    char json[2048];
    snprintf(json, sizeof json, scene, light, optics, integ, seed, ms);
    wisp_scene *s = ru_scene(ctx, json);
    if (!s)
        return NULL;
    wisp_render_options opt;
    wisp_render_options_default(&opt);
    opt.spp = strcmp(integ, "path") ? spp : spp / spp_div();
    wisp_image *im = NULL;
    if (wisp_render(s, &opt, NULL, NULL, &im) != WISP_STATUS_OK) {
        fprintf(stderr, "render failed: %s\n", wisp_context_last_error(ctx));
        check_failed++;
    }
    wisp_scene_destroy(s);
    return im;
}

static double mae(const wisp_image *a, const wisp_image *b, const wisp_image *c)
{
    /* MAE of a against the mean of b and c (c NULL: against b) */
    size_t n = (size_t)wisp_image_width(a) * (size_t)wisp_image_height(a) * 3;
    const float *p = wisp_image_pixels_const(a), *q = wisp_image_pixels_const(b);
    const float *r = c ? wisp_image_pixels_const(c) : q;
    double s = 0;
    for (size_t k = 0; k < n; k++)
        s += fabs((double)p[k] - 0.5 * ((double)q[k] + r[k]));
    return s / (double)n;
}

/* The mean over the pixels where the box is (the middle 14 x 12, inside
 * its projection from this camera). */
static double box_mean(const wisp_image *im)
{
    double s = 0;
    for (int j = 6; j < 18; j++)
        for (int i = 9; i < 23; i++)
            for (int c = 0; c < 3; c++)
                s += ru_px(im, i, j, c);
    return s / (14 * 12 * 3);
}

int main(void)
{
    wisp_context *ctx;
    CHECK_OK(ctx, wisp_context_create(&ctx));
    wisp_context_set_threads(ctx, 2);
    const char *lights[] = {
        "\"lights\": [{\"type\": \"directional\", \"direction\": [1, 0.6, -0.5], \"color\": [1, 1, 1]}],",
        "\"lights\": [], \"sky_light\": true,",
        "\"lights\": [{\"type\": \"point\", \"position\": [-2.5, -2, 1.5], \"color\": [3, 3, 3],"
        " \"fade_distance\": 2, \"fade_power\": 2}],",
        "\"lights\": [{\"type\": \"directional\", \"direction\": [1, 0.6, -0.5], \"color\": [1, 1, 1],"
        " \"angle\": 10}], \"solids\": [{\"type\": \"plane\", \"normal\": [0, 0, 1], \"offset\": -1.3,"
        " \"material\": {\"color\": [0.8, 0.8, 0.8], \"ambient\": 0, \"diffuse\": 0.9}}],",
        "\"lights\": [{\"type\": \"directional\", \"direction\": [1, 0.6, -0.5], \"color\": [1, 1, 1]}],"};
    const char *optics[] = {"", "", "", "", ", \"emission\": [0.3, 0.15, 0.05]"};
    const char *names[] = {"sun", "sky", "point", "disc sun, ground", "sun, emission"};
    const char *grid = ", \"multiple_scattering\": {\"res\": 24, \"paths\": 64}";
    for (int l = 0; l < 5; l++) {
        wisp_image *p1 = render(ctx, lights[l], optics[l], "path", 1, "", 512);
        wisp_image *p2 = render(ctx, lights[l], optics[l], "path", 2, "", 512);
        wisp_image *ms = render(ctx, lights[l], optics[l], "exact", 1, grid, 4);
        wisp_image *ss = render(ctx, lights[l], optics[l], "exact", 1, "", 4);
        if (!p1 || !p2 || !ms || !ss)
            break;
        /* the mean of two seeds has half the variance of one: its noise
         * MAE is MAE(p1, p2) / 2 */
        double noise = mae(p1, p2, NULL) / 2;
        double ref = 0.5 * (box_mean(p1) + box_mean(p2));
        double e_ms = mae(ms, p1, p2), e_ss = mae(ss, p1, p2);
        double r_ms = box_mean(ms) / ref, r_ss = box_mean(ss) / ref;
        printf("%s: path noise MAE %.4f; grid MAE %.4f, mean ratio %.3f; single scattering MAE %.4f, ratio %.3f\n",
               names[l], noise, e_ms, r_ms, e_ss, r_ss);
        CHECK(e_ms < 0.02 + noise);
        CHECK(fabs(r_ms - 1) < 0.05);
        CHECK(r_ss < 0.8); /* what the grid has to add */
        wisp_image_destroy(p1);
        wisp_image_destroy(p2);
        wisp_image_destroy(ms);
        wisp_image_destroy(ss);
    }
    /* the grid does not depend on the thread count */
    wisp_image *a = render(ctx, lights[0], optics[0], "exact", 1, grid, 1);
    wisp_context_set_threads(ctx, 1);
    wisp_image *b = render(ctx, lights[0], optics[0], "exact", 1, grid, 1);
    if (a && b) {
        size_t n = (size_t)wisp_image_width(a) * (size_t)wisp_image_height(a) * 3 * sizeof(float);
        CHECK(!memcmp(wisp_image_pixels_const(a), wisp_image_pixels_const(b), n));
    }
    wisp_image_destroy(a);
    wisp_image_destroy(b);
    wisp_context_destroy(ctx);
    return check_summary();
}
