/* scene_json.h: the JSON scene reader (layer 7 io, filling the layer-4
 * scene).  docs/scene-format.md is its contract. */
#ifndef WISP_SCENE_JSON_H
#define WISP_SCENE_JSON_H

#include <stddef.h>
#include "scene.h"

/* Parses len bytes of JSON text (need not be NUL-terminated) into a new
 * scene.  name is the file name used in messages ("scene.json: camera.fov:
 * ..."); base_dir (may be NULL = the current folder) resolves relative file
 * names; source_path (may be NULL) is recorded on the scene.  On failure *out
 * is NULL and the context holds one line naming the file, the JSON path and
 * what is wrong. */
wisp_status scene_json_parse(wisp_context *ctx, const char *json, size_t len,
                             const char *base_dir, const char *name,
                             const char *source_path, wisp_scene **out);
/* The same for one frame of a sequence: a grid volume's file name with a
 * run of '#' reads the frame's file (cloud_####.vdb -> cloud_0007.vdb);
 * frame -1 leaves names as they are. */
wisp_status scene_json_parse_frame(wisp_context *ctx, const char *json, size_t len, const char *base_dir,
                                   const char *name, const char *source_path, long frame, wisp_scene **out);

#endif
