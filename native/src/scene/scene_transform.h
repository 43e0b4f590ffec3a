/* scene_transform.h: a volume's "transform" in the scene format: translate,
 * rotate (degrees, XYZ Euler as Blender's) and scale, or a whole 4x4
 * matrix, read into the row-major matrix wisp_volume_set_transform takes
 * (docs/scene-format.md). */
#ifndef WISP_SCENE_TRANSFORM_H
#define WISP_SCENE_TRANSFORM_H

#include <cjson/cJSON.h>

#include "json_read.h"

/* Reads the transform object jt found at path into m (world from local).
 * Refuses, naming the JSON path: an unknown key, "matrix" beside any of
 * translate/rotate/scale, arrays of the wrong length, non-finite numbers, a
 * scale of 0 on any axis, a matrix whose last row is not 0 0 0 1 or whose
 * linear part is singular. */
wisp_status scene_read_transform(const json_reader *r, const cJSON *jt, const char *path,
                                 double m[16]);

/* m = m inner: the transform inner (a .vdb's own placement) followed by m. */
void scene_transform_after(double m[16], const double inner[16]);

#endif
