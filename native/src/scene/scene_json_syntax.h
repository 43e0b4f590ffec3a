/* scene_json_syntax.h: the scene reader's diagnostics of text that is not
 * valid JSON (scene_json_syntax.c). */
#ifndef WISP_SCENE_JSON_SYNTAX_H
#define WISP_SCENE_JSON_SYNTAX_H

#include <stddef.h>

#include "json_read.h"

/* Line and column (1-based) of offset pos in text. */
void json_line_col(const char *text, size_t pos, int *line, int *col);
/* WISP_STATUS_PARSE: "file:line:col: not valid JSON near "..." (hint)",
 * where end is where cJSON stopped (may be NULL). */
wisp_status json_syntax_error(const json_reader *r, const char *json, size_t len, const char *end);
/* Whether the nesting of json[0, len) passes max_depth; then 1, path gets
 * the JSON path leading there and *where its offset. */
int json_too_deep(const char *json, size_t len, int max_depth, char path[JR_PATH_MAX], size_t *where);

#endif
