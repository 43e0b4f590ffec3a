/* scene_json.c: reads a scene file (JSON, with Debian's cJSON) into a
 * wisp_scene.  docs/scene-format.md is the contract; this file enforces it
 * strictly, because scene files travel between people: every unknown key,
 * wrong type, non-finite number and out-of-range value is an error whose one
 * line names the file, the JSON path and what is wrong, e.g.
 *   scene.json: volumes[0].params.octaves: 40 is above the maximum 16
 * This file reads the document and every section but the volumes
 * (scene_json_volume.c); text that is not JSON is explained by
 * scene_json_syntax.c.  Values go into the builder's descriptors and
 * through the builder's functions (scene_build.h), which hold the checks a
 * builder call and a scene file share; the reader adds the JSON types, the
 * key ranges of scene_keys.h and the path in each message.  Defaults come
 * from scene.c (scene_init_defaults and friends); the typed, path-aware
 * reading of values is json_read.h. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "context.h"
#include "json_read.h"
#include "scene.h"
#include "scene_build.h"
#include "scene_keys.h"
#include "scene_json.h"
#include "scene_json_syntax.h"
#include "scene_json_volume.h"
#include "volume.h"

#define IMAGE_MAX 16384
#define SPP_MAX 4096
#define SCENE_DEPTH_MAX 32 /* JSON nesting; real scenes use about 6 */
#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

static pthread_mutex_t cjson_lock = PTHREAD_MUTEX_INITIALIZER;


/* ------------------------------------------------------------------------ */
/* Image, camera                                                             */
/* ------------------------------------------------------------------------ */

static wisp_status read_image(const json_reader *r, const cJSON *img, wisp_scene *s)
{
    static const char *const keys[] = {"width", "height", "spp", "exposure", "view"};
    /* the order of wisp_view's first values */
    static const char *const views[] = {"standard", "filmic"};
    if (!img)
        return WISP_STATUS_OK;
    wisp_status st = jr_check_object(r, img, "image", keys, COUNT(keys));
    if (!st)
        st = jr_int(r, img, "image", "width", &s->width, 1, IMAGE_MAX);
    if (!st)
        st = jr_int(r, img, "image", "height", &s->height, 1, IMAGE_MAX);
    if (!st)
        st = jr_int(r, img, "image", "spp", &s->spp, 1, SPP_MAX);
    double exposure = s->exposure;
    if (!st)
        st = jr_double(r, img, "image", "exposure", &exposure, scene_key_exposure);
    int view = (int)s->view;
    if (!st)
        st = jr_enum(r, img, "image", "view", views, COUNT(views), &view);
    scene_site site = {r->ctx, r, "image"};
    if (!st)
        st = scene_set_view(&site, s, exposure, view);
    if (st)
        return st;
    /* The float RGB image a render needs must fit in what the library may
     * allocate (WISP_MAX_ALLOC / physical memory). */
    size_t bytes;
    if (!wisp_mul3_size((size_t)s->width, (size_t)s->height, 3 * sizeof(float), &bytes) ||
        bytes > wisp_alloc_limit())
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, "image",
                     "%dx%d needs %.1f MiB for its pixels, more than the %.1f MiB this machine allows "
                     "(physical memory or WISP_MAX_ALLOC)",
                     s->width, s->height, (double)s->width * s->height * 12.0 / 1048576.0,
                     (double)wisp_alloc_limit() / 1048576.0);
    return WISP_STATUS_OK;
}

/* Union of the volumes' world bounds, or [-1,1]^3 when there are none. */
static aabb volumes_union(const wisp_scene *s)
{
    aabb u = {v3(-1, -1, -1), v3(1, 1, 1)};
    for (size_t i = 0; i < s->volume_count; i++) {
        double mn[3], mx[3];
        volume_get_world_bounds(s->volumes[i].volume, mn, mx);
        aabb b = {v3_from_d(mn), v3_from_d(mx)};
        if (i == 0)
            u = b;
        else {
            u.min = v3_min(u.min, b.min);
            u.max = v3_max(u.max, b.max);
        }
    }
    return u;
}

static wisp_status read_camera(const json_reader *r, const cJSON *cam, wisp_scene *s)
{
    static const char *const keys[] = {"type", "position", "look_at", "up", "fov", "width"};
    static const char *const types[] = {"perspective", "orthographic"};
    scene_camera *c = &s->camera;
    int have_pos = 0, have_look = 0, have_width = 0;
    wisp_status st = WISP_STATUS_OK;
    if (cam) {
        int type = 0;
        st = jr_check_object(r, cam, "camera", keys, COUNT(keys));
        if (!st)
            st = jr_enum(r, cam, "camera", "type", types, COUNT(types), &type);
        if (st)
            return st;
        c->type = type ? CAMERA_ORTHOGRAPHIC : CAMERA_PERSPECTIVE;
        if (c->type == CAMERA_PERSPECTIVE && jr_get(cam, "width"))
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, "camera.width",
                         "only an orthographic camera has a width; a perspective camera takes \"fov\"");
        if (c->type == CAMERA_ORTHOGRAPHIC && jr_get(cam, "fov"))
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, "camera.fov",
                         "only a perspective camera has a fov; an orthographic camera takes \"width\" (metres)");
        have_width = jr_get(cam, "width") != NULL;
        st = jr_vec(r, cam, "camera", "position", &c->position, &have_pos);
        if (!st)
            st = jr_vec(r, cam, "camera", "look_at", &c->look_at, &have_look);
        if (!st)
            st = jr_vec(r, cam, "camera", "up", &c->up, NULL);
        if (!st)
            st = jr_float(r, cam, "camera", "fov", &c->fov,
                          (jr_range){0, 180, 1, 1, "the horizontal angle in degrees, strictly between 0 and 180"});
        if (!st)
            st = jr_float(r, cam, "camera", "width", &c->width, (jr_range){0, JR_NUM_MAX, 1, 0, "metres"});
        if (st)
            return st;
        if (!(v3_len(c->up) > 0))
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, "camera.up", "is the zero vector");
    }

    /* Defaults that frame the volumes: the bounding sphere of their union
     * fits the narrower of the horizontal and vertical angles, with 15%
     * margin, seen from scene_default_view_direction(). */
    aabb u = volumes_union(s);
    vec3 centre = v3_scale(v3_add(u.min, u.max), 0.5f);
    float radius = 0.5f * v3_len(v3_sub(u.max, u.min));
    if (!have_look)
        c->look_at = centre;
    if (!have_pos) {
        float dist;
        if (c->type == CAMERA_PERSPECTIVE) {
            double hx = c->fov * 0.5 * 3.14159265358979323846 / 180.0;
            double hy = atan(tan(hx) * s->height / s->width);
            double h = hx < hy ? hx : hy;
            dist = (float)(1.15 * radius / sin(h));
        } else {
            dist = 3.0f * radius;
        }
        c->position = v3_madd(c->look_at, scene_default_view_direction(), -dist);
    }
    if (c->type == CAMERA_ORTHOGRAPHIC && !have_width) {
        float aspect = (float)s->width / (float)s->height;
        c->width = 2.3f * radius * (aspect > 1.0f ? aspect : 1.0f);
    }

    vec3 dir = v3_sub(c->look_at, c->position);
    float dl = v3_len(dir), ul = v3_len(c->up);
    if (!(dl > 0))
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, "camera.look_at",
                     "is the camera's position [%g, %g, %g]; the camera needs a direction to look in",
                     c->position.x, c->position.y, c->position.z);
    if (!(v3_len(v3_cross(v3_scale(dir, 1.0f / dl), v3_scale(c->up, 1.0f / ul))) > 1e-4f))
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, "camera.up",
                     "the camera looks along its up vector [%g, %g, %g] (from [%g, %g, %g] to [%g, %g, %g]), "
                     "so the image has no up; choose an up that is not parallel to the view",
                     c->up.x, c->up.y, c->up.z, c->position.x, c->position.y, c->position.z, c->look_at.x,
                     c->look_at.y, c->look_at.z);
    return WISP_STATUS_OK;
}

/* ------------------------------------------------------------------------ */
/* Background, ambient, lights                                               */
/* ------------------------------------------------------------------------ */

static wisp_status read_sky(const json_reader *r, const cJSON *sky, const char *path, wisp_scene *s)
{
    static const char *const keys[] = {"texture", "seed", "coverage", "sharpness", "frequency",
                                       "terms", "sky", "cloud", "scale", "form"};
    static const char *const textures[] = {"gardner"};
    static const char *const forms[] = {"periodic", "peachey"};
    wisp_gardner_desc gd = s->background.sky, *g = &gd;
    double scale = s->background.sky_scale;
    int tex = 0;
    double seed = g->seed;
    vec3 skyc = v3(g->sky[0], g->sky[1], g->sky[2]), cloud = v3(g->cloud[0], g->cloud[1], g->cloud[2]);
    wisp_status st = jr_check_object(r, sky, path, keys, COUNT(keys));
    if (!st)
        st = jr_enum(r, sky, path, "texture", textures, COUNT(textures), &tex);
    if (!st)
        st = jr_enum(r, sky, path, "form", forms, COUNT(forms), &g->form);
    if (!st && jr_get(sky, "seed")) {
        char p[JR_PATH_MAX];
        jr_path_key(p, path, "seed");
        st = jr_int_value(r, jr_get(sky, "seed"), p, scene_key_seed.lo, scene_key_seed.hi, &seed);
    }
    if (!st)
        st = jr_float(r, sky, path, "coverage", &g->coverage, scene_key_sky_coverage);
    if (!st)
        st = jr_float(r, sky, path, "sharpness", &g->sharpness, scene_key_sky_coverage);
    if (!st)
        st = jr_float(r, sky, path, "frequency", &g->frequency, scene_key_sky_frequency);
    if (!st)
        st = jr_int(r, sky, path, "terms", &g->terms, (int)scene_key_sky_terms.lo,
                    (int)scene_key_sky_terms.hi);
    if (!st)
        st = jr_color(r, sky, path, "sky", &skyc);
    if (!st)
        st = jr_color(r, sky, path, "cloud", &cloud);
    if (!st)
        st = jr_double(r, sky, path, "scale", &scale, scene_key_sky_scale);
    if (st)
        return st;
    g->seed = (uint32_t)seed;
    g->sky[0] = skyc.x, g->sky[1] = skyc.y, g->sky[2] = skyc.z;
    g->cloud[0] = cloud.x, g->cloud[1] = cloud.y, g->cloud[2] = cloud.z;
    scene_site site = {r->ctx, r, path};
    if (!(st = scene_set_sky(&site, s, g)))
        st = scene_set_sky_scale(&site, s, scale);
    return st;
}

static wisp_status read_background(const json_reader *r, const cJSON *bg, wisp_scene *s)
{
    static const char *const keys[] = {"sky", "color"};
    if (!bg)
        return WISP_STATUS_OK;
    if (!cJSON_IsObject(bg)) {
        if (!cJSON_IsArray(bg) && !cJSON_IsNumber(bg))
            return jr_type_error(r, "background", "a colour [r, g, b] or an object {\"sky\": {...}}", bg);
        return jr_color_value(r, bg, "background", &s->background.color);
    }
    wisp_status st = jr_check_object(r, bg, "background", keys, COUNT(keys));
    if (st)
        return st;
    if (!jr_get(bg, "sky"))
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, "background",
                     "an object background needs \"sky\" (for a plain colour write [r, g, b])");
    st = jr_color(r, bg, "background", "color", &s->background.color);
    if (!st)
        st = read_sky(r, jr_get(bg, "sky"), "background.sky", s);
    return st;
}

static wisp_status read_light(const json_reader *r, const cJSON *jl, const char *path, scene_light *l)
{
    static const char *const keys[] = {"type", "direction", "position", "color", "fade_distance",
                                       "fade_power", "angle"};
    static const char *const types[] = {"directional", "point"};
    scene_light_default(l);
    int type = 0;
    wisp_status st = jr_check_object(r, jl, path, keys, COUNT(keys));
    if (!st)
        st = jr_enum(r, jl, path, "type", types, COUNT(types), &type);
    if (st)
        return st;
    l->type = type ? LIGHT_POINT : LIGHT_DIRECTIONAL;
    char p[JR_PATH_MAX];
    if (l->type == LIGHT_DIRECTIONAL) {
        static const char *const point_only[] = {"position", "fade_distance", "fade_power"};
        if (!st)
            st = jr_float(r, jl, path, "angle", &l->angle,
                          (jr_range){0, 180, 0, 1, "the sun's angular diameter, degrees"});
        if (st)
            return st;
        for (size_t i = 0; i < COUNT(point_only); i++)
            if (jr_get(jl, point_only[i])) {
                jr_path_key(p, path, point_only[i]);
                return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                             "a directional light has no %s (it is infinitely far; give \"direction\", "
                             "the way its light travels, or make it \"type\": \"point\")",
                             point_only[i]);
            }
        st = jr_direction(r, jl, path, "direction", &l->direction);
    } else {
        if (jr_get(jl, "direction") || jr_get(jl, "angle")) {
            jr_path_key(p, path, jr_get(jl, "direction") ? "direction" : "angle");
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                         "a point light shines every way and has no direction; give its \"position\"");
        }
        if (!jr_get(jl, "position"))
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "a point light needs a \"position\"");
        st = jr_vec(r, jl, path, "position", &l->position, NULL);
        if (!st)
            st = jr_float(r, jl, path, "fade_distance", &l->fade_distance,
                          (jr_range){0, JR_NUM_MAX, 0, 0, "metres; 0 means no fade"});
        if (!st)
            st = jr_float(r, jl, path, "fade_power", &l->fade_power, (jr_range){0, 100, 1, 0, NULL});
    }
    if (!st)
        st = jr_color(r, jl, path, "color", &l->color);
    return st;
}

static wisp_status read_lights(const json_reader *r, const cJSON *jls, wisp_scene *s)
{
    if (!jls) {
        /* No "lights" key: the default sun.  "lights": [] means darkness. */
        s->lights = malloc(sizeof *s->lights);
        if (!s->lights)
            return jr_fail(r, WISP_STATUS_OUT_OF_MEMORY, "lights", "out of memory");
        scene_light_default(&s->lights[0]);
        s->light_count = 1;
        return WISP_STATUS_OK;
    }
    wisp_status st = jr_need_array(r, jls, "lights", "light objects");
    if (st)
        return st;
    size_t n = (size_t)cJSON_GetArraySize(jls);
    if (n) {
        s->lights = calloc(n, sizeof *s->lights);
        if (!s->lights)
            return jr_fail(r, WISP_STATUS_OUT_OF_MEMORY, "lights", "out of memory");
    }
    size_t i = 0;
    for (const cJSON *c = jls->child; c; c = c->next, i++) {
        char p[JR_PATH_MAX];
        jr_path_index(p, "lights", i);
        if ((st = read_light(r, c, p, &s->lights[i])))
            return st;
        s->light_count = i + 1;
    }
    return WISP_STATUS_OK;
}

/* ------------------------------------------------------------------------ */
/* Solids                                                                    */
/* ------------------------------------------------------------------------ */

static void put3(double d[3], vec3 v)
{
    d[0] = v.x;
    d[1] = v.y;
    d[2] = v.z;
}

/* A colour key into a double[3] (jr_color reads floats, which the
 * builder's cast back to float keeps exactly). */
static wisp_status rd_color(const json_reader *r, const cJSON *obj, const char *path, const char *key,
                            double dst[3])
{
    vec3 c = v3_from_d(dst);
    wisp_status st = jr_color(r, obj, path, key, &c);
    if (!st)
        put3(dst, c);
    return st;
}

static wisp_status read_material(const json_reader *r, const cJSON *jm, const char *path, wisp_solid_desc *d)
{
    static const char *const keys[] = {"color", "ambient", "diffuse", "phong", "phong_size"};
    static const char *const tkeys[] = {"texture", "color1", "color2", "size"};
    static const char *const textures[] = {"checker"};
    wisp_status st = jr_check_object(r, jm, path, keys, COUNT(keys));
    if (st)
        return st;
    const cJSON *col = jr_get(jm, "color");
    char p[JR_PATH_MAX];
    jr_path_key(p, path, "color");
    if (cJSON_IsObject(col)) {
        int tex = 0;
        st = jr_check_object(r, col, p, tkeys, COUNT(tkeys));
        if (!st && !jr_get(col, "texture"))
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                         "a textured colour needs \"texture\": \"checker\" (or write a colour [r, g, b])");
        if (!st)
            st = jr_enum(r, col, p, "texture", textures, COUNT(textures), &tex);
        if (!st)
            st = rd_color(r, col, p, "color1", d->color1);
        if (!st)
            st = rd_color(r, col, p, "color2", d->color2);
        if (!st)
            st = jr_double(r, col, p, "size", &d->checker_size, scene_key_checker_size);
        if (st)
            return st;
        d->checker = 1;
    } else if (col) {
        vec3 c;
        if ((st = jr_color_value(r, col, p, &c)))
            return st;
        put3(d->color, c);
        d->checker = 0;
    }
    st = jr_double(r, jm, path, "ambient", &d->ambient, scene_key_finish);
    if (!st)
        st = jr_double(r, jm, path, "diffuse", &d->diffuse, scene_key_finish);
    if (!st)
        st = jr_double(r, jm, path, "phong", &d->phong, scene_key_finish);
    if (!st)
        st = jr_double(r, jm, path, "phong_size", &d->phong_size, scene_key_phong_size);
    return st;
}

/* One solid: its keys' types and ranges here, then the builder's
 * scene_add_solid, which checks the rest (a box's min below its max, a
 * cylinder's length, a direction's length) and appends it. */
static wisp_status read_solid(const json_reader *r, const cJSON *js, const char *path, wisp_scene *s)
{
    static const char *const types[] = {"plane", "sphere", "box", "cylinder", "disc"};
    static const char *const kplane[] = {"type", "normal", "offset", "material"};
    static const char *const ksphere[] = {"type", "center", "radius", "material"};
    static const char *const kbox[] = {"type", "min", "max", "material"};
    static const char *const kcyl[] = {"type", "base", "cap", "radius", "material"};
    static const char *const kdisc[] = {"type", "center", "normal", "radius", "material"};
    static const char *const *const kinds[] = {kplane, ksphere, kbox, kcyl, kdisc};
    static const size_t nkinds[] = {COUNT(kplane), COUNT(ksphere), COUNT(kbox), COUNT(kcyl), COUNT(kdisc)};
    char p[JR_PATH_MAX];
    if (!cJSON_IsObject(js))
        return jr_type_error(r, path, "a solid object {\"type\": ...}", js);
    const cJSON *jt = jr_get(js, "type");
    if (!jt) {
        char list[128];
        jr_join(types, COUNT(types), list, sizeof list);
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "a solid needs a \"type\": one of %s", list);
    }
    int type;
    jr_path_key(p, path, "type");
    wisp_status st = jr_enum_value(r, jt, p, types, COUNT(types), &type);
    if (!st)
        st = jr_check_object(r, js, path, kinds[type], nkinds[type]);
    if (st)
        return st;
    wisp_solid_desc d;
    scene_build_solid_default(&d);
    d.type = type;
    switch ((solid_type)type) {
    case SOLID_PLANE:
        st = jr_vecd(r, js, path, "normal", d.normal, NULL);
        if (!st)
            st = jr_double(r, js, path, "offset", &d.offset, scene_key_solid_offset);
        break;
    case SOLID_SPHERE:
        st = jr_vecd(r, js, path, "center", d.center, NULL);
        if (!st)
            st = jr_double(r, js, path, "radius", &d.radius, scene_key_solid_radius);
        break;
    case SOLID_BOX:
        st = jr_vecd(r, js, path, "min", d.min, NULL);
        if (!st)
            st = jr_vecd(r, js, path, "max", d.max, NULL);
        break;
    case SOLID_CYLINDER:
        st = jr_vecd(r, js, path, "base", d.base, NULL);
        if (!st)
            st = jr_vecd(r, js, path, "cap", d.cap, NULL);
        if (!st)
            st = jr_double(r, js, path, "radius", &d.radius, scene_key_solid_radius);
        break;
    case SOLID_DISC:
        st = jr_vecd(r, js, path, "center", d.center, NULL);
        if (!st)
            st = jr_vecd(r, js, path, "normal", d.normal, NULL);
        if (!st)
            st = jr_double(r, js, path, "radius", &d.radius, scene_key_solid_radius);
        break;
    }
    if (!st && jr_get(js, "material")) {
        jr_path_key(p, path, "material");
        st = read_material(r, jr_get(js, "material"), p, &d);
    }
    scene_site site = {r->ctx, r, path};
    if (!st)
        st = scene_add_solid(&site, s, &d);
    return st;
}

static wisp_status read_solids(const json_reader *r, const cJSON *jss, wisp_scene *s)
{
    if (!jss)
        return WISP_STATUS_OK;
    wisp_status st = jr_need_array(r, jss, "solids", "solid objects");
    if (st)
        return st;
    size_t i = 0;
    for (const cJSON *c = jss->child; c; c = c->next, i++) {
        char p[JR_PATH_MAX];
        jr_path_index(p, "solids", i);
        if ((st = read_solid(r, c, p, s)))
            return st;
    }
    return WISP_STATUS_OK;
}

/* ------------------------------------------------------------------------ */
/* March settings                                                            */
/* ------------------------------------------------------------------------ */

/* A step: a length in metres > 0, or "auto" (stored as 0). */
static wisp_status rd_step(const json_reader *r, const cJSON *obj, const char *key, double *dst)
{
    const cJSON *it = jr_get(obj, key);
    if (!it)
        return WISP_STATUS_OK;
    char p[JR_PATH_MAX];
    jr_path_key(p, "march", key);
    if (cJSON_IsString(it)) {
        if (strcmp(it->valuestring, "auto"))
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                         "expected a length in metres or \"auto\", got \"%.40s\"", it->valuestring);
        *dst = 0;
        return WISP_STATUS_OK;
    }
    if (!cJSON_IsNumber(it))
        return jr_type_error(r, p, "a length in metres or \"auto\"", it);
    return jr_double(r, obj, "march", key, dst, scene_key_step);
}

/* The density cache: "auto" (0), "off" (-1) or voxels along the longest
 * side of each volume's bounds. */
static wisp_status rd_cache(const json_reader *r, const cJSON *obj, int *dst)
{
    const cJSON *it = jr_get(obj, "cache");
    if (!it)
        return WISP_STATUS_OK;
    char p[JR_PATH_MAX];
    jr_path_key(p, "march", "cache");
    if (cJSON_IsString(it)) {
        if (!strcmp(it->valuestring, "auto"))
            *dst = 0;
        else if (!strcmp(it->valuestring, "off"))
            *dst = -1;
        else
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                           "expected \"auto\", \"off\" or a resolution, got \"%.40s\"",
                           it->valuestring);
        return WISP_STATUS_OK;
    }
    if (!cJSON_IsNumber(it))
        return jr_type_error(r, p, "\"auto\", \"off\" or a resolution (voxels)", it);
    return jr_int(r, obj, "march", "cache", dst, (int)scene_key_cache.lo, (int)scene_key_cache.hi);
}

static wisp_status read_march(const json_reader *r, const cJSON *jm, wisp_scene *s)
{
    static const char *const keys[] = {"integrator", "step", "shadow_step", "shadows", "table_res",
                                       "termination", "jitter", "skip", "cache", "pov37",
                                       "max_bounces", "seed", "multiple_scattering",
                                       "noise_target"};
    static const char *const pkeys[] = {"intervals", "samples", "aa_level", "aa_threshold",
                                        "multiple_scattering"};
    /* in the order of wisp_integrator */
    static const char *const integrators[] = {"exact", "pov37", "path"};
    static const char *const shadows[] = {"rays", "none", "table"};
    if (!jm)
        return WISP_STATUS_OK;
    wisp_march_desc d;
    scene_march_desc_of(&s->march, &d);
    int integ = (int)d.integrator;
    wisp_status st = jr_check_object(r, jm, "march", keys, COUNT(keys));
    if (!st)
        st = jr_enum(r, jm, "march", "integrator", integrators, COUNT(integrators), &integ);
    if (!st)
        st = rd_step(r, jm, "step", &d.step);
    if (!st)
        st = rd_step(r, jm, "shadow_step", &d.shadow_step);
    if (!st)
        st = jr_enum(r, jm, "march", "shadows", shadows, COUNT(shadows), &d.shadows);
    if (!st)
        st = jr_int(r, jm, "march", "table_res", &d.table_res, (int)scene_key_table_res.lo,
                    (int)scene_key_table_res.hi);
    if (!st)
        st = jr_double(r, jm, "march", "termination", &d.termination, scene_key_termination);
    if (!st)
        st = jr_bool(r, jm, "march", "jitter", &d.jitter);
    if (!st)
        st = jr_bool(r, jm, "march", "skip", &d.skip);
    if (!st)
        st = rd_cache(r, jm, &d.cache);
    if (!st)
        st = jr_int(r, jm, "march", "max_bounces", &d.max_bounces, (int)scene_key_max_bounces.lo,
                    (int)scene_key_max_bounces.hi);
    if (!st && jr_get(jm, "seed")) {
        double seed;
        st = jr_int_value(r, jr_get(jm, "seed"), "march.seed", scene_key_seed.lo, scene_key_seed.hi,
                          &seed);
        if (!st)
            d.seed = (uint32_t)seed;
    }
    if (!st)
        st = jr_double(r, jm, "march", "noise_target", &d.noise_target, scene_key_noise_target);
    /* multiple_scattering: true, false, or {"res": R, "paths": N} */
    const cJSON *jo = jr_get(jm, "multiple_scattering");
    if (!st && jo) {
        const char *op = "march.multiple_scattering";
        if (cJSON_IsBool(jo)) {
            d.multiple_scattering_res = cJSON_IsTrue(jo) ? -1 : 0;
        } else if (cJSON_IsObject(jo)) {
            static const char *const okeys[] = {"res", "paths"};
            d.multiple_scattering_res = -1;
            st = jr_check_object(r, jo, op, okeys, COUNT(okeys));
            if (!st)
                st = jr_int(r, jo, op, "res", &d.multiple_scattering_res, (int)scene_key_ms_res.lo,
                            (int)scene_key_ms_res.hi);
            if (!st)
                st = jr_int(r, jo, op, "paths", &d.multiple_scattering_paths,
                            (int)scene_key_ms_paths.lo, (int)scene_key_ms_paths.hi);
        } else {
            st = jr_type_error(r, op, "true, false or {\"res\": ..., \"paths\": ...}", jo);
        }
    }
    const cJSON *jp = jr_get(jm, "pov37");
    if (!st && jp) {
        const char *pp = "march.pov37";
        st = jr_check_object(r, jp, pp, pkeys, COUNT(pkeys));
        if (!st)
            st = jr_int(r, jp, pp, "intervals", &d.pov37.intervals,
                        (int)scene_key_pov37_intervals.lo, (int)scene_key_pov37_intervals.hi);
        if (!st)
            st = jr_int(r, jp, pp, "samples", &d.pov37.samples, (int)scene_key_pov37_samples.lo,
                        (int)scene_key_pov37_samples.hi);
        if (!st)
            st = jr_int(r, jp, pp, "aa_level", &d.pov37.aa_level, (int)scene_key_pov37_aa_level.lo,
                        (int)scene_key_pov37_aa_level.hi);
        if (!st)
            st = jr_double(r, jp, pp, "aa_threshold", &d.pov37.aa_threshold,
                           scene_key_pov37_aa_threshold);
        if (!st)
            st = jr_bool(r, jp, pp, "multiple_scattering", &d.pov37.multiple_scattering);
    }
    if (st)
        return st;
    d.integrator = (wisp_integrator)integ;
    scene_site site = {r->ctx, r, "march"};
    return scene_set_march(&site, s, &d);
}

/* ------------------------------------------------------------------------ */
/* The file                                                                  */
/* ------------------------------------------------------------------------ */

wisp_status scene_json_parse(wisp_context *ctx, const char *json, size_t len, const char *base_dir,
                             const char *name, const char *source_path, wisp_scene **out)
{
    return scene_json_parse_frame(ctx, json, len, base_dir, name, source_path, -1, out);
}

wisp_status scene_json_parse_frame(wisp_context *ctx, const char *json, size_t len, const char *base_dir,
                                   const char *name, const char *source_path, long frame, wisp_scene **out)
{
    static const char *const keys[] = {"camera", "image",  "background", "ambient",  "sky_light",
                                       "lights", "solids", "volumes",    "march"};
    json_reader rd = {ctx, name, base_dir ? base_dir : ".", NULL, 0, frame};
    const json_reader *r = &rd;
    *out = NULL;
    /* A UTF-8 byte-order mark is harmless; some editors write one. */
    if (len >= 3 && !memcmp(json, "\xEF\xBB\xBF", 3)) {
        json += 3;
        len -= 3;
    }
    rd.text = json;
    rd.text_len = len;
    if (memchr(json, '\0', len))
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: contains a NUL byte; a scene file is JSON text", name);
    char deep[JR_PATH_MAX];
    size_t where = 0;
    if (json_too_deep(json, len, SCENE_DEPTH_MAX, deep, &where)) {
        int line, col;
        json_line_col(json, where, &line, &col);
        return wisp_fail(ctx, WISP_STATUS_PARSE,
                         "%s:%d:%d: %s%snested deeper than %d levels; a scene file needs about 6", name, line,
                         col, deep, *deep ? ": " : "", SCENE_DEPTH_MAX);
    }
    size_t first = 0;
    while (first < len && isspace((unsigned char)json[first]))
        first++;
    if (first == len)
        return wisp_fail(ctx, WISP_STATUS_PARSE,
                         "%s: the file is empty; the smallest scene is {\"volumes\": [{\"model\": \"cloud\"}]}",
                         name);
    const char *end = NULL;
    /* cJSON records its last error position in a process-wide variable; the
     * lock keeps loads on different threads (distinct contexts) from racing
     * on it.  The position used here comes from return_parse_end instead. */
    pthread_mutex_lock(&cjson_lock);
    cJSON *root = cJSON_ParseWithLengthOpts(json, len, &end, 0);
    pthread_mutex_unlock(&cjson_lock);
    if (!root)
        return json_syntax_error(r, json, len, end);
    /* Anything after the top-level value other than white space is junk. */
    size_t pos = end ? (size_t)(end - json) : len;
    while (pos < len && isspace((unsigned char)json[pos]))
        pos++;
    wisp_status st = WISP_STATUS_OK;
    if (pos < len)
        st = json_syntax_error(r, json, len, json + pos);
    else if (!cJSON_IsObject(root))
        st = jr_type_error(r, "", "a scene object {...} at the top level", root);
    else
        st = jr_check_object(r, root, "", keys, COUNT(keys));
    wisp_scene *s = NULL;
    if (!st) {
        s = calloc(1, sizeof *s);
        if (!s)
            st = wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory", name);
    }
    if (!st) {
        s->ctx = ctx;
        scene_init_defaults(s);
        if ((source_path && !(s->source_path = strdup(source_path))) || !(s->base_dir = strdup(rd.base_dir)))
            st = wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory", name);
    }
    /* Image before camera (the framing needs the aspect), volumes before
     * camera (it frames them). */
    if (!st)
        st = read_image(r, jr_get(root, "image"), s);
    if (!st)
        st = scene_json_read_volumes(r, jr_get(root, "volumes"), s);
    if (!st)
        st = read_camera(r, jr_get(root, "camera"), s);
    if (!st)
        st = read_background(r, jr_get(root, "background"), s);
    if (!st)
        st = jr_color(r, root, "", "ambient", &s->ambient);
    if (!st)
        st = jr_bool(r, root, "", "sky_light", &s->sky_light);
    if (!st)
        st = read_lights(r, jr_get(root, "lights"), s);
    if (!st)
        st = read_solids(r, jr_get(root, "solids"), s);
    if (!st)
        st = read_march(r, jr_get(root, "march"), s);
    cJSON_Delete(root);
    if (st) {
        scene_destroy(s);
        return st;
    }
    wisp_clear_error(ctx);
    *out = s;
    return WISP_STATUS_OK;
}
