/* cmd_import.c: `wisp import FILE.df3|FILE.vdb -o SCENE.json`: writes a
 * ready-to-render scene around a density grid: one grid volume that reads
 * the file (for a .vdb, the grid named on the command line or density, and
 * no other), a camera that frames it, a sun and a sky colour.  The scene is
 * written to a temporary file beside SCENE.json, read back through the
 * library's own scene reader (so a scene it writes always loads), and only
 * then renamed over SCENE.json. */
#define _XOPEN_SOURCE 700
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cli_json.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: wisp import FILE.df3|FILE.vdb -o SCENE.json [--bounds X0,Y0,Z0,X1,Y1,Z1]\n"
            "                   [--density D] [--name NAME] [--grid NAME] [--level-set]\n"
            "\n"
            "Writes a scene that renders the grid: a \"grid\" volume reading FILE, a camera\n"
            "framing it from the front and a little above, a sun and a sky colour.\n"
            "\n"
            "  -o, --output F   the scene file to write (written atomically)\n"
            "  --bounds ...     world box the grid fills, metres (default: a .vdb's own\n"
            "                   bounds; for a .df3 a box of longest side 2 m centred at\n"
            "                   the origin with the grid's proportions)\n"
            "  --density D      the grid model's density: extinction per metre for a\n"
            "                   stored value of 1 (default: 4 / the bounds' thinnest side,\n"
            "                   an optical depth of 4 across it for a value of 1)\n"
            "  --name NAME      the volume's name (default \"grid\")\n"
            "  --grid NAME      the .vdb grid to render (default density; it must exist\n"
            "                   and hold floats, else exit 2 with the file's grids listed)\n"
            "  --level-set      read a level set as a fog volume (OpenVDB's sdfToFogVolume:\n"
            "                   1 inside, 0 outside); without it a level set is refused\n"
            "  -h, --help       this help\n"
            "\n"
            "FILE is written into the scene relative to SCENE.json's folder when it lies\n"
            "inside it, otherwise as an absolute path.\n");
}

static int parse_bounds(const char *s, double mn[3], double mx[3])
{
    double v[6];
    const char *p = s;
    for (int i = 0; i < 6; i++) {
        char *end;
        errno = 0;
        v[i] = strtod(p, &end);
        if (end == p || errno || !isfinite(v[i]))
            return 0;
        p = end;
        if (i < 5) {
            if (*p != ',')
                return 0;
            p++;
        }
    }
    if (*p)
        return 0;
    for (int a = 0; a < 3; a++) {
        mn[a] = v[a];
        mx[a] = v[a + 3];
        if (!(mn[a] < mx[a]))
            return 0;
    }
    return 1;
}

/* Newly allocated folder of path ("." if none). */
static char *folder_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        return strdup(".");
    if (slash == path)
        return strdup("/");
    return strndup(path, (size_t)(slash - path));
}

/* How the scene at scene_path should name grid_path: relative to the
 * scene's folder when the grid is inside it, else absolute.  Newly
 * allocated, NULL if a path cannot be resolved. */
static char *grid_reference(const char *grid_path, const char *scene_path)
{
    char gabs[PATH_MAX], dabs[PATH_MAX];
    char *dir = folder_of(scene_path);
    if (!dir)
        return NULL;
    int ok = realpath(grid_path, gabs) && realpath(dir, dabs);
    free(dir);
    if (!ok)
        return NULL;
    size_t ld = strlen(dabs);
    if (!strcmp(dabs, "/"))
        return strdup(gabs + 1);
    if (!strncmp(gabs, dabs, ld) && gabs[ld] == '/')
        return strdup(gabs + ld + 1);
    return strdup(gabs);
}

int cmd_import(int argc, char **argv)
{
    const char *verb = argv[0], *in = NULL, *out = NULL, *name = "grid", *grid_name = NULL;
    int level_set = 0;
    double bmin[3] = {0, 0, 0}, bmax[3] = {0, 0, 0}, density = 0;
    int have_bounds = 0, have_density = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return CLI_OK;
        }
        int takes = !strcmp(a, "-o") || !strcmp(a, "--output") || !strcmp(a, "--bounds") ||
                    !strcmp(a, "--density") || !strcmp(a, "--name") || !strcmp(a, "--grid");
        if (takes && i + 1 >= argc) {
            cli_error(verb, "%s needs a value (see wisp import --help)", a);
            return CLI_USAGE;
        }
        if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            out = argv[++i];
        } else if (!strcmp(a, "--bounds")) {
            const char *v = argv[++i];
            if (!parse_bounds(v, bmin, bmax)) {
                cli_error(verb, "--bounds %s: expected X0,Y0,Z0,X1,Y1,Z1 with X0 < X1, Y0 < Y1, Z0 < Z1", v);
                return CLI_USAGE;
            }
            have_bounds = 1;
        } else if (!strcmp(a, "--density")) {
            const char *v = argv[++i];
            if (!cli_parse_double(v, &density) || !isfinite(density)) {
                cli_error(verb, "--density %s: expected a number", v);
                return CLI_USAGE;
            }
            have_density = 1;
        } else if (!strcmp(a, "--name")) {
            name = argv[++i];
        } else if (!strcmp(a, "--grid")) {
            grid_name = argv[++i];
            if (!*grid_name) {
                cli_error(verb, "--grid needs the name of a grid in the .vdb");
                return CLI_USAGE;
            }
        } else if (!strcmp(a, "--level-set")) {
            level_set = 1;
        } else if (a[0] == '-' && a[1]) {
            cli_error(verb, "unknown option '%s' (see wisp import --help)", a);
            return CLI_USAGE;
        } else if (in) {
            cli_error(verb, "one grid file at a time (got '%s' and '%s')", in, a);
            return CLI_USAGE;
        } else {
            in = a;
        }
    }
    if (!in) {
        cli_error(verb, "which grid? usage: wisp import FILE.df3|FILE.vdb -o SCENE.json");
        return CLI_USAGE;
    }
    if (!out) {
        cli_error(verb, "no output file: give -o SCENE.json");
        return CLI_USAGE;
    }
    int df3 = cli_has_ext(in, ".df3"), vdb = cli_has_ext(in, ".vdb");
    if (!df3 && !vdb) {
        cli_error(verb, "%s: not a .df3 or .vdb file name", in);
        return CLI_USAGE;
    }
    if (df3 && (grid_name || level_set)) {
        cli_error(verb, "%s: %s applies to a .vdb (a df3 holds one unnamed grid)", in,
                  grid_name ? "--grid" : "--level-set");
        return CLI_USAGE;
    }
    struct stat st;
    if (stat(in, &st) != 0) {
        cli_error(verb, "%s: %s", in, strerror(errno));
        return CLI_USAGE;
    }
    if (S_ISDIR(st.st_mode)) {
        cli_error(verb, "%s: is a folder", in);
        return CLI_USAGE;
    }
    /* The scene reader's rule for volume names (they become file names). */
    size_t nl = strlen(name);
    int name_ok = nl > 0 && nl < 64 && name[0] != '.';
    for (size_t i = 0; i < nl; i++)
        name_ok &= isalnum((unsigned char)name[i]) || name[i] == '_' || name[i] == '-' || name[i] == '.';
    if (!name_ok) {
        cli_error(verb, "--name '%s': use 1 to 63 letters, digits, '_', '-' or '.' (not first)", name);
        return CLI_USAGE;
    }
    if (have_density) {
        /* Checked against the grid model's own table, not retyped here. */
        size_t n = 0;
        wisp_model_param_count("grid", &n);
        for (size_t i = 0; i < n; i++) {
            wisp_param_info p;
            if (wisp_model_param_info("grid", i, &p) == WISP_STATUS_OK && !strcmp(p.name, "density") &&
                (density < p.min_value || density > p.max_value)) {
                cli_error(verb, "--density %g: outside the grid model's range %g to %g", density, p.min_value,
                          p.max_value);
                return CLI_USAGE;
            }
        }
    }

    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx)) {
        cli_error(verb, "out of memory");
        return CLI_FAIL;
    }
    int rc = CLI_OK;
    char *ref = NULL, *tmp = NULL;
    FILE *f = NULL;
    wisp_grid *g = NULL;
    wisp_scene *check = NULL;
    wisp_vdb_read_options ro = {grid_name, level_set};
    wisp_status s = df3 ? wisp_grid_read_df3(ctx, in, &g) : wisp_grid_read_vdb_grid(ctx, in, &ro, &g);
    if (s) {
        rc = cli_status_exit(verb, ctx, s == WISP_STATUS_IO ? WISP_STATUS_PARSE : s);
        goto done;
    }
    size_t d[3];
    wisp_grid_dims(g, d);
    if (!have_bounds) {
        if (vdb) {
            wisp_grid_bounds(g, bmin, bmax);
        } else {
            size_t m = d[0] > d[1] ? d[0] : d[1];
            m = m > d[2] ? m : d[2];
            for (int a = 0; a < 3; a++) {
                double half = m ? (double)d[a] / (double)m : 1.0;
                bmin[a] = -half;
                bmax[a] = half;
            }
        }
    }
    if (!(ref = grid_reference(in, out))) {
        cli_error(verb, "%s: cannot resolve the path of the grid or of the scene's folder: %s", out,
                  strerror(errno));
        rc = CLI_FAIL;
        goto done;
    }

    /* The camera that the scene reader would choose (docs/scene-format.md,
     * "Defaults"), written out so that the scene is easy to edit: the
     * bounding sphere fits the 40-degree horizontal and the vertical angle
     * of a 640x360 image with 15% margin, seen along (0, 1, -0.8): from about
     * 39 degrees above, so flat grids (POV-Ray's spiral.df3 is 50x50x5) show
     * their face rather than their edge. */
    double c[3], r = 0, dir[3] = {0, 1, -0.8}, dl = sqrt(1 + 0.64);
    for (int a = 0; a < 3; a++) {
        c[a] = 0.5 * (bmin[a] + bmax[a]);
        r += (bmax[a] - bmin[a]) * (bmax[a] - bmin[a]);
        dir[a] /= dl;
    }
    r = 0.5 * sqrt(r);
    if (!have_density) {
        /* Without --density: a full-valued voxel column across the thinnest
         * side has optical depth 4, so any grid shows up at first render. */
        double thin = bmax[0] - bmin[0];
        for (int a = 1; a < 3; a++)
            if (bmax[a] - bmin[a] < thin)
                thin = bmax[a] - bmin[a];
        density = thin > 0 ? 4.0 / thin : 1.0;
        if (density > 1e6)
            density = 1e6;
        have_density = 1;
    }
    double hx = 20.0 * 3.14159265358979323846 / 180.0, hy = atan(tan(hx) * 360.0 / 640.0);
    double dist = 1.15 * r / sin(hx < hy ? hx : hy), pos[3];
    for (int a = 0; a < 3; a++)
        pos[a] = c[a] - dir[a] * dist;

    size_t tl = strlen(out) + 16;
    tmp = malloc(tl);
    if (!tmp) {
        rc = CLI_FAIL;
        goto done;
    }
    snprintf(tmp, tl, "%s.tmpXXXXXX", out);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        cli_error(verb, "%s: cannot write here: %s", out, strerror(errno));
        free(tmp);
        tmp = NULL;
        rc = CLI_FAIL;
        goto done;
    }
    f = fdopen(fd, "w");
    if (!f) {
        close(fd);
        rc = CLI_FAIL;
        goto done;
    }
    fprintf(f, "{\n  \"comment\": ");
    char note[512];
    snprintf(note, sizeof note, "made by wisp import from %s (%zux%zux%zu voxels)", in, d[0], d[1], d[2]);
    cli_json_string(f, note);
    fprintf(f, ",\n  \"camera\": {\"type\": \"perspective\", \"position\": ");
    cli_json_vec3(f, pos);
    fprintf(f, ", \"look_at\": ");
    cli_json_vec3(f, c);
    fprintf(f, ", \"up\": [0, 0, 1], \"fov\": 40},\n");
    fprintf(f, "  \"image\": {\"width\": 640, \"height\": 360, \"spp\": 1},\n");
    fprintf(f, "  \"background\": [0.62, 0.7, 0.8],\n");
    fprintf(f, "  \"ambient\": [0.1, 0.1, 0.1],\n");
    fprintf(f, "  \"lights\": [{\"type\": \"directional\", \"direction\": [1, 1, -1.5], \"color\": [1, 0.96, 0.9]}],\n");
    fprintf(f, "  \"volumes\": [{\n    \"name\": ");
    cli_json_string(f, name);
    fprintf(f, ",\n    \"model\": \"grid\",\n    \"file\": ");
    cli_json_string(f, ref);
    if (vdb) {
        /* always named: the scene says which grid it renders */
        fprintf(f, ",\n    \"grid\": ");
        cli_json_string(f, grid_name ? grid_name : "density");
        if (level_set)
            fprintf(f, ",\n    \"level_set_to_fog\": true");
    }
    fprintf(f, ",\n    \"bounds\": {\"min\": ");
    cli_json_vec3(f, bmin);
    fprintf(f, ", \"max\": ");
    cli_json_vec3(f, bmax);
    fprintf(f, "}");
    if (have_density) {
        fprintf(f, ",\n    \"params\": {\"density\": ");
        cli_json_number(f, density);
        fprintf(f, "}");
    }
    /* The library's optics defaults for the two keys a reader tunes first. */
    fprintf(f, ",\n    \"optics\": {");
    for (size_t i = 0, k = 0; i < wisp_optics_count(); i++) {
        wisp_optics_info oi = {.size = sizeof oi};
        if (wisp_optics_get_info(i, &oi) != WISP_STATUS_OK ||
            (strcmp(oi.name, "absorption") && strcmp(oi.name, "scattering")))
            continue;
        fprintf(f, "%s\"%s\": ", k++ ? ", " : "", oi.name);
        cli_json_number(f, oi.default_value);
    }
    fprintf(f, "}\n  }]\n}\n");
    int werr = ferror(f) || fflush(f) || fsync(fileno(f));
    werr |= fclose(f);
    f = NULL;
    if (werr) {
        cli_error(verb, "%s: write failed: %s", out, strerror(errno));
        rc = CLI_FAIL;
        goto done;
    }
    /* Read it back as any tool will; a failure here is a bad --name or a
     * bug, never a half-valid file left behind. */
    if ((s = wisp_scene_load(ctx, tmp, &check))) {
        rc = cli_status_exit(verb, ctx, s);
        goto done;
    }
    if (rename(tmp, out) != 0) {
        cli_error(verb, "%s: cannot write it: %s", out, strerror(errno));
        rc = CLI_FAIL;
        goto done;
    }
    free(tmp);
    tmp = NULL;
    fprintf(stderr, "wisp import: %s (%zux%zux%zu) -> %s\n", in, d[0], d[1], d[2], out);
done:
    if (f)
        fclose(f);
    if (tmp) {
        unlink(tmp);
        free(tmp);
    }
    wisp_scene_destroy(check);
    free(ref);
    wisp_grid_destroy(g);
    wisp_context_destroy(ctx);
    return rc;
}
