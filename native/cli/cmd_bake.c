/* cmd_bake.c: `wisp bake SCENE.json (--res N[,NY,NZ] | --voxel SIZE) -o OUT`:
 * samples one volume's density at the centre of every voxel over its bounds
 * and writes a POV-Ray df3 or an OpenVDB file.  The output is written only
 * when the bake finished: Ctrl-C (exit 130) and every error leave no file,
 * and an existing file at OUT is untouched then.
 *
 * A df3 carries no scale, bounds or placement of its own, so beside OUT.df3
 * the bake writes OUT.df3.json (the side file, docs/povray.md "A hand
 * bake"): the density its largest integer stands for, the voxel counts and
 * padding, and the bounds in wisp's and POV-Ray's axes, which is what
 * povray/wisp.inc's Wisp_Baked_Media_Box needs (cli_grid_out.c writes both).
 *
 * Split work (docs/scale-out.md): --frames A-B bakes one file per frame at
 * time frame / fps into an OUT with a #### pattern; --brick K/N bakes only
 * slab K of N of the grid's z layers into a wisp brick file (OUT.wbrick),
 * which `wisp merge` joins; --resume skips an output that is already
 * there and reads back whole. */
#define _XOPEN_SOURCE 700
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_json.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: wisp bake SCENE.json (--res N[,NY,NZ] | --voxel SIZE) -o OUT.df3|OUT.vdb\n"
            "                 [--volume NAME] [--bits 8|16|32] [--scale S] [--pad N]\n"
            "                 [--time T | --frames A-B [--fps F]] [--brick K/N] [--resume]\n"
            "                 [--threads N] [--quiet]\n"
            "\n"
            "Bakes a volume's density over its bounds into a grid, sampled at voxel centres.\n"
            "\n"
            "  --res N          N x N x N voxels; --res NX,NY,NZ sets each axis\n"
            "  --voxel SIZE     voxel edge in metres; each axis gets ceil(extent / SIZE)\n"
            "  -o, --output F   .df3 (POV-Ray density file) or .vdb (OpenVDB float grid)\n"
            "  --volume NAME    the volume to bake (default: the scene's first)\n"
            "  --bits B         df3 integer width 8, 16 or 32 (default 16)\n"
            "  --scale S        df3: the density the largest integer stands for\n"
            "                   (default: the grid's maximum); larger values clip\n"
            "  --pad N          df3: N zero voxels added on every side (default 0)\n"
            "  --time T         time in seconds passed to the density (default 0)\n"
            "  --frames A-B     one file per frame A..B at time frame / fps; OUT holds a\n"
            "                   #### pattern for the frame number (cloud_####.vdb)\n"
            "  --fps F          frames per second for --frames (default 24)\n"
            "  --brick K/N      bake only brick K of N (slabs of z layers) into OUT.wbrick,\n"
            "                   for `wisp merge`; N at most the grid's z voxels\n"
            "  --resume         skip an output that exists and reads back whole\n"
            "  --threads N      threads (default: all cores); output is the same for any N\n"
            "  --quiet          no progress bar or summary\n"
            "\n"
            "A .df3 output gets a side file OUT.df3.json beside it: the density its largest\n"
            "integer stands for (also printed as \"value 1 = density S\"), the voxels, the\n"
            "padding and the bounds in wisp's and POV-Ray's axes (docs/povray.md).\n"
            "  -h, --help       this help\n"
            "\n"
            "Exit status: 0 done, 2 bad usage or bad input, 1 other failures, 130 cancelled.\n");
}

/* "N" or "NX,NY,NZ", each a whole number >= 1. */
static int parse_res(const char *s, long res[3])
{
    char buf[128];
    if (strlen(s) >= sizeof buf)
        return 0;
    strcpy(buf, s);
    char *parts[3];
    int n = 0;
    char *p = buf;
    for (;;) {
        if (n == 3)
            return 0;
        parts[n++] = p;
        char *comma = strchr(p, ',');
        if (!comma)
            break;
        *comma = '\0';
        p = comma + 1;
    }
    if (n != 1 && n != 3)
        return 0;
    for (int i = 0; i < n; i++)
        if (!cli_parse_int(parts[i], &res[i]) || res[i] < 1)
            return 0;
    if (n == 1)
        res[1] = res[2] = res[0];
    return 1;
}

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Needs an argument after option argv[*i]. */
static const char *value_of(const char *verb, int argc, char **argv, int *i)
{
    if (*i + 1 >= argc) {
        cli_error(verb, "%s needs a value (see wisp bake --help)", argv[*i]);
        return NULL;
    }
    return argv[++*i];
}

/* Whether OUT is already a finished output of this task (--resume): a
 * brick of the same bake, slab and time, or a grid file that reads back. */
static int already_done(wisp_context *ctx, const char *out, int brick, const wisp_brick_info *want,
                        int df3)
{
    if (access(out, F_OK) != 0)
        return 0;
    int ok = 0;
    if (brick) {
        wisp_brick_info have = {.size = sizeof have};
        ok = wisp_brick_read(ctx, out, &have, NULL) == WISP_STATUS_OK && have.source == want->source &&
             have.index == want->index && have.count == want->count &&
             !memcmp(have.dims, want->dims, sizeof have.dims) && have.time == want->time;
    } else {
        wisp_grid *g = NULL;
        ok = (df3 ? wisp_grid_read_df3(ctx, out, &g) : wisp_grid_read_vdb(ctx, out, &g)) == WISP_STATUS_OK;
        wisp_grid_destroy(g);
    }
    return ok;
}

int cmd_bake(int argc, char **argv)
{
    const char *verb = argv[0];
    const char *scene_path = NULL, *out = NULL, *volume_name = NULL, *res_arg = NULL, *voxel_arg = NULL;
    const char *frames_arg = NULL, *brick_arg = NULL;
    long res[3] = {0, 0, 0}, bits = 16, pad = 0, threads = 0;
    long frame_a = 0, frame_b = 0, brick_k = 0, brick_n = 0;
    double voxel = 0, t = 0, scale = 0, fps = 24.0;
    int quiet = 0, have_bits = 0, have_pad = 0, have_scale = 0, have_time = 0, have_fps = 0, resume = 0;

    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            quiet = 1;
        } else if (!strcmp(a, "--resume")) {
            resume = 1;
        } else if (!strcmp(a, "--res")) {
            if (!(v = value_of(verb, argc, argv, &i)))
                return CLI_USAGE;
            if (!parse_res(v, res)) {
                cli_error(verb, "--res %s: expected N or NX,NY,NZ with whole numbers >= 1", v);
                return CLI_USAGE;
            }
            res_arg = v;
        } else if (!strcmp(a, "--voxel")) {
            if (!(v = value_of(verb, argc, argv, &i)))
                return CLI_USAGE;
            if (!cli_parse_double(v, &voxel) || !isfinite(voxel) || !(voxel > 0)) {
                cli_error(verb, "--voxel %s: expected a voxel size in metres > 0", v);
                return CLI_USAGE;
            }
            voxel_arg = v;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (!(out = value_of(verb, argc, argv, &i)))
                return CLI_USAGE;
        } else if (!strcmp(a, "--volume")) {
            if (!(volume_name = value_of(verb, argc, argv, &i)))
                return CLI_USAGE;
        } else if (!strcmp(a, "--bits")) {
            if (!(v = value_of(verb, argc, argv, &i)))
                return CLI_USAGE;
            if (!cli_parse_int(v, &bits) || (bits != 8 && bits != 16 && bits != 32)) {
                cli_error(verb, "--bits %s: expected 8, 16 or 32", v);
                return CLI_USAGE;
            }
            have_bits = 1;
        } else if (!strcmp(a, "--scale")) {
            if (!(v = value_of(verb, argc, argv, &i)))
                return CLI_USAGE;
            if (!cli_parse_double(v, &scale) || !isfinite(scale) || !(scale > 0)) {
                cli_error(verb, "--scale %s: expected a density > 0", v);
                return CLI_USAGE;
            }
            have_scale = 1;
        } else if (!strcmp(a, "--pad")) {
            if (!(v = value_of(verb, argc, argv, &i)))
                return CLI_USAGE;
            if (!cli_parse_int(v, &pad) || pad < 0 || pad > 1024) {
                cli_error(verb, "--pad %s: expected a whole number of voxels 0..1024", v);
                return CLI_USAGE;
            }
            have_pad = 1;
        } else if (!strcmp(a, "--time")) {
            if (!(v = value_of(verb, argc, argv, &i)))
                return CLI_USAGE;
            if (!cli_parse_double(v, &t) || !isfinite(t)) {
                cli_error(verb, "--time %s: expected a time in seconds", v);
                return CLI_USAGE;
            }
            have_time = 1;
        } else if (!strcmp(a, "--frames")) {
            if (!(v = value_of(verb, argc, argv, &i)))
                return CLI_USAGE;
            if (!cli_parse_frames(verb, v, &frame_a, &frame_b))
                return CLI_USAGE;
            frames_arg = v;
        } else if (!strcmp(a, "--fps")) {
            if (!(v = value_of(verb, argc, argv, &i)))
                return CLI_USAGE;
            if (!cli_parse_double(v, &fps) || !isfinite(fps) || !(fps > 0) || fps > 1e6) {
                cli_error(verb, "--fps %s: expected frames per second > 0", v);
                return CLI_USAGE;
            }
            have_fps = 1;
        } else if (!strcmp(a, "--brick")) {
            if (!(v = value_of(verb, argc, argv, &i)))
                return CLI_USAGE;
            if (!cli_parse_part(verb, "--brick", v, &brick_k, &brick_n))
                return CLI_USAGE;
            brick_arg = v;
        } else if (!strcmp(a, "--threads")) {
            if (!(v = value_of(verb, argc, argv, &i)))
                return CLI_USAGE;
            if (!cli_parse_int(v, &threads) || threads < 0 || threads > 1024) {
                cli_error(verb, "--threads %s: expected 0 (all cores) to 1024", v);
                return CLI_USAGE;
            }
        } else if (a[0] == '-' && a[1]) {
            cli_error(verb, "unknown option '%s' (see wisp bake --help)", a);
            return CLI_USAGE;
        } else if (scene_path) {
            cli_error(verb, "one scene at a time (got '%s' and '%s')", scene_path, a);
            return CLI_USAGE;
        } else {
            scene_path = a;
        }
    }
    if (!scene_path) {
        cli_error(verb, "which scene? usage: wisp bake SCENE.json --res N -o OUT.df3 (see --help)");
        return CLI_USAGE;
    }
    if (!out) {
        cli_error(verb, "no output file: give -o OUT.df3 or -o OUT.vdb");
        return CLI_USAGE;
    }
    if (!res_arg == !voxel_arg) {
        cli_error(verb, res_arg ? "give --res or --voxel, not both" : "give the grid size: --res N[,NY,NZ] or --voxel SIZE");
        return CLI_USAGE;
    }
    int brick = brick_arg != NULL;
    int df3 = cli_has_ext(out, ".df3"), vdb = cli_has_ext(out, ".vdb");
    if (brick && !cli_has_ext(out, ".wbrick")) {
        cli_error(verb, "-o %s: with --brick the output is a brick file ending in .wbrick "
                        "(wisp merge makes the .vdb or .df3)", out);
        return CLI_USAGE;
    }
    if (!brick && !df3 && !vdb) {
        cli_error(verb, "-o %s: the output must end in .df3 or .vdb", out);
        return CLI_USAGE;
    }
    if ((vdb || brick) && (have_bits || have_pad || have_scale)) {
        cli_error(verb, "--bits, --scale and --pad are for .df3 output; a .vdb or brick holds floats");
        return CLI_USAGE;
    }
    if (vdb && !wisp_has_openvdb()) {
        cli_error(verb, "-o %s: this wisp was built without OpenVDB; write a .df3 instead", out);
        return CLI_FAIL;
    }
    if (frames_arg && have_time) {
        cli_error(verb, "--time and --frames exclude each other (a frame's time is frame / fps)");
        return CLI_USAGE;
    }
    if (have_fps && !frames_arg) {
        cli_error(verb, "--fps needs --frames");
        return CLI_USAGE;
    }
    if (cli_has_frame_pattern(out) && !frames_arg) {
        cli_error(verb, "-o %s: the name has a # frame pattern, but no --frames A-B is given", out);
        return CLI_USAGE;
    }
    if (frames_arg && frame_b > frame_a && !cli_has_frame_pattern(out)) {
        cli_error(verb, "-o %s: --frames %s writes a file per frame; put a #### frame pattern in the "
                        "name (cloud_####.vdb)", out, frames_arg);
        return CLI_USAGE;
    }

    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx)) {
        cli_error(verb, "out of memory");
        return CLI_FAIL;
    }
    wisp_context_set_threads(ctx, (int)threads);
    /* Before the load, so Ctrl-C at any point ends in exit 130, not a kill. */
    cli_install_interrupt();
    wisp_scene *scene = NULL;
    wisp_grid *grid = NULL;
    float *slab = NULL;
    char *path = NULL;
    wisp_status s = frames_arg ? wisp_scene_load_frame(ctx, scene_path, frame_a, &scene)
                               : wisp_scene_load(ctx, scene_path, &scene);
    int rc = CLI_OK;
    if (s) {
        rc = cli_status_exit(verb, ctx, s);
        goto done;
    }
    size_t index = 0;
    if (volume_name) {
        if ((s = wisp_scene_find_volume(scene, volume_name, &index))) {
            rc = cli_status_exit(verb, ctx, s);
            goto done;
        }
    } else if (wisp_scene_volume_count(scene) == 0) {
        cli_error(verb, "%s: the scene has no volumes to bake", scene_path);
        rc = CLI_USAGE;
        goto done;
    }
    const wisp_volume *vol = wisp_scene_volume(scene, index);
    const char *vname = wisp_scene_volume_name(scene, index);
    double bmin[3], bmax[3];
    wisp_volume_get_bounds(vol, bmin, bmax);
    size_t dims[3];
    for (int a = 0; a < 3; a++) {
        if (voxel_arg) {
            double n = ceil((bmax[a] - bmin[a]) / voxel - 1e-9);
            if (!(n <= 1e9)) {
                cli_error(verb, "--voxel %s: %g voxels along %c is too many", voxel_arg, n, "xyz"[a]);
                rc = CLI_USAGE;
                goto done;
            }
            dims[a] = n < 1 ? 1 : (size_t)n;
        } else {
            dims[a] = (size_t)res[a];
        }
    }
    if (df3)
        for (int a = 0; a < 3; a++)
            if (dims[a] + 2 * (size_t)pad > 65535) {
                cli_error(verb, "%zu voxels along %c (with padding) do not fit a df3, whose header holds sizes "
                                "up to 65535",
                          dims[a] + 2 * (size_t)pad, "xyz"[a]);
                rc = CLI_USAGE;
                goto done;
            }
    size_t bytes = wisp_grid_byte_size(dims[0], dims[1], dims[2]);
    if (bytes == 0) {
        cli_error(verb, "a %zux%zux%zu grid is too large to address", dims[0], dims[1], dims[2]);
        rc = CLI_USAGE;
        goto done;
    }
    wisp_brick_info binfo = {.size = sizeof binfo};
    if (brick) {
        /* A brick file holds no placement, so the merge of a transformed
         * volume's bricks would lose its transform: refused, not wrong. */
        double m[16], id[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        wisp_volume_get_transform(vol, m);
        if (memcmp(m, id, sizeof m)) {
            cli_error(verb, "--brick %s: volume \"%s\" has a transform, which brick files do not "
                      "carry yet; bake it whole", brick_arg, vname);
            rc = CLI_USAGE;
            goto done;
        }
        if (wisp_brick_range(ctx, dims[2], (int)brick_k, (int)brick_n, &binfo.z0, &binfo.z1)) {
            cli_error(verb, "--brick %s: %s", brick_arg, wisp_context_last_error(ctx));
            rc = CLI_USAGE;
            goto done;
        }
        if (!cli_scene_fingerprint(verb, scene_path, vname, &binfo.source)) {
            rc = CLI_USAGE;
            goto done;
        }
        binfo.index = (int)brick_k;
        binfo.count = (int)brick_n;
        memcpy(binfo.dims, dims, sizeof dims);
        memcpy(binfo.min, bmin, sizeof bmin);
        memcpy(binfo.max, bmax, sizeof bmax);
        snprintf(binfo.volume, sizeof binfo.volume, "%s", vname);
        snprintf(binfo.model, sizeof binfo.model, "%s", wisp_volume_model(vol));
        size_t slab_bytes = wisp_grid_byte_size(dims[0], dims[1], binfo.z1 - binfo.z0);
        slab = slab_bytes ? malloc(slab_bytes) : NULL;
        if (!slab) {
            cli_error(verb, "--brick %s: out of memory for a %zux%zux%zu slab", brick_arg, dims[0], dims[1],
                      binfo.z1 - binfo.z0);
            rc = CLI_USAGE;
            goto done;
        }
    }
    cli_df3_choice choice = {bits, pad, scale};

    for (long frame = frames_arg ? frame_a : 0; frame <= (frames_arg ? frame_b : 0); frame++) {
        double ft = frames_arg ? cli_frame_time(frame, fps) : t;
        if (frames_arg && frame > frame_a) {
            /* Each frame's own grid files (a #### sequence) */
            wisp_scene_destroy(scene);
            scene = NULL;
            if ((s = wisp_scene_load_frame(ctx, scene_path, frame, &scene))) {
                rc = cli_status_exit(verb, ctx, s);
                goto done;
            }
            vol = wisp_scene_volume(scene, index);
            vname = wisp_scene_volume_name(scene, index);
            wisp_volume_get_bounds(vol, bmin, bmax);
            memcpy(binfo.min, bmin, sizeof bmin);
            memcpy(binfo.max, bmax, sizeof bmax);
        }
        free(path);
        path = cli_frame_path(out, frame);
        if (!path) {
            cli_error(verb, "out of memory");
            rc = CLI_FAIL;
            goto done;
        }
        binfo.time = ft;
        if (resume && already_done(ctx, path, brick, &binfo, df3)) {
            if (!quiet)
                fprintf(stderr, "wisp bake: %s is already done (--resume): skipped\n", path);
            continue;
        }
        double t0 = now_seconds();
        if (brick)
            s = wisp_bake_slab(vol, dims[0], dims[1], dims[2], binfo.z0, binfo.z1, ft, cli_progress,
                               quiet ? NULL : (void *)"bake", slab);
        else
            s = wisp_bake(vol, dims[0], dims[1], dims[2], ft, cli_progress, quiet ? NULL : (void *)"bake", &grid);
        double seconds = now_seconds() - t0;
        if (s == WISP_STATUS_OUT_OF_MEMORY) {
            /* The grid the user asked for does not fit: bad input, not a crash. */
            const char *why = wisp_context_last_error(ctx);
            if (*why)
                cli_error(verb, "%s %s: %s", res_arg ? "--res" : "--voxel", res_arg ? res_arg : voxel_arg, why);
            else
                cli_error(verb, "%s %s: a %zux%zux%zu grid needs %.1f MiB, more than this machine allows",
                          res_arg ? "--res" : "--voxel", res_arg ? res_arg : voxel_arg, dims[0], dims[1], dims[2],
                          (double)bytes / 1048576.0);
            rc = CLI_USAGE;
            goto done;
        }
        if (s) {
            rc = cli_status_exit(verb, ctx, s);
            goto done;
        }
        if (cli_interrupted()) {
            cli_error(verb, "cancelled");
            rc = CLI_INTERRUPTED;
            goto done;
        }
        if (brick) {
            if ((s = wisp_brick_write(ctx, path, &binfo, slab))) {
                rc = cli_status_exit(verb, ctx, s == WISP_STATUS_INVALID_ARGUMENT ? WISP_STATUS_IO : s);
                goto done;
            }
        } else {
            rc = cli_write_grid(verb, ctx, grid, path, df3 ? &choice : NULL, vname, wisp_volume_model(vol), ft,
                                quiet);
            wisp_grid_destroy(grid);
            grid = NULL;
            if (rc != CLI_OK)
                goto done;
        }
        if (!quiet) {
            size_t nz = brick ? binfo.z1 - binfo.z0 : dims[2];
            double nvox = (double)dims[0] * (double)dims[1] * (double)nz;
            fprintf(stderr, "wisp bake: %s (%s) %zux%zux%zu in %.2f s (%.2f Mvoxel/s) -> %s\n", vname,
                    wisp_volume_model(vol), dims[0], dims[1], nz, seconds,
                    seconds > 0 ? nvox / seconds / 1e6 : 0.0, path);
        }
    }
done:
    free(path);
    free(slab);
    wisp_grid_destroy(grid);
    wisp_scene_destroy(scene);
    wisp_context_destroy(ctx);
    return rc;
}
