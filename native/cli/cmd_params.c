/* cmd_params.c: `wisp params [MODEL] [--json]`, every density model's
 * parameter table as the library declares it (STYLE.md 8: declared once,
 * read by everyone; this verb retypes nothing). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cli_json.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: wisp params [MODEL] [--json]\n"
            "\n"
            "Prints the parameter table of every density model, or of MODEL only:\n"
            "name, type, default, min, max, unit and a one-line help.  These are the\n"
            "keys of a volume's \"params\" in a scene file (docs/scene-format.md).\n"
            "\n"
            "  --json     print the tables as JSON instead\n"
            "  -h, --help this help\n"
            "\n"
            "models:");
    for (size_t i = 0; i < wisp_model_count(); i++)
        fprintf(f, " %s", wisp_model_name(i));
    fputc('\n', f);
}

static const char *type_name(wisp_param_type t)
{
    switch (t) {
    case WISP_PARAM_FLOAT: return "float";
    case WISP_PARAM_INT: return "int";
    case WISP_PARAM_BOOL: return "bool";
    case WISP_PARAM_ENUM: return "enum";
    }
    return "?";
}

/* A table value: whole numbers without a decimal point, bools as words. */
static void fmt_value(char *buf, size_t n, double v, wisp_param_type t)
{
    if (t == WISP_PARAM_BOOL)
        snprintf(buf, n, "%s", v != 0 ? "true" : "false");
    else if (!isfinite(v))
        snprintf(buf, n, "%s", v < 0 ? "-inf" : "inf");
    else
        snprintf(buf, n, "%.10g", v);
}

/* The default; an enum row's as its name ("lattice"). */
static void fmt_default(char *buf, size_t n, const char *model, size_t i, const wisp_param_info *p)
{
    const char *name = p->type == WISP_PARAM_ENUM && p->default_value >= 0
                           ? wisp_model_param_choice(model, i, (size_t)p->default_value)
                           : NULL;
    if (name)
        snprintf(buf, n, "%s", name);
    else
        fmt_value(buf, n, p->default_value, p->type);
}

static void print_table(const char *model, const char *help)
{
    size_t count = 0;
    wisp_model_param_count(model, &count);
    printf("%s: %s\n", model, help ? help : "");
    if (count == 0) {
        printf("  (no parameters)\n\n");
        return;
    }
    /* Column widths from the contents. */
    int w[6] = {4, 4, 7, 3, 3, 4};
    for (size_t i = 0; i < count; i++) {
        wisp_param_info p = {.size = sizeof p};
        char b[3][40];
        if (wisp_model_param_info(model, i, &p))
            continue;
        fmt_default(b[0], sizeof b[0], model, i, &p);
        fmt_value(b[1], sizeof b[1], p.min_value, p.type == WISP_PARAM_BOOL ? WISP_PARAM_INT : p.type);
        fmt_value(b[2], sizeof b[2], p.max_value, p.type == WISP_PARAM_BOOL ? WISP_PARAM_INT : p.type);
        int l[6] = {(int)strlen(p.name), (int)strlen(type_name(p.type)), (int)strlen(b[0]),
                    (int)strlen(b[1]), (int)strlen(b[2]), (int)strlen(p.unit ? p.unit : "")};
        for (int k = 0; k < 6; k++)
            if (l[k] > w[k])
                w[k] = l[k];
    }
    printf("  %-*s  %-*s  %-*s  %-*s  %-*s  %-*s  %s\n", w[0], "name", w[1], "type", w[2], "default", w[3],
           "min", w[4], "max", w[5], "unit", "help");
    for (size_t i = 0; i < count; i++) {
        wisp_param_info p = {.size = sizeof p};
        char b[3][40];
        if (wisp_model_param_info(model, i, &p))
            continue;
        fmt_default(b[0], sizeof b[0], model, i, &p);
        fmt_value(b[1], sizeof b[1], p.min_value, p.type == WISP_PARAM_BOOL ? WISP_PARAM_INT : p.type);
        fmt_value(b[2], sizeof b[2], p.max_value, p.type == WISP_PARAM_BOOL ? WISP_PARAM_INT : p.type);
        printf("  %-*s  %-*s  %-*s  %-*s  %-*s  %-*s  %s\n", w[0], p.name, w[1], type_name(p.type), w[2], b[0],
               w[3], b[1], w[4], b[2], w[5], p.unit && *p.unit ? p.unit : "-", p.help ? p.help : "");
    }
    putchar('\n');
}

static void print_json_model(const char *model, const char *help)
{
    size_t count = 0;
    wisp_model_param_count(model, &count);
    printf("    {\"name\": ");
    cli_json_string(stdout, model);
    printf(", \"help\": ");
    cli_json_string(stdout, help ? help : "");
    printf(",\n     \"params\": [");
    for (size_t i = 0; i < count; i++) {
        wisp_param_info p = {.size = sizeof p};
        if (wisp_model_param_info(model, i, &p))
            continue;
        printf("%s\n       {\"name\": ", i ? "," : "");
        cli_json_string(stdout, p.name);
        printf(", \"type\": \"%s\", \"default\": ", type_name(p.type));
        cli_json_number(stdout, p.default_value);
        printf(", \"min\": ");
        cli_json_number(stdout, p.min_value);
        printf(", \"max\": ");
        cli_json_number(stdout, p.max_value);
        printf(", \"unit\": ");
        cli_json_string(stdout, p.unit ? p.unit : "");
        printf(", \"help\": ");
        cli_json_string(stdout, p.help ? p.help : "");
        if (p.type == WISP_PARAM_ENUM) {
            printf(", \"choices\": [");
            const char *c;
            for (size_t v = 0; (c = wisp_model_param_choice(model, i, v)); v++) {
                printf("%s", v ? ", " : "");
                cli_json_string(stdout, c);
            }
            putchar(']');
        }
        putchar('}');
    }
    printf("]}");
}

int cmd_params(int argc, char **argv)
{
    const char *verb = argv[0], *only = NULL;
    int json = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(argv[i], "--json")) {
            json = 1;
        } else if (argv[i][0] == '-') {
            cli_error(verb, "unknown option '%s' (see wisp params --help)", argv[i]);
            return CLI_USAGE;
        } else if (only) {
            cli_error(verb, "one model at most (got '%s' and '%s')", only, argv[i]);
            return CLI_USAGE;
        } else {
            only = argv[i];
        }
    }
    size_t n = wisp_model_count(), found = n;
    if (only) {
        for (size_t i = 0; i < n; i++)
            if (!strcmp(wisp_model_name(i), only))
                found = i;
        if (found == n) {
            char list[256] = "";
            for (size_t i = 0; i < n; i++) {
                strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
                strncat(list, wisp_model_name(i), sizeof list - strlen(list) - 1);
            }
            cli_error(verb, "unknown model '%s' (models: %s)", only, list);
            return CLI_USAGE;
        }
    }
    if (json)
        printf("{\"models\": [\n");
    int first = 1;
    for (size_t i = 0; i < n; i++) {
        if (only && i != found)
            continue;
        if (json) {
            if (!first)
                printf(",\n");
            print_json_model(wisp_model_name(i), wisp_model_help(i));
        } else {
            print_table(wisp_model_name(i), wisp_model_help(i));
        }
        first = 0;
    }
    if (json)
        printf("\n]}\n");
    return fflush(stdout) == 0 ? CLI_OK : CLI_FAIL;
}
