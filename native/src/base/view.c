/* view.c: the view transforms of view.h.  The filmic curve, on the
 * scene-linear value x (after the exposure):
 *   t = clip((log2(x / 0.18) - B) / (W - B), 0, 1)    B = -10, W = 6.5 stops
 *   u = t^a,  a = ln(1/2) / ln(tg),  tg = -B / (W - B)  (so 0.18 -> u = 1/2)
 *   f = u^p / (u^p + (1 - u)^p),  p = 2                 (f(1/2) = 1/2)
 * f is 0 at and below 0.18 * 2^-10, 1 at and above 0.18 * 2^6.5 = 16.29,
 * strictly increasing between, with zero slope at both ends (p > 1): the
 * highlights roll into white instead of clipping.  Computed in double. */
#include "view.h"

#include <math.h>

#include "image.h"

int view_valid(wisp_view view, double exposure)
{
    return (view == WISP_VIEW_STANDARD || view == WISP_VIEW_FILMIC || view == WISP_VIEW_LINEAR) &&
           isfinite(exposure) && fabs(exposure) <= VIEW_EXPOSURE_MAX;
}

float view_scale(double exposure) { return (float)exp2(exposure); }

float view_filmic(float x)
{
    if (!(x > 0.0f))
        return 0.0f;
    const double range = VIEW_FILMIC_WHITE - VIEW_FILMIC_BLACK;
    double t = (log2((double)x / VIEW_FILMIC_GREY) - VIEW_FILMIC_BLACK) / range;
    if (t <= 0.0)
        return 0.0f;
    if (t >= 1.0)
        return 1.0f;
    const double tg = -VIEW_FILMIC_BLACK / range;
    double u = pow(t, log(0.5) / log(tg));
    double a = pow(u, VIEW_FILMIC_CONTRAST), b = pow(1.0 - u, VIEW_FILMIC_CONTRAST);
    return (float)(a / (a + b));
}

float view_encode(wisp_view view, float scale, float x)
{
    float v = x * scale;
    switch (view) {
    case WISP_VIEW_FILMIC:
        return view_filmic(v);
    case WISP_VIEW_LINEAR:
        return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; /* NaN -> 0 */
    case WISP_VIEW_STANDARD:
    default:
        return image_srgb_encode(v);
    }
}
