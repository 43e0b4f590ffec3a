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

static void render_tile(const march_ctx *mc, march_scratch *sc, const camera_rig *rig,
                        wisp_image *im, int spp, long tile, int tiles_x, render_poll *poll)
{
    int x0 = (int)(tile % tiles_x) * RENDER_TILE, y0 = (int)(tile / tiles_x) * RENDER_TILE;
    int x1 = x0 + RENDER_TILE < im->width ? x0 + RENDER_TILE : im->width;
    int y1 = y0 + RENDER_TILE < im->height ? y0 + RENDER_TILE : im->height;
    for (int j = y0; j < y1; j++) {
        for (int i = x0; i < x1; i++) {
            vec3 sum = v3(0, 0, 0);
            for (int s = 0; s < spp; s++) {
                float x, y;
                camera_sample(i, j, s, spp, im->width, im->height, &x, &y);
                vec3 o, d;
                camera_ray(rig, x, y, &o, &d);
                vec3 c;
                if (mc->integrator == WISP_INTEGRATOR_POV37) {
                    c = march_ray_pov37(mc, sc, o, d);
                } else if (mc->integrator == WISP_INTEGRATOR_PATH) {
                    rng_stream r = rng_stream_at((uint32_t)i, (uint32_t)j, (uint32_t)s, 0x9a7bu, mc->seed);
                    c = march_path(mc, sc, o, d, &r, 1);
                } else {
                    float u = mc->jitter
                                  ? 1.0f - camera_hash01((uint32_t)i, (uint32_t)j, (uint32_t)s, 0x3cu)
                                  : 1.0f;
                    c = march_ray(mc, sc, o, d, u);
                }
                sum = v3_add(sum, c);
            }
            sum = v3_scale(sum, 1.0f / (float)spp);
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
                       wisp_integrator integrator, double time, wisp_progress_fn progress,
                       void *user, wisp_image **out, wisp_render_stats *stats)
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
    int ok = scr != NULL;
    for (int t = 0; ok && t < nthreads; t++)
        ok = march_scratch_init(&scr[t], &mc);
    if (!ok) {
        if (scr)
            for (int t = 0; t < nthreads; t++)
                march_scratch_release(&scr[t]);
        free(scr);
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
        st = march_msgrid_build(&mc, scr, nthreads, scene->march.ms_res, scene->march.ms_paths, progress,
                                user);
    if (st != WISP_STATUS_OK) {
        for (int t = 0; t < nthreads; t++)
            march_scratch_release(&scr[t]);
        free(scr);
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
            march_ctx_release(&mc);
            image_destroy(im);
            return st;
        }
        mc.shadow_lookup = shadow_table_lookup;
        mc.shadow_user = &tables;
    }

    int tiles_x = (width + RENDER_TILE - 1) / RENDER_TILE;
    int tiles_y = (height + RENDER_TILE - 1) / RENDER_TILE;
    long ntiles = (long)tiles_x * tiles_y;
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
            render_tile(&mc, sc, &rig, im, spp, tile, tiles_x, &poll);
            long d = atomic_fetch_add(&done, 1) + 1;
            if (tid == 0 && progress && d < ntiles && !progress(user, (double)d / (double)ntiles))
                atomic_store(&cancel, 1);
        }
    }
    if (!atomic_load(&cancel) && progress && !progress(user, 1.0))
        cancel = 1;

    uint64_t shadow_rays = 0, density = 0;
    for (int t = 0; t < nthreads; t++) {
        shadow_rays += scr[t].count.shadow_rays;
        density += scr[t].count.density_samples;
        march_scratch_release(&scr[t]);
    }
    free(scr);
    shadow_tables_release(&tables);
    march_ctx_release(&mc);
    if (atomic_load(&cancel)) {
        image_destroy(im);
        return wisp_fail(ctx, WISP_STATUS_CANCELLED, "render: cancelled");
    }
    if (stats) {
        stats->camera_rays = (uint64_t)width * (uint64_t)height * (uint64_t)spp;
        stats->shadow_rays = shadow_rays;
        stats->density_samples = density;
        stats->seconds = omp_get_wtime() - t_start;
    }
    *out = im;
    return WISP_STATUS_OK;
}
