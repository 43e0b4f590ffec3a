/* api_export.c: the API boundary of the POV-Ray export (wisp.h, "POV-Ray
 * export"): checks the handles and options, then hands over to
 * pov_export.c, which assumes valid input. */
#include <string.h>

#include "context.h"
#include "grid.h"
#include "pov_export.h"
#include "struct_size.h"

void wisp_pov_options_default(wisp_pov_options *opt)
{
    if (!opt)
        return;
    memset(opt, 0, sizeof *opt);
    opt->size = sizeof *opt;
    opt->res = GRID_DEFAULT_RES;
    opt->bits = 16;
    opt->time = 0.0;
    opt->frame = -1;
    opt->width = 0;
    opt->height = 0;
}

wisp_status wisp_export_pov(const wisp_scene *scene, const char *path,
                            const wisp_pov_options *opt, wisp_progress_fn progress, void *user)
{
    if (!scene)
        return WISP_STATUS_INVALID_ARGUMENT;
    wisp_context *ctx = scene->ctx;
    wisp_clear_error(ctx);
    if (scene->building)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "export-pov: the scene is still being built (call wisp_scene_commit)");
    if (!path || !*path)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "export-pov: output path is empty");
    wisp_pov_options o;
    wisp_pov_options_default(&o);
    wisp_status s;
    if (opt && (s = struct_size_read(ctx, "wisp_pov_options", &o, sizeof o, opt, sizeof o)) !=
                   WISP_STATUS_OK)
        return s;
    if (o.res < 1 || o.res > 4096)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: res %d is outside 1..4096 voxels", path, o.res);
    if (o.bits != 8 && o.bits != 16 && o.bits != 32)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: bits %d is not 8, 16 or 32", path, o.bits);
    if (!(o.time == o.time) || o.time > 1e9 || o.time < -1e9)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: time %g is not a finite number",
                         path, o.time);
    if (o.frame < -1 || o.frame > 9999)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: frame %d is outside -1..9999 (four digits in file names)", path,
                         o.frame);
    if (o.width > 65536 || o.height > 65536)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: image size %zux%zu is outside 0..65536", path, o.width, o.height);
    for (size_t i = 0; i < scene->volume_count; i++)
        if (!scene->volumes[i].volume)
            return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: volume %zu has no model",
                             path, i);
    return pov_export_write(scene, path, &o, progress, user);
}
