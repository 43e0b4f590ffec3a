/* march_msgrid.c: building the multiple-scattering light grid
 * (march_msgrid.h): the lights' part from photons (march_photon.h), the
 * rest from camera paths of the path integrator at the nodes. */
#include "march_msgrid.h"

#include <math.h>
#include <omp.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>

#include "context.h"
#include "march_path.h"
#include "march_photon.h"

/* How often thread 0 polls progress for a cancel while nodes are traced. */
#define MSGRID_POLL_NODES 64
/* Nodes times paths per node over this is the photon count: a photon's
 * collisions inform every node along its track, where a camera path from
 * a node informs that node alone. */
#define PHOTON_SHARE 8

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

/* Shapes volume mv's grid: res nodes along the longest side of its
 * bounds, at least 2 on every axis, spanning the bounds. */
static int msgrid_shape(march_volume *mv, int res)
{
    march_msgrid *g = &mv->ms;
    vec3 size = v3_sub(mv->box.max, mv->box.min);
    float longest = fmaxf(size.x, fmaxf(size.y, size.z)), sz[3] = {size.x, size.y, size.z};
    float inv[3];
    for (int a = 0; a < 3; a++) {
        /* a side of inf (bounds near FLT_MAX, scaled) gives inf / inf: NaN,
         * which no int holds; such an axis gets 2 nodes (and is flat) */
        float f = (float)res * sz[a] / longest;
        int n = f >= 0.0f && f <= (float)res ? (int)ceilf(f) : 2;
        g->n[a] = n < 2 ? 2 : n;
        inv[a] = sz[a] > 0.0f ? (float)(g->n[a] - 1) / sz[a] : 0.0f;
    }
    g->origin = mv->box.min;
    g->inv_h = v3(inv[0], inv[1], inv[2]);
    size_t count = (size_t)g->n[0] * (size_t)g->n[1] * (size_t)g->n[2];
    g->node = calloc(count, sizeof *g->node);
    g->flux = calloc(count, sizeof *g->flux);
    return g->node && g->flux;
}

static size_t grid_count(const march_msgrid *g) { return (size_t)g->n[0] * (size_t)g->n[1] * (size_t)g->n[2]; }

/* Node q's position. */
static vec3 grid_node(const march_msgrid *g, size_t q)
{
    size_t i = q % (size_t)g->n[0], j = q / (size_t)g->n[0] % (size_t)g->n[1], k = q / (size_t)g->n[0] / (size_t)g->n[1];
    return v3(g->origin.x + (g->inv_h.x > 0.0f ? (float)i / g->inv_h.x : 0.0f),
              g->origin.y + (g->inv_h.y > 0.0f ? (float)j / g->inv_h.y : 0.0f),
              g->origin.z + (g->inv_h.z > 0.0f ? (float)k / g->inv_h.z : 0.0f));
}

/* Whether node q of volume mv's grid can be read (node_live). */
static int grid_live(const march_volume *mv, size_t q)
{
    vec3 pl = grid_node(&mv->ms, q), dl = v3(0, 0, 1);
    march_volume_ray(mv, &pl, &dl);
    return node_live(&mv->maj, pl);
}

/* ---- the lights' part: photons (march_photon.h) ----
 *
 * A node holds the mean of J over its trilinear tent (the function whose
 * blend the render reads) weighted by the square root of the volume's
 * density:
 *   J_n = integral of tent_n sqrt(rho) phi / (4 pi integral of tent_n sqrt(rho)),
 * phi the fluence of light scattered at least once.  The numerator is the
 * photons' collision estimate (march_photon_track_fn), each collision
 * splatted to its cell's eight nodes; the denominator a quadrature of the
 * density (tent_density).  The weight is measured, not derived: the render
 * reads J where the volume scatters, and sees mostly a cloud's outer
 * skin, where J is lower than deeper in.  A plain mean over the tent
 * (rho^0) blurs the air's darkness into the cloud (a back-lit cumulus at 40
 * nodes 5% dark against Cycles); rho^1 lifts the skin to the inside's
 * light (a small cumulus at 16 nodes 11% bright against the path
 * integrator); rho^(1/2) keeps both within 2.2%, and every box of the
 * Cycles tier (uniform inside) is the same under any weight.
 * Sums are kept per thread in fixed point and added as integers, so the
 * grid is the same for any thread count and any order of photons. */

/* Fixed-point units per unit of deposit: a photon of the mean power
 * colliding at sqrt(rho) / mu of one cell's side. */
#define MSGRID_FIXED 16777216.0f
/* The largest deposit in fixed point, far below where 10^7 of them would
 * overflow a node's sum (a guard: a sane scene's are ~2^24). */
#define MSGRID_FIXED_MAX 6.8e10f
/* The per-thread sums of the photon pass take this much at most. */
#define MSGRID_TALLY_BYTES ((size_t)1 << 30)

typedef struct photon_tally {
    const march_ctx *mc;
    int64_t **acc;          /* per volume: 6 per node (J's rgb, F's xyz), NULL: no grid */
    const float *to_units;  /* per volume: fixed-point units per unit of power times length */
} photon_tally;

static void tally_node(int64_t *acc, const march_msgrid *g, int i, int j, int k, float wt, const float *v)
{
    if (i < 0 || j < 0 || k < 0 || i >= g->n[0] || j >= g->n[1] || k >= g->n[2] || !(wt > 0.0f))
        return;
    int64_t *a = acc + 6 * (((size_t)k * (size_t)g->n[1] + (size_t)j) * (size_t)g->n[0] + (size_t)i);
    for (int c = 0; c < 6; c++)
        a[c] += (int64_t)clampf(v[c] * wt, -MSGRID_FIXED_MAX, MSGRID_FIXED_MAX);
}

static void photon_track(void *user, int volume, vec3 p, vec3 d, float rho, vec3 w)
{
    photon_tally *pt = user;
    if (!pt->acc[volume])
        return;
    const march_msgrid *g = &pt->mc->volumes[volume].ms;
    vec3 u = v3_mul(v3_sub(p, g->origin), g->inv_h);
    float q = pt->to_units[volume] * sqrtf(rho), gw = (w.x + w.y + w.z) * (1.0f / 3.0f) * q;
    /* F gathers the direction the light comes from, -d */
    float val[6] = {w.x * q, w.y * q, w.z * q, -d.x * gw, -d.y * gw, -d.z * gw};
    if (!(isfinite(val[0]) && isfinite(val[1]) && isfinite(val[2]) && isfinite(gw)))
        return;
    /* a collision lies in the volume's bounds: the grid's, give or take
     * rounding (and a transformed volume's oriented box inside them) */
    if (!(u.x > -1.0f && u.y > -1.0f && u.z > -1.0f && u.x < (float)g->n[0] && u.y < (float)g->n[1] &&
          u.z < (float)g->n[2]))
        return;
    float fx = floorf(u.x), fy = floorf(u.y), fz = floorf(u.z);
    int i0 = (int)fx, j0 = (int)fy, k0 = (int)fz;
    float ax = u.x - fx, ay = u.y - fy, az = u.z - fz;
    for (int c = 0; c < 8; c++) {
        float wt = ((c & 1) ? ax : 1.0f - ax) * ((c & 2) ? ay : 1.0f - ay) * ((c & 4) ? az : 1.0f - az);
        tally_node(pt->acc[volume], g, i0 + (c & 1), j0 + ((c >> 1) & 1), k0 + ((c >> 2) & 1), wt, val);
    }
}

/* The integral of each node's tent times the square root of volume mv's
 * density, the denominator of the node's weighted mean: a midpoint rule
 * of MSGRID_QUAD^3 points per cell. */
#define MSGRID_QUAD 2
static double *tent_density(const march_ctx *mc, march_scratch *scratch, int nthreads, const march_volume *mv)
{
    const march_msgrid *g = &mv->ms;
    double *den = calloc(grid_count(g), sizeof *den);
    if (!den)
        return NULL;
    int cells = (g->n[0] - 1) * (g->n[1] - 1) * (g->n[2] - 1);
    const int Q = MSGRID_QUAD, nq = Q * Q * Q;
    /* per cell its 8 corners' sums, then added serially: the same sums
     * for any thread count */
    float *part = malloc((size_t)cells * 8 * sizeof *part);
    if (!part) {
        free(den);
        return NULL;
    }
#pragma omp parallel for num_threads(nthreads) schedule(dynamic, 64)
    for (int c = 0; c < cells; c++) {
        march_scratch *sc = &scratch[omp_get_thread_num()];
        int i = c % (g->n[0] - 1), j = c / (g->n[0] - 1) % (g->n[1] - 1), k = c / (g->n[0] - 1) / (g->n[1] - 1);
        float x[MSGRID_QUAD * MSGRID_QUAD * MSGRID_QUAD], y[MSGRID_QUAD * MSGRID_QUAD * MSGRID_QUAD],
            z[MSGRID_QUAD * MSGRID_QUAD * MSGRID_QUAD], dn[MSGRID_QUAD * MSGRID_QUAD * MSGRID_QUAD];
        float fr[MSGRID_QUAD * MSGRID_QUAD * MSGRID_QUAD][3];
        for (int q = 0; q < nq; q++) {
            fr[q][0] = ((float)(q % Q) + 0.5f) / (float)Q;
            fr[q][1] = ((float)(q / Q % Q) + 0.5f) / (float)Q;
            fr[q][2] = ((float)(q / Q / Q) + 0.5f) / (float)Q;
            x[q] = g->origin.x + ((float)i + fr[q][0]) / g->inv_h.x;
            y[q] = g->origin.y + ((float)j + fr[q][1]) / g->inv_h.y;
            z[q] = g->origin.z + ((float)k + fr[q][2]) / g->inv_h.z;
        }
        march_density(mc, sc, mv, (size_t)nq, x, y, z, dn);
        for (int q = 0; q < nq; q++)
            dn[q] = sqrtf(dn[q]);
        for (int corner = 0; corner < 8; corner++) {
            float sum = 0.0f;
            for (int q = 0; q < nq; q++)
                sum += dn[q] * ((corner & 1) ? fr[q][0] : 1.0f - fr[q][0]) *
                       ((corner & 2) ? fr[q][1] : 1.0f - fr[q][1]) * ((corner & 4) ? fr[q][2] : 1.0f - fr[q][2]);
            part[(size_t)c * 8 + (size_t)corner] = sum / (float)nq;
        }
    }
    for (int c = 0; c < cells; c++) {
        int i = c % (g->n[0] - 1), j = c / (g->n[0] - 1) % (g->n[1] - 1), k = c / (g->n[0] - 1) / (g->n[1] - 1);
        for (int corner = 0; corner < 8; corner++) {
            size_t q = ((size_t)(k + ((corner >> 2) & 1)) * (size_t)g->n[1] + (size_t)(j + ((corner >> 1) & 1))) *
                           (size_t)g->n[0] +
                       (size_t)(i + (corner & 1));
            den[q] += part[(size_t)c * 8 + (size_t)corner];
        }
    }
    free(part);
    /* in units of density times a cell's volume */
    return den;
}

/* The lights' part of every grid, from `photons` photons: each node's
 * density-weighted mean of the fluence over its tent, over 4 pi. */
static wisp_status grid_photons(march_ctx *mc, march_scratch *scratch, int nthreads, long photons,
                                wisp_progress_fn progress, void *user)
{
    march_photon_lights pl;
    if (!march_photon_lights_init(&pl, mc))
        return wisp_fail(mc->scene->ctx, WISP_STATUS_OUT_OF_MEMORY, "render: out of memory");
    if (!(pl.power > 0.0f) || photons < 1) {
        march_photon_lights_release(&pl);
        return WISP_STATUS_OK;
    }
    size_t nv = mc->volume_count, nodes = 0;
    for (size_t v = 0; v < nv; v++)
        nodes += mc->volumes[v].ms.node ? grid_count(&mc->volumes[v].ms) : 0;
    /* every thread keeps its own sums: so many threads at most as keep
     * them within MSGRID_TALLY_BYTES (a single one always) */
    size_t per = nodes * 6 * sizeof(int64_t);
    if (per && (size_t)nthreads * per > MSGRID_TALLY_BYTES)
        nthreads = MSGRID_TALLY_BYTES / per > 1 ? (int)(MSGRID_TALLY_BYTES / per) : 1;
    int64_t **acc = calloc((size_t)nthreads * (nv ? nv : 1), sizeof *acc);
    int ok = acc != NULL;
    float *to_units = calloc(nv ? nv : 1, sizeof *to_units);
    ok = ok && to_units;
    float mean = pl.power / (float)photons; /* a photon's mean power */
    for (size_t v = 0; ok && v < nv; v++) {
        const march_msgrid *g = &mc->volumes[v].ms;
        to_units[v] = MSGRID_FIXED * v3_max_coord(g->inv_h) / mean;
        for (int t = 0; ok && t < nthreads && g->node; t++)
            ok = (acc[(size_t)t * nv + v] = calloc(6 * grid_count(g), sizeof **acc)) != NULL;
    }
    atomic_int cancel = 0;
    if (ok) {
#pragma omp parallel num_threads(nthreads)
        {
            int tid = omp_get_thread_num();
            march_scratch *sc = &scratch[tid];
            long done = 0;
#pragma omp for schedule(dynamic, 256)
            for (long i = 0; i < photons; i++) {
                if (atomic_load(&cancel))
                    continue;
                if (tid == 0 && progress && ++done % (MSGRID_POLL_NODES * 16) == 0 && !progress(user, 0.0))
                    atomic_store(&cancel, 1);
                /* one stream per photon, whatever thread traces it */
                rng_stream r = rng_stream_at((uint32_t)i, (uint32_t)(i >> 32), 1u, 0x9f07u, mc->seed);
                photon_tally pt = {mc, acc + (size_t)tid * nv, to_units};
                march_photon_trace(mc, sc, &pl, photons, &r, photon_track, &pt);
            }
        }
    }
    for (size_t v = 0; ok && !atomic_load(&cancel) && v < nv; v++) {
        march_volume *mv = &mc->volumes[v];
        march_msgrid *g = &mv->ms;
        if (!g->node)
            continue;
        double *den = tent_density(mc, scratch, nthreads, mv);
        if (!(ok = den != NULL))
            break;
        /* J = (integral of tent sqrt(rho) fluence) / (4 pi integral of
         * tent sqrt(rho)); den is in sqrt(rho) times a cell's volume */
        double cell = 1.0 / ((double)g->inv_h.x * (double)g->inv_h.y * (double)g->inv_h.z);
        double unit = 1.0 / ((double)to_units[v] * 4.0 * 3.14159265358979 * cell);
        for (size_t q = 0; q < grid_count(g); q++) {
            int64_t sum[6] = {0};
            for (int t = 0; t < nthreads; t++)
                for (int c = 0; c < 6; c++)
                    sum[c] += acc[(size_t)t * nv + v][6 * q + c];
            if (!(den[q] > 0.0))
                continue;
            double back = unit / den[q];
            g->node[q] = v3_add(g->node[q], v3((float)(sum[0] * back), (float)(sum[1] * back), (float)(sum[2] * back)));
            g->flux[q] = v3_add(g->flux[q], v3((float)(sum[3] * back), (float)(sum[4] * back), (float)(sum[5] * back)));
        }
        free(den);
    }
    if (acc)
        for (size_t i = 0; i < (size_t)nthreads * nv; i++)
            free(acc[i]);
    free(acc);
    free(to_units);
    march_photon_lights_release(&pl);
    if (!ok)
        return wisp_fail(mc->scene->ctx, WISP_STATUS_OUT_OF_MEMORY, "render: out of memory");
    if (atomic_load(&cancel))
        return wisp_fail(mc->scene->ctx, WISP_STATUS_CANCELLED, "render: cancelled");
    return WISP_STATUS_OK;
}

/* ---- camera paths from the nodes ----
 * paths per live node, in directions spread over the sphere: J is their
 * mean, F the mean of their grey part times the direction (flags: the
 * march_path flags, PATH_NO_LIGHTS when photons carry the lights). */
static wisp_status grid_paths(march_ctx *mc, march_scratch *scratch, int nthreads, int paths, int flags,
                              wisp_progress_fn progress, void *user)
{
    for (size_t v = 0; v < mc->volume_count; v++) {
        march_volume *mv = &mc->volumes[v];
        march_msgrid *g = &mv->ms;
        if (!g->node)
            continue;
        size_t count = grid_count(g);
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
                if (!grid_live(mv, (size_t)q))
                    continue;
                vec3 p = grid_node(g, (size_t)q);
                /* one stream per node, whatever thread traces it */
                rng_stream r = rng_stream_at((uint32_t)q, (uint32_t)v, 0u, 0x35f1u, mc->seed);
                vec3 sum = v3(0, 0, 0), flux = v3(0, 0, 0);
                for (int s = 0; s < paths; s++) {
                    float z = 1.0f - 2.0f * rng_01(&r), phi = 6.28318531f * rng_01(&r);
                    float rr = sqrtf(fmaxf(0.0f, 1.0f - z * z));
                    vec3 d = v3(rr * cosf(phi), rr * sinf(phi), z);
                    vec3 L = march_path(mc, sc, p, d, &r, flags, NULL);
                    if (isfinite(L.x) && isfinite(L.y) && isfinite(L.z)) {
                        sum = v3_add(sum, L);
                        /* L_s arrives from d: the light travels along -d,
                         * and k's alpha is the dot of d with the view */
                        flux = v3_madd(flux, d, (L.x + L.y + L.z) * (1.0f / 3.0f));
                    }
                }
                g->node[q] = v3_add(g->node[q], v3_scale(sum, 1.0f / (float)paths));
                g->flux[q] = v3_add(g->flux[q], v3_scale(flux, 1.0f / (float)paths));
            }
        }
        if (atomic_load(&cancel))
            return wisp_fail(mc->scene->ctx, WISP_STATUS_CANCELLED, "render: cancelled");
    }
    return WISP_STATUS_OK;
}

/* Whether the scene has light the photons do not carry: the volumes'
 * emission, the thesis's ambient, or solids that reflect the lights. */
static int other_sources(const march_ctx *mc)
{
    const wisp_scene *s = mc->scene;
    if (s->solid_count || v3_max_coord(s->ambient) > 0.0f)
        return 1;
    for (size_t v = 0; v < mc->volume_count; v++)
        if (mc->volumes[v].emitter || v3_max_coord(mc->volumes[v].emission) > 0.0f)
            return 1;
    return 0;
}

static wisp_status grid_trace(march_ctx *mc, march_scratch *scratch, int nthreads, int res, int paths,
                              wisp_progress_fn progress, void *user)
{
    long nodes = 0;
    int flat = 0;
    for (size_t v = 0; v < mc->volume_count; v++) {
        march_volume *mv = &mc->volumes[v];
        if (!mv->scatters)
            continue;
        if (!msgrid_shape(mv, res))
            return wisp_fail(mc->scene->ctx, WISP_STATUS_OUT_OF_MEMORY, "render: out of memory");
        const march_msgrid *g = &mv->ms;
        flat |= !(g->inv_h.x > 0.0f && g->inv_h.y > 0.0f && g->inv_h.z > 0.0f);
        nodes += (long)grid_count(g);
    }
    if (flat || !march_photon_usable(mc))
        return grid_paths(mc, scratch, nthreads, paths, 0, progress, user);
    long photons = nodes * (long)paths / PHOTON_SHARE;
    wisp_status st = grid_photons(mc, scratch, nthreads, photons > 0 ? photons : 1, progress, user);
    if (st == WISP_STATUS_OK && other_sources(mc))
        st = grid_paths(mc, scratch, nthreads, paths, PATH_NO_LIGHTS, progress, user);
    return st;
}

/* For an isotropic reader (pov37, and POV-Ray's emitting media): each
 * node's J times the P1 factor of march_msgrid_light for the view
 * direction from the scene's camera to the node, so that J alone shows the
 * light's anisotropy as the exact integrator does, for that camera. */
static wisp_status grid_face_camera(march_ctx *mc)
{
    const scene_camera *cam = &mc->scene->camera;
    vec3 fwd = v3_norm(v3_sub(cam->look_at, cam->position));
    for (size_t v = 0; v < mc->volume_count; v++) {
        march_volume *mv = &mc->volumes[v];
        march_msgrid *g = &mv->ms;
        if (!g->node || mv->mean_cosine == 0.0f)
            continue;
        vec3 *faced = malloc(grid_count(g) * sizeof *faced);
        if (!faced)
            return wisp_fail(mc->scene->ctx, WISP_STATUS_OUT_OF_MEMORY, "render: out of memory");
        for (size_t q = 0; q < grid_count(g); q++) {
            vec3 p = grid_node(g, q);
            vec3 d = cam->type == CAMERA_ORTHOGRAPHIC ? fwd : v3_norm(v3_sub(p, cam->position));
            faced[q] = march_msgrid_light(g, p, d, mv->mean_cosine);
        }
        free(g->node);
        g->node = faced;
    }
    return WISP_STATUS_OK;
}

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
    if (st == WISP_STATUS_OK && mc->integrator == WISP_INTEGRATOR_POV37)
        st = grid_face_camera(mc);
    return st;
}

void march_msgrid_release(march_msgrid *g)
{
    free(g->node);
    free(g->flux);
    g->node = g->flux = NULL;
}
