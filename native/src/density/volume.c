/* volume.c: the wisp_volume object behind wisp.h's wisp_volume_* calls:
 * creation at a model's defaults, parameter, bounds, primitive and grid
 * setters that check names, ranges, types and state, commit and
 * evaluation.  Errors name the model and parameter and say what is wrong
 * and what would be right.  The JSON reader and the API boundary both call
 * these; the models (density_<model>.c) get only valid input. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "context.h"
#include "density.h"
#include "density_util.h"
#include "df3.h"
#include "grid.h"
#include "struct_size.h"
#include "vdb_module.h"
#include "volume.h"
#include "xform.h"

/* "uniform, gas, cloud, grid" into buf. */
static void list_models(char *buf, size_t len)
{
    buf[0] = '\0';
    size_t used = 0;
    for (size_t i = 0; i < density_model_count() && used < len; i++)
        used += (size_t)snprintf(buf + used, len - used, "%s%s", i ? ", " : "",
                                 density_model_at(i)->name);
}

static void list_params(const density_model *m, char *buf, size_t len)
{
    buf[0] = '\0';
    size_t used = 0;
    for (size_t i = 0; i < m->param_count && used < len; i++)
        used += (size_t)snprintf(buf + used, len - used, "%s%s", i ? ", " : "", m->params[i].name);
}

static wisp_status unknown_model(wisp_context *ctx, const char *model)
{
    char names[256];
    list_models(names, sizeof names);
    return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "unknown density model '%s' (models: %s)",
                     model ? model : "(null)", names);
}

/* ---- volume lifecycle --------------------------------------------------- */

wisp_status volume_create(wisp_context *ctx, const char *model, wisp_volume **out)
{
    if (!out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "wisp_volume_create: out is NULL");
    *out = NULL;
    if (!ctx)
        return WISP_STATUS_INVALID_ARGUMENT;
    const density_model *m = density_model_find(model);
    if (!m)
        return unknown_model(ctx, model);
    wisp_volume *v = calloc(1, sizeof *v);
    if (!v)
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "volume: out of memory");
    v->ctx = ctx;
    v->model = m;
    if (m->create && !(v->model_state = m->create())) {
        free(v);
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "volume: out of memory");
    }
    for (size_t i = 0; i < m->param_count && i < DENSITY_MAX_PARAMS; i++)
        v->params[i] = m->params[i].default_value;
    v->bounds.min = v3(-1.0f, -1.0f, -1.0f);
    v->bounds.max = v3(1.0f, 1.0f, 1.0f);
    v->bounds_shape = WISP_BOUNDS_BOX;
    *out = v;
    return WISP_STATUS_OK;
}

void volume_destroy(wisp_volume *v)
{
    if (!v)
        return;
    if (v->committed && v->model->release)
        v->model->release(v);
    if (v->model->destroy)
        v->model->destroy(v->model_state);
    free(v);
}

const char *volume_model(const wisp_volume *v) { return v ? v->model->name : NULL; }

/* Setters refuse a committed volume: after commit it is shared read-only. */
/* "'cloud'" (or "'a', 'b'"): the models with every flag in flags, into buf. */
static void list_models_with(unsigned flags, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < density_model_count(); i++) {
        const density_model *m = density_model_at(i);
        if (!density_model_has(m, flags) || used >= len)
            continue;
        int w = snprintf(buf + used, len - used, "%s'%s'", used ? ", " : "", m->name);
        used += w > 0 ? (size_t)w : 0;
    }
}

static wisp_status check_mutable(const wisp_volume *v, const char *what)
{
    if (v->committed)
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s volume: %s after commit (a committed volume is immutable)",
                         v->model->name, what);
    return WISP_STATUS_OK;
}

/* ---- parameters ----------------------------------------------------------- */

wisp_status volume_set_param(wisp_volume *v, const char *name, double value)
{
    if (!v)
        return WISP_STATUS_INVALID_ARGUMENT;
    wisp_status s = check_mutable(v, "set_param");
    if (s != WISP_STATUS_OK)
        return s;
    const density_model *m = v->model;
    int i = density_param_index(m, name);
    if (i < 0) {
        char names[512];
        list_params(m, names, sizeof names);
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: unknown parameter '%s' (parameters: %s)", m->name,
                         name ? name : "(null)", names);
    }
    const density_param_row *p = &m->params[i];
    if (!isfinite(value))
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT, "%s.%s: %g is not a finite number",
                         m->name, p->name, value);
    if ((p->type == WISP_PARAM_INT || p->type == WISP_PARAM_ENUM) && value != floor(value))
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT, "%s.%s: %.17g is not an integer",
                         m->name, p->name, value);
    if (p->type == WISP_PARAM_BOOL && value != 0.0 && value != 1.0)
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s.%s: %g is not a boolean (0 or 1)", m->name, p->name, value);
    if (value < p->min_value)
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s.%s: %g is below the minimum %g", m->name, p->name, value,
                         p->min_value);
    if (value > p->max_value)
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s.%s: %g is above the maximum %g", m->name, p->name, value,
                         p->max_value);
    v->params[i] = value;
    return WISP_STATUS_OK;
}

wisp_status volume_get_param(const wisp_volume *v, const char *name, double *value)
{
    if (!v || !value)
        return WISP_STATUS_INVALID_ARGUMENT;
    int i = density_param_index(v->model, name);
    if (i < 0) {
        char names[512];
        list_params(v->model, names, sizeof names);
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: unknown parameter '%s' (parameters: %s)", v->model->name,
                         name ? name : "(null)", names);
    }
    *value = v->params[i];
    return WISP_STATUS_OK;
}

/* ---- bounds, primitives, grid data ------------------------------------ */

wisp_status volume_set_bounds(wisp_volume *v, const double min[3], const double max[3],
                              wisp_bounds_shape shape)
{
    if (!v)
        return WISP_STATUS_INVALID_ARGUMENT;
    wisp_status s = check_mutable(v, "set_bounds");
    if (s != WISP_STATUS_OK)
        return s;
    if (!min || !max)
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT, "bounds: min or max is NULL");
    static const char axis[3] = {'x', 'y', 'z'};
    for (int a = 0; a < 3; a++) {
        if (!isfinite(min[a]) || !isfinite(max[a]) || fabs(min[a]) > 1e30 || fabs(max[a]) > 1e30)
            return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                             "bounds: %c range [%g, %g] must be finite", axis[a], min[a], max[a]);
        /* Compare in float, the precision the models use. */
        if (!((float)min[a] < (float)max[a]))
            return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                             "bounds: min.%c %g must be below max.%c %g", axis[a], min[a], axis[a],
                             max[a]);
    }
    if (shape != WISP_BOUNDS_BOX && shape != WISP_BOUNDS_SPHERE)
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "bounds: shape %d is not box (0) or sphere (1)", (int)shape);
    v->bounds.min = v3_from_d(min);
    v->bounds.max = v3_from_d(max);
    v->bounds_shape = shape;
    return WISP_STATUS_OK;
}

void volume_get_bounds(const wisp_volume *v, double min[3], double max[3])
{
    if (!v || !min || !max)
        return;
    min[0] = v->bounds.min.x;
    min[1] = v->bounds.min.y;
    min[2] = v->bounds.min.z;
    max[0] = v->bounds.max.x;
    max[1] = v->bounds.max.y;
    max[2] = v->bounds.max.z;
}

wisp_status volume_set_transform(wisp_volume *v, const double m[16])
{
    if (!v)
        return WISP_STATUS_INVALID_ARGUMENT;
    wisp_status s = check_mutable(v, "set_transform");
    if (s != WISP_STATUS_OK)
        return s;
    double id[16];
    xform_identity_matrix(id);
    char err[256];
    xform x;
    if (!xform_from_matrix(&x, m ? m : id, err, sizeof err))
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT, "transform: %s", err);
    v->xf = x;
    return WISP_STATUS_OK;
}

void volume_get_transform(const wisp_volume *v, double m[16])
{
    if (!m)
        return;
    if (v && v->xf.active)
        memcpy(m, v->xf.m, sizeof v->xf.m);
    else
        xform_identity_matrix(m);
}

void volume_get_world_bounds(const wisp_volume *v, double min[3], double max[3])
{
    if (!v || !min || !max)
        return;
    aabb w = xform_world_box(&v->xf, v->bounds);
    min[0] = w.min.x;
    min[1] = w.min.y;
    min[2] = w.min.z;
    max[0] = w.max.x;
    max[1] = w.max.y;
    max[2] = w.max.z;
}

wisp_status volume_add_primitive(wisp_volume *v, const wisp_primitive *prim)
{
    if (!v)
        return WISP_STATUS_INVALID_ARGUMENT;
    wisp_status s = check_mutable(v, "add_primitive");
    if (s != WISP_STATUS_OK)
        return s;
    if (!prim)
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT, "add_primitive: prim is NULL");
    density_prims *pl = density_volume_prims(v);
    if (!density_model_has(v->model, DENSITY_TAKES_PRIMITIVES) || !pl) {
        char which[128];
        list_models_with(DENSITY_TAKES_PRIMITIVES, which, sizeof which);
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "model '%s' takes no shape primitives (only %s has a macro shape)",
                         v->model->name, which);
    }
    wisp_primitive in = {0};
    s = struct_size_read(v->ctx, "wisp_primitive", &in, sizeof in, prim, sizeof in);
    if (s != WISP_STATUS_OK)
        return s;
    shape_prim sp;
    char err[256];
    if (!shape_prim_from_public(&in, &sp, err, sizeof err))
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT, "shape[%zu]: %s", pl->count, err);
    if (pl->count == pl->cap) {
        size_t cap = pl->cap ? pl->cap * 2 : 8;
        size_t bytes;
        if (cap < pl->cap || __builtin_mul_overflow(cap, sizeof *pl->items, &bytes))
            return wisp_fail(v->ctx, WISP_STATUS_OUT_OF_MEMORY, "shape: too many primitives");
        shape_prim *p = realloc(pl->items, bytes);
        if (!p)
            return wisp_fail(v->ctx, WISP_STATUS_OUT_OF_MEMORY, "shape: out of memory");
        pl->items = p;
        pl->cap = cap;
    }
    pl->items[pl->count++] = sp;
    return WISP_STATUS_OK;
}

size_t volume_primitive_count(const wisp_volume *v)
{
    const density_prims *pl = v ? density_volume_prims(v) : NULL;
    return pl ? pl->count : 0;
}

/* Takes ownership of data (nx*ny*nz floats, checked by the caller); the
 * grid is read as POV-Ray reads a df3 unless the caller says otherwise. */
static void adopt_grid(wisp_volume *v, size_t nx, size_t ny, size_t nz, float *data)
{
    density_grid_data *g = density_volume_grid(v);
    free(g->values);
    g->values = data;
    g->dims[0] = nx;
    g->dims[1] = ny;
    g->dims[2] = nz;
    g->source = g->sampling = GRID_SAMPLE_POV_DF3;
    g->background = 0.0f;
    g->sampler = NULL;
}

/* Whether v's model takes grid data (and so keeps a density_grid_data). */
static wisp_status check_grid_model(const wisp_volume *v, const char *what)
{
    if ((!density_model_has(v->model, DENSITY_TAKES_GRID) &&
         !density_model_has(v->model, DENSITY_TAKES_MAP)) ||
        !density_volume_grid(v)) {
        char grids[128], maps[128];
        list_models_with(DENSITY_TAKES_GRID, grids, sizeof grids);
        list_models_with(DENSITY_TAKES_MAP, maps, sizeof maps);
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: model '%s' takes no grid data (only %s does, and %s a map)", what,
                         v->model->name, grids, maps);
    }
    return WISP_STATUS_OK;
}

wisp_status volume_set_grid(wisp_volume *v, size_t nx, size_t ny, size_t nz, const float *data)
{
    if (!v)
        return WISP_STATUS_INVALID_ARGUMENT;
    wisp_status s = check_mutable(v, "set_grid");
    if (s == WISP_STATUS_OK)
        s = check_grid_model(v, "set_grid");
    if (s != WISP_STATUS_OK)
        return s;
    size_t bytes;
    s = grid_check_size(v->ctx, nx, ny, nz, "set_grid", &bytes);
    if (s != WISP_STATUS_OK)
        return s;
    size_t n = bytes / sizeof(float);
    if (n > 0 && !data)
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT, "set_grid: data is NULL");
    for (size_t i = 0; i < n; i++)
        if (!(data[i] >= 0.0f) || !isfinite(data[i]))
            return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                             "set_grid: value %g at index %zu (x %zu, y %zu, z %zu) must be "
                             "finite and >= 0",
                             (double)data[i], i, i % nx, (i / nx) % ny, i / nx / ny);
    float *copy = malloc(n ? bytes : sizeof(float));
    if (!copy)
        return wisp_fail(v->ctx, WISP_STATUS_OUT_OF_MEMORY, "set_grid: cannot allocate %zu bytes",
                         bytes);
    if (n)
        memcpy(copy, data, bytes);
    adopt_grid(v, nx, ny, nz, copy);
    return WISP_STATUS_OK;
}

wisp_status volume_set_grid_from(wisp_volume *v, const wisp_grid *g)
{
    if (!v)
        return WISP_STATUS_INVALID_ARGUMENT;
    if (!g)
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT, "set_grid_from: grid is NULL");
    if (g->sampling == GRID_SAMPLE_VDB_BOX && !(g->background >= 0.0f && isfinite(g->background)))
        return wisp_fail(v->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "set_grid_from: background %g must be finite and >= 0",
                         (double)g->background);
    /* OpenVDB's sampler comes with the data (density_grid.c, layer 3, does
     * not reach up to the io layer for it). */
    const vdb_module *m = g->sampling == GRID_SAMPLE_VDB_BOX ? vdb_module_get() : NULL;
    if (g->sampling == GRID_SAMPLE_VDB_BOX && !m)
        return wisp_fail(v->ctx, WISP_STATUS_UNSUPPORTED,
                         "set_grid_from: the grid samples as OpenVDB does, and OpenVDB is not "
                         "available (wisp_has_openvdb)");
    wisp_status s = volume_set_grid(v, g->dims[0], g->dims[1], g->dims[2], g->data);
    if (s != WISP_STATUS_OK)
        return s;
    density_grid_data *d = density_volume_grid(v);
    d->source = d->sampling = g->sampling;
    d->background = g->sampling == GRID_SAMPLE_VDB_BOX ? g->background : 0.0f;
    d->sampler = m ? m->sample : NULL;
    return WISP_STATUS_OK;
}

wisp_status volume_load_df3(wisp_volume *v, const char *path)
{
    if (!v)
        return WISP_STATUS_INVALID_ARGUMENT;
    wisp_status s = check_mutable(v, "load_df3");
    if (s == WISP_STATUS_OK)
        s = check_grid_model(v, "load_df3");
    if (s != WISP_STATUS_OK)
        return s;
    wisp_grid *g;
    s = df3_read(v->ctx, path, &g);
    if (s != WISP_STATUS_OK)
        return s;
    adopt_grid(v, g->dims[0], g->dims[1], g->dims[2], g->data);
    g->data = NULL;
    grid_destroy(g);
    return WISP_STATUS_OK;
}

/* ---- commit and evaluation --------------------------------------------------- */

wisp_status volume_commit(wisp_volume *v)
{
    if (!v)
        return WISP_STATUS_INVALID_ARGUMENT;
    wisp_status s = check_mutable(v, "commit");
    if (s != WISP_STATUS_OK)
        return s;
    /* A grid asked to sample as OpenVDB does ("sampling" 2) that did not
     * come from a .vdb gets OpenVDB's sampler here, from the io layer;
     * the module is opened only then. */
    double sampling = 0.0;
    density_grid_data *g = density_volume_grid(v);
    if (density_model_has(v->model, DENSITY_TAKES_GRID) && g && !g->sampler &&
        volume_get_param(v, "sampling", &sampling) == WISP_STATUS_OK && sampling == 2.0) {
        const vdb_module *m = vdb_module_get();
        g->sampler = m ? m->sample : NULL;
    }
    char err[512] = "";
    s = v->model->commit(v, err, sizeof err);
    if (s != WISP_STATUS_OK)
        return wisp_fail(v->ctx, s, "%s volume: %s", v->model->name, err);
    v->committed = 1;
    return WISP_STATUS_OK;
}

float volume_density(const wisp_volume *v, double x, double y, double z, double t)
{
    if (!v || !v->committed)
        return 0.0f;
    return v->model->density(v, v3((float)x, (float)y, (float)z), (float)t);
}

void volume_density_batch(const wisp_volume *v, size_t n, const float *x, const float *y,
                          const float *z, float t, float *out)
{
    if (!out)
        return;
    if (!v || !v->committed || !x || !y || !z) {
        for (size_t i = 0; i < n; i++)
            out[i] = 0.0f;
        return;
    }
    if (v->model->density_batch)
        v->model->density_batch(v, n, x, y, z, t, out);
    else
        density_batch_by_points(v, n, x, y, z, t, out);
}
