/* scene_keys.c: the ranges of the scene keys the reader and the builder
 * share (scene_keys.h). */
#include "scene_keys.h"

#include "view.h"

const jr_range scene_key_exposure = {-VIEW_EXPOSURE_MAX, VIEW_EXPOSURE_MAX, 0, 0, "EV"};

const jr_range scene_key_camera_fov = {0, 180, 1, 1,
                                       "the horizontal angle in degrees, strictly between 0 and 180"};
const jr_range scene_key_camera_width = {0, JR_NUM_MAX, 1, 0, "metres"};

const jr_range scene_key_sun_angle = {0, 180, 0, 1, "the sun's angular diameter, degrees"};
const jr_range scene_key_fade_distance = {0, JR_NUM_MAX, 0, 0, "metres; 0 means no fade"};
const jr_range scene_key_fade_power = {0, 100, 1, 0, NULL};

const jr_range scene_key_extinction = {0, INFINITY, 0, 0, NULL};

const jr_range scene_key_emission_strength = {0, 1e6, 0, 0,
                                              "an emission strength per unit of the grid"};
const jr_range scene_key_emission_temperature = {0, 1e5, 1, 0, "kelvin per unit of the grid"};
const jr_range scene_key_emission_intensity = {0, 1, 0, 0,
                                               "Principled Volume's blackbody intensity"};

const jr_range scene_key_step = {0, JR_NUM_MAX, 1, 0, "metres, or \"auto\""};
const jr_range scene_key_table_res = {2, 1024, 0, 0, NULL};
const jr_range scene_key_termination = {0, 1, 0, 1, "a transmittance; 0 never stops early"};
const jr_range scene_key_cache = {1, 4096, 0, 0, NULL};
const jr_range scene_key_max_bounces = {1, 100000, 0, 0, NULL};
const jr_range scene_key_seed = {0, 4294967295.0, 0, 0, NULL};
const jr_range scene_key_noise_target = {0, 1, 0, 1, "a relative standard error; 0 takes every sample"};
const jr_range scene_key_ms_res = {2, 128, 0, 0, NULL};
const jr_range scene_key_ms_paths = {1, 65536, 0, 0, NULL};
const jr_range scene_key_pov37_intervals = {1, 1000, 0, 0, NULL};
const jr_range scene_key_pov37_samples = {1, 10000, 0, 0, NULL};
const jr_range scene_key_pov37_aa_level = {0, 16, 0, 0, NULL};
const jr_range scene_key_pov37_aa_threshold = {0, INFINITY, 0, 0, NULL};

const jr_range scene_key_sky_coverage = {0, 1, 0, 0, NULL};
const jr_range scene_key_sky_frequency = {0, 1e6, 1, 0, "cycles across the sky"};
const jr_range scene_key_sky_terms = {1, 16, 0, 0, NULL};
const jr_range scene_key_sky_scale = {0, JR_NUM_MAX, 1, 0, NULL};

const jr_range scene_key_solid_offset = {-INFINITY, INFINITY, 0, 0, NULL};
const jr_range scene_key_solid_radius = {0, INFINITY, 1, 0, NULL};
const jr_range scene_key_checker_size = {0, JR_NUM_MAX, 1, 0, "metres per square"};
const jr_range scene_key_finish = {0, INFINITY, 0, 0, NULL};
const jr_range scene_key_phong_size = {0, JR_NUM_MAX, 1, 0, NULL};
