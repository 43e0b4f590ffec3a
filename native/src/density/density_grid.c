/* density_grid.c: model "grid", a dense float grid (wisp_volume_set_grid, a
 * df3 file or a .vdb grid) mapped onto the volume's bounds, read by the
 * rule its data came with (grid_sampling, grid.h; docs/models.md).
 *
 * GRID_SAMPLE_POV_DF3, exactly as POV-Ray 3.7 samples `density_file df3`
 * (docs/povray.md, read in POV-Ray's source):
 *   E = (p - min) / (max - min); the density is 0 unless 0 <= E < 1 on
 *   every axis (half-open: E = 1 gives 0); per axis u = E N, i = floor(u),
 *   f = u - i;
 *   interpolate 0 (nearest): V[i], voxel i covering [i/N, (i+1)/N);
 *   interpolate 1 (trilinear): lerp(V[i], V[(i+1) mod N], f) per axis, so
 *   sample i sits at i/N and the last cell wraps to V[0].
 *   The arithmetic is in double, as POV-Ray's.
 *
 * GRID_SAMPLE_VDB_BOX, as OpenVDB samples the grid the block was copied
 * from: voxel i's sample sits at its centre, index point i = E N - 1/2;
 * interpolate 1 is tools::BoxSampler (trilinear over the eight voxels
 * around the point), 0 tools::PointSampler (the nearest centre), both run
 * by the OpenVDB module on the block (the volume is handed the sampler
 * with the data, wisp_volume_set_grid_from), whose outside reads
 * the grid's background; 0 outside the bounds (closed: the outer voxels'
 * faces, where BoxSampler has blended half-way to the background).
 *
 * The parameter sampling overrides the data's own rule (1 POV-Ray's, 2
 * OpenVDB's with background 0 for data not from a .vdb); commit resolves it
 * into the grid data's sampling (density.h's density_grid_data, the
 * model's model_state), which the density cache and the export read too.
 * Either way the result is multiplied by the parameter density. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "density.h"
#include "density_util.h"
#include "grid.h"

enum { G_DENSITY, G_INTERPOLATE, G_SAMPLING, G_COUNT };

static const density_param_row grid_params[G_COUNT] = {
    [G_DENSITY] = {"density", WISP_PARAM_FLOAT, 1.0, 0.0, 1e6, "1/m",
                   "multiplies the grid's values (a df3 reads as integer/max in [0, 1])"},
    [G_INTERPOLATE] = {"interpolate", WISP_PARAM_INT, 1.0, 0.0, 1.0, "",
                       "0 nearest voxel, 1 trilinear (POV-Ray's sampling: with its wrap of the "
                       "last cell; OpenVDB's: BoxSampler)"},
    [G_SAMPLING] = {"sampling", WISP_PARAM_INT, 0.0, 0.0, 2.0, "",
                    "0 as the data's own file is read (a df3 or array as POV-Ray reads a df3, "
                    "a .vdb as OpenVDB reads it), 1 POV-Ray's, 2 OpenVDB's (docs/models.md)"},
};

typedef struct grid_state {
    float max_value; /* largest grid value (and background), for max_density */
    /* GRID_SAMPLE_VDB_BOX: the block OpenVDB's sampler reads */
    grid_block block;
} grid_state;

static wisp_status grid_commit(wisp_volume *v, char *err, size_t errlen)
{
    density_grid_data *g = density_grid_data_of(v);
    if (!g->values) {
        snprintf(err, errlen,
                 "model 'grid' has no data: give it a grid (wisp_volume_set_grid) or a df3 "
                 "file (wisp_volume_load_df3, scene key \"file\")");
        return WISP_STATUS_INVALID_ARGUMENT;
    }
    const int choice = (int)v->params[G_SAMPLING];
    g->sampling = choice == 1   ? GRID_SAMPLE_POV_DF3
                  : choice == 2 ? GRID_SAMPLE_VDB_BOX
                                : g->source;
    if (g->sampling == GRID_SAMPLE_VDB_BOX && !g->sampler) {
        snprintf(err, errlen, "a grid read from a .vdb is sampled by OpenVDB, which is not "
                              "available (wisp_has_openvdb)");
        return WISP_STATUS_UNSUPPORTED;
    }
    grid_state *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return WISP_STATUS_OUT_OF_MEMORY;
    }
    size_t n = g->dims[0] * g->dims[1] * g->dims[2];
    float m = g->sampling == GRID_SAMPLE_VDB_BOX ? g->background : 0.0f;
    for (size_t i = 0; i < n; i++)
        if (g->values[i] > m)
            m = g->values[i];
    s->max_value = m;
    if (g->sampling == GRID_SAMPLE_VDB_BOX) {
        s->block.data = g->values;
        for (int a = 0; a < 3; a++)
            s->block.n[a] = g->dims[a];
        s->block.background = g->background;
    }
    v->state = s;
    return WISP_STATUS_OK;
}

static void grid_release(wisp_volume *v)
{
    free(v->state);
    v->state = NULL;
}

static inline double lerp_d(double f, double a, double b) { return a + f * (b - a); }

/* GRID_SAMPLE_VDB_BOX: OpenVDB's sampler at the point's index coordinates. */
static float vdb_density(const wisp_volume *v, vec3 p)
{
    const grid_state *s = v->state;
    const double P[3] = {p.x, p.y, p.z};
    const double lo[3] = {v->bounds.min.x, v->bounds.min.y, v->bounds.min.z};
    const double hi[3] = {v->bounds.max.x, v->bounds.max.y, v->bounds.max.z};
    double ijk[3];
    for (int a = 0; a < 3; a++) {
        double e = (P[a] - lo[a]) / (hi[a] - lo[a]);
        if (!(e >= 0.0 && e <= 1.0)) /* closed, and NaN gives 0 */
            return 0.0f;
        ijk[a] = e * (double)s->block.n[a] - 0.5;
    }
    if (v->bounds_shape == WISP_BOUNDS_SPHERE && !shape_bounds_inside(v->bounds_shape, v->bounds, p))
        return 0.0f;
    double d = density_grid_data_of(v)->sampler(&s->block, v->params[G_INTERPOLATE] < 0.5, ijk);
    return density_sanitize((float)(d * v->params[G_DENSITY]));
}

static float grid_density(const wisp_volume *v, vec3 p, float t)
{
    (void)t;
    const density_grid_data *g = density_grid_data_of(v);
    if (g->sampling == GRID_SAMPLE_VDB_BOX)
        return vdb_density(v, p);
    const size_t nx = g->dims[0], ny = g->dims[1], nz = g->dims[2];
    if (nx == 0 || ny == 0 || nz == 0) /* POV-Ray: a zero size reads as density 0 */
        return 0.0f;
    const double P[3] = {p.x, p.y, p.z};
    const double lo[3] = {v->bounds.min.x, v->bounds.min.y, v->bounds.min.z};
    const double hi[3] = {v->bounds.max.x, v->bounds.max.y, v->bounds.max.z};
    const size_t N[3] = {nx, ny, nz};
    size_t i0[3], i1[3];
    double f[3];
    const int mode = (int)v->params[G_INTERPOLATE];
    for (int a = 0; a < 3; a++) {
        double e = (P[a] - lo[a]) / (hi[a] - lo[a]);
        if (!(e >= 0.0 && e < 1.0)) /* half-open, and NaN gives 0 */
            return 0.0f;
        double u = e * (double)N[a];
        double fl = floor(u);
        size_t i = (size_t)fl;
        /* e < 1 but e*N may round up to N: stay on the last voxel. */
        if (i >= N[a])
            i = N[a] - 1;
        i0[a] = i;
        i1[a] = (i + 1) % N[a];
        f[a] = u - fl;
        if (f[a] < 0.0)
            f[a] = 0.0;
    }
    if (v->bounds_shape == WISP_BOUNDS_SPHERE && !shape_bounds_inside(v->bounds_shape, v->bounds, p))
        return 0.0f;
    const float *V = g->values;
#define AT(i, j, k) ((double)V[(i) + nx * ((j) + ny * (k))])
    double d;
    if (mode == 0) {
        d = AT(i0[0], i0[1], i0[2]);
    } else {
        double c00 = lerp_d(f[0], AT(i0[0], i0[1], i0[2]), AT(i1[0], i0[1], i0[2]));
        double c10 = lerp_d(f[0], AT(i0[0], i1[1], i0[2]), AT(i1[0], i1[1], i0[2]));
        double c01 = lerp_d(f[0], AT(i0[0], i0[1], i1[2]), AT(i1[0], i0[1], i1[2]));
        double c11 = lerp_d(f[0], AT(i0[0], i1[1], i1[2]), AT(i1[0], i1[1], i1[2]));
        d = lerp_d(f[2], lerp_d(f[1], c00, c10), lerp_d(f[1], c01, c11));
    }
#undef AT
    return density_sanitize((float)(d * v->params[G_DENSITY]));
}

static float grid_max(const wisp_volume *v, aabb box, float t)
{
    (void)t;
    const grid_state *s = v->state;
    aabb b = v->bounds;
    if (box.max.x < b.min.x || box.min.x > b.max.x || box.max.y < b.min.y ||
        box.min.y > b.max.y || box.max.z < b.min.z || box.min.z > b.max.z)
        return 0.0f;
    return s->max_value * density_param(v, G_DENSITY);
}

/* The density cache reads a grid as the model does when the read is
 * trilinear, a box (a sphere cut is the model's own business), and the
 * values are ones the model would not sanitise after blending. */
static int grid_cacheable(const wisp_volume *v)
{
    double mode = v->params[G_INTERPOLATE], mult = v->params[G_DENSITY];
    if (mode < 0.5 || !(mult >= 0.0) || !isfinite(mult))
        return 0;
    const density_grid_data *g = density_grid_data_of(v);
    if (v->bounds_shape != WISP_BOUNDS_BOX || !g->values)
        return 0;
    return g->dims[0] > 0 && g->dims[1] > 0 && g->dims[2] > 0;
}

const density_model density_grid_model = {
    .name = "grid",
    .help = "a dense grid, df3 or .vdb file mapped onto the bounds, sampled as POV-Ray 3.7 "
            "reads a df3 or as OpenVDB reads a .vdb",
    .params = grid_params,
    .param_count = G_COUNT,
    .flags = DENSITY_TAKES_GRID | DENSITY_CACHEABLE,
    .cacheable = grid_cacheable,
    .commit = grid_commit,
    .release = grid_release,
    .create = density_grid_data_create,
    .destroy = density_grid_data_destroy,
    .grid_data = density_grid_data_of,
    .density = grid_density,
    .density_batch = density_batch_by_points,
    .max_density = grid_max,
};
