/* march_cache.c: building the density caches of march_cache.h. */
#include "march_cache.h"

#include <stdlib.h>
#include <string.h>

#include "context.h"
#include "density.h"

/* The procedural bake's voxel counts: the rule of pov_export.c's plan, so a
 * cache at res R and `wisp export-pov --res R` bake the same voxels. */
static void cache_dims(const aabb b, int res, size_t n[3])
{
    double ext[3] = {(double)b.max.x - b.min.x, (double)b.max.y - b.min.y,
                     (double)b.max.z - b.min.z};
    double longest = fmax(ext[0], fmax(ext[1], ext[2]));
    for (int a = 0; a < 3; a++) {
        double k = longest > 0.0 ? floor(res * ext[a] / longest + 0.5) : 1.0;
        n[a] = k < 1.0 ? 1 : (size_t)k;
    }
}

/* A grid volume is cached when the float sampler reads it as the model
 * does: trilinear, a box (a sphere cut is the model's own business), and
 * values the model would not sanitise after blending. */
static int grid_cacheable(const wisp_volume *v)
{
    double mode = 1.0, mult = 1.0;
    if (wisp_volume_get_param(v, "interpolate", &mode) != WISP_STATUS_OK || mode < 0.5)
        return 0;
    if (wisp_volume_get_param(v, "density", &mult) != WISP_STATUS_OK || !(mult >= 0.0) ||
        !isfinite(mult))
        return 0;
    if (v->bounds_shape != WISP_BOUNDS_BOX || !v->grid)
        return 0;
    return v->grid_dims[0] > 0 && v->grid_dims[1] > 0 && v->grid_dims[2] > 0;
}

int march_cache_wanted(const wisp_volume *v)
{
    if (v->model == &density_gas_model || v->model == &density_cloud_model)
        return 1;
    return v->model == &density_grid_model && grid_cacheable(v);
}

/* Node count of an (a+p) x (b+p) x (c+p) grid, or 0 when above the cap. */
static size_t node_count(const size_t n[3], size_t extra)
{
    size_t total = 1;
    for (int a = 0; a < 3; a++) {
        size_t k = n[a] + extra;
        if (k > MARCH_CACHE_MAX_NODES || total > MARCH_CACHE_MAX_NODES / k)
            return 0;
        total *= k;
    }
    return total <= MARCH_CACHE_MAX_NODES && total * sizeof(float) <= wisp_alloc_limit() ? total : 0;
}

static void set_frame(march_cache *c, vec3 origin, aabb b, const size_t cells[3])
{
    c->origin = origin;
    vec3 ext = v3_sub(b.max, b.min);
    c->inv_h = v3(ext.x > 0.0f ? (float)cells[0] / ext.x : 0.0f,
                  ext.y > 0.0f ? (float)cells[1] / ext.y : 0.0f,
                  ext.z > 0.0f ? (float)cells[2] / ext.z : 0.0f);
}

static wisp_status build_grid(march_cache *c, const wisp_volume *v)
{
    const size_t *N = v->grid_dims;
    size_t total = node_count(N, 1);
    if (!total)
        return WISP_STATUS_OK;
    double mult = 1.0;
    wisp_volume_get_param(v, "density", &mult);
    float *node = malloc(total * sizeof *node);
    if (!node)
        return WISP_STATUS_OK; /* too big for this machine: the model reads the grid itself */
    const size_t nx = N[0] + 1, ny = N[1] + 1, nz = N[2] + 1;
    for (size_t k = 0; k < nz; k++)
        for (size_t j = 0; j < ny; j++)
            for (size_t i = 0; i < nx; i++) {
                float g = v->grid[i % N[0] + N[0] * (j % N[1] + N[1] * (k % N[2]))];
                /* a value the model's sanitising would treat specially
                 * after blending: leave this grid to the model */
                if (!(g >= 0.0f) || !isfinite(g)) {
                    free(node);
                    return WISP_STATUS_OK;
                }
                node[i + nx * (j + ny * k)] = (float)((double)g * mult);
            }
    c->node = node;
    c->n[0] = (int)nx;
    c->n[1] = (int)ny;
    c->n[2] = (int)nz;
    c->half_open = 1;
    c->voxels = N[0] * N[1] * N[2];
    set_frame(c, v->bounds.min, v->bounds, N);
    return WISP_STATUS_OK;
}

/* The render's progress callback, asked only whether to go on. */
typedef struct poll_only {
    wisp_progress_fn fn;
    void *user;
} poll_only;

static bool poll_fn(void *user, double done)
{
    (void)done;
    const poll_only *p = user;
    return p->fn ? p->fn(p->user, 0.0) : true;
}

static wisp_status build_procedural(march_cache *c, const wisp_volume *v, int res, float t,
                                    wisp_progress_fn progress, void *user)
{
    size_t n[3];
    cache_dims(v->bounds, res, n);
    size_t total = node_count(n, 2);
    if (!total)
        return WISP_STATUS_OK;
    size_t voxels = n[0] * n[1] * n[2];
    float *baked = malloc(voxels * sizeof *baked);
    float *node = calloc(total, sizeof *node);
    if (!baked || !node) {
        free(baked);
        free(node);
        return WISP_STATUS_OK; /* the model is used instead */
    }
    poll_only p = {progress, user};
    wisp_status s = wisp_bake_into(v, n[0], n[1], n[2], t, poll_fn, &p, baked);
    if (s != WISP_STATUS_OK) {
        free(baked);
        free(node);
        return s;
    }
    const size_t nx = n[0] + 2, ny = n[1] + 2;
    for (size_t k = 0; k < n[2]; k++)
        for (size_t j = 0; j < n[1]; j++)
            memcpy(node + 1 + nx * ((j + 1) + ny * (k + 1)), baked + n[0] * (j + n[1] * k),
                   n[0] * sizeof *node);
    free(baked);
    c->node = node;
    c->n[0] = (int)nx;
    c->n[1] = (int)ny;
    c->n[2] = (int)(n[2] + 2);
    c->half_open = 0;
    c->voxels = voxels;
    /* node m sits at min + (m - 1/2) h */
    vec3 h = v3_sub(v->bounds.max, v->bounds.min);
    h = v3(h.x / (float)n[0], h.y / (float)n[1], h.z / (float)n[2]);
    set_frame(c, v3_sub(v->bounds.min, v3_scale(h, 0.5f)), v->bounds, n);
    return WISP_STATUS_OK;
}

wisp_status march_cache_build(march_cache *c, const wisp_volume *v, int res, float t,
                              wisp_progress_fn progress, void *user)
{
    memset(c, 0, sizeof *c);
    if (!march_cache_wanted(v))
        return WISP_STATUS_OK;
    if (v->model == &density_grid_model)
        return build_grid(c, v);
    if (res < 1)
        return WISP_STATUS_OK;
    return build_procedural(c, v, res, t, progress, user);
}

void march_cache_release(march_cache *c)
{
    free(c->node);
    memset(c, 0, sizeof *c);
}
