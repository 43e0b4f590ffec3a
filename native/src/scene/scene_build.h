/* scene_build.h: making a scene piece by piece (scene_build.c, with the
 * march settings in scene_build_march.c and the solids in
 * scene_build_solid.c), what wisp.h's builder calls (wisp_scene_create and
 * the wisp_scene_set_* and wisp_scene_add_* calls, wisp_scene_commit) do,
 * with their contracts (wisp.h is the manual).  Every setter checks its
 * values as the scene reader checks the same keys and names the field in
 * its message ("wisp_scene_set_march: table_res: 1 is below the minimum 2").
 *
 * The scene_set_* and scene_add_* functions hold the checks and take a
 * scene_site (scene_site.h): the scene file reader calls them too, with its
 * JSON path for the messages, so that a key is checked in one place.  They
 * do not ask whether the scene is still being built; the scene_build_*
 * functions, one per public call, do, and read the caller's struct by its
 * size. */
#ifndef WISP_SCENE_BUILD_H
#define WISP_SCENE_BUILD_H

#include "scene.h"
#include "scene_site.h"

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
wisp_status scene_build_image(wisp_scene *s, size_t width, size_t height, int spp);
wisp_status scene_build_integrator(wisp_scene *s, wisp_integrator integrator);
wisp_status scene_build_commit(wisp_scene *s);

/* INVALID_ARGUMENT, naming call, unless s is being built (made by
 * scene_build_create and not yet committed). */
wisp_status scene_build_check(const wisp_scene *s, const char *call);

/* The camera, one light (its fields named prefix + key: "" for a scene
 * file, whose site is the light's path, "lights[2]." for a builder call),
 * and a volume's optics with its self_shadow and shadow. */
wisp_status scene_set_camera(const scene_site *site, wisp_scene *s, const wisp_camera_desc *c);
wisp_status scene_set_light(const scene_site *site, const char *prefix, const wisp_light_desc *d,
                            scene_light *l);
wisp_status scene_set_optics(const scene_site *site, const wisp_optics_desc *d, scene_optics *o,
                             int *self_shadow, volume_shadow *shadow);

/* The march settings (scene_build_march.c): m as a descriptor; the
 * defaults; d checked and stored (every field). */
void scene_march_desc_of(const march_settings *m, wisp_march_desc *d);
void scene_build_march_default(wisp_march_desc *d);
wisp_status scene_set_march(const scene_site *site, wisp_scene *s, const wisp_march_desc *d);
wisp_status scene_build_march(wisp_scene *s, const wisp_march_desc *march);

/* Solids (scene_build_solid.c): the defaults; d checked and appended. */
void scene_build_solid_default(wisp_solid_desc *d);
wisp_status scene_add_solid(const scene_site *site, wisp_scene *s, const wisp_solid_desc *d);
wisp_status scene_build_add_solid(wisp_scene *s, const wisp_solid_desc *solid);

/* A volume's emission grid (scene_build_emission.c): the defaults (as
 * emitter_default's, in the blackbody mode); d checked and made the
 * emitter e (a scene file's emission_grid keys, below `where`); and the
 * committed grid-model volume grid, placed as volume index is placed,
 * checked and made that volume's emission grid with emitter e (the scene
 * owns grid on success only; a grid it had before is destroyed). */
void scene_build_emission_default(wisp_emission_desc *d);
wisp_status scene_check_emission(const scene_site *site, const wisp_emission_desc *d,
                                 scene_emitter *e);
wisp_status scene_set_volume_emission(const scene_site *site, wisp_scene *s, size_t index,
                                      wisp_volume *grid, const scene_emitter *e);
wisp_status scene_build_volume_emission(wisp_scene *s, const char *name, wisp_volume *grid,
                                        const wisp_emission_desc *emission);

/* The PNG output's exposure and view (fields "exposure", "view"). */
wisp_status scene_set_view(const scene_site *site, wisp_scene *s, double exposure, int view);
wisp_status scene_build_view(wisp_scene *s, double exposure, int view);
/* The sky dome's texture (NULL: the plain colour) and its scale. */
wisp_status scene_set_sky(const scene_site *site, wisp_scene *s, const wisp_gardner_desc *g);
wisp_status scene_build_sky(wisp_scene *s, const wisp_gardner_desc *sky);
wisp_status scene_set_sky_scale(const scene_site *site, wisp_scene *s, double scale);
wisp_status scene_build_sky_scale(wisp_scene *s, double scale);
wisp_status scene_build_sky_light(wisp_scene *s, int on);

#endif
