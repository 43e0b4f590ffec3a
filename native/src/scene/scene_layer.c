/* scene_layer.c: reads a cloud layer's weather map and default bounds
 * (scene_layer.h).  The map is a PNG read by io/'s libpng reader without
 * sRGB decoding (the grey codes are coverage values, code / (2^bits - 1));
 * a colour PNG, one whose red, green and blue differ anywhere, is refused
 * (the map is one channel: which colour would be meant is a guess).  The
 * map's top row is the region's far (+y) edge, as the image is seen from
 * above with north up. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "scene_layer.h"

#include "context.h"
#include "image.h"
#include "volume.h"

wisp_status scene_read_layer(const json_reader *r, const cJSON *jv, const char *path, wisp_volume *v,
                             int have_bounds, double mn[3], double mx[3])
{
    char p[JR_PATH_MAX], q[JR_PATH_MAX];
    double base = 0, top = 0;
    volume_get_param(v, "base", &base);
    volume_get_param(v, "top", &top);
    if (!(base < top)) {
        const cJSON *jp = jr_get(jv, "params");
        jr_path_key(q, path, "params");
        if (cJSON_IsObject(jp) && jr_get(jp, "top"))
            jr_path_key(p, q, "top");
        else if (cJSON_IsObject(jp) && jr_get(jp, "base"))
            jr_path_key(p, q, "base");
        else
            snprintf(p, sizeof p, "%s", q);
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                       "top %g m is not above base %g m; a cloud layer lies between base and top", top, base);
    }
    if (!have_bounds) {
        mn[0] = mn[1] = -SCENE_LAYER_HALF_SIDE;
        mx[0] = mx[1] = SCENE_LAYER_HALF_SIDE;
        mn[2] = base;
        mx[2] = top;
    }
    const cJSON *jm = jr_get(jv, "weather_map");
    if (!jm)
        return WISP_STATUS_OK;
    jr_path_key(p, path, "weather_map");
    if (!cJSON_IsString(jm) || !*jm->valuestring)
        return jr_type_error(r, p, "a greyscale PNG file name (relative to the scene's folder)", jm);
    const char *f = jm->valuestring;
    const char *dir = r->base_dir ? r->base_dir : ".";
    size_t need = strlen(dir) + strlen(f) + 2;
    char *full = malloc(need);
    if (!full)
        return jr_fail(r, WISP_STATUS_OUT_OF_MEMORY, p, "out of memory");
    if (f[0] == '/' || !strcmp(dir, "."))
        snprintf(full, need, "%s", f);
    else
        snprintf(full, need, "%s/%s", dir, f);
    struct stat sb;
    wisp_status st = WISP_STATUS_OK;
    wisp_image *im = NULL;
    if (stat(full, &sb) != 0) {
        int e = errno;
        st = jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "cannot open the weather map \"%.200s\" (%.300s): %s", f,
                     full, strerror(e));
    } else if (S_ISDIR(sb.st_mode)) {
        st = jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "\"%.300s\" is a folder, not a PNG weather map", full);
    } else if ((st = image_read_png(r->ctx, full, false, &im)) != WISP_STATUS_OK) {
        char msg[512];
        snprintf(msg, sizeof msg, "%s", context_error(r->ctx));
        st = jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "the weather map \"%.200s\" is not a readable PNG: %s", f,
                     *msg ? msg : status_text(st));
    }
    if (st) {
        free(full);
        return st;
    }
    const int w = im->width, h = im->height;
    const float *px = im->pixels;
    float *map = malloc((size_t)w * (size_t)h * sizeof *map);
    if (!map)
        st = jr_fail(r, WISP_STATUS_OUT_OF_MEMORY, p, "out of memory for a %d x %d weather map", w, h);
    for (int j = 0; !st && j < h; j++)
        for (int i = 0; i < w; i++) {
            const float *c = px + 3 * ((size_t)j * (size_t)w + (size_t)i);
            if (c[0] != c[1] || c[1] != c[2]) {
                st = jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                             "the weather map \"%.200s\" is not greyscale: pixel (%d, %d) is (%g, %g, %g); "
                             "a weather map is one grey channel of coverage",
                             f, i, j, (double)c[0], (double)c[1], (double)c[2]);
                break;
            }
            map[(size_t)(h - 1 - j) * (size_t)w + (size_t)i] = c[0];
        }
    if (!st && (st = volume_set_grid(v, (size_t)w, (size_t)h, 1, map)))
        st = jr_fail(r, st, p, "%s", context_error(r->ctx));
    free(map);
    image_destroy(im);
    free(full);
    return st;
}
