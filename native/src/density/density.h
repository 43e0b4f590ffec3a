/* density.h: layer 3, the volume density models and the wisp_volume object.
 *
 * A model is a table of parameters plus three functions: commit (validate
 * and precompute), density (one point) and density_batch (many points, the
 * same values bit for bit).  Parameters are declared once, in the model's
 * table (density_<model>.c); the JSON reader, CLI, Python binding and Blender
 * panels all read that table through wisp_model_param_info(). */
#ifndef WISP_DENSITY_H
#define WISP_DENSITY_H

#include <stddef.h>
#include "grid.h"
#include "noise.h"
#include "shape.h"
#include "vec.h"
#include "xform.h"
#include "wisp/wisp.h"

#define DENSITY_MAX_PARAMS 32

/* What a model takes and allows, read by the code outside the model files
 * (the API, the scene reader, the density cache, the POV-Ray export)
 * instead of asking which model a volume is.  The same bits as the public
 * WISP_MODEL_* flags (wisp.h). */
enum {
    /* takes macro-shape primitives (wisp_volume_add_primitive, the scene's
     * "shape"); without bounds the scene reader bounds the volume by their
     * extent grown by the "displacement" parameter */
    DENSITY_TAKES_PRIMITIVES = WISP_MODEL_TAKES_PRIMITIVES,
    /* takes grid data (wisp_volume_set_grid, df3 and .vdb files, the
     * scene's "file"); the density cache copies the grid itself */
    DENSITY_TAKES_GRID = WISP_MODEL_TAKES_GRID,
    /* the density cache may stand in for density(): the model's cacheable()
     * says for which volumes (NULL: all); without the flag none is cached
     * (the model is cheaper than the cache's trilinear read) */
    DENSITY_CACHEABLE = WISP_MODEL_CACHEABLE,
    /* takes a 2-D map through wisp_volume_set_grid (nz 1; the scene's
     * "weather_map"), which is not its density: the export and the cache
     * do not treat it as a grid volume */
    DENSITY_TAKES_MAP = WISP_MODEL_TAKES_MAP,
    /* with DENSITY_CACHEABLE: cached only when the scene asks for a cache
     * resolution, never by the exact integrator's automatic choice (a
     * cloud layer spans kilometres: its cache would be coarse or huge, and
     * its own skipping follows the covered volume) */
    DENSITY_CACHE_ON_REQUEST = 1u << 8,
};
/* The flags wisp.h publishes (wisp_model_flags). */
#define DENSITY_PUBLIC_FLAGS                                                                 \
    (DENSITY_TAKES_PRIMITIVES | DENSITY_TAKES_GRID | DENSITY_CACHEABLE | DENSITY_TAKES_MAP)

typedef struct density_model {
    const char *name;
    const char *help;
    const wisp_param_info *params;
    size_t param_count;
    /* Per parameter, NULL or (for a WISP_PARAM_ENUM row) the names of its
     * values 0..max_value, NULL-terminated; NULL for none. */
    const char *const *const *param_choices;
    unsigned flags; /* DENSITY_* above */
    /* With DENSITY_CACHEABLE: whether this committed volume's cache reads
     * as the model does (NULL: always). */
    int (*cacheable)(const wisp_volume *v);
    /* Validates and precomputes into v->state; on error writes a message
     * (without the volume's name) into err and returns a status. */
    wisp_status (*commit)(wisp_volume *v, char *err, size_t errlen);
    void (*release)(wisp_volume *v); /* frees v->state (may be NULL) */
    /* Density at a world point inside or outside the bounds; >= 0, finite. */
    float (*density)(const wisp_volume *v, vec3 p, float t);
    /* Optional; NULL means loop over density(). */
    void (*density_batch)(const wisp_volume *v, size_t n, const float *x, const float *y,
                          const float *z, float t, float *out);
    /* Optional conservative upper bound of the density over a box at time t
     * (for empty-space skipping); NULL means unknown (use sampling). */
    float (*max_density)(const wisp_volume *v, aabb box, float t);
    /* Optional conservative lower bound of the density over a box at time t
     * (the path integrator's residual ratio tracking); NULL means 0. */
    float (*min_density)(const wisp_volume *v, aabb box, float t);
} density_model;

/* All models, in the order wisp_model_name() lists them. */
const density_model *density_model_at(size_t i);
size_t density_model_count(void);
const density_model *density_model_find(const char *name);
/* Whether the model has every flag in flags. */
static inline int density_model_has(const density_model *m, unsigned flags)
{
    return m && (m->flags & flags) == flags;
}
/* Index of a parameter in a model's table, or -1. */
int density_param_index(const density_model *m, const char *name);

struct wisp_volume {
    wisp_context *ctx;
    const density_model *model;
    double params[DENSITY_MAX_PARAMS]; /* in table order, defaults at create */
    aabb bounds;   /* in the volume's own frame, as are prims and density() */
    wisp_bounds_shape bounds_shape;
    xform xf;      /* places that frame in the world (xform.h); inactive: identity */
    shape_prim *prims;
    size_t prim_count, prim_cap;
    /* grid model data: x fastest, mapped onto bounds, read by the rule of
     * grid_sampling (grid.h); grid_background is the value beyond the block
     * (GRID_SAMPLE_VDB_BOX) */
    float *grid;
    size_t grid_dims[3];
    int grid_source;   /* the data's own grid_sampling (grid.h), from where it came */
    int grid_sampling; /* the one used: grid_source, or the parameter "sampling"'s
                          choice, resolved by commit */
    float grid_background;
    /* GRID_SAMPLE_VDB_BOX: OpenVDB's sampler, handed over with the data */
    grid_sampler_fn grid_sampler;
    int committed;
    void *state; /* model-specific, made by commit */
};

/* Reads parameter `name` of v as float (the model's own code uses indices). */
static inline float density_param(const wisp_volume *v, int index) { return (float)v->params[index]; }

#endif
