/* scene_layer.h: the scene-file side of a "cloud_layer" volume
 * (docs/scene-format.md): its greyscale PNG weather map ("weather_map",
 * relative to the scene's folder), its default bounds, and the check that
 * the base lies below the top, each error at its JSON path. */
#ifndef WISP_SCENE_LAYER_H
#define WISP_SCENE_LAYER_H

#include <cjson/cJSON.h>

#include "json_read.h"
#include "wisp/wisp.h"

/* Half the side of the default region, metres: a layer without "bounds"
 * covers [-5 km, 5 km]^2 between its base and top. */
#define SCENE_LAYER_HALF_SIDE 5000.0

/* Checks base < top (the volume's parameters as read), reads jv's
 * "weather_map" if present into v's map, and when have_bounds is 0 writes
 * the default bounds into mn, mx.  path is the volume's JSON path. */
wisp_status scene_read_layer(const json_reader *r, const cJSON *jv, const char *path, wisp_volume *v,
                             int have_bounds, double mn[3], double mx[3]);

#endif
