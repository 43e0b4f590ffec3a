/* scene_generate.c: reads a generated cloud shape of a scene file
 * (scene_generate.h): the type by name with a suggestion for a near miss,
 * the seed, a size > 0 on every axis and a centre, every error at its JSON
 * path. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene_generate.h"

#include "cloud_types.h"
#include "context.h"
#include "volume.h"

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

static int param_named(const cJSON *jparams, const char *name)
{
    return cJSON_IsObject(jparams) && cJSON_GetObjectItemCaseSensitive(jparams, name) != NULL;
}

static wisp_status set_default(wisp_volume *v, const cJSON *jparams, const char *name, double value)
{
    if (param_named(jparams, name))
        return WISP_STATUS_OK;
    return volume_set_param(v, name, value);
}

wisp_status scene_read_generated_shape(const json_reader *r, const cJSON *jsh, const char *path,
                                       wisp_volume *v, const cJSON *jparams, aabb *extent,
                                       double *base_z)
{
    static const char *const keys[] = {"generate", "seed", "size", "center"};
    char p[JR_PATH_MAX];
    wisp_status st = jr_check_object(r, jsh, path, keys, COUNT(keys));
    if (st)
        return st;
    const char *names[16];
    size_t nt = cloud_type_count();
    for (size_t i = 0; i < nt && i < COUNT(names); i++)
        names[i] = cloud_type_at(i)->name;
    if (nt > COUNT(names))
        nt = COUNT(names);
    const cJSON *jg = jr_get(jsh, "generate");
    if (!jg)
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path,
                       "a generated shape needs \"generate\": a cloud type (wisp shapes lists them)");
    int type = 0;
    jr_path_key(p, path, "generate");
    if ((st = jr_enum_value(r, jg, p, names, nt, &type)))
        return st;
    const cloud_type_desc info = *cloud_type_at((size_t)type);
    double seed = 0;
    const cJSON *js = jr_get(jsh, "seed");
    if (js) {
        jr_path_key(p, path, "seed");
        if ((st = jr_int_value(r, js, p, 0, 4294967295.0, &seed)))
            return st;
    }
    double size[3] = {info.default_size[0], info.default_size[1], info.default_size[2]};
    double center[3] = {0, 0, 0};
    if ((st = jr_vecd(r, jsh, path, "size", size, NULL)) || (st = jr_vecd(r, jsh, path, "center", center, NULL)))
        return st;
    for (int a = 0; a < 3; a++) {
        char q[JR_PATH_MAX];
        jr_path_key(p, path, "size");
        jr_path_index(q, p, (size_t)a);
        if ((st = jr_check_range(r, q, size[a], (jr_range){0, JR_NUM_MAX, 1, 0, "metres"})))
            return st;
    }
    size_t n = 0;
    wisp_primitive *prims = malloc(256 * sizeof *prims);
    if (!prims)
        return jr_fail(r, WISP_STATUS_OUT_OF_MEMORY, path, "out of memory for the generated shape");
    cloud_type_generate((size_t)type, (uint32_t)seed, size, center, prims, 256, &n);
    for (size_t i = 0; !st && i < n && i < 256; i++) {
        st = volume_add_primitive(v, &prims[i]);
        vec3 lo = v3_from_d(prims[i].center), hi = lo;
        lo = v3_sub(lo, v3_from_d(prims[i].radii));
        hi = v3_add(hi, v3_from_d(prims[i].radii));
        if (lo.z < (float)center[2])
            lo.z = (float)center[2];
        extent->min = v3_min(extent->min, lo);
        extent->max = v3_max(extent->max, hi);
    }
    free(prims);
    if (st)
        return jr_fail(r, st, path, "%s", status_text(st));
    cloud_type_look look;
    cloud_type_params((size_t)type, size, &look);
    if ((st = set_default(v, jparams, "seed", seed)) ||
        (st = set_default(v, jparams, "frequency", look.frequency)) ||
        (st = set_default(v, jparams, "displacement", look.displacement)) ||
        (st = set_default(v, jparams, "density", look.density)))
        return jr_fail(r, st, path, "the billow size %g m of this size is outside the cloud's parameter ranges", look.billow_size);
    *base_z = center[2];
    return WISP_STATUS_OK;
}

wisp_status scene_generate_set_base(const json_reader *r, const char *path, wisp_volume *v,
                                    const cJSON *jparams, double base_z)
{
    if (param_named(jparams, "base"))
        return WISP_STATUS_OK;
    double mn[3], mx[3];
    volume_get_bounds(v, mn, mx);
    double f = cloud_type_base(base_z, mn[2], mx[2]);
    if (f == 0.0)
        return WISP_STATUS_OK; /* the base plane is outside the bounds: no cut to make */
    wisp_status st = volume_set_param(v, "base", f);
    if (st)
        return jr_fail(r, st, path, "the base plane z = %g m does not fit the bounds", base_z);
    return WISP_STATUS_OK;
}
