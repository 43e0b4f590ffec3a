/* cli_grid_out.c: writes a baked or merged grid the way `wisp bake` always
 * has: a .vdb, or a .df3 with its side file OUT.df3.json (docs/povray.md
 * "A hand bake": the density its largest integer stands for, the voxel
 * counts and padding, the bounds in wisp's and POV-Ray's axes), the side
 * file staged before the df3 is written and renamed into place after it.
 * `wisp bake` and `wisp merge` share it, so a merged file is the bytes a
 * single bake writes. */
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cli_json.h"

/* Stages OUT.json's text in a temporary file beside it; *tmp gets its
 * name (to rename or unlink).  Returns 0 on success, else errno. */
static int stage_side_file(const char *side, char **tmp, const char *df3, const char *vname,
                           const char *model, double scale, long bits, long pad,
                           const size_t dims[3], const double mn[3], const double mx[3], double t,
                           const wisp_grid *grid)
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
    /* a transformed volume bakes in its own frame: the grid's placement, as
     * the scene format writes it (world = matrix own) */
    double m[16], id[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    wisp_grid_get_transform(grid, m);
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

int cli_write_grid(const char *verb, wisp_context *ctx, const wisp_grid *grid, const char *out,
                   const cli_df3_choice *df3, const char *vname, const char *model, double t,
                   int quiet)
{
    char *side = NULL, *side_tmp = NULL;
    int side_written = 0, rc = CLI_OK;
    double used_scale = 0;
    size_t dims[3];
    double bmin[3], bmax[3];
    wisp_grid_dims(grid, dims);
    wisp_grid_bounds(grid, bmin, bmax);
    wisp_status s;
    if (df3) {
        wisp_df3_options opt;
        wisp_df3_options_default(&opt);
        opt.bits = (int)df3->bits;
        opt.pad = (int)df3->pad;
        opt.scale = df3->scale;
        /* The density value 1 stands for: the library's rule (wisp.h,
         * wisp_df3_options.scale), the grid's maximum unless given. */
        used_scale = df3->scale;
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
            return CLI_FAIL;
        }
        snprintf(side, sl, "%s.json", out);
        /* A device or FIFO output (written directly) gets no side file: it
         * would be a new file beside /dev/stdout. */
        struct stat ost;
        int regular = stat(out, &ost) != 0 || S_ISREG(ost.st_mode);
        int e = !regular ? 0 : stage_side_file(side, &side_tmp, out, vname, model, used_scale, df3->bits,
                                df3->pad, dims, bmin, bmax, t, grid);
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
        fprintf(stderr, "wisp %s: value 1 = density %.9g (df3 integer %lu)%s%s\n", verb, used_scale,
                df3->bits == 32 ? 4294967295ul : (1ul << df3->bits) - 1ul,
                side_written ? "; scale and placement in " : "", side_written ? side : "");
done:
    if (side_tmp) {
        unlink(side_tmp);
        free(side_tmp);
    }
    free(side);
    return rc;
}
