/* test_sky_repeat.c: whether Gardner's sky repeats, measured on figure 2.2's
 * own view (examples/fig2_2_gardner_sky.json, camera straight up) with the
 * sky's texture scale set to 6, rendered at 160x90.  The measure is the peak
 * normalised autocorrelation of the image's luminance (the Pearson
 * correlation of the image with itself shifted by (dx, dy), over the part the
 * two overlap) among the lags with |dx| > W/8 or |dy| > H/8, up to half the
 * image each way.  A repeating texture correlates near 1 at its period; the
 * periodic form measures 0.975 (period 2/frequency, about 6x3 repeats in the
 * frame), the Peachey form 0.461 (the figure's seed 5), 0.452 to 0.478 over
 * the four seeds tried; the bound is 0.8. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "render_util.h"
#include "scene.h"
#include "wisp/wisp.h"

enum { W = 160, H = 90 };

/* Peak correlation over the lags beyond 1/8 of the image; *lag_x, *lag_y get
 * where it was. */
static double acf_peak(const double *y, int *lag_x, int *lag_y)
{
    double best = -2.0;
    for (int dy = 0; dy <= H / 2; dy++)
        for (int dx = -W / 2; dx <= W / 2; dx++) {
            if (abs(dx) * 8 <= W && dy * 8 <= H)
                continue;
            const int x0 = dx > 0 ? dx : 0, x1 = dx < 0 ? W + dx : W;
            double sa = 0, sb = 0, n = 0;
            for (int j = dy; j < H; j++)
                for (int i = x0; i < x1; i++) {
                    sa += y[j * W + i];
                    sb += y[(j - dy) * W + i - dx];
                    n++;
                }
            const double ma = sa / n, mb = sb / n;
            double ab = 0, aa = 0, bb = 0;
            for (int j = dy; j < H; j++)
                for (int i = x0; i < x1; i++) {
                    double a = y[j * W + i] - ma, b = y[(j - dy) * W + i - dx] - mb;
                    ab += a * b;
                    aa += a * a;
                    bb += b * b;
                }
            const double c = ab / sqrt(aa * bb);
            if (c > best) {
                best = c;
                *lag_x = dx;
                *lag_y = dy;
            }
        }
    return best;
}

/* Figure 2.2 at sky scale 6 in the given form and seed: the peak
 * correlation beyond 1/8 of the image. */
static double figure_peak(wisp_context *ctx, int form, uint32_t seed)
{
    wisp_scene *s = NULL;
    CHECK_OK(ctx, wisp_scene_load(ctx, WISP_SOURCE_DIR "/examples/fig2_2_gardner_sky.json", &s));
    if (!s)
        return 2.0;
    s->background.sky_scale = 6.0f;
    s->background.sky.form = form;
    s->background.sky.seed = seed;
    s->width = W;
    s->height = H;
    s->spp = 1;
    wisp_image *im = ru_render(ctx, s, WISP_INTEGRATOR_SCENE);
    double *y = malloc(sizeof(double) * W * H);
    double peak = 2.0;
    if (im && y) {
        for (int j = 0; j < H; j++)
            for (int i = 0; i < W; i++)
                y[j * W + i] = 0.2126 * ru_px(im, i, j, 0) + 0.7152 * ru_px(im, i, j, 1) +
                               0.0722 * ru_px(im, i, j, 2);
        int lx = 0, ly = 0;
        peak = acf_peak(y, &lx, &ly);
        printf("fig 2.2 at sky scale 6, %s form, seed %u: peak correlation %.3f at lag (%d, %d)\n",
               form == WISP_GARDNER_PEACHEY ? "Peachey" : "periodic", seed, peak, lx, ly);
    }
    free(y);
    wisp_image_destroy(im);
    wisp_scene_destroy(s);
    return peak;
}

int main(void)
{
    wisp_context *ctx = NULL;
    CHECK(wisp_context_create(&ctx) == WISP_STATUS_OK);
    /* The measure sees the periodic form's repeat (measured 0.975) ... */
    CHECK(figure_peak(ctx, WISP_GARDNER_PERIODIC, 5) > 0.9);
    /* ... and none in the Peachey form, for the figure's seed and others. */
    const uint32_t seeds[] = {5, 1, 2, 12345};
    for (int k = 0; k < 4; k++)
        CHECK(figure_peak(ctx, WISP_GARDNER_PEACHEY, seeds[k]) < 0.8);
    wisp_context_destroy(ctx);
    return check_summary();
}
