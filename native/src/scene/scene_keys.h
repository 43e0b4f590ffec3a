/* scene_keys.h: the range of each numeric scene key that the scene file
 * reader (scene_json*.c) and the builder calls (scene_build*.c) both check,
 * one row per key (scene_keys.c), so that a key's limits and the words of
 * its message are stated once.  docs/scene-format.md lists the same ranges
 * for people. */
#ifndef WISP_SCENE_KEYS_H
#define WISP_SCENE_KEYS_H

#include "json_read.h"

/* "image" */
extern const jr_range scene_key_exposure;
/* "camera" */
extern const jr_range scene_key_camera_fov;
extern const jr_range scene_key_camera_width;
/* "lights" */
extern const jr_range scene_key_sun_angle;
extern const jr_range scene_key_fade_distance;
extern const jr_range scene_key_fade_power;
/* a volume's "optics" (a phase parameter's range is its phase table row's) */
extern const jr_range scene_key_extinction;
/* a grid volume's "emission_grid" (emitter.h) */
extern const jr_range scene_key_emission_strength;
extern const jr_range scene_key_emission_temperature;
extern const jr_range scene_key_emission_intensity;
/* "march"; the integer keys' ranges are whole numbers in [lo, hi] */
extern const jr_range scene_key_step;          /* step and shadow_step; "auto" is 0 */
extern const jr_range scene_key_table_res;
extern const jr_range scene_key_termination;
extern const jr_range scene_key_cache;         /* a resolution; "auto" is 0, "off" -1 */
extern const jr_range scene_key_max_bounces;
extern const jr_range scene_key_seed;          /* march.seed and a sky's seed */
extern const jr_range scene_key_noise_target;
extern const jr_range scene_key_ms_res;        /* multiple_scattering.res; off is 0 */
extern const jr_range scene_key_ms_paths;
extern const jr_range scene_key_pov37_intervals;
extern const jr_range scene_key_pov37_samples;
extern const jr_range scene_key_pov37_aa_level;
extern const jr_range scene_key_pov37_aa_threshold;
/* "background": {"sky": {...}} */
extern const jr_range scene_key_sky_coverage;  /* and sharpness */
extern const jr_range scene_key_sky_frequency;
extern const jr_range scene_key_sky_terms;
extern const jr_range scene_key_sky_scale;
/* "solids" and their "material" */
extern const jr_range scene_key_solid_offset;
extern const jr_range scene_key_solid_radius;
extern const jr_range scene_key_checker_size;
extern const jr_range scene_key_finish;        /* ambient, diffuse, phong */
extern const jr_range scene_key_phong_size;

#endif
