/* texture2d.h: layer 2, 2D procedural textures (thesis 2.2).  The public
 * functions wisp_texture_checker and wisp_texture_gardner are the interface;
 * this header only adds the inline helpers other layers use. */
#ifndef WISP_TEXTURE2D_H
#define WISP_TEXTURE2D_H

#include "vec.h"
#include "wisp/wisp.h"

static inline vec3 texture_checker(float s, float t, float n, vec3 c1, vec3 c2)
{
    float a[3] = {c1.x, c1.y, c1.z}, b[3] = {c2.x, c2.y, c2.z}, o[3];
    wisp_texture_checker(s, t, n, a, b, o);
    return v3(o[0], o[1], o[2]);
}

static inline vec3 texture_gardner(const wisp_gardner_desc *d, float s, float t)
{
    float o[3];
    wisp_texture_gardner(d, s, t, o);
    return v3(o[0], o[1], o[2]);
}

#endif
