/* json_read.c: see json_read.h. */
#include "json_read.h"

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "context.h"

/* ------------------------------------------------------------------------ */
/* Messages                                                                  */
/* ------------------------------------------------------------------------ */

/* "name: path: message" on the context. */
wisp_status jr_fail(const json_reader *r, wisp_status st, const char *path, const char *fmt, ...)
{
    char msg[WISP_ERROR_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    size_t off;
    if (path && *path && r->text && jr_path_offset(r->text, r->text_len, path, &off)) {
        int line = 1;
        for (size_t i = 0; i < off; i++)
            line += r->text[i] == '\n';
        return wisp_fail(r->ctx, st, "%s:%d: %s: %s", r->name, line, path, msg);
    }
    if (path && *path)
        return wisp_fail(r->ctx, st, "%s: %s: %s", r->name, path, msg);
    return wisp_fail(r->ctx, st, "%s: %s", r->name, msg);
}

/* A scan that keeps the JSON path of the value being read, the way the
 * reader names it, and stops where it equals the target.  The text has
 * parsed already, so the scan may assume well-formed JSON. */
int jr_path_offset(const char *text, size_t len, const char *path, size_t *offset)
{
    enum { DEPTH = 64 };
    char cur[JR_PATH_MAX];
    size_t cur_len = 0, base[DEPTH], index[DEPTH];
    char kind[DEPTH];
    int depth = 0, expect_key = 0, pending = 0;
    cur[0] = '\0';
    for (size_t i = 0; i < len; i++) {
        char c = text[i];
        if (isspace((unsigned char)c))
            continue;
        if (pending && c != ']') {
            /* The first character of an array element. */
            if (!strcmp(cur, path)) {
                *offset = i;
                return 1;
            }
        }
        pending = 0;
        if (c == '"') {
            size_t start = i++;
            while (i < len && text[i] != '"') {
                if (text[i] == '\\')
                    i++;
                i++;
            }
            if (expect_key && depth > 0) {
                /* An object's key: cur = container path + "." + key. */
                size_t l = base[depth - 1];
                cur[l] = '\0';
                cur_len = l;
                if (l)
                    jr_path_append(cur, &cur_len, ".");
                size_t klen = i - start - 1;
                if (cur_len + klen + 1 < JR_PATH_MAX) {
                    memcpy(cur + cur_len, text + start + 1, klen);
                    cur_len += klen;
                    cur[cur_len] = '\0';
                } else {
                    cur_len = JR_PATH_MAX - 1; /* too long to match anything */
                    cur[0] = '\1';
                }
                if (!strcmp(cur, path)) {
                    *offset = start;
                    return 1;
                }
                expect_key = 0;
            }
        } else if (c == '{' || c == '[') {
            if (depth == DEPTH)
                return 0;
            kind[depth] = c;
            base[depth] = cur_len;
            index[depth] = 0;
            depth++;
            if (c == '{') {
                expect_key = 1;
            } else {
                char part[32];
                snprintf(part, sizeof part, "[0]");
                jr_path_append(cur, &cur_len, part);
                pending = 1;
            }
        } else if (c == '}' || c == ']') {
            if (depth == 0)
                return 0;
            depth--;
            cur_len = base[depth];
            cur[cur_len] = '\0';
            expect_key = 0;
        } else if (c == ',' && depth > 0) {
            if (kind[depth - 1] == '{') {
                expect_key = 1;
            } else {
                char part[32];
                cur_len = base[depth - 1];
                cur[cur_len] = '\0';
                snprintf(part, sizeof part, "[%zu]", ++index[depth - 1]);
                jr_path_append(cur, &cur_len, part);
                pending = 1;
            }
        }
    }
    return 0;
}

/* Appends src to out (capacity JR_PATH_MAX), truncating; paths this long
 * only come from hostile files, where a cut message is fine. */
void jr_path_append(char out[JR_PATH_MAX], size_t *len, const char *src)
{
    while (*src && *len + 1 < JR_PATH_MAX)
        out[(*len)++] = *src++;
    out[*len] = '\0';
}

void jr_path_key(char out[JR_PATH_MAX], const char *parent, const char *key)
{
    size_t len = 0;
    out[0] = '\0';
    jr_path_append(out, &len, parent);
    if (*parent)
        jr_path_append(out, &len, ".");
    jr_path_append(out, &len, key);
}

void jr_path_index(char out[JR_PATH_MAX], const char *parent, size_t i)
{
    char num[32];
    size_t len = 0;
    sprintf(num, "[%zu]", i);
    out[0] = '\0';
    jr_path_append(out, &len, parent);
    jr_path_append(out, &len, num);
}

/* A number as a person would write it: 40, 0.5, 1e-06. */
const char *jr_fmt_num(double v, char buf[32])
{
    snprintf(buf, 32, "%.9g", v);
    return buf;
}

/* What a JSON value is, for "expected X, got Y" messages. */
void jr_describe(const cJSON *it, char *buf, size_t n)
{
    char num[32];
    if (!it)
        snprintf(buf, n, "nothing");
    else if (cJSON_IsNumber(it))
        snprintf(buf, n, "the number %s", jr_fmt_num(it->valuedouble, num));
    else if (cJSON_IsString(it)) {
        size_t len = strlen(it->valuestring);
        snprintf(buf, n, "the string \"%.40s%s\"", it->valuestring, len > 40 ? "..." : "");
    } else if (cJSON_IsBool(it))
        snprintf(buf, n, "%s", cJSON_IsTrue(it) ? "true" : "false");
    else if (cJSON_IsNull(it))
        snprintf(buf, n, "null");
    else if (cJSON_IsArray(it))
        snprintf(buf, n, "an array of %d", cJSON_GetArraySize(it));
    else
        snprintf(buf, n, "an object");
}

wisp_status jr_type_error(const json_reader *r, const char *path, const char *expected, const cJSON *got)
{
    char d[96];
    jr_describe(got, d, sizeof d);
    return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "expected %s, got %s", expected, d);
}

/* Levenshtein distance, for "did you mean" (names here are short). */
size_t jr_edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63)
        return 99;
    size_t row[64];
    for (size_t j = 0; j <= lb; j++)
        row[j] = j;
    for (size_t i = 1; i <= la; i++) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= lb; j++) {
            size_t up = row[j];
            size_t cost = tolower((unsigned char)a[i - 1]) == tolower((unsigned char)b[j - 1]) ? 0 : 1;
            size_t best = diag + cost;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            if (up + 1 < best)
                best = up + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

/* Writes " did you mean \"x\"?" into buf when a name is close, else "". */
void jr_suggest(const char *given, const char *const *names, size_t n, char *buf, size_t len)
{
    size_t best = 99, bi = 0;
    for (size_t i = 0; i < n; i++) {
        size_t d = jr_edit_distance(given, names[i]);
        if (d < best) {
            best = d;
            bi = i;
        }
    }
    size_t allow = strlen(given) / 3 + 1;
    if (n && best <= allow)
        snprintf(buf, len, " did you mean \"%s\"?", names[bi]);
    else if (len)
        buf[0] = '\0';
}

void jr_join(const char *const *names, size_t n, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < n && used < len; i++) {
        int w = snprintf(buf + used, len - used, "%s%s", i ? ", " : "", names[i]);
        if (w < 0)
            break;
        used += (size_t)w;
    }
}

/* ------------------------------------------------------------------------ */
/* Objects and typed values                                                  */
/* ------------------------------------------------------------------------ */

const cJSON *jr_get(const cJSON *obj, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(obj, key);
}

/* obj must be an object whose keys are all in keys (or "comment", a free
 * string allowed anywhere), each at most once. */
wisp_status jr_check_object(const json_reader *r, const cJSON *obj, const char *path,
                                const char *const *keys, size_t nkeys)
{
    if (!cJSON_IsObject(obj))
        return jr_type_error(r, path, "an object", obj);
    for (const cJSON *c = obj->child; c; c = c->next) {
        char p[JR_PATH_MAX];
        jr_path_key(p, path, c->string);
        for (const cJSON *d = obj->child; d != c; d = d->next)
            if (!strcmp(d->string, c->string))
                return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "the key appears twice");
        if (!strcmp(c->string, "comment")) {
            if (!cJSON_IsString(c))
                return jr_type_error(r, p, "a string (a comment)", c);
            continue;
        }
        size_t k = 0;
        while (k < nkeys && strcmp(keys[k], c->string))
            k++;
        if (k == nkeys) {
            char s[96], list[512];
            jr_suggest(c->string, keys, nkeys, s, sizeof s);
            jr_join(keys, nkeys, list, sizeof list);
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "unknown key;%s valid keys here: %s", s, list);
        }
    }
    return WISP_STATUS_OK;
}

wisp_status jr_number(const json_reader *r, const cJSON *it, const char *path, double *out)
{
    if (!cJSON_IsNumber(it))
        return jr_type_error(r, path, "a number", it);
    double v = it->valuedouble;
    if (!isfinite(v))
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "is not a finite number (it overflows)");
    if (fabs(v) > JR_NUM_MAX)
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "%g is too large (the limit is 1e30)", v);
    *out = v;
    return WISP_STATUS_OK;
}


int jr_range_why(double v, jr_range rg, char *why, size_t n)
{
    char a[32], b[32], tail[128] = "";
    if (rg.what)
        snprintf(tail, sizeof tail, " (%s)", rg.what);
    if (rg.lo_open ? !(v > rg.lo) : !(v >= rg.lo))
        snprintf(why, n, rg.lo_open ? "%s must be greater than %s%s" : "%s is below the minimum %s%s",
                 jr_fmt_num(v, a), jr_fmt_num(rg.lo, b), tail);
    else if (rg.hi_open ? !(v < rg.hi) : !(v <= rg.hi))
        snprintf(why, n, rg.hi_open ? "%s must be less than %s%s" : "%s is above the maximum %s%s",
                 jr_fmt_num(v, a), jr_fmt_num(rg.hi, b), tail);
    else
        return 0;
    return 1;
}

wisp_status jr_check_range(const json_reader *r, const char *path, double v, jr_range rg)
{
    char why[256];
    if (jr_range_why(v, rg, why, sizeof why))
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "%s", why);
    return WISP_STATUS_OK;
}

/* Optional number obj[key] into *dst (left alone when absent). */
wisp_status jr_double(const json_reader *r, const cJSON *obj, const char *parent, const char *key,
                             double *dst, jr_range rg)
{
    const cJSON *it = jr_get(obj, key);
    if (!it)
        return WISP_STATUS_OK;
    char p[JR_PATH_MAX];
    jr_path_key(p, parent, key);
    double v = 0.0; /* set on success; GCC cannot see that */
    wisp_status s = jr_number(r, it, p, &v);
    if (!s)
        s = jr_check_range(r, p, v, rg);
    if (!s)
        *dst = v;
    return s;
}

wisp_status jr_float(const json_reader *r, const cJSON *obj, const char *parent, const char *key,
                            float *dst, jr_range rg)
{
    double v = *dst;
    wisp_status s = jr_double(r, obj, parent, key, &v, rg);
    if (!s)
        *dst = (float)v;
    return s;
}

wisp_status jr_int_value(const json_reader *r, const cJSON *it, const char *path, double lo, double hi,
                             double *out)
{
    double v = 0.0; /* set on success; GCC cannot see that */
    wisp_status s = jr_number(r, it, path, &v);
    if (s)
        return s;
    if (v != floor(v)) {
        char a[32];
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "%s is not a whole number", jr_fmt_num(v, a));
    }
    s = jr_check_range(r, path, v, (jr_range){lo, hi, 0, 0, NULL});
    if (!s)
        *out = v;
    return s;
}

wisp_status jr_int(const json_reader *r, const cJSON *obj, const char *parent, const char *key, int *dst,
                          int lo, int hi)
{
    const cJSON *it = jr_get(obj, key);
    if (!it)
        return WISP_STATUS_OK;
    char p[JR_PATH_MAX];
    jr_path_key(p, parent, key);
    double v = 0.0; /* set on success; GCC cannot see that */
    wisp_status s = jr_int_value(r, it, p, lo, hi, &v);
    if (!s)
        *dst = (int)v;
    return s;
}

wisp_status jr_bool(const json_reader *r, const cJSON *obj, const char *parent, const char *key, int *dst)
{
    const cJSON *it = jr_get(obj, key);
    if (!it)
        return WISP_STATUS_OK;
    char p[JR_PATH_MAX];
    jr_path_key(p, parent, key);
    if (!cJSON_IsBool(it))
        return jr_type_error(r, p, "true or false", it);
    *dst = cJSON_IsTrue(it) ? 1 : 0;
    return WISP_STATUS_OK;
}

/* A string naming one of names; *dst is its index. */
wisp_status jr_enum_value(const json_reader *r, const cJSON *it, const char *path, const char *const *names,
                              size_t n, int *dst)
{
    char list[256];
    jr_join(names, n, list, sizeof list);
    if (!cJSON_IsString(it)) {
        char exp[300];
        snprintf(exp, sizeof exp, "one of the strings %s", list);
        return jr_type_error(r, path, exp, it);
    }
    for (size_t i = 0; i < n; i++)
        if (!strcmp(it->valuestring, names[i])) {
            *dst = (int)i;
            return WISP_STATUS_OK;
        }
    char s[96];
    jr_suggest(it->valuestring, names, n, s, sizeof s);
    return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "unknown value \"%.60s\";%s expected one of %s",
                 it->valuestring, s, list);
}

wisp_status jr_enum(const json_reader *r, const cJSON *obj, const char *parent, const char *key,
                           const char *const *names, size_t n, int *dst)
{
    const cJSON *it = jr_get(obj, key);
    if (!it)
        return WISP_STATUS_OK;
    char p[JR_PATH_MAX];
    jr_path_key(p, parent, key);
    return jr_enum_value(r, it, p, names, n, dst);
}

/* [x, y, z] of finite numbers. */
wisp_status jr_vec_value(const json_reader *r, const cJSON *it, const char *path, double out[3])
{
    if (!cJSON_IsArray(it) || cJSON_GetArraySize(it) != 3)
        return jr_type_error(r, path, "an array of 3 numbers [x, y, z]", it);
    int i = 0;
    for (const cJSON *c = it->child; c; c = c->next, i++) {
        char p[JR_PATH_MAX];
        jr_path_index(p, path, (size_t)i);
        wisp_status s = jr_number(r, c, p, &out[i]);
        if (s)
            return s;
    }
    return WISP_STATUS_OK;
}

/* Optional vector; *given (may be NULL) tells whether the key was there. */
wisp_status jr_vecd(const json_reader *r, const cJSON *obj, const char *parent, const char *key,
                           double dst[3], int *given)
{
    const cJSON *it = jr_get(obj, key);
    if (given)
        *given = it != NULL;
    if (!it)
        return WISP_STATUS_OK;
    char p[JR_PATH_MAX];
    jr_path_key(p, parent, key);
    return jr_vec_value(r, it, p, dst);
}

wisp_status jr_vec(const json_reader *r, const cJSON *obj, const char *parent, const char *key, vec3 *dst,
                          int *given)
{
    double d[3] = {dst->x, dst->y, dst->z};
    wisp_status s = jr_vecd(r, obj, parent, key, d, given);
    if (!s)
        *dst = v3_from_d(d);
    return s;
}

/* A colour: [r, g, b] or one number for grey, every channel >= 0 (linear
 * RGB; values above 1 are allowed, they are light). */
wisp_status jr_color_value(const json_reader *r, const cJSON *it, const char *path, vec3 *dst)
{
    double c[3];
    if (cJSON_IsNumber(it)) {
        wisp_status s = jr_number(r, it, path, &c[0]);
        if (s)
            return s;
        c[1] = c[2] = c[0];
        if (c[0] < 0) {
            char a[32];
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "%s is negative; colours must be >= 0",
                         jr_fmt_num(c[0], a));
        }
    } else {
        if (!cJSON_IsArray(it) || cJSON_GetArraySize(it) != 3)
            return jr_type_error(r, path, "a colour [r, g, b] (or one number for grey)", it);
        wisp_status s = jr_vec_value(r, it, path, c);
        if (s)
            return s;
        for (int i = 0; i < 3; i++)
            if (c[i] < 0) {
                char p[JR_PATH_MAX], a[32];
                jr_path_index(p, path, (size_t)i);
                return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "%s is negative; colours must be >= 0",
                             jr_fmt_num(c[i], a));
            }
    }
    *dst = v3_from_d(c);
    return WISP_STATUS_OK;
}

wisp_status jr_color(const json_reader *r, const cJSON *obj, const char *parent, const char *key, vec3 *dst)
{
    const cJSON *it = jr_get(obj, key);
    if (!it)
        return WISP_STATUS_OK;
    char p[JR_PATH_MAX];
    jr_path_key(p, parent, key);
    return jr_color_value(r, it, p, dst);
}

/* A direction: non-zero, returned unit length. */
wisp_status jr_direction(const json_reader *r, const cJSON *obj, const char *parent, const char *key,
                                vec3 *dst)
{
    int given;
    double d[3];
    wisp_status s = jr_vecd(r, obj, parent, key, d, &given);
    if (s || !given)
        return s;
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(len > 1e-12)) {
        char p[JR_PATH_MAX];
        jr_path_key(p, parent, key);
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "is the zero vector; a direction needs a length");
    }
    *dst = v3((float)(d[0] / len), (float)(d[1] / len), (float)(d[2] / len));
    return WISP_STATUS_OK;
}

wisp_status jr_need_array(const json_reader *r, const cJSON *it, const char *path, const char *of)
{
    if (!cJSON_IsArray(it)) {
        char exp[96];
        snprintf(exp, sizeof exp, "an array of %s", of);
        return jr_type_error(r, path, exp, it);
    }
    return WISP_STATUS_OK;
}
