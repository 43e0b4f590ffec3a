/* sky.h: layer 5, what a ray that escapes the scene sees. */
#ifndef WISP_SKY_H
#define WISP_SKY_H

#include "scene.h"
#include "vec.h"

/* Radiance of the background in unit direction d: the background colour, or
 * Gardner's texture (figure 2.2) on a dome, blending into the horizon colour
 * (background.color) towards and below the horizon. */
vec3 sky_radiance(const scene_background *bg, vec3 d);

#endif
