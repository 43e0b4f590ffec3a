/* render.c: the image loop.  The image is cut into RENDER_TILE^2 tiles that
 * OpenMP threads take one at a time; every pixel's value depends only on the
 * scene and the pixel and sample indices (the jitter is a hash of them), so
 * the image is bit-identical for any thread count and schedule.
 *
 * Progress and cancel: the calling thread is OpenMP's thread 0; it alone
 * calls the progress callback, after each tile it finishes, with the number
 * of finished tiles read from an atomic counter.  When the callback returns
 * false it raises an atomic flag.  Every thread checks the flag after each
 * pixel, and thread 0 also calls the callback from inside a tile when a
 * tile runs long (RENDER_POLL_SECONDS), so a cancel takes effect within
 * about one pixel's time even for absurdly fine march steps. */
#include "render.h"

#include <math.h>
#include <omp.h>
#include <stdatomic.h>
#include <stdlib.h>

#include "camera.h"
#include "context.h"
#include "image.h"
#include "march.h"
#include "march_msgrid.h"
#include "march_path.h"
#include "shadow_table.h"

/* How often thread 0 reports progress from inside a long tile. */
#define RENDER_POLL_SECONDS 0.1

/* Samples per round of a pixel with a noise target (march.noise_target):
 * the step its count grows by, each round stratified on its own. */
#define RENDER_ROUND 16
/* The pilot that measures a pixel's spread: the sample variance of few
 * skewed path samples is more often low than high, so a small pilot asks
 * for too few samples (a 16-sample pilot left 1.37x the target's noise,
 * 32 1.21x, 64 1.14x, at 22%, 25% and 29% of a full render's rays). */
#define RENDER_PILOT 32

typedef struct render_poll {
    atomic_int *cancel;
    atomic_long *done;
    long ntiles;
    wisp_progress_fn progress; /* NULL on every thread but 0 */
    void *user;
    double last;
} render_poll;

/* Returns 1 when the render is cancelled. */
static int render_poll_cancel(render_poll *p)
{
    if (atomic_load(p->cancel))
        return 1;
    if (p->progress) {
        double now = omp_get_wtime();
        if (now - p->last >= RENDER_POLL_SECONDS) {
            p->last = now;
            if (!p->progress(p->user, (double)atomic_load(p->done) / (double)p->ntiles)) {
                atomic_store(p->cancel, 1);
                return 1;
            }
        }
    }
    return 0;
}

/* One sample's radiance along the ray through screen point (x, y); the
 * path integrator places its samples in the pixel itself, by the pixel's
 * low-discrepancy points (march_path.h), stratified jointly with the
 * path's first free flight. */
static vec3 render_sample(const march_ctx *mc, march_scratch *sc, const camera_rig *rig,
                          const wisp_image *im, int i, int j, int s, float x, float y)
{
    vec3 o, d;
    if (mc->integrator == WISP_INTEGRATOR_PATH) {
        path_ld ld = {(uint32_t)s,
                      (uint32_t)rng_mix64(((uint64_t)(uint32_t)i << 32 | (uint32_t)j) ^
                                          ((uint64_t)mc->seed << 17) ^ 0x51ed270b7a3c4f1dull),
                      -1, {0}};
        const uint32_t *uv = path_ld_group(&ld, 0);
        float u = (float)(uv[0] >> 8) * 0x1p-24f, v = (float)(uv[1] >> 8) * 0x1p-24f;
        camera_ray(rig, ((float)i + u) / (float)im->width - 0.5f, 0.5f - ((float)j + v) / (float)im->height,
                   &o, &d);
        rng_stream r = rng_stream_at((uint32_t)i, (uint32_t)j, (uint32_t)s, 0x9a7bu, mc->seed);
        return march_path(mc, sc, o, d, &r, PATH_BACKGROUND, &ld);
    }
    camera_ray(rig, x, y, &o, &d);
    if (mc->integrator == WISP_INTEGRATOR_POV37)
        return march_ray_pov37(mc, sc, o, d);
    float u = mc->jitter ? 1.0f - camera_hash01((uint32_t)i, (uint32_t)j, (uint32_t)s, 0x3cu) : 1.0f;
    return march_ray(mc, sc, o, d, u);
}

/* Pixel (i, j) with a noise target.  A pilot of RENDER_PILOT samples,
 * stratified over the pixel, measures the spread of the pixel's grey value (r + g + b) / 3:
 * from its mean m and sample variance v, N = v / (target m)^2 samples give
 * a mean of relative standard error target.  The pixel is then the mean of
 * N further samples (at least one round, rounded up to whole rounds, at
 * most spp - RENDER_PILOT), each round stratified over the pixel on its
 * own.  The pilot is left out of the mean: N depends on the pilot alone,
 * so the mean of the samples after it is unbiased, where stopping on the
 * samples' own running error would favour the pixels that have not yet
 * drawn a bright path (measured 7 standard errors low on a cloud).  Only
 * this pixel's samples decide, so the image is the same for any thread
 * count.  Returns the samples traced, the pilot included. */
static int render_pixel_target(const march_ctx *mc, march_scratch *sc, const camera_rig *rig,
                               const wisp_image *im, int spp, float target, int i, int j, vec3 *out)
{
    double mean = 0.0, m2 = 0.0; /* Welford's running mean and sum of squared deviations */
    for (int s = 0; s < RENDER_PILOT; s++) {
        float x = 0.0f, y = 0.0f; /* path places its own samples: render_sample */
        if (mc->integrator != WISP_INTEGRATOR_PATH)
            camera_sample_round(i, j, s, 0, RENDER_PILOT, im->width, im->height, &x, &y);
        vec3 c = render_sample(mc, sc, rig, im, i, j, s, x, y);
        double g = ((double)c.x + (double)c.y + (double)c.z) / 3.0;
        if (!isfinite(g))
            g = 0.0;
        double dl = g - mean;
        mean += dl / (double)(s + 1);
        m2 += dl * (g - mean);
    }
    double var = m2 / (double)(RENDER_PILOT - 1), want = (double)target * mean;
    int most = spp - RENDER_PILOT, n = RENDER_ROUND;
    if (var > 0.0) {
        double need = mean > 0.0 ? var / (want * want) : (double)most;
        n = need < (double)most ? RENDER_ROUND * (int)ceil(need / RENDER_ROUND) : most;
        n = n < RENDER_ROUND ? RENDER_ROUND : n > most ? most : n;
    }
    vec3 sum = v3(0, 0, 0);
    for (int s0 = RENDER_PILOT; s0 < RENDER_PILOT + n; s0 += RENDER_ROUND) {
        int nr = RENDER_PILOT + n - s0 < RENDER_ROUND ? RENDER_PILOT + n - s0 : RENDER_ROUND;
        for (int s = s0; s < s0 + nr; s++) {
            float x = 0.0f, y = 0.0f;
            if (mc->integrator != WISP_INTEGRATOR_PATH)
                camera_sample_round(i, j, s, s0, nr, im->width, im->height, &x, &y);
            sum = v3_add(sum, render_sample(mc, sc, rig, im, i, j, s, x, y));
        }
    }
    *out = v3_scale(sum, 1.0f / (float)n);
    return RENDER_PILOT + n;
}

static void render_tile(const march_ctx *mc, march_scratch *sc, const camera_rig *rig,
                        wisp_image *im, int spp, float target, long tile, int tiles_x, int row0,
                        int row1, render_poll *poll, uint64_t *rays)
{
    int x0 = (int)(tile % tiles_x) * RENDER_TILE, y0 = (int)(tile / tiles_x) * RENDER_TILE;
    int x1 = x0 + RENDER_TILE < im->width ? x0 + RENDER_TILE : im->width;
    int y1 = y0 + RENDER_TILE < im->height ? y0 + RENDER_TILE : im->height;
    if (y0 < row0)
        y0 = row0;
    if (y1 > row1)
        y1 = row1;
    for (int j = y0; j < y1; j++) {
        for (int i = x0; i < x1; i++) {
            vec3 sum = v3(0, 0, 0);
            if (target > 0.0f && spp >= RENDER_PILOT + RENDER_ROUND) {
                *rays += (uint64_t)render_pixel_target(mc, sc, rig, im, spp, target, i, j, &sum);
            } else {
                for (int s = 0; s < spp; s++) {
                    float x = 0.0f, y = 0.0f; /* path places its own samples: render_sample */
                    if (mc->integrator != WISP_INTEGRATOR_PATH)
                        camera_sample(i, j, s, spp, im->width, im->height, &x, &y);
                    sum = v3_add(sum, render_sample(mc, sc, rig, im, i, j, s, x, y));
                }
                sum = v3_scale(sum, 1.0f / (float)spp);
                *rays += (uint64_t)spp;
            }
            float *px = im->pixels + ((size_t)j * (size_t)im->width + (size_t)i) * 3;
            px[0] = isfinite(sum.x) ? sum.x : 0.0f;
            px[1] = isfinite(sum.y) ? sum.y : 0.0f;
            px[2] = isfinite(sum.z) ? sum.z : 0.0f;
            if (render_poll_cancel(poll))
                return;
        }
    }
}

wisp_status render_run(const wisp_scene *scene, int width, int height, int spp,
                       wisp_integrator integrator, double time, int row0, int row1,
                       wisp_progress_fn progress, void *user, wisp_image **out,
                       wisp_render_stats *stats)
{
    wisp_context *ctx = scene->ctx;
    double t_start = omp_get_wtime();
    camera_rig rig;
    if (!camera_setup(&rig, &scene->camera, width, height))
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "camera: degenerate (position equals look_at, up parallel to the view, "
                         "fov outside (0, 180) or orthographic width <= 0)");
    wisp_image *im;
    wisp_status st = image_alloc(ctx, width, height, &im);
    if (st != WISP_STATUS_OK)
        return st;
    march_ctx mc;
    st = march_ctx_init(&mc, scene, integrator, (float)time);
    if (st != WISP_STATUS_OK) {
        image_destroy(im);
        return st;
    }
    int nthreads = wisp_thread_count(ctx);
    march_scratch *scr = calloc((size_t)nthreads, sizeof *scr);
    uint64_t *rays = calloc((size_t)nthreads, sizeof *rays); /* camera rays per thread */
    int ok = scr != NULL && rays != NULL;
    for (int t = 0; ok && t < nthreads; t++)
        ok = march_scratch_init(&scr[t], &mc);
    if (!ok) {
        if (scr)
            for (int t = 0; t < nthreads; t++)
                march_scratch_release(&scr[t]);
        free(scr);
        free(rays);
        march_ctx_release(&mc);
        image_destroy(im);
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "render: out of memory");
    }

    /* Costly volumes are baked once into density caches before anything
     * reads a density (the shadow tables included). */
    st = march_ctx_cache(&mc, progress, user);
    /* The path integrator tracks against per-cell density bounds; the
     * exact integrator's multiple-scattering grid is traced by it. */
    if (st == WISP_STATUS_OK && (mc.integrator == WISP_INTEGRATOR_PATH || mc.msgrid))
        st = march_path_prepare(&mc);
    if (st == WISP_STATUS_OK && mc.msgrid)
        st = march_msgrid_build(&mc, scr, nthreads, march_msgrid_res(scene), scene->march.ms_paths, progress,
                                user);
    if (st != WISP_STATUS_OK) {
        for (int t = 0; t < nthreads; t++)
            march_scratch_release(&scr[t]);
        free(scr);
        free(rays);
        march_ctx_release(&mc);
        image_destroy(im);
        return st;
    }

    /* march.shadows "table" replaces shadow rays from volume samples of
     * the single-scattering integrators by a lookup in per-light,
     * per-volume transmittance grids. */
    shadow_tables tables = {0};
    if (scene->march.shadows == SHADOWS_TABLE && mc.integrator != WISP_INTEGRATOR_PATH &&
        mc.light_count && mc.volume_count) {
        st = shadow_tables_build(&tables, &mc, scene->march.table_res, nthreads, scr, ctx);
        if (st != WISP_STATUS_OK) {
            for (int t = 0; t < nthreads; t++)
                march_scratch_release(&scr[t]);
            free(scr);
            free(rays);
            march_ctx_release(&mc);
            image_destroy(im);
            return st;
        }
        mc.shadow_lookup = shadow_table_lookup;
        mc.shadow_user = &tables;
    }

    /* Only the tiles that hold rows [row0, row1); a pixel's value depends
     * on its indices alone, so a band is those rows of the whole image. */
    int tiles_x = (width + RENDER_TILE - 1) / RENDER_TILE;
    int tile_row0 = row0 / RENDER_TILE, tile_row1 = (row1 + RENDER_TILE - 1) / RENDER_TILE;
    long tile0 = (long)tile_row0 * tiles_x;
    long ntiles = (long)(tile_row1 - tile_row0) * tiles_x;
    atomic_long done = 0;
    atomic_int cancel = 0;
    if (progress && !progress(user, 0.0))
        cancel = 1;

#pragma omp parallel num_threads(nthreads)
    {
        int tid = omp_get_thread_num();
        march_scratch *sc = &scr[tid];
        render_poll poll = {&cancel, &done, ntiles, tid == 0 ? progress : NULL, user, omp_get_wtime()};
#pragma omp for schedule(dynamic, 1)
        for (long tile = 0; tile < ntiles; tile++) {
            if (atomic_load(&cancel))
                continue;
            render_tile(&mc, sc, &rig, im, spp, scene->march.noise_target, tile0 + tile, tiles_x,
                        row0, row1, &poll, &rays[tid]);
            long d = atomic_fetch_add(&done, 1) + 1;
            if (tid == 0 && progress && d < ntiles && !progress(user, (double)d / (double)ntiles))
                atomic_store(&cancel, 1);
        }
    }
    if (!atomic_load(&cancel) && progress && !progress(user, 1.0))
        cancel = 1;

    uint64_t shadow_rays = 0, density = 0, camera_rays = 0;
    for (int t = 0; t < nthreads; t++) {
        camera_rays += rays[t];
        shadow_rays += scr[t].count.shadow_rays;
        density += scr[t].count.density_samples;
        march_scratch_release(&scr[t]);
    }
    free(scr);
    free(rays);
    shadow_tables_release(&tables);
    march_ctx_release(&mc);
    if (atomic_load(&cancel)) {
        image_destroy(im);
        return wisp_fail(ctx, WISP_STATUS_CANCELLED, "render: cancelled");
    }
    if (stats) {
        stats->camera_rays = camera_rays;
        stats->shadow_rays = shadow_rays;
        stats->density_samples = density;
        stats->seconds = omp_get_wtime() - t_start;
    }
    *out = im;
    return WISP_STATUS_OK;
}
