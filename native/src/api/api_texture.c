/* api_texture.c: the API boundary of the 2D procedural textures
 * (texture2d.c), which take any input and need no checks here but the
 * Gardner desc's size. */
#include <string.h>

#include "texture2d.h"

void wisp_texture_checker(float s, float t, float n, const float c1[3], const float c2[3],
                          float rgb_out[3])
{
    texture2d_checker(s, t, n, c1, c2, rgb_out);
}

void wisp_gardner_desc_default(wisp_gardner_desc *desc)
{
    if (!desc)
        return;
    memset(desc, 0, sizeof *desc);
    texture2d_gardner_default(desc);
    desc->size = sizeof *desc;
}

void wisp_texture_gardner(const wisp_gardner_desc *desc, float s, float t, float rgb_out[3])
{
    /* the struct has had its size field from its first sized version on */
    texture2d_gardner(desc && desc->size == sizeof *desc ? desc : NULL, s, t, rgb_out);
}
