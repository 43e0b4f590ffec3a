/* cmd_render.c: wisp render SCENE.json -o OUT.(png|exr|pfm) [options]:
 * renders a scene file to an image, with a progress bar on a terminal,
 * Ctrl-C to cancel (exit 130, no file written) and a one-line summary.  The
 * output's folder is checked before the render, so a path that cannot be
 * written is bad input (exit 2) found at once. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"

static void usage(FILE *to)
{
    fprintf(to,
            "usage: wisp render SCENE.json -o OUT.(png|exr|pfm) [--width W] [--height H] [--spp N]\n"
            "                   [--threads N] [--integrator exact|pov37|path] [--linear] [--bits 8|16|32]\n"
            "                   [--exposure EV] [--view standard|filmic] [--seed S] [--time T] [--quiet]\n"
            "                   [--frames A-B [--fps F]] [--tile K/N | --merge-tiles TILE.wbrick...]\n"
            "  --frames A-B: one image per frame at time frame / fps (default 24 fps); OUT\n"
            "  holds a #### frame pattern.  --tile K/N renders only band K of N of the rows\n"
            "  into OUT.wbrick; --merge-tiles joins the tiles (any order) into OUT, byte for\n"
            "  byte the single render (docs/scale-out.md).\n"
            "  PNG is 8-bit through the view (default standard: sRGB) after the exposure\n"
            "  (default 0; both also from the scene's \"image\"), 16-bit with --bits 16,\n"
            "  linear with --linear; EXR is linear half (--bits 16, default) or float\n"
            "  (--bits 32); PFM is linear float.\n");
}

static const char *extension(const char *path)
{
    const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
    return dot && (!slash || dot > slash) ? dot + 1 : "";
}

/* Parses an integer option value within [lo, hi]. */
static int int_arg(const char *opt, const char *val, long lo, long hi, long *out)
{
    if (!val) {
        cli_error("render", "%s needs a value", opt);
        return 0;
    }
    if (!cli_parse_int(val, out) || *out < lo || *out > hi) {
        cli_error("render", "%s: \"%s\" is not a whole number in %ld..%ld", opt, val, lo, hi);
        return 0;
    }
    return 1;
}

/* The verb, with room for the --merge-tiles names (tiles: argc slots). */
static int render_verb(int argc, char **argv, const char **tiles)
{
    const char *scene_path = NULL, *out_path = NULL;
    wisp_render_options opt;
    wisp_render_options_default(&opt);
    long threads = 0, bits = 0;
    int linear = 0, quiet = 0;
    int have_exposure = 0, have_view = 0;
    long seed = -1; /* -1: the scene's march.seed */
    double exposure = 0.0, fps = 24.0;
    wisp_view view = WISP_VIEW_STANDARD;
    const char *frames_arg = NULL, *tile_arg = NULL;
    long frame_a = 0, frame_b = 0, tile_k = 0, tile_n = 0;
    int merge_tiles = 0, have_time = 0, have_fps = 0;
    size_t ntiles = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        long v;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (!val) {
                cli_error("render", "%s needs a file name", a);
                return CLI_USAGE;
            }
            out_path = val;
            i++;
        } else if (!strcmp(a, "--width") || !strcmp(a, "--height") || !strcmp(a, "--spp")) {
            if (!int_arg(a, val, 1, !strcmp(a, "--spp") ? 4096 : 16384, &v))
                return CLI_USAGE;
            if (a[2] == 'w')
                opt.width = (size_t)v;
            else if (a[2] == 'h')
                opt.height = (size_t)v;
            else
                opt.spp = (int)v;
            i++;
        } else if (!strcmp(a, "--threads")) {
            if (!int_arg(a, val, 0, 1024, &threads))
                return CLI_USAGE;
            i++;
        } else if (!strcmp(a, "--bits")) {
            if (!int_arg(a, val, 8, 32, &bits) || (bits != 8 && bits != 16 && bits != 32)) {
                if (bits)
                    cli_error("render", "--bits: must be 8 or 16 (PNG), 16 or 32 (EXR)");
                return CLI_USAGE;
            }
            i++;
        } else if (!strcmp(a, "--exposure")) {
            /* Blender's view exposure has the same range */
            if (!val || !cli_parse_double(val, &exposure) || !isfinite(exposure) ||
                fabs(exposure) > 32.0) {
                cli_error("render", "--exposure: \"%s\" is not a number of EV in -32..32",
                          val ? val : "");
                return CLI_USAGE;
            }
            have_exposure = 1;
            i++;
        } else if (!strcmp(a, "--view")) {
            if (val && !strcmp(val, "standard"))
                view = WISP_VIEW_STANDARD;
            else if (val && !strcmp(val, "filmic"))
                view = WISP_VIEW_FILMIC;
            else {
                cli_error("render", "--view: \"%s\" is not standard or filmic", val ? val : "");
                return CLI_USAGE;
            }
            have_view = 1;
            i++;
        } else if (!strcmp(a, "--integrator")) {
            if (!val) {
                cli_error("render", "--integrator needs exact, pov37 or path");
                return CLI_USAGE;
            }
            if (!strcmp(val, "exact"))
                opt.integrator = WISP_INTEGRATOR_EXACT;
            else if (!strcmp(val, "pov37"))
                opt.integrator = WISP_INTEGRATOR_POV37;
            else if (!strcmp(val, "path"))
                opt.integrator = WISP_INTEGRATOR_PATH;
            else {
                cli_error("render", "--integrator: \"%s\" is not exact, pov37 or path", val);
                return CLI_USAGE;
            }
            i++;
        } else if (!strcmp(a, "--seed")) {
            long v;
            if (!val || !cli_parse_int(val, &v) || v < 0 || v > 4294967295L) {
                cli_error("render", "--seed: \"%s\" is not a whole number in 0..4294967295", val ? val : "");
                return CLI_USAGE;
            }
            seed = v;
            i++;
        } else if (!strcmp(a, "--time")) {
            if (!val || !cli_parse_double(val, &opt.time)) {
                cli_error("render", "--time needs a number of seconds");
                return CLI_USAGE;
            }
            have_time = 1;
            i++;
        } else if (!strcmp(a, "--frames")) {
            if (!val || !cli_parse_frames("render", val, &frame_a, &frame_b))
                return CLI_USAGE;
            frames_arg = val;
            i++;
        } else if (!strcmp(a, "--fps")) {
            if (!val || !cli_parse_double(val, &fps) || !(fps > 0) || fps > 1e6) {
                cli_error("render", "--fps: \"%s\" is not frames per second > 0", val ? val : "");
                return CLI_USAGE;
            }
            have_fps = 1;
            i++;
        } else if (!strcmp(a, "--tile")) {
            if (!val || !cli_parse_part("render", "--tile", val, &tile_k, &tile_n))
                return CLI_USAGE;
            tile_arg = val;
            i++;
        } else if (!strcmp(a, "--merge-tiles")) {
            merge_tiles = 1;
        } else if (!strcmp(a, "--linear")) {
            linear = 1;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            quiet = 1;
        } else if (a[0] == '-' && a[1]) {
            cli_error("render", "unknown option %s", a);
            usage(stderr);
            return CLI_USAGE;
        } else if (!scene_path) {
            scene_path = a;
        } else if (merge_tiles) {
            tiles[ntiles++] = a;
        } else {
            cli_error("render", "unexpected argument \"%s\" (one scene file only)", a);
            return CLI_USAGE;
        }
    }
    if (!scene_path || !out_path) {
        cli_error("render", !scene_path ? "no scene file given" : "no output file given (-o OUT.png)");
        usage(stderr);
        return CLI_USAGE;
    }
    if (frames_arg && have_time) {
        cli_error("render", "--time and --frames exclude each other (a frame's time is frame / fps)");
        return CLI_USAGE;
    }
    if (have_fps && !frames_arg) {
        cli_error("render", "--fps needs --frames");
        return CLI_USAGE;
    }
    if (cli_has_frame_pattern(out_path) && !frames_arg) {
        cli_error("render", "%s: the name has a # frame pattern, but no --frames A-B is given", out_path);
        return CLI_USAGE;
    }
    if (frames_arg && frame_b > frame_a && !cli_has_frame_pattern(out_path)) {
        cli_error("render", "%s: --frames writes an image per frame: put a #### frame pattern in the name",
                  out_path);
        return CLI_USAGE;
    }
    if (tile_arg && merge_tiles) {
        cli_error("render", "--tile renders one tile, --merge-tiles joins them: not both");
        return CLI_USAGE;
    }
    if (merge_tiles && (ntiles == 0 || (frames_arg && frame_b > frame_a))) {
        cli_error("render", ntiles ? "--merge-tiles joins the tiles of one frame" : "--merge-tiles: no tiles given");
        return CLI_USAGE;
    }
    if (tile_arg && !cli_has_ext(out_path, ".wbrick")) {
        cli_error("render", "%s: with --tile the output is a tile file ending in .wbrick (--merge-tiles "
                            "makes the image)", out_path);
        return CLI_USAGE;
    }
    const char *ext = tile_arg ? "pfm" : extension(out_path);
    int pfm = !strcasecmp(ext, "pfm"), exr = !strcasecmp(ext, "exr");
    if (!pfm && !exr && strcasecmp(ext, "png")) {
        cli_error("render", "%s: the output must end in .png, .exr or .pfm", out_path);
        return CLI_USAGE;
    }
    if (pfm && bits) {
        cli_error("render", "--bits applies to PNG and EXR only (PFM is 32-bit float)");
        return CLI_USAGE;
    }
    if (exr && bits == 8) {
        cli_error("render", "--bits: EXR is 16 (half) or 32 (float), not 8");
        return CLI_USAGE;
    }
    if (!exr && !pfm && bits == 32) {
        cli_error("render", "--bits: PNG is 8 or 16, not 32 (write .exr or .pfm for float)");
        return CLI_USAGE;
    }
    if ((pfm || exr) && (have_exposure || have_view)) {
        cli_error("render", "--%s applies to PNG only (%s keeps the render's linear values)",
                  have_exposure ? "exposure" : "view", pfm ? "PFM" : "EXR");
        return CLI_USAGE;
    }
    if (linear && have_view) {
        cli_error("render", "--linear and --view cannot be used together (linear is no view)");
        return CLI_USAGE;
    }
    if (!bits)
        bits = exr ? 16 : linear ? 16 : 8;
    if (!cli_output_writable("render", out_path))
        return CLI_USAGE;

    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK) {
        cli_error("render", "out of memory");
        return CLI_FAIL;
    }
    wisp_status s = wisp_context_set_threads(ctx, (int)threads);
    /* Before the load, so Ctrl-C at any point ends in exit 130, not a kill. */
    cli_install_interrupt();
    wisp_scene *scene = NULL;
    if (s == WISP_STATUS_OK)
        s = frames_arg ? wisp_scene_load_frame(ctx, scene_path, frame_a, &scene)
                       : wisp_scene_load(ctx, scene_path, &scene);
    if (s != WISP_STATUS_OK) {
        int rc = cli_status_exit("render", ctx, s);
        /* a scene that cannot be read is bad input, whatever the cause */
        if (rc == CLI_FAIL && s == WISP_STATUS_IO)
            rc = CLI_USAGE;
        wisp_context_destroy(ctx);
        return rc;
    }
    if (seed >= 0)
        wisp_scene_set_seed(scene, (uint32_t)seed);
    if (cli_interrupted()) {
        cli_error("render", "cancelled");
        wisp_scene_destroy(scene);
        wisp_context_destroy(ctx);
        return CLI_INTERRUPTED;
    }
    wisp_image *img = NULL;
    wisp_render_stats stats = {.size = sizeof stats};
    int rc = CLI_OK;
    char *frame_path = NULL;
    for (long frame = frames_arg ? frame_a : 0; rc == CLI_OK && frame <= (frames_arg ? frame_b : 0); frame++) {
    free(frame_path);
    frame_path = cli_frame_path(out_path, frame);
    const char *out_file = frame_path ? frame_path : out_path;
    if (frames_arg)
        opt.time = cli_frame_time(frame, fps);
    if (frames_arg && frame > frame_a) {
        /* Each frame's own grid files (a #### sequence) */
        wisp_scene_destroy(scene);
        scene = NULL;
        if ((s = wisp_scene_load_frame(ctx, scene_path, frame, &scene))) {
            rc = cli_status_exit("render", ctx, s);
            break;
        }
        if (seed >= 0)
            wisp_scene_set_seed(scene, (uint32_t)seed);
    }
    wisp_image_destroy(img);
    img = NULL;
    memset(&stats, 0, sizeof stats);
    stats.size = sizeof stats;
    uint64_t source = 0;
    if ((tile_arg || merge_tiles) && !cli_tile_source("render", scene_path, &opt, seed, &source)) {
        rc = CLI_USAGE;
        break;
    }
    if (merge_tiles) {
        rc = cli_merge_tiles("render", ctx, tiles, ntiles, source, &img);
        if (rc != CLI_OK)
            break;
        s = WISP_STATUS_OK;
    } else if (tile_arg) {
        size_t w, h;
        wisp_scene_image_size(scene, &w, &h);
        h = opt.height ? opt.height : h;
        size_t r0, r1;
        if (wisp_brick_range(ctx, (size_t)h, (int)tile_k, (int)tile_n, &r0, &r1)) {
            cli_error("render", "--tile %s: %s", tile_arg, wisp_context_last_error(ctx));
            rc = CLI_USAGE;
            break;
        }
        s = wisp_render_rows(scene, &opt, r0, r1, cli_progress, quiet ? NULL : (void *)"render", &img,
                             &stats);
    } else {
        s = wisp_render_with_stats(scene, &opt, cli_progress, quiet ? NULL : (void *)"render", &img,
                                   &stats);
    }
    if (s == WISP_STATUS_OK && cli_interrupted())
        s = WISP_STATUS_CANCELLED;
    if (s == WISP_STATUS_OK && tile_arg) {
        rc = cli_write_tile("render", ctx, img, out_file, (int)tile_k, (int)tile_n, source, opt.time);
        if (rc != CLI_OK)
            break;
    } else if (s == WISP_STATUS_OK && pfm) {
        s = wisp_image_write_pfm(img, out_file);
    } else if (s == WISP_STATUS_OK && exr) {
        s = wisp_image_write_exr(img, out_file, (int)bits);
    } else if (s == WISP_STATUS_OK) {
        /* the options win over the scene's "image"; --linear is no view */
        double scene_exposure;
        wisp_view scene_view;
        wisp_scene_image_view(scene, &scene_exposure, &scene_view);
        s = wisp_image_write_png_view(img, out_file, (int)bits,
                                      have_exposure ? exposure : scene_exposure,
                                      linear ? WISP_VIEW_LINEAR : have_view ? view : scene_view);
    }
    if (s != WISP_STATUS_OK) {
        rc = cli_status_exit("render", ctx, s);
        if (s == WISP_STATUS_IO)
            rc = CLI_FAIL;
    } else if (!quiet) {
        double sec = stats.seconds > 0 ? stats.seconds : 1e-9;
        fprintf(stderr,
                "wisp render: %s: %zux%zu, %d thread%s, %.2f s, %llu camera rays, %llu shadow rays, "
                "%.3g density samples/s\n",
                out_file, wisp_image_width(img), wisp_image_height(img), wisp_context_threads(ctx),
                wisp_context_threads(ctx) == 1 ? "" : "s", stats.seconds,
                (unsigned long long)stats.camera_rays, (unsigned long long)stats.shadow_rays,
                (double)stats.density_samples / sec);
    }
    }
    free(frame_path);
    wisp_image_destroy(img);
    wisp_scene_destroy(scene);
    wisp_context_destroy(ctx);
    return rc;
}

int cmd_render(int argc, char **argv)
{
    /* at most one tile name per argument; freed on every way out */
    const char **tiles = calloc((size_t)argc, sizeof *tiles);
    if (!tiles) {
        cli_error("render", "out of memory");
        return CLI_FAIL;
    }
    int rc = render_verb(argc, argv, tiles);
    free(tiles);
    return rc;
}
