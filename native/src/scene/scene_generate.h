/* scene_generate.h: a scene volume's generated macro shape, "shape":
 * {"generate": TYPE, "seed": S, "size": [w, d, h], "center": [x, y, z]}
 * (docs/scene-format.md), read into the cloud's primitives through the
 * public generator (wisp_cloud_generate). */
#ifndef WISP_SCENE_GENERATE_H
#define WISP_SCENE_GENERATE_H

#include <cjson/cJSON.h>

#include "json_read.h"
#include "vec.h"
#include "wisp/wisp.h"

/* Reads the object jsh at path, adds the primitives to v and grows *extent
 * by them (clipped below at the base plane, where the density is cut).
 * Parameters the volume's "params" (jparams, may be NULL) does not name are
 * set: the noise "seed" to the shape's seed, and from the type's billow
 * size b = billow h: frequency 2 / b,
 * displacement 0.3 b, density 30 / b (an optical depth of about 30 per billow).
 * *base_z gets the base plane, for the "base" cut once the bounds are
 * known (scene_generate_set_base). */
wisp_status scene_read_generated_shape(const json_reader *r, const cJSON *jsh, const char *path,
                                       wisp_volume *v, const cJSON *jparams, aabb *extent,
                                       double *base_z);
/* Sets the cloud's "base" to the fraction of the bounds' height where
 * base_z lies, unless jparams names "base". */
wisp_status scene_generate_set_base(const json_reader *r, const char *path, wisp_volume *v,
                                    const cJSON *jparams, double base_z);

#endif
