/* test_render_determinism.c: the image is the same for any thread count and
 * on every run (jitter keyed by pixel and sample, never by thread), also as
 * PNG bytes; the progress callback runs on the calling thread only, rises
 * monotonically to 1, and cancels. */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdint.h>

#include "render_util.h"

static const char *scene_json =
    "{\"camera\": {\"position\": [0,-7,1.6], \"look_at\": [0,0,1.5], \"fov\": 45},"
    " \"image\": {\"width\": 40, \"height\": 24, \"spp\": 2},"
    " \"background\": {\"sky\": {\"texture\": \"gardner\"}}, \"ambient\": [0.3,0.35,0.45],"
    " \"lights\": [{\"type\": \"directional\", \"direction\": [-0.5,0.6,-0.6], \"color\": [1.3,1.3,1.2]},"
    "            {\"type\": \"point\", \"position\": [2,-2,4], \"color\": [0.3,0.3,0.3]}],"
    " \"solids\": [{\"type\": \"plane\", \"normal\": [0,0,1], \"offset\": 0,"
    "   \"material\": {\"color\": {\"texture\": \"checker\"}}}],"
    " \"volumes\": [{\"model\": \"cloud\", \"shape\": [{\"type\": \"sphere\", \"center\": [0,0,1.6], \"radius\": 1.0},"
    "                {\"type\": \"sphere\", \"center\": [0.9,0.2,1.3], \"radius\": 0.7}],"
    "   \"optics\": {\"absorption\": [0.02,0.02,0.02], \"scattering\": [1,1,1],"
    "                \"phase\": {\"type\": \"hg\", \"g\": 0.3}}}],"
    " \"march\": {\"step\": 0.05}}";

typedef struct progress_log {
    pthread_t caller;
    int calls, wrong_thread, decreasing, cancel_after;
    double last;
} progress_log;

static bool on_progress(void *user, double done)
{
    progress_log *p = user;
    p->calls++;
    if (!pthread_equal(pthread_self(), p->caller))
        p->wrong_thread++;
    if (done < p->last)
        p->decreasing++;
    p->last = done;
    return !(p->cancel_after > 0 && p->calls >= p->cancel_after);
}

static wisp_image *render_threads(wisp_context *ctx, const wisp_scene *s, int threads,
                                  wisp_integrator integ, progress_log *log)
{
    wisp_context_set_threads(ctx, threads);
    wisp_render_options opt;
    wisp_render_options_default(&opt);
    opt.integrator = integ;
    wisp_image *im = NULL;
    CHECK_OK(ctx, wisp_render(s, &opt, log ? on_progress : NULL, log, &im));
    return im;
}

static int same_pixels(const wisp_image *a, const wisp_image *b)
{
    return a && b && wisp_image_width(a) == wisp_image_width(b) &&
           wisp_image_height(a) == wisp_image_height(b) &&
           !memcmp(wisp_image_pixels_const(a), wisp_image_pixels_const(b),
                   (size_t)wisp_image_width(a) * (size_t)wisp_image_height(a) * 3 * sizeof(float));
}

static int same_file(const char *p, const char *q)
{
    FILE *a = fopen(p, "rb"), *b = fopen(q, "rb");
    int same = a && b;
    while (same) {
        int ca = fgetc(a), cb = fgetc(b);
        if (ca != cb)
            same = 0;
        if (ca == EOF || cb == EOF)
            break;
    }
    if (a) fclose(a);
    if (b) fclose(b);
    return same;
}

int main(void)
{
    wisp_context *ctx;
    wisp_context_create(&ctx);
    wisp_scene *s = ru_scene(ctx, scene_json);
    if (!s)
        return check_summary();
    for (int k = 0; k < 2; k++) {
        wisp_integrator integ = k ? WISP_INTEGRATOR_POV37 : WISP_INTEGRATOR_EXACT;
        progress_log log = {pthread_self(), 0, 0, 0, 0, -1.0};
        wisp_image *a = render_threads(ctx, s, 1, integ, NULL);
        wisp_image *b = render_threads(ctx, s, 2, integ, &log);
        wisp_image *c = render_threads(ctx, s, 2, integ, NULL);
        wisp_image *d = render_threads(ctx, s, 3, integ, NULL);
        CHECK(same_pixels(a, b));
        CHECK(same_pixels(b, c));
        CHECK(same_pixels(a, d));
        /* the picture is not trivially constant */
        CHECK(a && ru_mean(a) > 0.05 && ru_px(a, 20, 2, 2) != ru_px(a, 20, 22, 2));
        CHECK(log.calls >= 2);
        CHECK(log.wrong_thread == 0);
        CHECK(log.decreasing == 0);
        CHECK_NEAR(log.last, 1.0, 0.0);
        char pa[64], pb[64];
        snprintf(pa, sizeof pa, "determinism_%d_a.png", k);
        snprintf(pb, sizeof pb, "determinism_%d_b.png", k);
        if (a && b) {
            CHECK_OK(ctx, wisp_image_write_png(a, pa, 16, true));
            CHECK_OK(ctx, wisp_image_write_png(b, pb, 16, true));
            CHECK(same_file(pa, pb));
            remove(pa);
            remove(pb);
        }
        wisp_image_destroy(a);
        wisp_image_destroy(b);
        wisp_image_destroy(c);
        wisp_image_destroy(d);
    }
    /* Cancel: the second progress call returns false. */
    progress_log log = {pthread_self(), 0, 0, 0, 2, -1.0};
    wisp_context_set_threads(ctx, 2);
    wisp_image *im = (wisp_image *)1;
    wisp_status st = wisp_render(s, NULL, on_progress, &log, &im);
    CHECK(st == WISP_STATUS_CANCELLED);
    CHECK(im == NULL);
    CHECK(log.calls == 2);
    CHECK(log.wrong_thread == 0);
    /* Cancel at the very first call (done = 0). */
    log = (progress_log){pthread_self(), 0, 0, 0, 1, -1.0};
    st = wisp_render(s, NULL, on_progress, &log, &im);
    CHECK(st == WISP_STATUS_CANCELLED && im == NULL && log.calls == 1);
    /* Bad overrides are refused with a message. */
    wisp_render_options opt;
    wisp_render_options_default(&opt);
    opt.width = 70000; /* above the 65536 pixels a side may have */
    CHECK(wisp_render(s, &opt, NULL, NULL, &im) == WISP_STATUS_INVALID_ARGUMENT && im == NULL);
    CHECK(strstr(wisp_context_last_error(ctx), "width") != NULL);
    CHECK(wisp_render(NULL, NULL, NULL, NULL, &im) == WISP_STATUS_INVALID_ARGUMENT);
    wisp_scene_destroy(s);
    wisp_context_destroy(ctx);
    return check_summary();
}
