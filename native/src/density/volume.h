/* volume.h: the wisp_volume object's operations (volume.c), one for each
 * wisp_volume_* call of wisp.h with the same contract: wisp.h is their
 * manual.  Layers above the models (the scene reader, the caches, the
 * export, the bake) call these, never the public names; the API boundary
 * (api_volume.c) forwards to them. */
#ifndef WISP_VOLUME_H
#define WISP_VOLUME_H

#include <stddef.h>
#include "wisp/wisp.h"

wisp_status volume_create(wisp_context *ctx, const char *model, wisp_volume **out);
void volume_destroy(wisp_volume *v);
const char *volume_model(const wisp_volume *v);
wisp_status volume_set_param(wisp_volume *v, const char *name, double value);
wisp_status volume_get_param(const wisp_volume *v, const char *name, double *value);
wisp_status volume_set_bounds(wisp_volume *v, const double min[3], const double max[3],
                              wisp_bounds_shape shape);
void volume_get_bounds(const wisp_volume *v, double min[3], double max[3]);
wisp_status volume_set_transform(wisp_volume *v, const double m[16]);
void volume_get_transform(const wisp_volume *v, double m[16]);
void volume_get_world_bounds(const wisp_volume *v, double min[3], double max[3]);
wisp_status volume_add_primitive(wisp_volume *v, const wisp_primitive *prim);
size_t volume_primitive_count(const wisp_volume *v);
wisp_status volume_set_grid(wisp_volume *v, size_t nx, size_t ny, size_t nz, const float *data);
wisp_status volume_set_grid_from(wisp_volume *v, const wisp_grid *g);
wisp_status volume_load_df3(wisp_volume *v, const char *path);
wisp_status volume_commit(wisp_volume *v);
float volume_density(const wisp_volume *v, double x, double y, double z, double t);
void volume_density_batch(const wisp_volume *v, size_t n, const float *x, const float *y,
                          const float *z, float t, float *out);

/* bake.c: wisp_bake, wisp_bake_into and wisp_bake_slab. */
wisp_status volume_bake(const wisp_volume *v, size_t nx, size_t ny, size_t nz, double t,
                        wisp_progress_fn progress, void *user, wisp_grid **out);
wisp_status volume_bake_into(const wisp_volume *v, size_t nx, size_t ny, size_t nz, double t,
                             wisp_progress_fn progress, void *user, float *out);
wisp_status volume_bake_slab(const wisp_volume *v, size_t nx, size_t ny, size_t nz, size_t z0,
                             size_t z1, double t, wisp_progress_fn progress, void *user, float *out);

#endif
