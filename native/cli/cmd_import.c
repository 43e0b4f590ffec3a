/* cmd_import.c: `wisp import FILE.df3|FILE.vdb -o SCENE.json`: writes a
 * ready-to-render scene around a density grid: one grid volume that reads
 * the file (for a .vdb, the grid named on the command line or density, and
 * no other), a camera that frames it, a sun and a sky colour.  FILE may be
 * a numbered sequence (fluid_data_####.vdb, import_sequence.h): one scene
 * naming the pattern, framed over every frame.  The scene is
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
#include "import_sequence.h"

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
            "inside it, otherwise as an absolute path.\n"
            "\n"
            "A numbered sequence, FILE with one run of '#' in its name (a simulation's\n"
            "cache/fluid_data_####.vdb; quote it for the shell), gives one scene whose grid\n"
            "volume names the pattern: every frame is read, and the camera and the default\n"
            "density frame the union of their bounds, so the whole sequence renders with\n"
            "one of each; the scene leaves the bounds to each frame's own .vdb (--bounds is\n"
            "refused).  Frames whose grid has no active voxels are counted, not refused.\n");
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

/* The scene text: one grid volume reading ref, framed by the camera at pos
 * looking at c.  A sequence's scene leaves the bounds out (write_bounds 0),
 * so that every frame keeps its own .vdb's. */
static void emit_scene(FILE *f, const char *note, const double pos[3], const double c[3],
                       const char *name, const char *ref, int vdb, const char *grid_name,
                       int level_set, int write_bounds, const double bmin[3], const double bmax[3],
                       double density)
{
    fprintf(f, "{\n  \"comment\": ");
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
    if (write_bounds) {
        fprintf(f, ",\n    \"bounds\": {\"min\": ");
        cli_json_vec3(f, bmin);
        fprintf(f, ", \"max\": ");
        cli_json_vec3(f, bmax);
        fprintf(f, "}");
    }
    fprintf(f, ",\n    \"params\": {\"density\": ");
    cli_json_number(f, density);
    fprintf(f, "}");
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
    int pattern = import_is_pattern(in);
    if (pattern && !vdb) {
        cli_error(verb, "%s: a numbered sequence is read from .vdb files", in);
        return CLI_USAGE;
    }
    if (pattern && have_bounds) {
        cli_error(verb, "%s: --bounds would stretch every frame into one box; a sequence's frames "
                        "keep their own .vdb bounds", in);
        return CLI_USAGE;
    }
    struct stat st;
    if (!pattern && stat(in, &st) != 0) {
        cli_error(verb, "%s: %s", in, strerror(errno));
        return CLI_USAGE;
    }
    if (!pattern && S_ISDIR(st.st_mode)) {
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
            wisp_param_info p = {.size = sizeof p};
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
    char *ref = NULL, *probe_ref = NULL, *tmp = NULL, *check_tmp = NULL;
    FILE *f = NULL;
    wisp_grid *g = NULL;
    wisp_scene *check = NULL;
    wisp_vdb_read_options ro = {sizeof ro, grid_name, level_set};
    import_sequence seq = {0};
    size_t empty_frames = 0;
    const char *probe = in; /* the file read for the grid's size, and the check */
    wisp_status s = WISP_STATUS_OK;
    if (pattern) {
        /* Every frame is read (a bad one exits 2 naming its file); the
         * camera and the density frame the union of their bounds, so the
         * whole sequence renders with one of each.  A frame whose grid has
         * no active voxels (a simulation's first frames) is counted, not
         * refused. */
        int lr = import_sequence_list(in, &seq);
        if (lr == -2) {
            cli_error(verb, "%s: a sequence names its frames by one run of '#' in the file name", in);
            rc = CLI_USAGE;
            goto done;
        }
        if (lr == -1) {
            cli_error(verb, "%s: cannot read its folder: %s", in, strerror(errno));
            rc = CLI_USAGE;
            goto done;
        }
        if (!seq.count) {
            cli_error(verb, "%s: no file matches (the frames are the name with its '#' run replaced by "
                            "the frame number, zero-padded to the run's width)", in);
            rc = CLI_USAGE;
            goto done;
        }
        const char *want = grid_name ? grid_name : "density";
        for (size_t k = 0; k < seq.count; k++) {
            const char *fp = seq.frames[k].path;
            wisp_vdb_grid_info info[64];
            info[0].size = sizeof info[0];
            size_t cnt = 0, named = 0, empty = 0;
            if ((s = wisp_vdb_list_grids(ctx, fp, info, 64, &cnt))) {
                rc = cli_status_exit(verb, ctx, s == WISP_STATUS_IO ? WISP_STATUS_PARSE : s);
                goto done;
            }
            for (size_t j = 0; j < cnt && j < 64; j++)
                if (!strcmp(info[j].name, want)) {
                    named++;
                    empty += info[j].empty != 0;
                }
            if (named == 1 && empty == 1) {
                empty_frames++;
                continue;
            }
            wisp_grid *gk = NULL;
            if ((s = wisp_grid_read_vdb_grid(ctx, fp, &ro, &gk))) {
                rc = cli_status_exit(verb, ctx, s == WISP_STATUS_IO ? WISP_STATUS_PARSE : s);
                goto done;
            }
            double lo[3], hi[3];
            wisp_grid_bounds(gk, lo, hi);
            for (int a = 0; a < 3; a++) {
                if (!g || lo[a] < bmin[a])
                    bmin[a] = lo[a];
                if (!g || hi[a] > bmax[a])
                    bmax[a] = hi[a];
            }
            if (!g) {
                g = gk;
                probe = fp;
            } else {
                wisp_grid_destroy(gk);
            }
        }
        if (!g) {
            cli_error(verb, "%s: the grid '%s' has no active voxels in any of the %zu frames: nothing "
                            "to frame the camera on",
                      in, want, seq.count);
            rc = CLI_USAGE;
            goto done;
        }
        have_bounds = 1; /* the union; the scene itself leaves bounds to each frame */
    } else {
        s = df3 ? wisp_grid_read_df3(ctx, in, &g) : wisp_grid_read_vdb_grid(ctx, in, &ro, &g);
    }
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
    if (!(probe_ref = grid_reference(probe, out))) {
        cli_error(verb, "%s: cannot resolve the path of the grid or of the scene's folder: %s", out,
                  strerror(errno));
        rc = CLI_FAIL;
        goto done;
    }
    if (pattern) {
        /* the frame's reference with the pattern's file name in place */
        const char *slash = strrchr(probe_ref, '/'), *pslash = strrchr(in, '/');
        size_t keep = slash ? (size_t)(slash - probe_ref) + 1 : 0;
        const char *pname = pslash ? pslash + 1 : in;
        size_t n = keep + strlen(pname) + 1;
        if (!(ref = malloc(n))) {
            rc = CLI_FAIL;
            goto done;
        }
        snprintf(ref, n, "%.*s%s", (int)keep, probe_ref, pname);
    } else if (!(ref = strdup(probe_ref))) {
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
    {
        /* a .vdb that rotates its grid: the bounds are in the grid's own
         * frame (index times voxel size), and its transform, which the
         * scene reader applies, is a rigid motion there: move the centre */
        double m[16], w[3];
        wisp_grid_get_transform(g, m);
        for (int a = 0; a < 3; a++)
            w[a] = m[4 * a] * c[0] + m[4 * a + 1] * c[1] + m[4 * a + 2] * c[2] + m[4 * a + 3];
        memcpy(c, w, sizeof c);
    }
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
    char note[768];
    if (seq.count)
        snprintf(note, sizeof note,
                 "made by wisp import from the sequence %s: frames %ld to %ld (%zu files, %zu with an "
                 "empty grid); the camera and the density frame every frame's grid",
                 in, seq.frames[0].number, seq.frames[seq.count - 1].number, seq.count, empty_frames);
    else
        snprintf(note, sizeof note, "made by wisp import from %s (%zux%zux%zu voxels)", in, d[0], d[1], d[2]);
    emit_scene(f, note, pos, c, name, ref, vdb, grid_name, level_set, !pattern, bmin,
               bmax, density);
    int werr = ferror(f) || fflush(f) || fsync(fileno(f));
    werr |= fclose(f);
    f = NULL;
    if (werr) {
        cli_error(verb, "%s: write failed: %s", out, strerror(errno));
        rc = CLI_FAIL;
        goto done;
    }
    /* Read it back as any tool will; a failure here is a bad --name or a
     * bug, never a half-valid file left behind.  A sequence's scene is
     * read back with its first non-empty frame in place of the pattern. */
    if (pattern) {
        size_t cl = strlen(out) + 16;
        if (!(check_tmp = malloc(cl))) {
            rc = CLI_FAIL;
            goto done;
        }
        snprintf(check_tmp, cl, "%s.tmpXXXXXX", out);
        int cfd = mkstemp(check_tmp);
        FILE *cf = cfd >= 0 ? fdopen(cfd, "w") : NULL;
        if (!cf) {
            if (cfd >= 0)
                close(cfd);
            cli_error(verb, "%s: cannot write here: %s", out, strerror(errno));
            free(check_tmp);
            check_tmp = NULL;
            rc = CLI_FAIL;
            goto done;
        }
        emit_scene(cf, note, pos, c, name, probe_ref, vdb, grid_name, level_set, 0, bmin, bmax,
                   density);
        if (fclose(cf) != 0) {
            cli_error(verb, "%s: write failed: %s", out, strerror(errno));
            rc = CLI_FAIL;
            goto done;
        }
    }
    if ((s = wisp_scene_load(ctx, check_tmp ? check_tmp : tmp, &check))) {
        /* the scene written is wisp's, not the user's: name the input and
         * say why, without the temporary file's name */
        const char *why = wisp_context_last_error(ctx), *t = check_tmp ? check_tmp : tmp;
        size_t tn = strlen(t);
        if (!strncmp(why, t, tn) && why[tn] == ':') {
            why += tn + 1;
            while (*why >= '0' && *why <= '9')
                why++;
            why += *why == ':';
            why += *why == ' ';
        }
        cli_error(verb, "%s: the scene made of it does not load: %s", probe, why);
        rc = CLI_USAGE; /* bad input: exit 2 */
        goto done;
    }
    if (rename(tmp, out) != 0) {
        cli_error(verb, "%s: cannot write it: %s", out, strerror(errno));
        rc = CLI_FAIL;
        goto done;
    }
    free(tmp);
    tmp = NULL;
    if (pattern)
        fprintf(stderr, "wisp import: %s (frames %ld to %ld, %zu files, %zu with an empty grid) -> %s\n",
                in, seq.frames[0].number, seq.frames[seq.count - 1].number, seq.count, empty_frames,
                out);
    else
        fprintf(stderr, "wisp import: %s (%zux%zux%zu) -> %s\n", in, d[0], d[1], d[2], out);
done:
    if (check_tmp) {
        unlink(check_tmp);
        free(check_tmp);
    }
    import_sequence_free(&seq);
    free(probe_ref);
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
