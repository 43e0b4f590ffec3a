/* scene_json_volume.h: reading a scene file's "volumes" array
 * (scene_json_volume.c) for the scene reader (scene_json.c). */
#ifndef WISP_SCENE_JSON_VOLUME_H
#define WISP_SCENE_JSON_VOLUME_H

#include "json_read.h"
#include "scene.h"

/* Reads jvs (may be NULL: no volumes) into s->volumes; s owns every volume
 * it made, also on failure (s->volume_count says how many). */
wisp_status scene_json_read_volumes(const json_reader *r, const cJSON *jvs, wisp_scene *s);

#endif
