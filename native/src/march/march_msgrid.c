/* march_msgrid.c: building the multiple-scattering light grid
 * (march_msgrid.h) from paths of the path integrator. */
#include "march_msgrid.h"

#include <math.h>
#include <omp.h>
#include <stdatomic.h>
#include <stdlib.h>

#include "context.h"
#include "march_path.h"

/* How often thread 0 polls progress for a cancel while nodes are traced. */
#define MSGRID_POLL_NODES 64

/* The majorant cell of coordinate f on an axis of n cells, clamped in
 * float before the cast: past -2 or n + 1 every neighbour is outside the
 * grid anyway, and a node of bounds far larger than their cells (or a NaN)
 * would overflow int.  Unlike cell_index it keeps points outside the grid
 * outside, so that they see no live neighbour. */
static int node_cell(float f, int n)
{
    return !(f >= -2.0f) ? -2 : f > (float)n + 1.0f ? n + 1 : (int)f;
}

/* Whether any majorant cell within one cell of p is live: a node there
 * can be read by a trilinear lookup from a point with density. */
static int node_live(const march_majorant *m, vec3 p)
{
    int c[3] = {node_cell((p.x - m->box.min.x) * m->inv_cell.x, m->n[0]),
                node_cell((p.y - m->box.min.y) * m->inv_cell.y, m->n[1]),
                node_cell((p.z - m->box.min.z) * m->inv_cell.z, m->n[2])};
    for (int dz = -1; dz <= 1; dz++)
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                int i = c[0] + dx, j = c[1] + dy, k = c[2] + dz;
                if (i < 0 || j < 0 || k < 0 || i >= m->n[0] || j >= m->n[1] || k >= m->n[2])
                    continue;
                if (m->cell[((size_t)k * (size_t)m->n[1] + (size_t)j) * (size_t)m->n[0] + (size_t)i] > 0.0f)
                    return 1;
            }
    return 0;
}

static wisp_status grid_trace(march_ctx *mc, march_scratch *scratch, int nthreads, int res, int paths,
                              wisp_progress_fn progress, void *user);

wisp_status march_msgrid_build(march_ctx *mc, march_scratch *scratch, int nthreads, int res, int paths,
                               wisp_progress_fn progress, void *user)
{
    /* the grid's paths scatter by each phase's Henyey-Greenstein stand-in
     * (march_msgrid.h); the integrator's own single scattering keeps the
     * phase */
    phase_fn *kept = malloc((mc->volume_count ? mc->volume_count : 1) * sizeof *kept);
    if (!kept)
        return wisp_fail(mc->scene->ctx, WISP_STATUS_OUT_OF_MEMORY, "render: out of memory");
    for (size_t v = 0; v < mc->volume_count; v++) {
        kept[v] = mc->volumes[v].phase;
        phase_pov_equivalent(&kept[v], &mc->volumes[v].phase);
    }
    wisp_status st = grid_trace(mc, scratch, nthreads, res, paths, progress, user);
    for (size_t v = 0; v < mc->volume_count; v++)
        mc->volumes[v].phase = kept[v];
    free(kept);
    return st;
}

static wisp_status grid_trace(march_ctx *mc, march_scratch *scratch, int nthreads, int res, int paths,
                              wisp_progress_fn progress, void *user)
{
    for (size_t v = 0; v < mc->volume_count; v++) {
        march_volume *mv = &mc->volumes[v];
        march_msgrid *g = &mv->ms;
        if (!mv->scatters)
            continue;
        vec3 size = v3_sub(mv->box.max, mv->box.min);
        float longest = fmaxf(size.x, fmaxf(size.y, size.z)), sz[3] = {size.x, size.y, size.z};
        float inv[3];
        for (int a = 0; a < 3; a++) {
            int n = longest > 0.0f ? (int)ceilf((float)res * sz[a] / longest) : 2;
            g->n[a] = n < 2 ? 2 : n;
            inv[a] = sz[a] > 0.0f ? (float)(g->n[a] - 1) / sz[a] : 0.0f;
        }
        g->origin = mv->box.min;
        g->inv_h = v3(inv[0], inv[1], inv[2]);
        size_t count = (size_t)g->n[0] * (size_t)g->n[1] * (size_t)g->n[2];
        g->node = calloc(count, sizeof *g->node);
        g->flux = calloc(count, sizeof *g->flux);
        if (!g->node || !g->flux)
            return wisp_fail(mc->scene->ctx, WISP_STATUS_OUT_OF_MEMORY, "render: out of memory");
        atomic_int cancel = 0;
#pragma omp parallel num_threads(nthreads)
        {
            march_scratch *sc = &scratch[omp_get_thread_num()];
            int tid = omp_get_thread_num();
            long done = 0;
#pragma omp for schedule(dynamic, 16)
            for (long q = 0; q < (long)count; q++) {
                if (atomic_load(&cancel))
                    continue;
                if (tid == 0 && progress && ++done % MSGRID_POLL_NODES == 0 && !progress(user, 0.0))
                    atomic_store(&cancel, 1);
                int i = (int)(q % g->n[0]), j = (int)(q / g->n[0] % g->n[1]), k = (int)(q / g->n[0] / g->n[1]);
                vec3 p = v3(g->origin.x + (inv[0] > 0.0f ? (float)i / inv[0] : 0.0f),
                            g->origin.y + (inv[1] > 0.0f ? (float)j / inv[1] : 0.0f),
                            g->origin.z + (inv[2] > 0.0f ? (float)k / inv[2] : 0.0f));
                vec3 pl = p, dl = v3(0, 0, 1);
                march_volume_ray(mv, &pl, &dl);
                if (!node_live(&mv->maj, pl))
                    continue;
                /* one stream per node, whatever thread traces it */
                rng_stream r = rng_stream_at((uint32_t)q, (uint32_t)v, 0u, 0x35f1u, mc->seed);
                vec3 sum = v3(0, 0, 0), flux = v3(0, 0, 0);
                for (int s = 0; s < paths; s++) {
                    float z = 1.0f - 2.0f * rng_01(&r), phi = 6.28318531f * rng_01(&r);
                    float rr = sqrtf(fmaxf(0.0f, 1.0f - z * z));
                    vec3 d = v3(rr * cosf(phi), rr * sinf(phi), z);
                    vec3 L = march_path(mc, sc, p, d, &r, 0, NULL);
                    if (isfinite(L.x) && isfinite(L.y) && isfinite(L.z)) {
                        sum = v3_add(sum, L);
                        /* L_s arrives from d: the light travels along -d,
                         * and k's alpha is the dot of d with the view */
                        flux = v3_madd(flux, d, (L.x + L.y + L.z) * (1.0f / 3.0f));
                    }
                }
                g->node[q] = v3_scale(sum, 1.0f / (float)paths);
                g->flux[q] = v3_scale(flux, 1.0f / (float)paths);
            }
        }
        if (atomic_load(&cancel))
            return wisp_fail(mc->scene->ctx, WISP_STATUS_CANCELLED, "render: cancelled");
    }
    return WISP_STATUS_OK;
}

void march_msgrid_release(march_msgrid *g)
{
    free(g->node);
    free(g->flux);
    g->node = g->flux = NULL;
}
