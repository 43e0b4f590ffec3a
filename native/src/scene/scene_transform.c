/* scene_transform.c: reading a volume's "transform" (scene_transform.h). */
#include "scene_transform.h"

#include <math.h>
#include <string.h>

#include "xform.h"

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* "matrix": 16 numbers row by row, or 4 rows of 4. */
static wisp_status read_matrix(const json_reader *r, const cJSON *jm, const char *path, double m[16])
{
    static const char *const expect =
        "a 4x4 matrix: 16 numbers row by row, or 4 rows of 4 numbers (the last row 0, 0, 0, 1)";
    if (!cJSON_IsArray(jm))
        return jr_type_error(r, path, expect, jm);
    int n = cJSON_GetArraySize(jm);
    if (n == 16) {
        int i = 0;
        for (const cJSON *c = jm->child; c; c = c->next, i++) {
            char p[JR_PATH_MAX];
            jr_path_index(p, path, (size_t)i);
            wisp_status st = jr_number(r, c, p, &m[i]);
            if (st)
                return st;
        }
        return WISP_STATUS_OK;
    }
    if (n != 4)
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "%d entries; expected %s", n, expect);
    int i = 0;
    for (const cJSON *row = jm->child; row; row = row->next, i++) {
        char p[JR_PATH_MAX];
        jr_path_index(p, path, (size_t)i);
        if (!cJSON_IsArray(row) || cJSON_GetArraySize(row) != 4)
            return jr_type_error(r, p, "a row of 4 numbers", row);
        int j = 0;
        for (const cJSON *c = row->child; c; c = c->next, j++) {
            char q[JR_PATH_MAX];
            jr_path_index(q, p, (size_t)j);
            wisp_status st = jr_number(r, c, q, &m[4 * i + j]);
            if (st)
                return st;
        }
    }
    return WISP_STATUS_OK;
}

void scene_transform_after(double m[16], const double inner[16])
{
    double r[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++)
                s += m[4 * i + k] * inner[4 * k + j];
            r[4 * i + j] = s;
        }
    memcpy(m, r, sizeof r);
}

wisp_status scene_read_transform(const json_reader *r, const cJSON *jt, const char *path,
                                 double m[16])
{
    static const char *const keys[] = {"translate", "rotate", "scale", "matrix"};
    if (!cJSON_IsObject(jt))
        return jr_type_error(r, path,
                             "an object {\"translate\": [x, y, z], \"rotate\": [degrees about x, y, "
                             "z], \"scale\": s or [sx, sy, sz]} or {\"matrix\": [16 numbers]}",
                             jt);
    wisp_status st = jr_check_object(r, jt, path, keys, COUNT(keys));
    if (st)
        return st;
    char p[JR_PATH_MAX];
    const cJSON *jm = jr_get(jt, "matrix");
    if (jm) {
        jr_path_key(p, path, "matrix");
        for (size_t k = 0; k < 3; k++)
            if (jr_get(jt, keys[k]))
                return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                               "a matrix is the whole transform; give either \"matrix\" or "
                               "translate/rotate/scale, not both (here also \"%s\")",
                               keys[k]);
        if ((st = read_matrix(r, jm, p, m)))
            return st;
    } else {
        double t[3] = {0, 0, 0}, rot[3] = {0, 0, 0}, s[3] = {1, 1, 1};
        if ((st = jr_vecd(r, jt, path, "translate", t, NULL)) ||
            (st = jr_vecd(r, jt, path, "rotate", rot, NULL)))
            return st;
        const cJSON *js = jr_get(jt, "scale");
        if (js) {
            jr_path_key(p, path, "scale");
            if (cJSON_IsNumber(js)) {
                if ((st = jr_number(r, js, p, &s[0])))
                    return st;
                s[1] = s[2] = s[0];
            } else if (!cJSON_IsArray(js) || cJSON_GetArraySize(js) != 3) {
                return jr_type_error(r, p, "a number or an array of 3 numbers [sx, sy, sz]", js);
            } else if ((st = jr_vec_value(r, js, p, s))) {
                return st;
            }
            for (int a = 0; a < 3; a++)
                if (s[a] == 0.0) {
                    return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                                   "the scale on %c is 0, which flattens the volume; a scale must "
                                   "be non-zero (negative mirrors)",
                                   "xyz"[a]);
                }
        }
        for (int a = 0; a < 3; a++)
            if (fabs(t[a]) > JR_NUM_MAX || fabs(rot[a]) > 1e6 || fabs(s[a]) > 1e15 ||
                fabs(s[a]) < 1e-15) {
                jr_path_key(p, path,
                            fabs(t[a]) > JR_NUM_MAX ? "translate"
                            : fabs(rot[a]) > 1e6    ? "rotate"
                                                    : "scale");
                return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                               "%c is out of range (translate within 1e30 m, rotate within 1e6 "
                               "degrees, |scale| from 1e-15 to 1e15)",
                               "xyz"[a]);
            }
        xform_compose(t, rot, s, m);
        jr_path_key(p, path, jr_get(jt, "scale") ? "scale" : "rotate");
    }
    char err[256];
    xform x;
    if (!xform_from_matrix(&x, m, err, sizeof err))
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, jm ? p : path, "%s", err);
    return WISP_STATUS_OK;
}
