/* main.c: the wisp command, a dispatcher over its verbs. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const struct verb {
    const char *name;
    int (*run)(int, char **);
    const char *help;
} verbs[] = {
    {"render", cmd_render, "render a scene to PNG or PFM"},
    {"bake", cmd_bake, "bake a volume's density to a df3 or vdb grid"},
    {"export-pov", cmd_export_pov, "export a scene to POV-Ray (.pov + .df3)"},
    {"import", cmd_import, "make a scene around a df3 or vdb grid"},
    {"params", cmd_params, "print the density models' parameter tables"},
    {"shapes", cmd_shapes, "list the cloud types, or print one's generated primitives"},
    {"info", cmd_info, "describe a df3 or vdb file"},
    {"compare", cmd_compare, "compare two images (error metrics, diff image)"},
    {"merge", cmd_merge, "join the bricks of a split bake into one df3 or vdb"},
    {"farm", cmd_farm, "split a bake or render into Slurm jobs; status, resubmit"},
};

static void usage(FILE *f)
{
    fprintf(f, "usage: wisp VERB [options]   (wisp VERB --help for each)\n\nverbs:\n");
    for (size_t i = 0; i < sizeof verbs / sizeof verbs[0]; i++)
        fprintf(f, "  %-11s %s\n", verbs[i].name, verbs[i].help);
    fprintf(f, "\nwisp --version prints the version.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return CLI_USAGE;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return CLI_OK;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("wisp %s\n", wisp_version_string());
        return CLI_OK;
    }
    for (size_t i = 0; i < sizeof verbs / sizeof verbs[0]; i++)
        if (!strcmp(argv[1], verbs[i].name))
            return verbs[i].run(argc - 1, argv + 1);
    fprintf(stderr, "wisp: unknown verb '%s'\n", argv[1]);
    usage(stderr);
    return CLI_USAGE;
}
