/* fuzz_render.h: a tiny, capped render of a fuzzer's scene, shared by the
 * scene file target (fuzz_scene.c) and the scene builder target
 * (fuzz_build.c).  It reads the scene's private struct (scene.h) to coarsen
 * its march settings, which the harness may do because it owns the scene. */
#ifndef WISP_FUZZ_RENDER_H
#define WISP_FUZZ_RENDER_H

#include "fuzz_common.h"

#include "scene.h"

/* The render of a parsed scene is capped so that it costs well under a
 * millisecond whatever the file asks for: it exists to reach the marcher's
 * code (integrators, shadows, tables, caches, skipping, solids, sky) with
 * the scene's settings, not to make a picture.  The harness owns the scene,
 * so it may coarsen its settings: at most RENDER_STEPS view steps and
 * shadow steps across the largest volume, a density cache of
 * RENDER_CACHE_RES voxels along the longest side whatever size (or auto) the
 * scene asks for (off stays off), shadow tables of at most
 * RENDER_TABLE_RES, POV-Ray 3.7 sampling of at most 4 samples, 2 intervals
 * and one level of refinement, and a 1x1 image with one sample.
 * Scenes with more lights, volumes or solids than a few are parsed and
 * probed but not rendered. */
#define RENDER_STEPS 8.0f
#define RENDER_CACHE_RES 4
#define RENDER_TABLE_RES 4

static inline void coarsen_march(wisp_scene *s)
{
    float diag = 0.0f;
    for (size_t i = 0; i < s->volume_count; i++) {
        double lo[3], hi[3], d = 0;
        wisp_volume_get_bounds(s->volumes[i].volume, lo, hi);
        for (int a = 0; a < 3; a++)
            d += (hi[a] - lo[a]) * (hi[a] - lo[a]);
        if ((float)sqrt(d) > diag)
            diag = (float)sqrt(d);
    }
    march_settings *m = &s->march;
    float coarse = diag / RENDER_STEPS;
    if (coarse > 0.0f && isfinite(coarse)) {
        if (!(m->step >= coarse))
            m->step = coarse;
        if (!(m->shadow_step >= coarse))
            m->shadow_step = coarse;
    }
    if (m->cache_res >= 0)
        m->cache_res = RENDER_CACHE_RES;
    if (m->table_res > RENDER_TABLE_RES)
        m->table_res = RENDER_TABLE_RES;
    if (m->pov37.samples > 4)
        m->pov37.samples = 4;
    if (m->pov37.intervals > 2)
        m->pov37.intervals = 2;
    if (m->pov37.aa_level > 2)
        m->pov37.aa_level = 2;
    /* the multiple-scattering grid (exact, or pov37 with its
     * multiple_scattering, which takes the default res when none is set) */
    if (m->ms_res > 4 || (m->ms_res == 0 && m->pov37.multiple_scattering))
        m->ms_res = 4;
    if (m->ms_paths > 2)
        m->ms_paths = 2;
}

static inline bool render_is_small(const wisp_scene *s)
{
    return s->light_count <= 4 && s->volume_count <= 4 && s->solid_count <= 8;
}

static bool fuzz_progress(void *user, double done)
{
    (void)done;
    int *calls = user;
    return ++*calls < 64;
}

/* Renders the committed scene 1 x 1 with one sample under the caps above,
 * when it is small; a failure must say why, a success gives a finite,
 * non-negative pixel. */
static inline void fuzz_render_tiny(wisp_context *ctx, wisp_scene *scene)
{
    if (!render_is_small(scene))
        return;
    coarsen_march(scene);
    wisp_render_options opt;
    wisp_render_options_default(&opt);
    opt.width = 1, opt.height = 1, opt.spp = 1;
    int calls = 0;
    wisp_image *img = NULL;
    wisp_status r = wisp_render(scene, &opt, fuzz_progress, &calls, &img);
    FUZZ_ASSERT_MESSAGE(ctx, r);
    fuzz_log(ctx, "wisp_render", r);
    if (r == WISP_STATUS_OK) {
        FUZZ_ASSERT(wisp_image_width(img) == 1 && wisp_image_height(img) == 1);
        const float *px = wisp_image_pixels_const(img);
        for (int k = 0; k < 3; k++)
            FUZZ_ASSERT(isfinite(px[k]) && px[k] >= 0.0f);
    }
    wisp_image_destroy(img);
}

#endif
