/* cmd_shapes.c: `wisp shapes [TYPE] [--seed S] [--size W D H] [--json]`,
 * the cloud types of the shape generator (wisp_cloud_type_get_info): name,
 * default size, billow size and help; with a TYPE, the primitives it
 * generates, as the scene file's "shape" array (docs/scene-format.md). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_json.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: wisp shapes [TYPE [--seed S] [--size W D H]] [--json]\n"
            "\n"
            "Lists the cloud types of \"shape\": {\"generate\": TYPE, \"seed\": S, \"size\": [w, d, h]}\n"
            "(docs/models.md): name, default size (metres), billow size (the noise scale a\n"
            "scene renders it with, as a fraction of h) and help.  With TYPE, prints the\n"
            "primitives it generates for the seed (default 0) and size (default the\n"
            "type's), as a scene file's \"shape\" array.\n"
            "\n"
            "  --seed S        the generator's seed, 0 .. 4294967295\n"
            "  --size W D H    the envelope in metres, each > 0\n"
            "  --json          the type list as JSON\n"
            "  -h, --help      this help\n");
}

static int find_type(const char *name, wisp_cloud_type_info *out)
{
    for (size_t i = 0; i < wisp_cloud_type_count(); i++)
        if (wisp_cloud_type_get_info(i, out) == WISP_STATUS_OK && !strcmp(out->name, name))
            return 1;
    return 0;
}

static int print_prims(const wisp_cloud_type_info *t, unsigned long seed, const double size[3])
{
    size_t n = 0;
    if (wisp_cloud_generate(t->name, (uint32_t)seed, size, NULL, NULL, 0, &n) != WISP_STATUS_OK)
        return CLI_FAIL;
    wisp_primitive *p = calloc(n ? n : 1, sizeof *p);
    if (!p || wisp_cloud_generate(t->name, (uint32_t)seed, size, NULL, p, n, &n) != WISP_STATUS_OK) {
        free(p);
        return CLI_FAIL;
    }
    printf("[\n");
    for (size_t i = 0; i < n; i++) {
        printf("  {\"type\": \"ellipsoid\", \"center\": [");
        for (int a = 0; a < 3; a++) {
            cli_json_number(stdout, p[i].center[a]);
            printf(a < 2 ? ", " : "], \"radii\": [");
        }
        for (int a = 0; a < 3; a++) {
            cli_json_number(stdout, p[i].radii[a]);
            printf(a < 2 ? ", " : "]}");
        }
        printf("%s\n", i + 1 < n ? "," : "");
    }
    printf("]\n");
    free(p);
    return fflush(stdout) == 0 ? CLI_OK : CLI_FAIL;
}

int cmd_shapes(int argc, char **argv)
{
    const char *verb = argv[0], *only = NULL;
    int json = 0, have_size = 0;
    long seed = 0;
    double size[3] = {0, 0, 0};
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(argv[i], "--json")) {
            json = 1;
        } else if (!strcmp(argv[i], "--seed")) {
            if (i + 1 >= argc || !cli_parse_int(argv[i + 1], &seed) || seed < 0 || seed > 4294967295L) {
                cli_error(verb, "--seed needs a whole number 0 .. 4294967295 (got '%s')",
                          i + 1 < argc ? argv[i + 1] : "");
                return CLI_USAGE;
            }
            i++;
        } else if (!strcmp(argv[i], "--size")) {
            for (int a = 0; a < 3; a++)
                if (i + 1 + a >= argc || !cli_parse_double(argv[i + 1 + a], &size[a]) || !(size[a] > 0) ||
                    size[a] > 1e30) {
                    cli_error(verb, "--size needs three sizes W D H in metres, each > 0 (got '%s')",
                              i + 1 + a < argc ? argv[i + 1 + a] : "");
                    return CLI_USAGE;
                }
            have_size = 1;
            i += 3;
        } else if (argv[i][0] == '-') {
            cli_error(verb, "unknown option '%s' (see wisp shapes --help)", argv[i]);
            return CLI_USAGE;
        } else if (only) {
            cli_error(verb, "one type at most (got '%s' and '%s')", only, argv[i]);
            return CLI_USAGE;
        } else {
            only = argv[i];
        }
    }
    const size_t n = wisp_cloud_type_count();
    if (only) {
        wisp_cloud_type_info t = {.size = sizeof t};
        if (!find_type(only, &t)) {
            char list[256] = "";
            for (size_t i = 0; i < n; i++) {
                wisp_cloud_type_info u = {.size = sizeof u};
                wisp_cloud_type_get_info(i, &u);
                strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
                strncat(list, u.name, sizeof list - strlen(list) - 1);
            }
            cli_error(verb, "unknown cloud type '%s' (types: %s)", only, list);
            return CLI_USAGE;
        }
        return print_prims(&t, (unsigned long)seed, have_size ? size : t.default_size);
    }
    if (json)
        printf("{\"types\": [\n");
    else
        printf("%-18s  %-22s  %-6s  %s\n", "type", "default size (m)", "billow", "help");
    for (size_t i = 0; i < n; i++) {
        wisp_cloud_type_info t = {.size = sizeof t};
        wisp_cloud_type_get_info(i, &t);
        if (json) {
            printf("  {\"name\": ");
            cli_json_string(stdout, t.name);
            printf(", \"default_size\": [");
            for (int a = 0; a < 3; a++) {
                cli_json_number(stdout, t.default_size[a]);
                printf(a < 2 ? ", " : "], \"billow\": ");
            }
            cli_json_number(stdout, t.billow);
            printf(", \"help\": ");
            cli_json_string(stdout, t.help);
            printf("}%s\n", i + 1 < n ? "," : "");
        } else {
            char sz[64];
            snprintf(sz, sizeof sz, "%g x %g x %g", t.default_size[0], t.default_size[1], t.default_size[2]);
            printf("%-18s  %-22s  %-6g  %s\n", t.name, sz, t.billow, t.help);
        }
    }
    if (json)
        printf("]}\n");
    return fflush(stdout) == 0 ? CLI_OK : CLI_FAIL;
}
