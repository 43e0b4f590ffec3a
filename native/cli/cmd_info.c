/* cmd_info.c: `wisp info FILE.df3|FILE.vdb [--json]`: a grid file's
 * dimensions, storage width and value statistics, read exactly as a scene's
 * grid volume would read it (df3 values integer / (2^bits - 1)). */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "cli_json.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: wisp info FILE.df3|FILE.vdb [--json]\n"
               "\n"
               "Describes a density grid: dimensions, bytes per voxel, bounds, and the\n"
               "minimum, maximum and mean value (df3 values as POV-Ray reads them,\n"
               "integer / (2^bits - 1); vdb values as stored).\n"
               "\n"
               "  --json     print the description as one JSON object\n"
               "  -h, --help this help\n");
}

int cmd_info(int argc, char **argv)
{
    const char *verb = argv[0], *path = NULL;
    int json = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(argv[i], "--json")) {
            json = 1;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            cli_error(verb, "unknown option '%s' (see wisp info --help)", argv[i]);
            return CLI_USAGE;
        } else if (path) {
            cli_error(verb, "one file at a time (got '%s' and '%s')", path, argv[i]);
            return CLI_USAGE;
        } else {
            path = argv[i];
        }
    }
    if (!path) {
        cli_error(verb, "which file? usage: wisp info FILE.df3|FILE.vdb");
        return CLI_USAGE;
    }
    int df3 = cli_has_ext(path, ".df3"), vdb = cli_has_ext(path, ".vdb");
    if (!df3 && !vdb) {
        cli_error(verb, "%s: not a .df3 or .vdb file name", path);
        return CLI_USAGE;
    }
    struct stat st;
    if (stat(path, &st) != 0) {
        cli_error(verb, "%s: %s", path, strerror(errno));
        return CLI_USAGE;
    }
    if (S_ISDIR(st.st_mode)) {
        cli_error(verb, "%s: is a folder", path);
        return CLI_USAGE;
    }

    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx)) {
        cli_error(verb, "out of memory");
        return CLI_FAIL;
    }
    wisp_grid *g = NULL;
    wisp_status s = df3 ? wisp_grid_read_df3(ctx, path, &g) : wisp_grid_read_vdb(ctx, path, &g);
    if (s) {
        int rc = cli_status_exit(verb, ctx, s == WISP_STATUS_IO ? WISP_STATUS_PARSE : s);
        wisp_context_destroy(ctx);
        return rc;
    }
    size_t d[3];
    double bmin[3], bmax[3];
    wisp_grid_dims(g, d);
    wisp_grid_bounds(g, bmin, bmax);
    size_t n = d[0] * d[1] * d[2]; /* the reader checked the product */
    const float *v = wisp_grid_data_const(g);
    double lo = n ? INFINITY : 0, hi = n ? -INFINITY : 0, sum = 0;
    size_t nonzero = 0;
    for (size_t i = 0; i < n; i++) {
        double x = v[i];
        if (x < lo)
            lo = x;
        if (x > hi)
            hi = x;
        sum += x;
        nonzero += x != 0;
    }
    double mean = n ? sum / (double)n : 0;
    /* A df3's width is only in its size (POVRAY.md 1); a vdb holds floats. */
    int bytes = 4; /* 0 for an empty df3: it has no voxels to give a width */
    if (df3)
        bytes = n ? (int)(((unsigned long long)st.st_size - 6) / n) : 0;
    const char *format = df3 ? "df3" : "vdb";

    if (json) {
        printf("{\"file\": ");
        cli_json_string(stdout, path);
        printf(", \"format\": \"%s\", \"dims\": [%zu, %zu, %zu], \"voxels\": %zu, \"bytes_per_voxel\": %d, "
               "\"bounds\": {\"min\": ",
               format, d[0], d[1], d[2], n, bytes);
        cli_json_vec3(stdout, bmin);
        printf(", \"max\": ");
        cli_json_vec3(stdout, bmax);
        printf("}, \"min\": ");
        cli_json_number(stdout, lo);
        printf(", \"max\": ");
        cli_json_number(stdout, hi);
        printf(", \"mean\": ");
        cli_json_number(stdout, mean);
        printf(", \"nonzero\": %zu}\n", nonzero);
    } else {
        printf("file           %s\n", path);
        if (df3 && bytes)
            printf("format         df3, %d-bit big-endian unsigned\n", bytes * 8);
        else if (df3)
            printf("format         df3, no voxels (the width is unknown)\n");
        else
            printf("format         OpenVDB, float\n");
        printf("dimensions     %zu x %zu x %zu (%zu voxels)\n", d[0], d[1], d[2], n);
        printf("bytes/voxel    %d\n", bytes);
        printf("bounds         [%g, %g, %g] to [%g, %g, %g]%s\n", bmin[0], bmin[1], bmin[2], bmax[0], bmax[1],
               bmax[2], df3 ? " (a df3 fills POV-Ray's unit cube)" : "");
        printf("min            %.9g\n", lo);
        printf("max            %.9g\n", hi);
        printf("mean           %.9g\n", mean);
        printf("non-zero       %zu (%.1f%%)\n", nonzero, n ? 100.0 * (double)nonzero / (double)n : 0.0);
    }
    wisp_grid_destroy(g);
    wisp_context_destroy(ctx);
    return fflush(stdout) == 0 ? CLI_OK : CLI_FAIL;
}
