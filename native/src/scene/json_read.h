/* json_read.h: typed reading of cJSON values with a JSON path for every
 * message, the strict checking the scene reader is built from: an object's
 * keys against a list (with "did you mean"), numbers that must be finite and
 * in range, whole numbers, booleans, enumerations, vectors, colours and
 * directions.  Each reader returns WISP_STATUS_OK or fails with one line
 * "file: json.path: what is wrong" on the context.  Optional values
 * (jr_double, jr_int, ...) leave *dst alone when the key is absent. */
#ifndef WISP_JSON_READ_H
#define WISP_JSON_READ_H

#include <cjson/cJSON.h>
#include <math.h>
#include <stddef.h>

#include "vec.h"
#include "wisp/wisp.h"

#define JR_PATH_MAX 256
#define JR_NUM_MAX 1e30 /* larger magnitudes overflow the floats a scene holds */

typedef struct json_reader {
    wisp_context *ctx;
    const char *name;     /* the file, for messages */
    const char *base_dir; /* for relative file names */
    const char *text;     /* the JSON text (may be NULL): messages then give the line */
    size_t text_len;
    long frame;           /* >= 0: a grid file's first run of '#' becomes this frame number */
} json_reader;

/* Offset in text of the value at a JSON path as jr_path_key/jr_path_index
 * write them ("volumes[0].params.octaves": the key's opening quote; an array
 * element: its first character); returns 0 when the path is not in the
 * text, else 1. */
int jr_path_offset(const char *text, size_t len, const char *path, size_t *offset);

/* Range with optional open ends; what describes the quantity for the
 * message ("degrees", "a transmittance"), may be NULL. */
typedef struct jr_range {
    double lo, hi;
    int lo_open, hi_open;
    const char *what;
} jr_range;

#define JR_ANY ((jr_range){-INFINITY, INFINITY, 0, 0, NULL})
#define JR_NONNEG ((jr_range){0, INFINITY, 0, 0, NULL})
#define JR_POSITIVE ((jr_range){0, INFINITY, 1, 0, NULL})

/* "file:line: path: message" on the context (path may be "" or NULL; the
 * line is left out when the path is not found in r->text). */
wisp_status jr_fail(const json_reader *r, wisp_status st, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
void jr_path_append(char out[JR_PATH_MAX], size_t *len, const char *src);
void jr_path_key(char out[JR_PATH_MAX], const char *parent, const char *key);
void jr_path_index(char out[JR_PATH_MAX], const char *parent, size_t i);
const char *jr_fmt_num(double v, char buf[32]);
void jr_describe(const cJSON *it, char *buf, size_t n);
wisp_status jr_type_error(const json_reader *r, const char *path, const char *expected, const cJSON *got);
size_t jr_edit_distance(const char *a, const char *b);
void jr_suggest(const char *given, const char *const *names, size_t n, char *buf, size_t len);
void jr_join(const char *const *names, size_t n, char *buf, size_t len);
const cJSON *jr_get(const cJSON *obj, const char *key);
wisp_status jr_check_object(const json_reader *r, const cJSON *obj, const char *path,
    const char *const *keys, size_t nkeys);
wisp_status jr_number(const json_reader *r, const cJSON *it, const char *path, double *out);
/* Whether v lies outside rg; if so, why (without a path) into why[n]:
 * "40 is above the maximum 16 (what)".  The one wording of a range
 * failure, for the reader's messages and the builder calls'. */
int jr_range_why(double v, jr_range rg, char *why, size_t n);
wisp_status jr_check_range(const json_reader *r, const char *path, double v, jr_range rg);
wisp_status jr_double(const json_reader *r, const cJSON *obj, const char *parent, const char *key,
    double *dst, jr_range rg);
wisp_status jr_float(const json_reader *r, const cJSON *obj, const char *parent, const char *key,
    float *dst, jr_range rg);
wisp_status jr_int_value(const json_reader *r, const cJSON *it, const char *path, double lo, double hi,
    double *out);
wisp_status jr_int(const json_reader *r, const cJSON *obj, const char *parent, const char *key, int *dst,
    int lo, int hi);
wisp_status jr_bool(const json_reader *r, const cJSON *obj, const char *parent, const char *key, int *dst);
wisp_status jr_enum_value(const json_reader *r, const cJSON *it, const char *path, const char *const *names,
    size_t n, int *dst);
wisp_status jr_enum(const json_reader *r, const cJSON *obj, const char *parent, const char *key,
    const char *const *names, size_t n, int *dst);
wisp_status jr_vec_value(const json_reader *r, const cJSON *it, const char *path, double out[3]);
wisp_status jr_vecd(const json_reader *r, const cJSON *obj, const char *parent, const char *key,
    double dst[3], int *given);
wisp_status jr_vec(const json_reader *r, const cJSON *obj, const char *parent, const char *key, vec3 *dst,
    int *given);
wisp_status jr_color_value(const json_reader *r, const cJSON *it, const char *path, vec3 *dst);
wisp_status jr_color(const json_reader *r, const cJSON *obj, const char *parent, const char *key, vec3 *dst);
wisp_status jr_direction(const json_reader *r, const cJSON *obj, const char *parent, const char *key,
    vec3 *dst);
wisp_status jr_need_array(const json_reader *r, const cJSON *it, const char *path, const char *of);

#endif
