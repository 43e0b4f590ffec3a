/* cli_render_split.c: a render split into tiles (docs/scale-out.md).  A
 * tile K of N is the band of rows wisp_brick_range gives for the image's
 * height, rendered alone (wisp_render_rows: the same bits as those rows of
 * the whole render) and kept as a wisp brick file whose "grid" is the
 * image: 3 * width floats by 1 by height rows, model "rgb-tile".  Merging
 * the tiles gives the float image of a single render, which `wisp render`
 * writes as it writes any, so the PNG or EXR is byte-identical. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define TILE_MODEL "rgb-tile"

/* The scene file's bytes and every setting that changes a pixel. */
int cli_tile_source(const char *verb, const char *scene_path, const wisp_render_options *opt, long seed,
                    uint64_t *out)
{
    char settings[160];
    snprintf(settings, sizeof settings, "render %zu %zu %d %d %ld %.17g", opt->width, opt->height, opt->spp,
             (int)opt->integrator, seed, opt->time);
    return cli_scene_fingerprint(verb, scene_path, settings, out);
}

int cli_write_tile(const char *verb, wisp_context *ctx, const wisp_image *img, const char *path, int k, int n,
                   uint64_t source, double t)
{
    wisp_brick_info b = {.size = sizeof b};
    int w = wisp_image_width(img), h = wisp_image_height(img);
    b.source = source;
    b.index = k;
    b.count = n;
    b.dims[0] = 3 * (size_t)w;
    b.dims[1] = 1;
    b.dims[2] = (size_t)h;
    if (wisp_brick_range(ctx, (size_t)h, k, n, &b.z0, &b.z1)) {
        cli_error(verb, "--tile %d/%d: %s", k, n, wisp_context_last_error(ctx));
        return CLI_USAGE;
    }
    b.time = t;
    b.max[0] = (double)w;
    b.max[1] = 1;
    b.max[2] = (double)h;
    snprintf(b.volume, sizeof b.volume, "image");
    snprintf(b.model, sizeof b.model, TILE_MODEL);
    const float *px = wisp_image_pixels_const(img) + b.z0 * 3 * (size_t)w;
    wisp_status s = wisp_brick_write(ctx, path, &b, px);
    return s ? cli_status_exit(verb, ctx, s == WISP_STATUS_INVALID_ARGUMENT ? WISP_STATUS_IO : s) : CLI_OK;
}

int cli_merge_tiles(const char *verb, wisp_context *ctx, const char *const *tiles, size_t n, uint64_t source,
                    wisp_image **out)
{
    *out = NULL;
    wisp_brick_info b = {.size = sizeof b};
    wisp_grid *g = NULL;
    if (wisp_brick_merge(ctx, tiles, n, &b, &g)) {
        cli_error(verb, "%s", wisp_context_last_error(ctx));
        return CLI_USAGE;
    }
    int rc = CLI_USAGE;
    if (strcmp(b.model, TILE_MODEL) || b.dims[1] != 1 || b.dims[0] % 3) {
        cli_error(verb, "%s: a brick of a bake, not a tile of a render", tiles[0]);
    } else if (b.source != source) {
        cli_error(verb, "%s: a tile of another render (the scene file or the size, spp, integrator, seed or "
                        "time differ from this command's)", tiles[0]);
    } else if (wisp_image_create(ctx, (int)(b.dims[0] / 3), (int)b.dims[2], out)) {
        rc = cli_status_exit(verb, ctx, WISP_STATUS_OUT_OF_MEMORY);
    } else {
        memcpy(wisp_image_pixels(*out), wisp_grid_data_const(g), b.dims[0] * b.dims[2] * sizeof(float));
        rc = CLI_OK;
    }
    wisp_grid_destroy(g);
    return rc;
}
