/* cmd_merge.c: `wisp merge -o OUT.vdb|OUT.df3 BRICK.wbrick...`: joins the
 * bricks of one split bake (`wisp bake --brick K/N`), given in any order,
 * into the file a single `wisp bake` writes, byte for byte (the bricks
 * hold the same floats; cli_grid_out.c writes them the same way).  A
 * brick that is missing, given twice, of another bake or damaged is bad
 * input: exit 2 naming it, and no output.  --resume skips an output that
 * already reads back whole. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: wisp merge -o OUT.vdb|OUT.df3 BRICK.wbrick... [--bits 8|16|32] [--scale S]\n"
            "                  [--pad N] [--resume] [--quiet]\n"
            "\n"
            "Joins the bricks of a split bake (wisp bake --brick K/N), in any order, into the\n"
            "file one `wisp bake` would have written, byte for byte.\n"
            "\n"
            "  -o, --output F   .vdb or .df3 (with its side file F.json, as wisp bake)\n"
            "  --bits, --scale, --pad   df3 encoding, as wisp bake\n"
            "  --resume         skip when OUT exists and reads back whole\n"
            "  --quiet          no summary\n"
            "  -h, --help       this help\n"
            "\n"
            "Exit status: 0 done, 2 bad usage or bad bricks, 1 other failures.\n");
}

int cmd_merge(int argc, char **argv)
{
    const char *verb = argv[0], *out = NULL;
    long bits = 16, pad = 0;
    double scale = 0;
    int quiet = 0, resume = 0, have_df3_opt = 0;
    const char **bricks = calloc((size_t)argc, sizeof *bricks);
    size_t n = 0;
    if (!bricks) {
        cli_error(verb, "out of memory");
        return CLI_FAIL;
    }
    int rc = CLI_USAGE;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            rc = CLI_OK;
            goto done;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            quiet = 1;
        } else if (!strcmp(a, "--resume")) {
            resume = 1;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output") || !strcmp(a, "--bits") ||
                   !strcmp(a, "--scale") || !strcmp(a, "--pad")) {
            if (!v) {
                cli_error(verb, "%s needs a value (see wisp merge --help)", a);
                goto done;
            }
            i++;
            if (a[1] == 'o' || !strcmp(a, "--output")) {
                out = v;
            } else if (!strcmp(a, "--bits")) {
                if (!cli_parse_int(v, &bits) || (bits != 8 && bits != 16 && bits != 32)) {
                    cli_error(verb, "--bits %s: expected 8, 16 or 32", v);
                    goto done;
                }
                have_df3_opt = 1;
            } else if (!strcmp(a, "--scale")) {
                if (!cli_parse_double(v, &scale) || !(scale > 0) || scale > 1e300) {
                    cli_error(verb, "--scale %s: expected a density > 0", v);
                    goto done;
                }
                have_df3_opt = 1;
            } else {
                if (!cli_parse_int(v, &pad) || pad < 0 || pad > 1024) {
                    cli_error(verb, "--pad %s: expected a whole number of voxels 0..1024", v);
                    goto done;
                }
                have_df3_opt = 1;
            }
        } else if (a[0] == '-' && a[1]) {
            cli_error(verb, "unknown option '%s' (see wisp merge --help)", a);
            goto done;
        } else {
            bricks[n++] = a;
        }
    }
    if (!out) {
        cli_error(verb, "no output file: give -o OUT.vdb or -o OUT.df3");
        goto done;
    }
    int df3 = cli_has_ext(out, ".df3"), vdb = cli_has_ext(out, ".vdb");
    if (!df3 && !vdb) {
        cli_error(verb, "-o %s: the output must end in .vdb or .df3", out);
        goto done;
    }
    if (vdb && have_df3_opt) {
        cli_error(verb, "--bits, --scale and --pad are for .df3 output; a .vdb holds floats");
        goto done;
    }
    if (n == 0) {
        cli_error(verb, "no bricks given (wisp merge -o OUT BRICK.wbrick...)");
        goto done;
    }
    if (vdb && !wisp_has_openvdb()) {
        cli_error(verb, "-o %s: this wisp was built without OpenVDB; write a .df3 instead", out);
        rc = CLI_FAIL;
        goto done;
    }
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx)) {
        cli_error(verb, "out of memory");
        rc = CLI_FAIL;
        goto done;
    }
    if (resume && access(out, F_OK) == 0) {
        wisp_grid *g = NULL;
        wisp_status r = df3 ? wisp_grid_read_df3(ctx, out, &g) : wisp_grid_read_vdb(ctx, out, &g);
        wisp_grid_destroy(g);
        if (r == WISP_STATUS_OK) {
            if (!quiet)
                fprintf(stderr, "wisp merge: %s is already done (--resume): skipped\n", out);
            wisp_context_destroy(ctx);
            rc = CLI_OK;
            goto done;
        }
    }
    cli_install_interrupt();
    wisp_brick_info info = {.size = sizeof info};
    wisp_grid *grid = NULL;
    wisp_status s = wisp_brick_merge(ctx, bricks, n, &info, &grid);
    if (s) {
        /* Every brick problem (missing file included) is the input's. */
        cli_error(verb, "%s", wisp_context_last_error(ctx));
        rc = s == WISP_STATUS_OUT_OF_MEMORY ? CLI_FAIL : CLI_USAGE;
    } else if (cli_interrupted()) {
        cli_error(verb, "cancelled");
        rc = CLI_INTERRUPTED;
    } else {
        cli_df3_choice choice = {bits, pad, scale};
        rc = cli_write_grid(verb, ctx, grid, out, df3 ? &choice : NULL, info.volume, info.model, info.time,
                            quiet);
        if (rc == CLI_OK && !quiet)
            fprintf(stderr, "wisp merge: %zu bricks of %s (%s) %zux%zux%zu -> %s\n", n, info.volume,
                    info.model, info.dims[0], info.dims[1], info.dims[2], out);
    }
    wisp_grid_destroy(grid);
    wisp_context_destroy(ctx);
done:
    free(bricks);
    return rc;
}
