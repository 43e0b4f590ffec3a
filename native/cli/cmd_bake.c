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
 * povray/wisp.inc's Wisp_Baked_Media_Box needs.  It is staged before the
 * df3 is written and renamed into place after it. */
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
            "                 [--time T] [--threads N] [--quiet]\n"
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

/* Stages OUT.json's text in a temporary file beside it; *tmp gets its
 * name (to rename or unlink).  Returns 0 on success, else errno. */
static int stage_side_file(const char *side, char **tmp, const char *df3, const char *vname,
                           const char *model, double scale, long bits, long pad,
                           const size_t dims[3], const double mn[3], const double mx[3], double t,
                           const wisp_volume *vol)
{
    size_t tl = strlen(side) + 16;
    *tmp = malloc(tl);
    if (!*tmp)
        return ENOMEM;
    snprintf(*tmp, tl, "%s.tmpXXXXXX", side);
    int fd = mkstemp(*tmp);
    if (fd < 0) {
        int e = errno;
        free(*tmp);
        *tmp = NULL;
        return e;
    }
    FILE *f = fdopen(fd, "w");
    if (!f) {
        int e = errno;
        close(fd);
        return e;
    }
    const char *base = strrchr(df3, '/');
    base = base ? base + 1 : df3;
    double pmn[3] = {mn[0], mn[2], mn[1]}, pmx[3] = {mx[0], mx[2], mx[1]};
    fprintf(f, "{\n  \"comment\": \"wisp bake's record of a df3, which holds no scale or placement "
               "of its own (docs/povray.md, A hand bake)\",\n  \"df3\": ");
    cli_json_string(f, base);
    fprintf(f, ",\n  \"volume\": ");
    cli_json_string(f, vname);
    fprintf(f, ",\n  \"model\": ");
    cli_json_string(f, model);
    fprintf(f, ",\n  \"time\": ");
    cli_json_number(f, t);
    fprintf(f, ",\n  \"scale\": ");
    cli_json_number(f, scale);
    fprintf(f, ",\n  \"bits\": %ld,\n  \"voxels\": [%zu, %zu, %zu],\n  \"pad\": %ld,\n"
               "  \"placement\": \"voxel i's sample at min + (i + 1/2) (max - min) / voxels, "
               "after pad zero voxels; axes in wisp's order (x, y, z)\",\n  \"bounds\": {\"min\": ",
            bits, dims[0], dims[1], dims[2], pad);
    cli_json_vec3(f, mn);
    fprintf(f, ", \"max\": ");
    cli_json_vec3(f, mx);
    fprintf(f, "},\n  \"pov_bounds\": {\"min\": ");
    cli_json_vec3(f, pmn);
    fprintf(f, ", \"max\": ");
    cli_json_vec3(f, pmx);
    fprintf(f, "}");
    /* a transformed volume bakes in its own frame: its placement, as the
     * scene format writes it (world = matrix own) */
    double m[16], id[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    wisp_volume_get_transform(vol, m);
    if (memcmp(m, id, sizeof m)) {
        fprintf(f, ",\n  \"transform\": {\"matrix\": [");
        for (int i = 0; i < 16; i++) {
            fprintf(f, i ? (i % 4 ? ", " : ",  ") : "");
            cli_json_number(f, m[i]);
        }
        fprintf(f, "]}");
    }
    fprintf(f, "\n}\n");
    int bad = ferror(f) || fflush(f) || fsync(fileno(f));
    int e = bad ? (errno ? errno : EIO) : 0;
    if (fclose(f) && !e)
        e = errno ? errno : EIO;
    return e;
}

int cmd_bake(int argc, char **argv)
{
    const char *verb = argv[0];
    const char *scene_path = NULL, *out = NULL, *volume_name = NULL, *res_arg = NULL, *voxel_arg = NULL;
    long res[3] = {0, 0, 0}, bits = 16, pad = 0, threads = 0;
    double voxel = 0, t = 0, scale = 0;
    int quiet = 0, have_bits = 0, have_pad = 0, have_scale = 0;
    char *side = NULL, *side_tmp = NULL; /* OUT.df3.json and its staging file */
    int side_written = 0;
    double used_scale = 0;

    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            quiet = 1;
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
    int df3 = cli_has_ext(out, ".df3"), vdb = cli_has_ext(out, ".vdb");
    if (!df3 && !vdb) {
        cli_error(verb, "-o %s: the output must end in .df3 or .vdb", out);
        return CLI_USAGE;
    }
    if (vdb && (have_bits || have_pad || have_scale)) {
        cli_error(verb, "--bits, --scale and --pad are for .df3 output; a .vdb holds floats");
        return CLI_USAGE;
    }
    if (vdb && !wisp_has_openvdb()) {
        cli_error(verb, "-o %s: this wisp was built without OpenVDB; write a .df3 instead", out);
        return CLI_FAIL;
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
    wisp_status s = wisp_scene_load(ctx, scene_path, &scene);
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

    double t0 = now_seconds();
    s = wisp_bake(vol, dims[0], dims[1], dims[2], t, cli_progress, quiet ? NULL : (void *)"bake", &grid);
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
    if (df3) {
        wisp_df3_options opt;
        wisp_df3_options_default(&opt);
        opt.bits = (int)bits;
        opt.pad = (int)pad;
        opt.scale = scale;
        /* The density value 1 stands for: the library's rule (wisp.h,
         * wisp_df3_options.scale), the grid's maximum unless given. */
        used_scale = scale;
        if (!(used_scale > 0)) {
            const float *d = wisp_grid_data_const(grid);
            size_t n = dims[0] * dims[1] * dims[2];
            float m = 0.0f;
            for (size_t i = 0; i < n; i++)
                if (d[i] > m)
                    m = d[i];
            used_scale = m > 0.0f ? (double)m : 1.0;
        }
        size_t sl = strlen(out) + 6;
        side = malloc(sl);
        if (!side) {
            cli_error(verb, "out of memory");
            rc = CLI_FAIL;
            goto done;
        }
        snprintf(side, sl, "%s.json", out);
        /* A device or FIFO output (written directly) gets no side file: it
         * would be a new file beside /dev/stdout. */
        struct stat ost;
        int regular = stat(out, &ost) != 0 || S_ISREG(ost.st_mode);
        int e = !regular ? 0 : stage_side_file(side, &side_tmp, out, vname, wisp_volume_model(vol), used_scale, bits,
                                pad, dims, bmin, bmax, t, vol);
        if (e) {
            cli_error(verb, "%s: cannot write it: %s", side, strerror(e));
            rc = CLI_FAIL;
            goto done;
        }
        s = wisp_grid_write_df3(grid, out, &opt);
    } else {
        s = wisp_grid_write_vdb(grid, out);
    }
    if (s) {
        /* Writing failed (unwritable folder, full disk): not the input's fault. */
        rc = cli_status_exit(verb, ctx, s == WISP_STATUS_INVALID_ARGUMENT ? WISP_STATUS_IO : s);
        goto done;
    }
    if (side_tmp) {
        if (rename(side_tmp, side) != 0) {
            cli_error(verb, "%s written, but its side file %s is not: %s", out, side, strerror(errno));
            rc = CLI_FAIL;
            goto done;
        }
        free(side_tmp);
        side_tmp = NULL;
        side_written = 1;
    }
    if (df3 && !quiet)
        fprintf(stderr, "wisp bake: value 1 = density %.9g (df3 integer %lu)%s%s\n", used_scale,
                bits == 32 ? 4294967295ul : (1ul << bits) - 1ul,
                side_written ? "; scale and placement in " : "", side_written ? side : "");
    if (!quiet) {
        double nvox = (double)dims[0] * (double)dims[1] * (double)dims[2];
        fprintf(stderr, "wisp bake: %s (%s) %zux%zux%zu in %.2f s (%.2f Mvoxel/s) -> %s\n", vname,
                wisp_volume_model(vol), dims[0], dims[1], dims[2], seconds,
                seconds > 0 ? nvox / seconds / 1e6 : 0.0, out);
    }
done:
    if (side_tmp) {
        unlink(side_tmp);
        free(side_tmp);
    }
    free(side);
    wisp_grid_destroy(grid);
    wisp_scene_destroy(scene);
    wisp_context_destroy(ctx);
    return rc;
}
