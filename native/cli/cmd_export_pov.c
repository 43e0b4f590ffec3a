/* cmd_export_pov.c: `wisp export-pov`, a scene to a POV-Ray 3.7 .pov plus
 * one df3 per volume (wisp_export_pov).  With --frames each frame is its own
 * OUT_NNNN.pov with its own df3s, so nothing overwrites anything; Ctrl-C
 * stops with exit 130 and leaves no partial frame. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char *const VERB = "export-pov";

static void usage(FILE *f)
{
    fprintf(f,
            "usage: wisp export-pov SCENE.json -o OUT.pov [options]\n"
            "\n"
            "Writes OUT.pov (POV-Ray 3.7: #version 3.7, assumed_gamma 1.0, camera, lights,\n"
            "background, solids, and each volume as a hollow box with media) and beside it\n"
            "one df3 per volume, OUT_<volume>.df3 (and OUT_sky.png for a sky background).\n"
            "Render it from its folder with\n"
            "  povray +IOUT.pov +W320 +H240 +Q9 -A\n"
            "\n"
            "options:\n"
            "  -o, --output OUT.pov  the scene file to write (required)\n"
            "  --res N               voxels along each volume's longest side (default 64;\n"
            "                        grid volumes keep their own samples)\n"
            "  --bits 8|16|32        df3 integer width (default 16)\n"
            "  --time T              wisp time in seconds (default 0)\n"
            "  --frames A-B          a sequence: OUT_NNNN.pov (+ OUT_NNNN_<volume>.df3) for\n"
            "                        frames A..B at time frame/fps\n"
            "  --fps F               frames per second for --frames (default 24)\n"
            "  --width W --height H  image size written in the camera (default the scene's;\n"
            "                        one alone keeps the scene's aspect)\n"
            "  -q, --quiet           do not list the files written\n");
}

static void on_log(void *user, int level, const char *message)
{
    (void)user;
    /* Errors (level 2) come back as the call's status and are printed once
     * by cli_status_exit. */
    if (level == 0)
        printf("%s\n", message);
    else if (level == 1)
        fprintf(stderr, "wisp %s: warning: %s\n", VERB, message);
}

/* OUT.pov -> OUT_0007.pov (the frame goes before the extension). */
static char *frame_path(const char *out, long frame)
{
    size_t n = strlen(out);
    const char *slash = strrchr(out, '/');
    const char *dot = strrchr(out, '.');
    size_t stem = (dot && (!slash || dot > slash + 1)) ? (size_t)(dot - out) : n;
    char *p = malloc(n + 16);
    if (!p)
        return NULL;
    snprintf(p, n + 16, "%.*s_%04ld%s", (int)stem, out, frame, out + stem);
    return p;
}

static int need(int i, int argc, char **argv)
{
    if (i + 1 >= argc) {
        cli_error(VERB, "%s needs a value", argv[i]);
        return 0;
    }
    return 1;
}

int cmd_export_pov(int argc, char **argv)
{
    const char *scene_path = NULL, *out = NULL;
    wisp_pov_options opt;
    wisp_pov_options_default(&opt);
    long frame_a = -1, frame_b = -1;
    double fps = 24.0;
    int quiet = 0, have_time = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        long l;
        double d;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (!need(i, argc, argv))
                return CLI_USAGE;
            out = argv[++i];
        } else if (!strcmp(a, "--res")) {
            if (!need(i, argc, argv))
                return CLI_USAGE;
            if (!cli_parse_int(argv[++i], &l) || l < 1 || l > 4096) {
                cli_error(VERB, "--res: '%s' is not a whole number in 1..4096", argv[i]);
                return CLI_USAGE;
            }
            opt.res = (int)l;
        } else if (!strcmp(a, "--bits")) {
            if (!need(i, argc, argv))
                return CLI_USAGE;
            if (!cli_parse_int(argv[++i], &l) || (l != 8 && l != 16 && l != 32)) {
                cli_error(VERB, "--bits: '%s' is not 8, 16 or 32", argv[i]);
                return CLI_USAGE;
            }
            opt.bits = (int)l;
        } else if (!strcmp(a, "--time")) {
            if (!need(i, argc, argv))
                return CLI_USAGE;
            if (!cli_parse_double(argv[++i], &d)) {
                cli_error(VERB, "--time: '%s' is not a number of seconds", argv[i]);
                return CLI_USAGE;
            }
            opt.time = d;
            have_time = 1;
        } else if (!strcmp(a, "--fps")) {
            if (!need(i, argc, argv))
                return CLI_USAGE;
            if (!cli_parse_double(argv[++i], &d) || !(d > 0.0) || d > 1e6) {
                cli_error(VERB, "--fps: '%s' is not a positive number", argv[i]);
                return CLI_USAGE;
            }
            fps = d;
        } else if (!strcmp(a, "--frames")) {
            if (!need(i, argc, argv))
                return CLI_USAGE;
            const char *v = argv[++i];
            char buf[64];
            const char *dash = strchr(v, '-');
            int ok = 0;
            if (dash && (size_t)(dash - v) < sizeof buf) {
                memcpy(buf, v, (size_t)(dash - v));
                buf[dash - v] = 0;
                ok = cli_parse_int(buf, &frame_a) && cli_parse_int(dash + 1, &frame_b);
            } else if (!dash) {
                ok = cli_parse_int(v, &frame_a);
                frame_b = frame_a;
            }
            if (!ok || frame_a < 0 || frame_b < frame_a || frame_b > 9999) {
                cli_error(VERB, "--frames: '%s' is not A-B with 0 <= A <= B <= 9999", v);
                return CLI_USAGE;
            }
        } else if (!strcmp(a, "--width") || !strcmp(a, "--height")) {
            if (!need(i, argc, argv))
                return CLI_USAGE;
            if (!cli_parse_int(argv[++i], &l) || l < 1 || l > 65536) {
                cli_error(VERB, "%s: '%s' is not a whole number of pixels in 1..65536", a,
                          argv[i]);
                return CLI_USAGE;
            }
            if (a[2] == 'w')
                opt.width = (size_t)l;
            else
                opt.height = (size_t)l;
        } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
            quiet = 1;
        } else if (a[0] == '-' && a[1]) {
            cli_error(VERB, "unknown option '%s' (see wisp export-pov --help)", a);
            return CLI_USAGE;
        } else if (!scene_path) {
            scene_path = a;
        } else {
            cli_error(VERB, "one scene only: '%s' is extra", a);
            return CLI_USAGE;
        }
    }
    if (!scene_path || !out) {
        cli_error(VERB, "%s", !scene_path ? "no scene file given" : "no output given (-o OUT.pov)");
        usage(stderr);
        return CLI_USAGE;
    }
    if (have_time && frame_a >= 0) {
        cli_error(VERB, "--time and --frames exclude each other (frames use frame/fps)");
        return CLI_USAGE;
    }

    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx)) {
        cli_error(VERB, "out of memory");
        return CLI_FAIL;
    }
    if (!quiet)
        wisp_context_set_log(ctx, on_log, NULL);
    cli_install_interrupt();
    wisp_scene *scene = NULL;
    wisp_status s = frame_a >= 0 ? wisp_scene_load_frame(ctx, scene_path, frame_a, &scene)
                                 : wisp_scene_load(ctx, scene_path, &scene);
    if (s) {
        int rc = cli_status_exit(VERB, ctx, s);
        wisp_context_destroy(ctx);
        return rc;
    }
    if (frame_a < 0) {
        s = wisp_export_pov(scene, out, &opt, cli_progress, (void *)VERB);
    } else {
        for (long f = frame_a; f <= frame_b && !s; f++) {
            char *p = frame_path(out, f);
            if (!p) {
                cli_error(VERB, "out of memory");
                s = WISP_STATUS_OUT_OF_MEMORY;
                break;
            }
            /* The frame number is already in the .pov's name, and so in
             * every df3 name derived from it (OUT_0007_cloud.df3). */
            opt.frame = -1;
            opt.time = (double)f / fps;
            if (f > frame_a) {
                /* Each frame's own grid files (a #### sequence) */
                wisp_scene_destroy(scene);
                scene = NULL;
                if ((s = wisp_scene_load_frame(ctx, scene_path, f, &scene))) {
                    free(p);
                    break;
                }
            }
            s = wisp_export_pov(scene, p, &opt, cli_progress, (void *)VERB);
            free(p);
        }
    }
    int rc = cli_status_exit(VERB, ctx, s);
    wisp_scene_destroy(scene);
    wisp_context_destroy(ctx);
    return rc;
}
