/* render.h: layer 6, the image loop over tiles and threads. */
#ifndef WISP_RENDER_H
#define WISP_RENDER_H

#include "scene.h"
#include "wisp/wisp.h"

/* Tile side in pixels: tiles are the unit of work handed to threads. */
#define RENDER_TILE 16

/* Renders scene with resolved settings (width, height, spp > 0, integrator
 * EXACT or POV37), only rows [row0, row1) (0 <= row0 < row1 <= height; the
 * other rows stay black).  Inner function: arguments are valid
 * (api_render.c checks them). */
wisp_status render_run(const wisp_scene *scene, int width, int height, int spp,
                       wisp_integrator integrator, double time, int row0, int row1,
                       wisp_progress_fn progress, void *user, wisp_image **out,
                       wisp_render_stats *stats);

#endif
