/* scene_build.h: making a scene piece by piece (scene_build.c), what
 * wisp.h's builder calls (wisp_scene_create, wisp_scene_set_camera,
 * wisp_scene_set_lights, wisp_scene_add_volume, wisp_scene_set_background,
 * wisp_scene_set_image, wisp_scene_set_integrator, wisp_scene_commit) do,
 * with their contracts (wisp.h is the manual).  Every setter checks its
 * values as the scene reader checks the same keys and names the field in
 * its message ("wisp_scene_set_camera: fov 190 is outside (0, 180)"). */
#ifndef WISP_SCENE_BUILD_H
#define WISP_SCENE_BUILD_H

#include "scene.h"

/* wisp_camera_desc_default, wisp_light_desc_default, wisp_optics_desc_default */
void scene_build_camera_default(wisp_camera_desc *cam);
void scene_build_light_default(wisp_light_desc *light);
void scene_build_optics_default(wisp_optics_desc *optics);
wisp_status scene_build_create(wisp_context *ctx, wisp_scene **out);
wisp_status scene_build_camera(wisp_scene *s, const wisp_camera_desc *cam);
wisp_status scene_build_lights(wisp_scene *s, const wisp_light_desc *lights, size_t count);
wisp_status scene_build_add_volume(wisp_scene *s, const char *name, wisp_volume *volume,
                                   const wisp_optics_desc *optics);
wisp_status scene_build_background(wisp_scene *s, const double color[3], const double ambient[3]);
wisp_status scene_build_image(wisp_scene *s, int width, int height, int spp);
wisp_status scene_build_integrator(wisp_scene *s, wisp_integrator integrator);
wisp_status scene_build_commit(wisp_scene *s);

#endif
