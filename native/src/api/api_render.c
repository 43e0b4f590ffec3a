/* api_render.c: the API boundary of rendering: checks the scene handle and
 * the overrides, resolves them against the scene's settings, and calls the
 * image loop. */
#include <limits.h>
#include <math.h>
#include <string.h>

#include "context.h"
#include "render.h"
#include "scene.h"
#include "struct_size.h"

/* Largest supersampling the API accepts: more is never useful and the
 * per-pixel loop counts in int. */
#define RENDER_MAX_SPP 65536
#define RENDER_MAX_SIZE 65536 /* pixels per side, as wisp_scene_set_image */

void wisp_render_options_default(wisp_render_options *opt)
{
    if (!opt)
        return;
    memset(opt, 0, sizeof *opt);
    opt->size = sizeof *opt;
    opt->integrator = WISP_INTEGRATOR_SCENE;
}

wisp_status wisp_render_rows(const wisp_scene *scene, const wisp_render_options *opt, size_t row0,
                             size_t row1, wisp_progress_fn progress, void *user, wisp_image **out,
                             wisp_render_stats *stats)
{
    if (!scene || !out)
        return wisp_fail(scene ? scene->ctx : NULL, WISP_STATUS_INVALID_ARGUMENT,
                         "wisp_render: scene and out must not be NULL");
    *out = NULL;
    wisp_context *ctx = scene->ctx;
    if (scene->building)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "wisp_render: the scene is still being built (call wisp_scene_commit)");
    wisp_render_stats st;
    memset(&st, 0, sizeof st);
    st.size = sizeof st;
    wisp_status s;
    if (stats && (s = struct_size_write(ctx, "wisp_render_stats", stats, &st, sizeof st,
                                        sizeof st)) != WISP_STATUS_OK)
        return s;
    wisp_render_options def;
    wisp_render_options_default(&def);
    if (opt && (s = struct_size_read(ctx, "wisp_render_options", &def, sizeof def, opt,
                                     sizeof def)) != WISP_STATUS_OK)
        return s;
    opt = &def;
    if (opt->width > RENDER_MAX_SIZE || opt->height > RENDER_MAX_SIZE)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "render: width and height must be 0..%d (0 keeps the scene's), got %zu x %zu",
                         RENDER_MAX_SIZE, opt->width, opt->height);
    if (opt->spp < 0 || opt->spp > RENDER_MAX_SPP)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "render: spp %d is outside 1..%d",
                         opt->spp, RENDER_MAX_SPP);
    if (opt->integrator != WISP_INTEGRATOR_SCENE && opt->integrator != WISP_INTEGRATOR_EXACT &&
        opt->integrator != WISP_INTEGRATOR_POV37 && opt->integrator != WISP_INTEGRATOR_PATH)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "render: unknown integrator %d",
                         (int)opt->integrator);
    if (!isfinite(opt->time))
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "render: time must be finite");
    int w = opt->width ? (int)opt->width : scene->width;
    int h = opt->height ? (int)opt->height : scene->height;
    int spp = opt->spp ? opt->spp : (scene->spp > 0 ? scene->spp : 1);
    if (w <= 0 || h <= 0)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "image: size %d x %d is empty", w, h);
    if (spp > RENDER_MAX_SPP)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "image.spp: %d is above %d", spp,
                         RENDER_MAX_SPP);
    wisp_integrator integ = opt->integrator != WISP_INTEGRATOR_SCENE ? opt->integrator
                                                                     : scene->march.integrator;
    if (integ != WISP_INTEGRATOR_POV37 && integ != WISP_INTEGRATOR_PATH)
        integ = WISP_INTEGRATOR_EXACT;
    if (row1 > (size_t)h)
        row1 = (size_t)h;
    if (row0 >= row1)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "render: rows %zu..%zu are not a band of a %d-row image", row0, row1, h);
    /* both now within the image's height, at most 65536 */
    s = render_run(scene, w, h, spp, integ, opt->time, (int)row0, (int)row1, progress, user, out,
                   stats ? &st : NULL);
    if (stats)
        struct_size_write(ctx, "wisp_render_stats", stats, &st, sizeof st, sizeof st);
    return s;
}

wisp_status wisp_render_with_stats(const wisp_scene *scene, const wisp_render_options *opt,
                                   wisp_progress_fn progress, void *user, wisp_image **out,
                                   wisp_render_stats *stats)
{
    return wisp_render_rows(scene, opt, 0, SIZE_MAX, progress, user, out, stats);
}

wisp_status wisp_render(const wisp_scene *scene, const wisp_render_options *opt,
                        wisp_progress_fn progress, void *user, wisp_image **out)
{
    return wisp_render_with_stats(scene, opt, progress, user, out, NULL);
}
