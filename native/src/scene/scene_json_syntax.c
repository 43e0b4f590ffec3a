/* scene_json_syntax.c: what is wrong with a scene file that is not JSON at
 * all, in words a person can act on: the line and column cJSON stopped at,
 * the text there, and the likely slip (NaN or Infinity, a trailing comma, a
 * comment), and where nesting first runs deeper than a scene needs, with
 * the JSON path leading there. */
#include "scene_json_syntax.h"

#include <ctype.h>
#include <stdio.h>
#include <string.h>

#include "context.h"

/* Line and column (1-based) of offset pos in text. */
void json_line_col(const char *text, size_t pos, int *line, int *col)
{
    *line = 1;
    *col = 1;
    for (size_t i = 0; i < pos && text[i]; i++) {
        if (text[i] == '\n') {
            (*line)++;
            *col = 1;
        } else {
            (*col)++;
        }
    }
}

wisp_status json_syntax_error(const json_reader *r, const char *json, size_t len, const char *end)
{
    size_t pos = end && end >= json && end <= json + len ? (size_t)(end - json) : 0;
    /* cJSON points at or just after the offending token; show what is there. */
    while (pos > 0 && pos >= len)
        pos--;
    int line, col;
    json_line_col(json, pos, &line, &col);
    char near[24];
    size_t k = 0;
    for (size_t i = pos; i < len && k + 1 < sizeof near && json[i] != '\n'; i++)
        near[k++] = isprint((unsigned char)json[i]) ? json[i] : '?';
    near[k] = '\0';
    const char *hint = "";
    for (size_t i = pos > 10 ? pos - 10 : 0; i <= pos + 3 && i < len; i++)
        if (!strncmp(json + i, "NaN", 3) || !strncmp(json + i, "nan", 3) || !strncmp(json + i, "Infinity", 8) ||
            !strncmp(json + i, "inf", 3)) {
            hint = " (JSON has no NaN or Infinity; write a finite number)";
            break;
        }
    /* cJSON stops at or just after the bracket that follows a trailing comma. */
    for (size_t i = pos > 4 ? pos - 4 : 0; !*hint && i <= pos && i < len; i++)
        if (json[i] == ',') {
            size_t j = i + 1;
            while (j < len && isspace((unsigned char)json[j]))
                j++;
            if (j < len && j <= pos && (json[j] == '}' || json[j] == ']'))
                hint = " (a comma before a closing bracket: JSON allows no trailing comma)";
        }
    if (!*hint)
        for (size_t i = pos > 2 ? pos - 2 : 0; i <= pos && i < len; i++)
            if (json[i] == '/' && i + 1 < len && (json[i + 1] == '/' || json[i + 1] == '*')) {
                hint = " (JSON has no comments; use a \"comment\" key)";
                break;
            }
    return wisp_fail(r->ctx, WISP_STATUS_PARSE, "%s:%d:%d: not valid JSON near \"%s\"%s", r->name, line, col,
                     near, hint);
}

/* Scene files nest about six levels deep; cJSON would accept 1000 and then
 * only say "not valid JSON".  This scan finds where nesting first passes
 * max_depth and the JSON path leading there, so that the message can point
 * at it.  Returns 1 and fills path/pos when it does. */
int json_too_deep(const char *json, size_t len, int max_depth, char path[JR_PATH_MAX], size_t *where)
{
    enum { SHOWN = 8 };
    char kind[SHOWN];          /* '{' or '[' per level */
    size_t index[SHOWN];       /* array element index */
    char key[SHOWN][48];       /* current key of an object level */
    int depth = 0, in_string = 0, escape = 0, expect_key = 0;
    size_t key_start = 0;
    for (size_t i = 0; i < len; i++) {
        char c = json[i];
        if (in_string) {
            if (escape)
                escape = 0;
            else if (c == '\\')
                escape = 1;
            else if (c == '"') {
                in_string = 0;
                if (expect_key && depth >= 1 && depth <= SHOWN) {
                    size_t n = i - key_start;
                    if (n >= sizeof key[0])
                        n = sizeof key[0] - 1;
                    memcpy(key[depth - 1], json + key_start, n);
                    key[depth - 1][n] = '\0';
                }
                expect_key = 0;
            }
            continue;
        }
        if (c == '"') {
            in_string = 1;
            key_start = i + 1;
            /* A string right after '{' or ',' in an object is a key. */
            size_t b = i;
            while (b > 0 && isspace((unsigned char)json[b - 1]))
                b--;
            expect_key = depth >= 1 && depth <= SHOWN && kind[depth - 1] == '{' && b > 0 &&
                         (json[b - 1] == '{' || json[b - 1] == ',');
        } else if (c == '{' || c == '[') {
            if (++depth > max_depth) {
                size_t l = 0;
                path[0] = '\0';
                int shown = depth - 1 < SHOWN ? depth - 1 : SHOWN;
                for (int d = 0; d < shown; d++) {
                    if (kind[d] == '{') {
                        if (l)
                            jr_path_append(path, &l, ".");
                        jr_path_append(path, &l, key[d]);
                    } else {
                        char part[32];
                        snprintf(part, sizeof part, "[%zu]", index[d]);
                        jr_path_append(path, &l, part);
                    }
                }
                if (depth - 1 > SHOWN)
                    jr_path_append(path, &l, "...");
                *where = i;
                return 1;
            }
            if (depth <= SHOWN) {
                kind[depth - 1] = c;
                index[depth - 1] = 0;
                key[depth - 1][0] = '\0';
            }
        } else if (c == '}' || c == ']') {
            if (depth > 0)
                depth--;
        } else if (c == ',' && depth >= 1 && depth <= SHOWN && kind[depth - 1] == '[') {
            index[depth - 1]++;
        }
    }
    return 0;
}
