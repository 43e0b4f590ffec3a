/* sky.c: the background: a plain colour, or a sky dome textured with
 * Gardner's (1985) sine-sum clouds.
 *
 * Dome mapping: the texture lies on a flat cloud layer overhead, seen in
 * perspective: (s, t) = sky_scale * (d.x, d.y) / (d.z + 0.1).  The +0.1 keeps
 * the texture finite at the horizon, where it would otherwise shrink to
 * sub-pixel noise; the last part towards the horizon fades into the horizon
 * colour, as haze does, with weight exp(-d.z / 0.12). */
#include "sky.h"

#include <math.h>

#include "texture2d.h"

vec3 sky_radiance(const scene_background *bg, vec3 d)
{
    if (bg->type != BACKGROUND_SKY || d.z <= 0.0f)
        return bg->color;
    float scale = bg->sky_scale > 0.0f ? bg->sky_scale : 1.0f;
    float k = scale / (d.z + 0.1f);
    vec3 c = texture_gardner(&bg->sky, d.x * k, d.y * k);
    float haze = expf(-d.z / 0.12f);
    return v3_add(v3_scale(c, 1.0f - haze), v3_scale(bg->color, haze));
}
