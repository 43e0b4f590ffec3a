/* texture2d.h: 2D procedural textures (thesis 2.2): the functions behind
 * wisp_texture_checker and wisp_texture_gardner, and the vec3 helpers other
 * layers use. */
#ifndef WISP_TEXTURE2D_H
#define WISP_TEXTURE2D_H

#include "vec.h"
#include "wisp/wisp.h"

/* wisp.h's wisp_texture_checker, wisp_gardner_desc_default and
 * wisp_texture_gardner, with their contracts (texture2d.c). */
void texture2d_checker(float s, float t, float n, const float c1[3], const float c2[3],
                       float rgb_out[3]);
void texture2d_gardner_default(wisp_gardner_desc *desc);
void texture2d_gardner(const wisp_gardner_desc *desc, float s, float t, float rgb_out[3]);

static inline vec3 texture_checker(float s, float t, float n, vec3 c1, vec3 c2)
{
    float a[3] = {c1.x, c1.y, c1.z}, b[3] = {c2.x, c2.y, c2.z}, o[3];
    texture2d_checker(s, t, n, a, b, o);
    return v3(o[0], o[1], o[2]);
}

static inline vec3 texture_gardner(const wisp_gardner_desc *d, float s, float t)
{
    float o[3];
    texture2d_gardner(d, s, t, o);
    return v3(o[0], o[1], o[2]);
}

#endif
