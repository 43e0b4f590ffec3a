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

/* One row of a model's parameter table: the fields of wisp_param_info
 * after its size (model_lookup.c copies a row out into a caller's). */
typedef struct density_param_row {
    const char *name;
    wisp_param_type type;
    double default_value;
    double min_value;
    double max_value;
    const char *unit; /* "m", "1/m", "", ... */
    const char *help; /* one line */
} density_param_row;

/* The primitives a DENSITY_TAKES_PRIMITIVES model keeps, in its
 * model_state (density_inputs.c makes, frees and finds one). */
typedef struct density_prims {
    shape_prim *items;
    size_t count, cap;
} density_prims;

/* The grid data a DENSITY_TAKES_GRID or DENSITY_TAKES_MAP model keeps, in
 * its model_state (density_inputs.c): x fastest, mapped onto the bounds,
 * read by the rule of sampling (grid.h). */
typedef struct density_grid_data {
    float *values;     /* dims[0] dims[1] dims[2] floats; NULL until given */
    size_t dims[3];
    int source;        /* the data's own grid_sampling (grid.h), from where it came */
    int sampling;      /* the one used: source, or the parameter "sampling"'s
                          choice, resolved by commit */
    float background;  /* the value beyond the block (GRID_SAMPLE_VDB_BOX) */
    grid_sampler_fn sampler; /* GRID_SAMPLE_VDB_BOX: OpenVDB's, handed over with the data */
} density_grid_data;

typedef struct density_model {
    const char *name;
    const char *help;
    const density_param_row *params;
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
    /* The model's own inputs beyond its parameters and bounds (its
     * primitives, its grid): create makes v->model_state when the volume
     * is made (NULL on out of memory), destroy frees it with the volume.
     * Both NULL: the model keeps none. */
    void *(*create)(void);
    void (*destroy)(void *model_state);
    /* With DENSITY_TAKES_PRIMITIVES: the primitive list in v->model_state. */
    density_prims *(*prims)(const wisp_volume *v);
    /* With DENSITY_TAKES_GRID or DENSITY_TAKES_MAP: the grid data in
     * v->model_state. */
    density_grid_data *(*grid_data)(const wisp_volume *v);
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
    int committed;
    void *model_state; /* the model's inputs, made by its create row (NULL: none) */
    void *state;       /* model-specific, made by commit */
};

/* A volume's primitives and grid data: NULL when its model keeps none. */
static inline density_prims *density_volume_prims(const wisp_volume *v)
{
    return v->model->prims ? v->model->prims(v) : NULL;
}
static inline density_grid_data *density_volume_grid(const wisp_volume *v)
{
    return v->model->grid_data ? v->model->grid_data(v) : NULL;
}

/* density_inputs.c: the rows of a model whose model_state is a
 * density_prims, or a density_grid_data, and nothing else. */
void *density_prims_create(void);
void density_prims_destroy(void *model_state);
density_prims *density_prims_of(const wisp_volume *v);
void *density_grid_data_create(void);
void density_grid_data_destroy(void *model_state);
density_grid_data *density_grid_data_of(const wisp_volume *v);

/* Reads parameter `name` of v as float (the model's own code uses indices). */
static inline float density_param(const wisp_volume *v, int index) { return (float)v->params[index]; }

#endif
