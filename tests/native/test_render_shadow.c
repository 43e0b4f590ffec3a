/* test_render_shadow.c: shadows of a volume on a plane.
 *
 * A uniform absorbing slab [-1,1]^2 x [3, 3+L] hangs over the plane z = 0
 * (white, ambient 0.1, diffuse 0.9), lit straight down by a directional
 * light of colour 1 with scene ambient 1.  An orthographic camera at z = 2
 * looks straight down (below the slab, so view rays never cross it) over
 * x, y in [-2, 2].  POV-Ray's finish gives, per pixel,
 *   ambient + diffuse * (n.l = 1) * light transmittance,
 * so 0.1 + 0.9 exp(-sigma L) under the slab ("shadow": "density") and
 * 0.1 + 0.9 outside it; "bounds" gives the hard shadow 0.1 exactly inside
 * the box's outline; "none" no shadow.  Tolerance 1e-3 (both integrators;
 * constant media along the shadow ray are integrated exactly by both).
 * A point light 1e25 m straight above (no fade: POV-Ray's point light has
 * no inverse square) must cast the same shadow as the directional light:
 * the light's offset is too long for its squared length in float, and its
 * direction must still be straight up. */
#include <math.h>

#include "render_util.h"

static char json[2048];

static const char *const sun = "{\"type\": \"directional\", \"direction\": [0,0,-1], \"color\": [1,1,1]}";
static const char *const far_point = "{\"type\": \"point\", \"position\": [0,0,1e25], \"color\": [1,1,1]}";

static void make_scene(double L, double sigma, const char *shadow, const char *light)
{
    snprintf(json, sizeof json,
             "{\"camera\": {\"type\": \"orthographic\", \"position\": [0,0,2], \"look_at\": [0,0,0],"
             " \"up\": [0,1,0], \"width\": 4.0},"
             " \"image\": {\"width\": 16, \"height\": 16}, \"background\": [0,0,0], \"ambient\": [1,1,1],"
             " \"lights\": [%s],"
             " \"solids\": [{\"type\": \"plane\", \"normal\": [0,0,1], \"offset\": 0,"
             "   \"material\": {\"color\": [1,1,1], \"ambient\": 0.1, \"diffuse\": 0.9}}],"
             " \"volumes\": [{\"model\": \"uniform\", \"params\": {\"density\": 1},"
             "  \"bounds\": {\"min\": [-1,-1,3], \"max\": [1,1,%.17g]},"
             "  \"optics\": {\"absorption\": [%.17g,%.17g,%.17g], \"scattering\": [0,0,0]},"
             "  \"shadow\": \"%s\"}],"
             " \"march\": {\"termination\": 0}}",
             light, 3.0 + L, sigma, sigma, sigma, shadow);
}

/* Largest deviation from the expected pixel: `inside` where the pixel
 * centre lies in |x| < 1, |y| < 1 (pixel centres are 0.125 off the edges),
 * `outside` elsewhere. */
static double dev(const wisp_image *im, double inside, double outside)
{
    double m = 0;
    for (int j = 0; j < 16; j++)
        for (int i = 0; i < 16; i++) {
            double x = ((i + 0.5) / 16 - 0.5) * 4, y = (0.5 - (j + 0.5) / 16) * 4;
            double e = (fabs(x) < 1 && fabs(y) < 1) ? inside : outside;
            for (int c = 0; c < 3; c++)
                m = fmax(m, fabs(ru_px(im, i, j, c) - e));
        }
    return m;
}

int main(void)
{
    wisp_context *ctx;
    wisp_context_create(&ctx);
    wisp_context_set_threads(ctx, 2);
    const wisp_integrator integ[2] = {WISP_INTEGRATOR_EXACT, WISP_INTEGRATOR_POV37};
    const double cases[2][2] = {{0.5, 1.0}, {1.0, 2.5}};
    for (int c = 0; c < 2; c++) {
        double L = cases[c][0], sg = cases[c][1];
        const char *modes[3] = {"density", "bounds", "none"};
        double inside[3] = {0.1 + 0.9 * exp(-sg * L), 0.1, 1.0};
        for (int m = 0; m < 4; m++) {
            /* m = 3: the density shadow again, under the far point light */
            make_scene(L, sg, modes[m % 3], m < 3 ? sun : far_point);
            wisp_scene *s = ru_scene(ctx, json);
            for (int k = 0; s && k < 2; k++) {
                wisp_image *im = ru_render(ctx, s, integ[k]);
                if (im)
                    CHECK_NEAR(dev(im, inside[m % 3], 1.0), 0.0, 1e-3);
                wisp_image_destroy(im);
            }
            wisp_scene_destroy(s);
        }
    }
    /* A solid between the light and the plane occludes it: a sphere of
     * radius 0.5 at z = 1 leaves the centre pixels with ambient only. */
    const char *occl =
        "{\"camera\": {\"type\": \"orthographic\", \"position\": [0,0,0.2], \"look_at\": [0,0,0],"
        " \"up\": [0,1,0], \"width\": 4.0},"
        " \"image\": {\"width\": 16, \"height\": 16}, \"background\": [0,0,0], \"ambient\": [1,1,1],"
        " \"lights\": [{\"type\": \"directional\", \"direction\": [0,0,-1], \"color\": [1,1,1]}],"
        " \"solids\": [{\"type\": \"plane\", \"normal\": [0,0,1], \"offset\": 0,"
        "   \"material\": {\"color\": [1,1,1], \"ambient\": 0.1, \"diffuse\": 0.9}},"
        "  {\"type\": \"sphere\", \"center\": [0,0,1], \"radius\": 0.5}],"
        " \"volumes\": []}";
    wisp_scene *s = ru_scene(ctx, occl);
    if (s) {
        wisp_image *im = ru_render(ctx, s, WISP_INTEGRATOR_EXACT);
        if (im) {
            CHECK_NEAR(ru_px(im, 7, 7, 0), 0.1, 1e-5);  /* centre (-0.125, 0.125): under the sphere */
            CHECK_NEAR(ru_px(im, 0, 0, 0), 1.0, 1e-5);  /* corner: lit */
        }
        wisp_image_destroy(im);
        wisp_scene_destroy(s);
    }
    wisp_context_destroy(ctx);
    return check_summary();
}
