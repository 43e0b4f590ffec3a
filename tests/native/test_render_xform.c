/* test_render_xform.c: volumes placed by an affine transform (volumes[].
 * transform): optical depth through rotated and scaled uniform boxes
 * against the closed-form chord, a volume turned 90 degrees against the
 * untransformed one seen by a camera and light turned back, the same bits
 * for any thread count, and the API's refusals. */
#include <math.h>

#include "render_util.h"

#define PI 3.14159265358979323846

static char json[4096];

/* The row-major 3x3 rotation Rz Ry Rx (degrees), written out here apart
 * from the library's composition. */
static void rotation(const double deg[3], double R[9])
{
    double a = deg[0] * PI / 180, b = deg[1] * PI / 180, c = deg[2] * PI / 180;
    double ca = cos(a), sa = sin(a), cb = cos(b), sb = sin(b), cc = cos(c), sc = sin(c);
    double Rx[9] = {1, 0, 0, 0, ca, -sa, 0, sa, ca};
    double Ry[9] = {cb, 0, sb, 0, 1, 0, -sb, 0, cb};
    double Rz[9] = {cc, -sc, 0, sc, cc, 0, 0, 0, 1};
    double T[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            T[3 * i + j] = 0;
            for (int k = 0; k < 3; k++)
                T[3 * i + j] += Ry[3 * i + k] * Rx[3 * k + j];
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            R[3 * i + j] = 0;
            for (int k = 0; k < 3; k++)
                R[3 * i + j] += Rz[3 * i + k] * T[3 * k + j];
        }
}

typedef struct placed_box {
    double lo[3], hi[3], t[3], r[3], s[3];
} placed_box;

/* Length of the line o + u (0, 1, 0) inside the box placed by T R S:
 * local point S^-1 R^T (p - t), then the slab test, in double. */
static double chord(const placed_box *b, double ox, double oz)
{
    double R[9], o[3] = {ox - b->t[0], -5.0 - b->t[1], oz - b->t[2]}, d[3] = {0, 1, 0};
    rotation(b->r, R);
    double lo_t = -1e30, hi_t = 1e30;
    for (int a = 0; a < 3; a++) {
        double ol = (R[a] * o[0] + R[3 + a] * o[1] + R[6 + a] * o[2]) / b->s[a];
        double dl = (R[a] * d[0] + R[3 + a] * d[1] + R[6 + a] * d[2]) / b->s[a];
        if (fabs(dl) < 1e-15) {
            if (ol < b->lo[a] || ol > b->hi[a])
                return 0;
            continue;
        }
        double t0 = (b->lo[a] - ol) / dl, t1 = (b->hi[a] - ol) / dl;
        if (t0 > t1) { double x = t0; t0 = t1; t1 = x; }
        lo_t = t0 > lo_t ? t0 : lo_t;
        hi_t = t1 < hi_t ? t1 : hi_t;
    }
    return hi_t > lo_t ? hi_t - lo_t : 0;
}

/* Orthographic camera along +y, width 3, W x H pixels, white background,
 * absorption sigma only: every pixel is exp(-sigma chord). */
static void box_scene(const placed_box *b, double sigma, int W, int H)
{
    snprintf(json, sizeof json,
             "{\"camera\": {\"type\": \"orthographic\", \"position\": [0,-5,0], \"look_at\": [0,0,0],"
             " \"up\": [0,0,1], \"width\": 3.0}, \"image\": {\"width\": %d, \"height\": %d},"
             " \"background\": [1,1,1], \"ambient\": [0,0,0], \"lights\": [],"
             " \"volumes\": [{\"model\": \"uniform\", \"params\": {\"density\": 1},"
             "  \"bounds\": {\"min\": [%.17g,%.17g,%.17g], \"max\": [%.17g,%.17g,%.17g]},"
             "  \"transform\": {\"translate\": [%.17g,%.17g,%.17g], \"rotate\": [%.17g,%.17g,%.17g],"
             "   \"scale\": [%.17g,%.17g,%.17g]},"
             "  \"optics\": {\"absorption\": %.17g, \"scattering\": 0}}],"
             " \"march\": {\"termination\": 0}}",
             W, H, b->lo[0], b->lo[1], b->lo[2], b->hi[0], b->hi[1], b->hi[2], b->t[0], b->t[1],
             b->t[2], b->r[0], b->r[1], b->r[2], b->s[0], b->s[1], b->s[2], sigma);
}

/* Beer-Lambert through placed boxes, every pixel against exp(-sigma L) of
 * the chord L of its centre's ray (one sample per pixel, at the centre):
 * within 1e-4, the tolerance of the untransformed box (test_render_beer.c:
 * constant media are integrated exactly per step), plus what a position
 * error of 1e-5 m (float rounding of the camera ray and of its transform
 * into the box's frame, ~1e-7 relative over 5 m, with a margin of 20)
 * moves the chord by, from its slope across the pixel (large only where a
 * face is seen edge-on). */
static void test_beer_through_placed_boxes(wisp_context *ctx)
{
    const placed_box boxes[3] = {
        /* turned about the view axis: a constant chord of 0.8 over a tilted rectangle */
        {{-0.5, -0.5, -0.3}, {0.5, 0.5, 0.3}, {0.1, 0, -0.05}, {0, 35, 0}, {1.5, 0.8, 1.2}},
        /* turned about x then z, non-uniform scale: chords through opposite faces */
        {{-0.6, -0.4, -0.5}, {0.6, 0.4, 0.5}, {0, 0.2, 0.1}, {25, 0, 40}, {1, 1.3, 0.7}},
        /* all three angles, a mirror on y */
        {{-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, {-0.1, 0, 0}, {-30, 20, 65}, {1.2, -0.9, 1.0}},
    };
    const wisp_integrator integ[2] = {WISP_INTEGRATOR_EXACT, WISP_INTEGRATOR_POV37};
    const int W = 60, H = 48;
    const double sigma = 1.3, half = 1.5 / W; /* half a pixel, metres */
    for (int c = 0; c < 3; c++) {
        box_scene(&boxes[c], sigma, W, H);
        wisp_scene *s = ru_scene(ctx, json);
        for (int k = 0; s && k < 2; k++) {
            wisp_image *im = ru_render(ctx, s, integ[k]);
            if (!im)
                continue;
            int inside = 0;
            double worst = 0;
            for (int j = 0; j < H; j++)
                for (int i = 0; i < W; i++) {
                    double x = -1.5 + 3.0 * (i + 0.5) / W, z = 1.5 * H / W - 3.0 * (j + 0.5) / W;
                    double L = chord(&boxes[c], x, z), slope = 0;
                    for (int q = 0; q < 4; q++) {
                        double Lq = chord(&boxes[c], x + (q & 1 ? half : -half), z + (q & 2 ? half : -half));
                        slope = fmax(slope, fabs(Lq - L) / half);
                    }
                    inside += L > 0;
                    double e = exp(-sigma * L), tol = 1e-4 + sigma * slope * 1e-5;
                    for (int ch = 0; ch < 3; ch++)
                        worst = fmax(worst, fabs(ru_px(im, i, j, ch) - e) / tol);
                }
            printf("box %d integrator %d: %d of %d pixels see the box; worst |T - exp(-sigma L)| "
                   "%.3g of its tolerance\n", c, k, inside, W * H, worst);
            CHECK(inside >= 100);
            CHECK(worst <= 1.0);
            wisp_image_destroy(im);
        }
        wisp_scene_destroy(s);
    }
}

/* A gas volume turned 90 degrees about z, lit by a sun, against the
 * untransformed volume with the camera and the sun turned back by -90
 * degrees: the same picture in the volume's own frame. */
static const char *shadows_mode = "table";

static void turned_scene(int turned, const char *integrator, unsigned seed)
{
    /* Rz(-90): (x, y, z) -> (y, -x, z) */
    double cam[3] = {3, -5, 1.2}, sun[3] = {-0.3, 0.5, -1};
    if (!turned) {
        double cx = cam[0], sx = sun[0];
        cam[0] = cam[1], cam[1] = -cx;
        sun[0] = sun[1], sun[1] = -sx;
    }
    snprintf(json, sizeof json,
             "{\"camera\": {\"position\": [%g,%g,%g], \"look_at\": [0,0,0], \"up\": [0,0,1], \"fov\": 35},"
             " \"image\": {\"width\": 64, \"height\": 48}, \"background\": [0.2,0.3,0.5],"
             " \"ambient\": [0.05,0.05,0.05],"
             " \"lights\": [{\"type\": \"directional\", \"direction\": [%g,%g,%g], \"color\": [1,1,1]}],"
             " \"volumes\": [{\"model\": \"gas\", \"params\": {\"density\": 3},"
             "  \"bounds\": {\"min\": [-1,-0.6,-0.8], \"max\": [1,0.6,0.8]}%s,"
             "  \"optics\": {\"scattering\": 0.8, \"absorption\": 0.1}}],"
             " \"march\": {\"integrator\": \"%s\", \"step\": 0.02, \"shadow_step\": 0.04,"
             "  \"max_bounces\": 4, \"seed\": %u, \"shadows\": \"%s\"}}",
             cam[0], cam[1], cam[2], sun[0], sun[1], sun[2],
             turned ? ", \"transform\": {\"rotate\": [0, 0, 90]}" : "", integrator, seed,
             shadows_mode);
}

static double max_abs(const wisp_image *a, const wisp_image *b)
{
    size_t n = (size_t)wisp_image_width(a) * (size_t)wisp_image_height(a) * 3;
    const float *p = wisp_image_pixels_const(a), *q = wisp_image_pixels_const(b);
    double m = 0;
    for (size_t k = 0; k < n; k++)
        m = fmax(m, fabs((double)p[k] - q[k]));
    return m;
}

static wisp_image *render_json(wisp_context *ctx, int threads)
{
    wisp_context_set_threads(ctx, threads);
    wisp_scene *s = ru_scene(ctx, json);
    wisp_image *im = s ? ru_render(ctx, s, WISP_INTEGRATOR_SCENE) : NULL;
    wisp_scene_destroy(s);
    return im;
}

static void test_turned_equals_camera_turned_back(wisp_context *ctx)
{
    /* shadow tables (world-aligned grids over the world box) and shadow
     * rays (intervals through the oriented box), both integrators */
    const char *integ[4] = {"exact", "pov37", "exact", "pov37"};
    for (int k = 0; k < 4; k++) {
        shadows_mode = k < 2 ? "table" : "rays";
        turned_scene(1, integ[k], 0);
        wisp_image *a = render_json(ctx, 2);
        turned_scene(0, integ[k], 0);
        wisp_image *b = render_json(ctx, 2);
        if (a && b) {
            double mx = max_abs(a, b), mae = ru_mae(a, b), mean = ru_mean(b);
            printf("%s, shadow %s: turned vs camera turned back: max %.3g, MAE %.3g (mean %.3f)\n",
                   integ[k], shadows_mode, mx, mae, mean);
            /* float error: the ray taken into the volume's frame differs from
             * the turned camera's by rounding (1e-7 relative), which moves
             * samples by ~1e-7 m in a field varying over ~0.1 m */
            CHECK(mean > 0.05);
            CHECK_NEAR(mae, 0.0, 1e-5);
            CHECK_NEAR(mx, 0.0, 1e-3);
        }
        wisp_image_destroy(a);
        wisp_image_destroy(b);
    }
    shadows_mode = "table";
    /* The path integrator: the same random streams in both frames, so the
     * difference is rounding that flips a few decisions; it must be far
     * below the noise itself, measured as the MAE between two seeds (a
     * wrong frame would differ by the image's own contrast).  A flipped
     * decision costs more with the low-discrepancy samples (march_path.h):
     * 0.065 of the noise without them, 0.10 with them, so the bound is a
     * fifth of the noise. */
    turned_scene(1, "path", 0);
    wisp_image *a = render_json(ctx, 2);
    turned_scene(0, "path", 0);
    wisp_image *b = render_json(ctx, 2);
    turned_scene(0, "path", 1);
    wisp_image *c = render_json(ctx, 2);
    if (a && b && c) {
        double mae = ru_mae(a, b), noise = ru_mae(b, c);
        printf("path: turned vs turned back MAE %.3g, two seeds MAE %.3g\n", mae, noise);
        CHECK(noise > 0);
        CHECK(mae <= 0.2 * noise);
    }
    wisp_image_destroy(a);
    wisp_image_destroy(b);
    wisp_image_destroy(c);
}

static void test_threads_same_bits(wisp_context *ctx)
{
    const char *integ[3] = {"exact", "pov37", "path"};
    for (int k = 0; k < 3; k++) {
        turned_scene(1, integ[k], 0);
        wisp_image *a = render_json(ctx, 1), *b = render_json(ctx, 3);
        if (a && b) {
            size_t n = (size_t)wisp_image_width(a) * (size_t)wisp_image_height(a) * 3;
            CHECK(memcmp(wisp_image_pixels_const(a), wisp_image_pixels_const(b), n * sizeof(float)) == 0);
        }
        wisp_image_destroy(a);
        wisp_image_destroy(b);
    }
}

static void test_api(wisp_context *ctx)
{
    wisp_volume *v = NULL;
    CHECK_OK(ctx, wisp_volume_create(ctx, "uniform", &v));
    double m[16], id[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    wisp_volume_get_transform(v, m);
    CHECK(memcmp(m, id, sizeof m) == 0);
    /* T R S of Blender: rotate 90 about z takes local x to world y */
    double t[3] = {1, 2, 3}, r[3] = {0, 0, 90}, s[3] = {2, 1, 1};
    wisp_volume_compose_transform(t, r, s, m);
    CHECK_NEAR(m[0], 0, 1e-15);
    CHECK_NEAR(m[4], 2, 1e-15); /* column x: (0, 2, 0) */
    CHECK_NEAR(m[1], -1, 1e-15);
    CHECK_NEAR(m[3], 1, 0);
    CHECK_NEAR(m[7], 2, 0);
    CHECK_NEAR(m[11], 3, 0);
    CHECK_OK(ctx, wisp_volume_set_transform(v, m));
    double lo[3], hi[3];
    wisp_volume_get_world_bounds(v, lo, hi);
    /* [-1,1]^3 scaled 2 on x, turned: x in 1 +- 1, y in 2 +- 2, z in 3 +- 1 */
    CHECK_NEAR(lo[0], 0, 1e-6);
    CHECK_NEAR(hi[1], 4, 1e-6);
    CHECK_NEAR(lo[2], 2, 1e-6);
    double bad[16];
    memcpy(bad, id, sizeof bad);
    bad[5] = 0; /* scale 0 on y */
    CHECK(wisp_volume_set_transform(v, bad) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "singular") != NULL);
    memcpy(bad, id, sizeof bad);
    bad[3] = NAN;
    CHECK(wisp_volume_set_transform(v, bad) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "entry 3") != NULL);
    memcpy(bad, id, sizeof bad);
    bad[14] = -1; /* a frustum's last row */
    CHECK(wisp_volume_set_transform(v, bad) == WISP_STATUS_INVALID_ARGUMENT);
    wisp_volume_get_transform(v, bad);
    CHECK(memcmp(bad, m, sizeof m) == 0); /* unchanged by the refusals */
    CHECK_OK(ctx, wisp_volume_commit(v));
    CHECK(wisp_volume_set_transform(v, id) == WISP_STATUS_INVALID_ARGUMENT);
    wisp_volume_destroy(v);
}

int main(void)
{
    wisp_context *ctx;
    wisp_context_create(&ctx);
    wisp_context_set_threads(ctx, 2);
    test_api(ctx);
    test_beer_through_placed_boxes(ctx);
    test_turned_equals_camera_turned_back(ctx);
    test_threads_same_bits(ctx);
    wisp_context_destroy(ctx);
    return check_summary();
}
