/* view.h: view transforms, the curves that turn a scene-linear value into a
 * display value in [0, 1] for an 8- or 16-bit image (wisp.h, wisp_view):
 * sRGB (standard), wisp's filmic curve, or none (linear), after an exposure
 * scale.  docs/rendering.md ("Output") gives the filmic formula. */
#ifndef WISP_VIEW_H
#define WISP_VIEW_H

#include "wisp/wisp.h"

/* Exposure range in EV (Blender's view exposure has the same). */
#define VIEW_EXPOSURE_MAX 32.0

/* The filmic curve's constants: its log encoding spans VIEW_FILMIC_BLACK
 * to VIEW_FILMIC_WHITE stops around VIEW_FILMIC_GREY (the 16.5 stops of
 * latitude of Blender's Filmic), and VIEW_FILMIC_CONTRAST is the sigmoid's
 * slope at its pivot. */
#define VIEW_FILMIC_GREY 0.18
#define VIEW_FILMIC_BLACK -10.0
#define VIEW_FILMIC_WHITE 6.5
#define VIEW_FILMIC_CONTRAST 2.0
/* The display value VIEW_FILMIC_GREY maps to. */
#define VIEW_FILMIC_GREY_DISPLAY 0.5

/* Whether view is one of wisp_view's values and exposure finite and in
 * [-VIEW_EXPOSURE_MAX, VIEW_EXPOSURE_MAX]. */
int view_valid(wisp_view view, double exposure);

/* The multiplier an exposure stands for, 2^exposure, as the float the
 * writers multiply by (exactly 1 at exposure 0). */
float view_scale(double exposure);

/* The filmic curve on one scene-linear value: 0 for x <= 0 or NaN, 1 for
 * x >= 0.18 * 2^6.5, strictly increasing in between. */
float view_filmic(float x);

/* view's display value of x * scale (scale from view_scale), in [0, 1];
 * NaN maps to 0.  view must be valid. */
float view_encode(wisp_view view, float scale, float x);

#endif
