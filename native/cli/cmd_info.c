/* cmd_info.c: `wisp info FILE.df3|FILE.vdb [--grid NAME] [--level-set]
 * [--json]`: a grid file's dimensions, storage width and value statistics,
 * read exactly as a scene's grid volume would read it (df3 values integer /
 * (2^bits - 1)); for a .vdb first every grid the file holds, as OpenVDB
 * describes it (wisp_vdb_list_grids), then the one a scene would read. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>
#include <stdlib.h>

#include "cli.h"
#include "cli_json.h"

/* More grids than any simulation writes; the rest are counted, not listed. */
#define INFO_MAX_GRIDS 256

static void usage(FILE *f)
{
    fprintf(f, "usage: wisp info FILE.df3|FILE.vdb [--grid NAME] [--level-set] [--json]\n"
               "\n"
               "Describes a density grid: dimensions, bytes per voxel, bounds, and the\n"
               "minimum, maximum and mean value (df3 values as POV-Ray reads them,\n"
               "integer / (2^bits - 1); vdb values as stored).  For a .vdb it first lists\n"
               "every grid in the file (name, value type, class, active voxels, index and\n"
               "world bounding boxes, transform), then describes the grid a scene reads.\n"
               "\n"
               "  --grid NAME  the .vdb grid to describe (default density; it must exist\n"
               "               and hold floats: exit 2 otherwise)\n"
               "  --level-set  convert a level set to a fog volume (OpenVDB's\n"
               "               sdfToFogVolume) as wisp import --level-set does\n"
               "  --json       print the description as one JSON object\n"
               "  -h, --help   this help\n");
}

/* What `wisp bake` recorded beside a df3 (FILE.df3.json, cmd_bake.c): the
 * density its largest integer stands for, and the bounds. */
typedef struct side_file {
    int present;      /* the file exists */
    int ok;           /* and reads: scale > 0, bounds min < max */
    char path[4096];
    double scale;
    double min[3], max[3];
    long pad;
    int has_matrix;   /* a transformed volume's bake: its placement, world = matrix own */
    double matrix[16];
} side_file;

static int vec3_of(const cJSON *o, const char *key, double v[3])
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != 3)
        return 0;
    for (int i = 0; i < 3; i++) {
        const cJSON *x = cJSON_GetArrayItem(a, i);
        if (!cJSON_IsNumber(x) || !isfinite(x->valuedouble))
            return 0;
        v[i] = x->valuedouble;
    }
    return 1;
}

static void read_side_file(const char *df3, side_file *sf)
{
    memset(sf, 0, sizeof *sf);
    if (snprintf(sf->path, sizeof sf->path, "%s.json", df3) >= (int)sizeof sf->path)
        return;
    FILE *f = fopen(sf->path, "rb");
    if (!f)
        return;
    sf->present = 1;
    char buf[65536];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    int whole = feof(f);
    fclose(f);
    if (!whole)
        return; /* wisp's side files are a few hundred bytes */
    buf[n] = '\0';
    cJSON *j = cJSON_Parse(buf);
    const cJSON *sc = cJSON_GetObjectItemCaseSensitive(j, "scale");
    const cJSON *b = cJSON_GetObjectItemCaseSensitive(j, "bounds");
    const cJSON *pad = cJSON_GetObjectItemCaseSensitive(j, "pad");
    if (cJSON_IsNumber(sc) && sc->valuedouble > 0 && isfinite(sc->valuedouble) &&
        cJSON_IsObject(b) && vec3_of(b, "min", sf->min) && vec3_of(b, "max", sf->max) &&
        cJSON_IsNumber(pad) && pad->valuedouble >= 0 && pad->valuedouble < 65536) {
        sf->scale = sc->valuedouble;
        sf->pad = (long)pad->valuedouble;
        sf->ok = 1;
        for (int a = 0; a < 3; a++)
            sf->ok &= sf->min[a] < sf->max[a];
        const cJSON *t = cJSON_GetObjectItemCaseSensitive(j, "transform");
        const cJSON *m = cJSON_IsObject(t) ? cJSON_GetObjectItemCaseSensitive(t, "matrix") : NULL;
        if (t) {
            int good = cJSON_IsArray(m) && cJSON_GetArraySize(m) == 16;
            for (int i = 0; good && i < 16; i++) {
                const cJSON *x = cJSON_GetArrayItem(m, i);
                good = cJSON_IsNumber(x) && isfinite(x->valuedouble);
                if (good)
                    sf->matrix[i] = x->valuedouble;
            }
            sf->has_matrix = good;
            sf->ok &= good; /* a transform that does not read is not wisp's record */
        }
    }
    cJSON_Delete(j);
}

static void json_ivec3(const int v[3]) { printf("[%d, %d, %d]", v[0], v[1], v[2]); }

static void print_grid_list_json(const wisp_vdb_grid_info *gi, size_t listed, size_t count)
{
    printf("\"grid_count\": %zu, \"grids\": [", count);
    for (size_t i = 0; i < listed; i++) {
        const wisp_vdb_grid_info *g = &gi[i];
        printf("%s{\"name\": ", i ? ", " : "");
        cli_json_string(stdout, g->name);
        printf(", \"value_type\": ");
        cli_json_string(stdout, g->value_type);
        printf(", \"class\": ");
        cli_json_string(stdout, g->grid_class);
        printf(", \"active_voxels\": %llu, \"empty\": %s", (unsigned long long)g->active_voxels,
               g->empty ? "true" : "false");
        if (!g->empty) {
            printf(", \"index_bbox\": {\"min\": ");
            json_ivec3(g->index_min);
            printf(", \"max\": ");
            json_ivec3(g->index_max);
            printf("}, \"world_bbox\": {\"min\": ");
            cli_json_vec3(stdout, g->world_min);
            printf(", \"max\": ");
            cli_json_vec3(stdout, g->world_max);
            printf("}");
        }
        printf(", \"voxel_size\": ");
        cli_json_vec3(stdout, g->voxel_size);
        printf(", \"transform\": ");
        cli_json_string(stdout, g->transform);
        printf(", \"affine\": %s, \"axis_aligned\": %s", g->affine ? "true" : "false",
               g->axis_aligned ? "true" : "false");
        if (g->affine) {
            printf(", \"matrix\": [");
            for (int k = 0; k < 16; k++) {
                printf(k ? ", " : "");
                cli_json_number(stdout, g->matrix[k]);
            }
            printf("]");
        }
        printf(", \"background\": ");
        cli_json_number(stdout, g->background);
        printf("}");
    }
    printf("]");
}

static void print_grid_list_text(const wisp_vdb_grid_info *gi, size_t listed, size_t count)
{
    printf("grids          %zu in the file\n", count);
    for (size_t i = 0; i < listed; i++) {
        const wisp_vdb_grid_info *g = &gi[i];
        printf("  grid '%s': %s, %s, %llu active voxels", g->name, g->value_type, g->grid_class,
               (unsigned long long)g->active_voxels);
        if (g->value_type[0] && (!strcmp(g->value_type, "float") || !strcmp(g->value_type, "double")))
            printf(", background %g", g->background);
        printf("\n");
        if (g->empty)
            printf("    index bbox   none (no active voxels)\n");
        else
            printf("    index bbox   [%d, %d, %d] to [%d, %d, %d]\n"
                   "    world bbox   [%g, %g, %g] to [%g, %g, %g]\n",
                   g->index_min[0], g->index_min[1], g->index_min[2], g->index_max[0],
                   g->index_max[1], g->index_max[2], g->world_min[0], g->world_min[1],
                   g->world_min[2], g->world_max[0], g->world_max[1], g->world_max[2]);
        printf("    transform    %s, voxel size [%g, %g, %g]%s\n", g->transform, g->voxel_size[0],
               g->voxel_size[1], g->voxel_size[2],
               !g->affine ? " (not affine: wisp cannot read it)"
               : !g->axis_aligned ? " (rotated, sheared or mirrored: read in the grid's own frame, placed by this)" : "");
        if (g->affine)
            for (int r = 0; r < 3; r++)
                printf("      [%g, %g, %g, %g]\n", g->matrix[4 * r], g->matrix[4 * r + 1],
                       g->matrix[4 * r + 2], g->matrix[4 * r + 3]);
    }
    if (listed < count)
        printf("  ... and %zu more\n", count - listed);
}

int cmd_info(int argc, char **argv)
{
    const char *verb = argv[0], *path = NULL, *grid_name = NULL;
    int json = 0, level_set = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(argv[i], "--json")) {
            json = 1;
        } else if (!strcmp(argv[i], "--level-set")) {
            level_set = 1;
        } else if (!strcmp(argv[i], "--grid")) {
            if (i + 1 >= argc || !*argv[i + 1]) {
                cli_error(verb, "--grid needs the name of a grid in the .vdb (see wisp info --help)");
                return CLI_USAGE;
            }
            grid_name = argv[++i];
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

    if (df3 && (grid_name || level_set)) {
        cli_error(verb, "%s: %s applies to a .vdb (a df3 holds one unnamed grid)", path,
                  grid_name ? "--grid" : "--level-set");
        return CLI_USAGE;
    }

    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx)) {
        cli_error(verb, "out of memory");
        return CLI_FAIL;
    }
    const char *want = grid_name ? grid_name : "density";
    static wisp_vdb_grid_info gi[INFO_MAX_GRIDS];
    size_t count = 0, listed = 0;
    const wisp_vdb_grid_info *chosen = NULL;
    size_t same_name = 0;
    wisp_status s;
    if (vdb) {
        gi[0].size = sizeof gi[0];
        s = wisp_vdb_list_grids(ctx, path, gi, INFO_MAX_GRIDS, &count);
        if (s) {
            int rc = cli_status_exit(verb, ctx, s == WISP_STATUS_IO ? WISP_STATUS_PARSE : s);
            wisp_context_destroy(ctx);
            return rc;
        }
        listed = count < INFO_MAX_GRIDS ? count : INFO_MAX_GRIDS;
        for (size_t i = 0; i < listed; i++)
            if (!strcmp(gi[i].name, want)) {
                chosen = &gi[i];
                same_name++;
            }
    }
    /* A .vdb without the default grid is still described (exit 0): the
     * listing is what its owner needs to pick one.  A grid asked for by
     * name must exist; a grid that exists must read, or the reason is the
     * answer (exit 2), except an empty one, which is described. */
    int describe = !vdb || (chosen && (same_name > 1 || !chosen->empty ||
                                       strcmp(chosen->value_type, "float")));
    if (vdb && !chosen && grid_name)
        describe = 1; /* the reader's message lists the grids */
    wisp_grid *g = NULL;
    s = WISP_STATUS_OK;
    if (describe) {
        wisp_vdb_read_options ro = {sizeof ro, want, level_set};
        s = df3 ? wisp_grid_read_df3(ctx, path, &g) : wisp_grid_read_vdb_grid(ctx, path, &ro, &g);
    }
    if (s) {
        if (vdb && !json)
            print_grid_list_text(gi, listed, count);
        int rc = cli_status_exit(verb, ctx, s == WISP_STATUS_IO ? WISP_STATUS_PARSE : s);
        wisp_context_destroy(ctx);
        return rc;
    }
    if (!g) {
        /* nothing to read: no default grid, or the chosen one is empty */
        if (json) {
            printf("{\"file\": ");
            cli_json_string(stdout, path);
            printf(", \"format\": \"vdb\", ");
            print_grid_list_json(gi, listed, count);
            printf(", \"grid\": ");
            if (chosen)
                cli_json_string(stdout, want);
            else
                printf("null");
            printf(", \"dims\": [0, 0, 0], \"voxels\": 0, \"nonzero\": 0}\n");
        } else {
            printf("file           %s\n", path);
            printf("format         OpenVDB\n");
            print_grid_list_text(gi, listed, count);
            if (chosen)
                printf("grid           '%s' has no active voxels: it renders as empty space\n", want);
            else
                printf("grid           none named '%s' (choose one with --grid NAME)\n", want);
        }
        wisp_context_destroy(ctx);
        return fflush(stdout) == 0 ? CLI_OK : CLI_FAIL;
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
    side_file sf = {0};
    if (df3)
        read_side_file(path, &sf);
    /* A df3's width is only in its size (POVRAY.md 1); a vdb holds floats. */
    int bytes = 4; /* 0 for an empty df3: it has no voxels to give a width */
    if (df3)
        bytes = n ? (int)(((unsigned long long)st.st_size - 6) / n) : 0;
    const char *format = df3 ? "df3" : "vdb";

    if (json) {
        printf("{\"file\": ");
        cli_json_string(stdout, path);
        printf(", \"format\": \"%s\", ", format);
        if (vdb) {
            print_grid_list_json(gi, listed, count);
            printf(", \"grid\": ");
            cli_json_string(stdout, want);
            printf(", \"sampling\": \"openvdb\", ");
        } else {
            printf("\"sampling\": \"povray_df3\", ");
        }
        printf("\"dims\": [%zu, %zu, %zu], \"voxels\": %zu, \"bytes_per_voxel\": %d, "
               "\"bounds\": {\"min\": ",
               d[0], d[1], d[2], n, bytes);
        cli_json_vec3(stdout, bmin);
        printf(", \"max\": ");
        cli_json_vec3(stdout, bmax);
        printf("}, \"min\": ");
        cli_json_number(stdout, lo);
        printf(", \"max\": ");
        cli_json_number(stdout, hi);
        printf(", \"mean\": ");
        cli_json_number(stdout, mean);
        printf(", \"nonzero\": %zu", nonzero);
        if (sf.present) {
            printf(", \"side_file\": {\"path\": ");
            cli_json_string(stdout, sf.path);
            printf(", \"valid\": %s", sf.ok ? "true" : "false");
            if (sf.ok) {
                printf(", \"scale\": ");
                cli_json_number(stdout, sf.scale);
                printf(", \"pad\": %ld, \"bounds\": {\"min\": ", sf.pad);
                cli_json_vec3(stdout, sf.min);
                printf(", \"max\": ");
                cli_json_vec3(stdout, sf.max);
                printf("}");
                if (sf.has_matrix) {
                    printf(", \"transform\": {\"matrix\": [");
                    for (int i = 0; i < 16; i++) {
                        printf(i ? ", " : "");
                        cli_json_number(stdout, sf.matrix[i]);
                    }
                    printf("]}");
                }
            }
            printf("}");
        }
        printf("}\n");
    } else {
        printf("file           %s\n", path);
        if (df3 && bytes)
            printf("format         df3, %d-bit big-endian unsigned\n", bytes * 8);
        else if (df3)
            printf("format         df3, no voxels (the width is unknown)\n");
        else
            printf("format         OpenVDB\n");
        if (vdb) {
            print_grid_list_text(gi, listed, count);
            printf("grid           '%s', sampled as OpenVDB samples it (voxel centres, BoxSampler,\n"
                   "               the background beyond the active voxels)\n", want);
        }
        printf("dimensions     %zu x %zu x %zu (%zu voxels)\n", d[0], d[1], d[2], n);
        printf("bytes/voxel    %d\n", bytes);
        printf("bounds         [%g, %g, %g] to [%g, %g, %g]%s\n", bmin[0], bmin[1], bmin[2], bmax[0], bmax[1],
               bmax[2], df3 ? " (a df3 fills POV-Ray's unit cube)" : "");
        printf("min            %.9g\n", lo);
        printf("max            %.9g\n", hi);
        printf("mean           %.9g\n", mean);
        printf("non-zero       %zu (%.1f%%)\n", nonzero, n ? 100.0 * (double)nonzero / (double)n : 0.0);
        if (sf.ok)
            printf("side file      %s (wisp bake): value 1 = density %.9g; %ld padding voxels;\n"
                   "               wisp bounds [%g, %g, %g] to [%g, %g, %g]\n",
                   sf.path, sf.scale, sf.pad, sf.min[0], sf.min[1], sf.min[2], sf.max[0], sf.max[1],
                   sf.max[2]);
        if (sf.ok && sf.has_matrix)
            for (int r = 0; r < 3; r++)
                printf("%s[%g, %g, %g, %g]\n", r ? "               " : "placed by      ",
                       sf.matrix[4 * r], sf.matrix[4 * r + 1], sf.matrix[4 * r + 2], sf.matrix[4 * r + 3]);
        if (!sf.ok && sf.present)
            printf("side file      %s exists but is not a wisp bake record (no scale, pad and "
                   "bounds)\n", sf.path);
    }
    wisp_grid_destroy(g);
    wisp_context_destroy(ctx);
    return fflush(stdout) == 0 ? CLI_OK : CLI_FAIL;
}
