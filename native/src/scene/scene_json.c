/* scene_json.c: reads a scene file (JSON, with Debian's cJSON) into a
 * wisp_scene.  docs/scene-format.md is the contract; this file enforces it
 * strictly, because scene files travel between people: every unknown key,
 * wrong type, non-finite number and out-of-range value is an error whose one
 * line names the file, the JSON path and what is wrong, e.g.
 *   scene.json: volumes[0].params.octaves: 40 is above the maximum 16
 * Defaults come from scene.c (scene_init_defaults and friends) and, for
 * model parameters, from each model's parameter table; the typed, path-aware
 * reading of values is json_read.h. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "context.h"
#include "density.h"
#include "grid.h"
#include "json_read.h"
#include "model_lookup.h"
#include "scene.h"
#include "scene_generate.h"
#include "scene_json.h"
#include "scene_layer.h"
#include "scene_transform.h"
#include "shape.h"
#include "vdb_module.h"
#include "view.h"
#include "volume.h"

#define IMAGE_MAX 16384
#define SPP_MAX 4096
#define SCENE_DEPTH_MAX 32 /* JSON nesting; real scenes use about 6 */
#define VOLUMES_MAX 1024   /* each volume is marched by every ray */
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
    if (!st)
        st = jr_double(r, img, "image", "exposure", &s->exposure,
                       (jr_range){-VIEW_EXPOSURE_MAX, VIEW_EXPOSURE_MAX, 0, 0, "EV"});
    int view = (int)s->view;
    if (!st)
        st = jr_enum(r, img, "image", "view", views, COUNT(views), &view);
    s->view = (wisp_view)view;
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

static wisp_status read_sky(const json_reader *r, const cJSON *sky, const char *path, scene_background *b)
{
    static const char *const keys[] = {"texture", "seed", "coverage", "sharpness", "frequency",
                                       "terms", "sky", "cloud", "scale", "form"};
    static const char *const textures[] = {"gardner"};
    static const char *const forms[] = {"periodic", "peachey"};
    wisp_gardner_desc *g = &b->sky;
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
        st = jr_int_value(r, jr_get(sky, "seed"), p, 0, 4294967295.0, &seed);
    }
    if (!st)
        st = jr_float(r, sky, path, "coverage", &g->coverage, (jr_range){0, 1, 0, 0, NULL});
    if (!st)
        st = jr_float(r, sky, path, "sharpness", &g->sharpness, (jr_range){0, 1, 0, 0, NULL});
    if (!st)
        st = jr_float(r, sky, path, "frequency", &g->frequency, (jr_range){0, 1e6, 1, 0, "cycles across the sky"});
    if (!st)
        st = jr_int(r, sky, path, "terms", &g->terms, 1, 16);
    if (!st)
        st = jr_color(r, sky, path, "sky", &skyc);
    if (!st)
        st = jr_color(r, sky, path, "cloud", &cloud);
    if (!st)
        st = jr_float(r, sky, path, "scale", &b->sky_scale, (jr_range){0, JR_NUM_MAX, 1, 0, NULL});
    if (st)
        return st;
    g->seed = (uint32_t)seed;
    g->sky[0] = skyc.x, g->sky[1] = skyc.y, g->sky[2] = skyc.z;
    g->cloud[0] = cloud.x, g->cloud[1] = cloud.y, g->cloud[2] = cloud.z;
    b->type = BACKGROUND_SKY;
    return WISP_STATUS_OK;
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
        st = read_sky(r, jr_get(bg, "sky"), "background.sky", &s->background);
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

static wisp_status read_material(const json_reader *r, const cJSON *jm, const char *path, scene_material *m)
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
            st = jr_color(r, col, p, "color1", &m->color1);
        if (!st)
            st = jr_color(r, col, p, "color2", &m->color2);
        if (!st)
            st = jr_float(r, col, p, "size", &m->checker_size, (jr_range){0, JR_NUM_MAX, 1, 0, "metres per square"});
        if (st)
            return st;
        m->pigment = PIGMENT_CHECKER;
    } else if (col) {
        if ((st = jr_color_value(r, col, p, &m->color)))
            return st;
        m->pigment = PIGMENT_COLOR;
    }
    st = jr_float(r, jm, path, "ambient", &m->ambient, JR_NONNEG);
    if (!st)
        st = jr_float(r, jm, path, "diffuse", &m->diffuse, JR_NONNEG);
    if (!st)
        st = jr_float(r, jm, path, "phong", &m->phong, JR_NONNEG);
    if (!st)
        st = jr_float(r, jm, path, "phong_size", &m->phong_size, (jr_range){0, JR_NUM_MAX, 1, 0, NULL});
    return st;
}

static wisp_status read_solid(const json_reader *r, const cJSON *js, const char *path, scene_solid *o)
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
    memset(o, 0, sizeof *o);
    o->type = (solid_type)type;
    o->normal = v3(0, 0, 1);
    o->center = v3(0, 0, 0);
    o->radius = 1.0f;
    o->min = v3(-1, -1, -1);
    o->max = v3(1, 1, 1);
    o->base = v3(0, 0, 0);
    o->cap = v3(0, 0, 1);
    scene_material_default(&o->material);
    switch (o->type) {
    case SOLID_PLANE:
        st = jr_direction(r, js, path, "normal", &o->normal);
        if (!st)
            st = jr_float(r, js, path, "offset", &o->offset, JR_ANY);
        break;
    case SOLID_SPHERE:
        st = jr_vec(r, js, path, "center", &o->center, NULL);
        if (!st)
            st = jr_float(r, js, path, "radius", &o->radius, JR_POSITIVE);
        break;
    case SOLID_BOX:
        st = jr_vec(r, js, path, "min", &o->min, NULL);
        if (!st)
            st = jr_vec(r, js, path, "max", &o->max, NULL);
        for (int a = 0; !st && a < 3; a++)
            if (!(v3_get(o->min, a) < v3_get(o->max, a))) {
                jr_path_key(p, path, "max");
                st = jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "[%g, %g, %g] is not above min [%g, %g, %g] on %c",
                           o->max.x, o->max.y, o->max.z, o->min.x, o->min.y, o->min.z, "xyz"[a]);
            }
        break;
    case SOLID_CYLINDER:
        st = jr_vec(r, js, path, "base", &o->base, NULL);
        if (!st)
            st = jr_vec(r, js, path, "cap", &o->cap, NULL);
        if (!st)
            st = jr_float(r, js, path, "radius", &o->radius, JR_POSITIVE);
        if (!st && !(v3_len(v3_sub(o->cap, o->base)) > 0)) {
            jr_path_key(p, path, "cap");
            st = jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "is the same point as base; a cylinder needs a length");
        }
        break;
    case SOLID_DISC:
        st = jr_vec(r, js, path, "center", &o->center, NULL);
        if (!st)
            st = jr_direction(r, js, path, "normal", &o->normal);
        if (!st)
            st = jr_float(r, js, path, "radius", &o->radius, JR_POSITIVE);
        break;
    }
    if (!st && jr_get(js, "material")) {
        jr_path_key(p, path, "material");
        st = read_material(r, jr_get(js, "material"), p, &o->material);
    }
    return st;
}

static wisp_status read_solids(const json_reader *r, const cJSON *jss, wisp_scene *s)
{
    if (!jss)
        return WISP_STATUS_OK;
    wisp_status st = jr_need_array(r, jss, "solids", "solid objects");
    if (st)
        return st;
    size_t n = (size_t)cJSON_GetArraySize(jss);
    if (n && !(s->solids = calloc(n, sizeof *s->solids)))
        return jr_fail(r, WISP_STATUS_OUT_OF_MEMORY, "solids", "out of memory");
    size_t i = 0;
    for (const cJSON *c = jss->child; c; c = c->next, i++) {
        char p[JR_PATH_MAX];
        jr_path_index(p, "solids", i);
        if ((st = read_solid(r, c, p, &s->solids[i])))
            return st;
        s->solid_count = i + 1;
    }
    return WISP_STATUS_OK;
}

/* ------------------------------------------------------------------------ */
/* Volumes                                                                   */
/* ------------------------------------------------------------------------ */

/* The context's last message, copied out before a new one overwrites it. */
static void take_error(const json_reader *r, char *buf, size_t n)
{
    snprintf(buf, n, "%s", context_error(r->ctx));
}

static wisp_status lib_fail(const json_reader *r, wisp_status st, const char *path)
{
    char msg[WISP_ERROR_MAX];
    take_error(r, msg, sizeof msg);
    if (st == WISP_STATUS_IO)
        st = WISP_STATUS_INVALID_ARGUMENT; /* a file the scene names: the scene is wrong */
    return jr_fail(r, st, path, "%s", *msg ? msg : status_text(st));
}

static wisp_status read_params(const json_reader *r, const cJSON *jp, const char *path, wisp_volume *v,
                               const char *model)
{
    if (!cJSON_IsObject(jp))
        return jr_type_error(r, path, "an object of parameters {\"name\": value}", jp);
    size_t count = 0;
    model_lookup_param_count(model, &count);
    const char *names[DENSITY_MAX_PARAMS];
    wisp_param_info info[DENSITY_MAX_PARAMS];
    if (count > DENSITY_MAX_PARAMS)
        count = DENSITY_MAX_PARAMS;
    for (size_t i = 0; i < count; i++) {
        model_lookup_param_info(model, i, &info[i]);
        names[i] = info[i].name;
    }
    for (const cJSON *c = jp->child; c; c = c->next) {
        char p[JR_PATH_MAX];
        jr_path_key(p, path, c->string);
        for (const cJSON *d = jp->child; d != c; d = d->next)
            if (!strcmp(d->string, c->string))
                return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "the parameter appears twice");
        if (!strcmp(c->string, "comment") && cJSON_IsString(c))
            continue;
        size_t k = 0;
        while (k < count && strcmp(names[k], c->string))
            k++;
        if (k == count) {
            char sug[160], list[768];
            jr_suggest(c->string, names, count, sug, sizeof sug);
            /* A parameter of another model: say whose it is. */
            for (size_t mi = 0; !*sug && mi < density_model_count(); mi++) {
                const char *other = model_lookup_name(mi);
                size_t oc = 0;
                if (!strcmp(other, model) || model_lookup_param_count(other, &oc) != WISP_STATUS_OK)
                    continue;
                for (size_t i = 0; i < oc; i++) {
                    wisp_param_info oi;
                    if (model_lookup_param_info(other, i, &oi) == WISP_STATUS_OK && !strcmp(oi.name, c->string)) {
                        snprintf(sug, sizeof sug, " it belongs to the %s model;", other);
                        break;
                    }
                }
            }
            jr_join(names, count, list, sizeof list);
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                         "the %s model has no parameter \"%s\";%s its parameters: %s (see `wisp params %s`)",
                         model, c->string, sug, count ? list : "none", model);
        }
        const wisp_param_info *pi = &info[k];
        double val;
        wisp_status st;
        if (pi->type == WISP_PARAM_BOOL) {
            if (cJSON_IsBool(c))
                val = cJSON_IsTrue(c) ? 1 : 0;
            else if (cJSON_IsNumber(c) && (c->valuedouble == 0 || c->valuedouble == 1))
                val = c->valuedouble;
            else
                return jr_type_error(r, p, "true or false", c);
        } else if (pi->type == WISP_PARAM_ENUM && cJSON_IsString(c)) {
            /* a name of the row's choices (the integers stay accepted) */
            const char *choices[16];
            size_t nc = 0;
            while (nc < 16 && (choices[nc] = model_lookup_param_choice(model, k, nc)))
                nc++;
            int e = 0;
            if ((st = jr_enum_value(r, c, p, choices, nc, &e)))
                return st;
            val = e;
        } else {
            if (pi->type == WISP_PARAM_INT || pi->type == WISP_PARAM_ENUM) {
                if ((st = jr_number(r, c, p, &val)))
                    return st;
                if (val != floor(val)) {
                    char a[32];
                    return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "%s is not a whole number (%s is an integer)",
                                 jr_fmt_num(val, a), pi->name);
                }
            } else if ((st = jr_number(r, c, p, &val)))
                return st;
            char tail[96] = "";
            if (pi->unit && *pi->unit)
                snprintf(tail, sizeof tail, "%s", pi->unit);
            if ((st = jr_check_range(r, p, val, (jr_range){pi->min_value, pi->max_value, 0, 0, *tail ? tail : NULL})))
                return st;
        }
        if ((st = volume_set_param(v, pi->name, val)))
            return lib_fail(r, st, p);
    }
    return WISP_STATUS_OK;
}

/* Reads one primitive of a cloud's macro shape, its keys as its kind's row
 * names them (shape.h), and grows *extent by where its field reaches. */
static wisp_status read_primitive(const json_reader *r, const cJSON *jp, const char *path, wisp_primitive *pr,
                                  aabb *extent)
{
    const char *types[16], *keys[SHAPE_MAX_KEYS + 1] = {"type"};
    size_t ntypes = shape_kind_count < 16 ? shape_kind_count : 16;
    for (size_t i = 0; i < ntypes; i++)
        types[i] = shape_kinds[i]->name;
    char p[JR_PATH_MAX];
    if (!cJSON_IsObject(jp))
        return jr_type_error(r, path, "a primitive object {\"type\": ...}", jp);
    const cJSON *jt = jr_get(jp, "type");
    if (!jt) {
        char list[256];
        jr_join(types, ntypes, list, sizeof list);
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "a primitive needs a \"type\": one of %s", list);
    }
    int type;
    jr_path_key(p, path, "type");
    wisp_status st = jr_enum_value(r, jt, p, types, ntypes, &type);
    if (st)
        return st;
    const shape_kind *kind = shape_kinds[type];
    for (int i = 0; i < kind->nkeys; i++)
        keys[i + 1] = kind->keys[i].name;
    if ((st = jr_check_object(r, jp, path, keys, (size_t)kind->nkeys + 1)))
        return st;
    memset(pr, 0, sizeof *pr);
    pr->type = (wisp_primitive_type)type;
    for (int i = 0; !st && i < kind->nkeys; i++) {
        const shape_key *k = &kind->keys[i];
        double *dst = (double *)(void *)((char *)pr + k->offset);
        for (int a = 0; a < k->components; a++)
            dst[a] = k->def;
        jr_range rg = {k->min, k->max < JR_NUM_MAX ? k->max : JR_NUM_MAX, k->min_open, 0,
                       *k->unit ? k->unit : NULL};
        if (k->min == -INFINITY && k->max == INFINITY)
            rg = JR_ANY;
        if (k->components == 1) {
            st = jr_double(r, jp, path, k->name, dst, rg);
            continue;
        }
        int given = 0;
        st = jr_vecd(r, jp, path, k->name, dst, &given);
        jr_path_key(p, path, k->name);
        for (int a = 0; !st && given && a < 3 && !(k->min == -INFINITY && k->max == INFINITY); a++) {
            char q[JR_PATH_MAX];
            jr_path_index(q, p, (size_t)a);
            st = jr_check_range(r, q, dst[a], rg);
        }
    }
    if (st)
        return st;
    shape_prim sp = {.kind = kind, .strength = 1.0f};
    char why[256] = "";
    const char *key = NULL;
    if (!kind->prepare(pr, &sp, why, sizeof why, &key)) {
        if (key)
            jr_path_key(p, path, key);
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, key ? p : path, "%s", why);
    }
    double lo[3], hi[3];
    kind->extent(pr, lo, hi);
    aabb b = {v3_from_d(lo), v3_from_d(hi)};
    extent->min = v3_min(extent->min, b.min);
    extent->max = v3_max(extent->max, b.max);
    return WISP_STATUS_OK;
}

static int has_suffix(const char *s, const char *suf)
{
    size_t ls = strlen(s), lf = strlen(suf);
    if (ls < lf)
        return 0;
    for (size_t i = 0; i < lf; i++)
        if (tolower((unsigned char)s[ls - lf + i]) != suf[i])
            return 0;
    return 1;
}

/* Loads a grid volume's file; *gb gets a .vdb's own world bounds. */
/* Whether path's float grid named grid_name ("density" when NULL) is
 * there, alone of its name, not a level set, and has no active voxels;
 * then [gmin, gmax] is one voxel at the origin.  Anything else (a missing,
 * doubled or wrong-typed grid, an unreadable file) is left to
 * vdb_grid_read, which says what is wrong. */
static int vdb_grid_is_empty(wisp_context *ctx, const char *path, const char *grid_name,
                             double gmin[3], double gmax[3])
{
    wisp_vdb_grid_info info[64];
    size_t n = 0, named = 0, found = 0;
    if (vdb_grid_list(ctx, path, info, 64, &n) != WISP_STATUS_OK) {
        wisp_clear_error(ctx);
        return 0;
    }
    const char *want = grid_name ? grid_name : "density";
    for (size_t i = 0; i < n && i < 64; i++)
        if (!strcmp(info[i].name, want))
            named++, found = i;
    if (named != 1 || !info[found].empty || strcmp(info[found].value_type, "float") ||
        !strcmp(info[found].grid_class, "level set"))
        return 0;
    for (int a = 0; a < 3; a++) {
        double h = info[found].voxel_size[a] > 0.0 ? info[found].voxel_size[a] : 1.0;
        gmin[a] = -0.5 * h;
        gmax[a] = 0.5 * h;
    }
    return 1;
}

static wisp_status read_grid_file(const json_reader *r, const cJSON *jf, const char *path,
                                  const char *grid_name, int level_set_to_fog, wisp_volume *v,
                                  int *have_grid_bounds, double gmin[3], double gmax[3])
{
    if (!cJSON_IsString(jf) || !*jf->valuestring)
        return jr_type_error(r, path, "a file name (a .df3 or .vdb, relative to the scene's folder)", jf);
    const char *f = jf->valuestring;
    int df3 = has_suffix(f, ".df3"), vdb = has_suffix(f, ".vdb");
    if (!df3 && !vdb)
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path,
                     "\"%.200s\": the grid model reads .df3 or .vdb files", f);
    /* A sequence: the first run of '#' in the file's name is the frame
     * number, zero-padded to the run's width (cloud_####.vdb), when the
     * scene is loaded for a frame (wisp_scene_load_frame). */
    char framed[1024];
    const char *slash = strrchr(f, '/');
    const char *hash = r->frame >= 0 ? strchr(slash ? slash : f, '#') : NULL;
    if (hash) {
        size_t run = strspn(hash, "#");
        int n = snprintf(framed, sizeof framed, "%.*s%0*ld%s", (int)(hash - f), f, (int)run, r->frame, hash + run);
        if (n < 0 || (size_t)n >= sizeof framed)
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "\"%.200s\": the file name is too long", f);
        f = framed;
    }
    size_t need = strlen(r->base_dir) + strlen(f) + 2;
    char *full = malloc(need);
    if (!full)
        return jr_fail(r, WISP_STATUS_OUT_OF_MEMORY, path, "out of memory");
    if (f[0] == '/' || !strcmp(r->base_dir, "."))
        snprintf(full, need, "%s", f);
    else
        snprintf(full, need, "%s/%s", r->base_dir, f);
    wisp_status st = WISP_STATUS_OK;
    struct stat sb;
    if (stat(full, &sb) != 0) {
        int e = errno;
        st = jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "cannot open \"%.200s\" (%.300s): %s", f, full,
                   strerror(e));
    } else if (S_ISDIR(sb.st_mode)) {
        st = jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "\"%.300s\" is a folder, not a grid file", full);
    } else if (df3) {
        if ((st = volume_load_df3(v, full)))
            st = lib_fail(r, st, path);
    } else if (vdb_grid_is_empty(r->ctx, full, grid_name, gmin, gmax)) {
        /* A frame before anything was simulated (Mantaflow's first frames
         * hold empty grids): an empty volume, one zero voxel on the grid's
         * own voxel at the origin, so a sequence renders its background
         * there instead of refusing the frame. */
        const float zero = 0.0f;
        if ((st = volume_set_grid(v, 1, 1, 1, &zero)))
            st = lib_fail(r, st, path);
        *have_grid_bounds = 1;
    } else {
        wisp_grid *g = NULL;
        wisp_vdb_read_options o = {sizeof o, grid_name, level_set_to_fog};
        st = vdb_grid_read(r->ctx, full, &o, &g);
        if (!st) {
            st = volume_set_grid_from(v, g);
            double gm[16];
            memcpy(gm, g->xform, sizeof gm);
            if (!st && g->has_xform) /* a rotated .vdb: its bounds are in its own frame */
                st = volume_set_transform(v, gm);
            memcpy(gmin, g->min, sizeof g->min);
            memcpy(gmax, g->max, sizeof g->max);
            *have_grid_bounds = 1;
        }
        if (st)
            st = lib_fail(r, st, path);
        grid_destroy(g);
    }
    free(full);
    return st;
}

static int valid_name_char(char c)
{
    return isalnum((unsigned char)c) || c == '_' || c == '-' || c == '.';
}

static wisp_status read_name(const json_reader *r, const cJSON *jv, const char *path, const wisp_scene *s,
                             size_t index, char name[SCENE_NAME_MAX])
{
    const cJSON *jn = jr_get(jv, "name");
    char p[JR_PATH_MAX];
    jr_path_key(p, path, "name");
    if (!jn) {
        snprintf(name, SCENE_NAME_MAX, "volume%zu", index);
    } else {
        if (!cJSON_IsString(jn))
            return jr_type_error(r, p, "a string", jn);
        const char *n = jn->valuestring;
        size_t len = strlen(n);
        if (len == 0 || len >= SCENE_NAME_MAX)
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "a name needs 1 to %d characters (got %zu)",
                         SCENE_NAME_MAX - 1, len);
        for (size_t i = 0; i < len; i++)
            if (!valid_name_char(n[i]) || (i == 0 && n[i] == '.'))
                return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                             "\"%s\": names may use letters, digits, '_', '-' and '.' (not first), as they "
                             "become parts of file names",
                             n);
        memcpy(name, n, len + 1);
    }
    for (size_t i = 0; i < index; i++)
        if (!strcmp(s->volumes[i].name, name))
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, jn ? p : path,
                         "the name \"%s\" is already used by volumes[%zu]; volume names must be unique", name, i);
    return WISP_STATUS_OK;
}

/* "phase": a kind's name, or {"type": name, <the kind's parameters>}, all
 * from the phase table (phase.h). */
static wisp_status read_phase(const json_reader *r, const cJSON *jp, const char *p, phase_fn *out)
{
    const char *names[16];
    size_t nk = phase_kind_count < 16 ? phase_kind_count : 16;
    for (size_t i = 0; i < nk; i++)
        names[i] = phase_kinds[i]->name;
    int type = 0;
    wisp_status st;
    if (cJSON_IsString(jp)) {
        st = jr_enum_value(r, jp, p, names, nk, &type);
        if (st)
            return st;
        phase_init(out, phase_kinds[type]);
        phase_prepare(out);
        return WISP_STATUS_OK;
    }
    if (!cJSON_IsObject(jp))
        return jr_type_error(r, p, "a phase object {\"type\": ..., ...} or a phase name", jp);
    st = jr_enum(r, jp, p, "type", names, nk, &type);
    if (st)
        return st;
    const phase_kind *k = phase_kinds[type];
    for (const cJSON *it = jp->child; it; it = it->next) {
        if (!it->string || !strcmp(it->string, "type"))
            continue;
        int known = 0;
        for (int i = 0; i < k->nparams && !known; i++)
            known = !strcmp(it->string, k->params[i].name);
        if (known)
            continue;
        char q[JR_PATH_MAX], list[256] = "";
        jr_path_key(q, p, it->string);
        for (int i = 0; i < k->nparams; i++)
            snprintf(list + strlen(list), sizeof list - strlen(list), "%s\"%s\"", i ? ", " : "",
                     k->params[i].name);
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, q, "the \"%s\" phase (%s) has %s%s", k->name,
                       k->title, k->nparams ? "the parameters " : "no parameters", list);
    }
    phase_init(out, k);
    for (int i = 0; i < k->nparams && !st; i++) {
        const phase_param *pr = &k->params[i];
        st = jr_float(r, jp, p, pr->name, &out->p[i],
                      (jr_range){pr->min, pr->max, pr->min_open, pr->max_open, pr->help});
    }
    if (!st)
        phase_prepare(out);
    return st;
}

static wisp_status read_optics(const json_reader *r, const cJSON *jo, const char *path, scene_optics *o)
{
    static const char *const keys[] = {"absorption", "scattering", "emission", "extinction", "phase"};
    wisp_status st = jr_check_object(r, jo, path, keys, COUNT(keys));
    if (!st)
        st = jr_color(r, jo, path, "absorption", &o->absorption);
    if (!st)
        st = jr_color(r, jo, path, "scattering", &o->scattering);
    if (!st)
        st = jr_color(r, jo, path, "emission", &o->emission);
    if (!st)
        st = jr_float(r, jo, path, "extinction", &o->extinction, JR_NONNEG);
    if (st)
        return st;
    const cJSON *jp = jr_get(jo, "phase");
    if (!jp)
        return WISP_STATUS_OK;
    char p[JR_PATH_MAX];
    jr_path_key(p, path, "phase");
    return read_phase(r, jp, p, &o->phase);
}

/* "emission_grid": fire, a second grid of the volume's .vdb that emits
 * (emitter.h): {"grid": name, "mode": "blackbody" | "color", then
 * "temperature", "intensity", "tint" (blackbody) or "color", "strength"
 * (color)}.  The grid is read as the volume's is, and placed as the
 * volume's grid is placed: its own OpenVDB bounds, moved and stretched as
 * the volume's explicit "bounds" move and stretch the volume's grid. */
static wisp_status read_emission_grid(const json_reader *r, const cJSON *je, const char *path,
                                      const cJSON *jf, const char *model, scene_volume *sv,
                                      const double gmin[3], const double gmax[3],
                                      const double mn[3], const double mx[3])
{
    static const char *const keys[] = {"grid", "mode", "temperature", "intensity",
                                       "tint", "color", "strength"};
    static const char *const modes[] = {"blackbody", "color"};
    char p[JR_PATH_MAX];
    if (strcmp(model, "grid") || !cJSON_IsString(jf) || !has_suffix(jf->valuestring, ".vdb"))
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path,
                       "only a grid volume reading a .vdb has a second grid to emit by "
                       "(this volume's model is %s%s)",
                       model, strcmp(model, "grid") ? "" : " reading a df3");
    if (!cJSON_IsObject(je))
        return jr_type_error(r, path,
                             "an object {\"grid\": \"flame\", \"mode\": \"blackbody\" or \"color\", ...}",
                             je);
    wisp_status st = jr_check_object(r, je, path, keys, COUNT(keys));
    if (st)
        return st;
    scene_emitter *e = &sv->emitter;
    emitter_default(e);
    const cJSON *jg = jr_get(je, "grid");
    jr_path_key(p, path, "grid");
    if (!jg)
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path,
                       "an emission grid needs \"grid\": the name of a float grid of %.200s "
                       "(Mantaflow writes \"flame\" and \"heat\")",
                       jf->valuestring);
    if (!cJSON_IsString(jg) || !*jg->valuestring || strlen(jg->valuestring) >= EMITTER_GRID_MAX)
        return jr_type_error(r, p, "the name of a float grid in the .vdb (\"flame\", \"heat\", ...)", jg);
    snprintf(e->grid, sizeof e->grid, "%s", jg->valuestring);
    int mode = 0;
    if ((st = jr_enum(r, je, path, "mode", modes, COUNT(modes), &mode)))
        return st;
    e->kind = mode ? EMITTER_COLOR : EMITTER_BLACKBODY;
    static const char *const bb_only[] = {"temperature", "intensity", "tint"};
    static const char *const color_only[] = {"color", "strength"};
    const char *const *other = mode ? bb_only : color_only;
    size_t nother = mode ? COUNT(bb_only) : COUNT(color_only);
    for (size_t i = 0; i < nother; i++)
        if (jr_get(je, other[i])) {
            jr_path_key(p, path, other[i]);
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                           "\"%s\" belongs to the %s mode; this emission grid's mode is \"%s\"",
                           other[i], mode ? "blackbody" : "color", modes[mode]);
        }
    if (mode) {
        st = jr_color(r, je, path, "color", &e->color);
        if (!st)
            st = jr_float(r, je, path, "strength", &e->strength,
                          (jr_range){0, 1e6, 0, 0, "an emission strength per unit of the grid"});
    } else {
        st = jr_float(r, je, path, "temperature", &e->temperature,
                      (jr_range){0, 1e5, 1, 0, "kelvin per unit of the grid"});
        if (!st)
            st = jr_float(r, je, path, "intensity", &e->intensity,
                          (jr_range){0, 1, 0, 0, "Principled Volume's blackbody intensity"});
        if (!st)
            st = jr_color(r, je, path, "tint", &e->tint);
    }
    if (st)
        return st;

    if ((st = volume_create(r->ctx, "grid", &sv->emission)))
        return lib_fail(r, st, path);
    double imode = 1.0;
    if (volume_get_param(sv->volume, "interpolate", &imode) == WISP_STATUS_OK &&
        (st = volume_set_param(sv->emission, "interpolate", imode)))
        return lib_fail(r, st, path);
    int have = 0;
    double emin[3], emax[3];
    jr_path_key(p, path, "grid");
    if ((st = read_grid_file(r, jf, p, e->grid, 0, sv->emission, &have, emin, emax)))
        return st;
    for (int a = 0; a < 3; a++) {
        /* the affine map that took the volume's own grid bounds to its bounds */
        double k = (mx[a] - mn[a]) / (gmax[a] - gmin[a]);
        emin[a] = mn[a] + (emin[a] - gmin[a]) * k;
        emax[a] = mn[a] + (emax[a] - gmin[a]) * k;
    }
    /* the flame sits in the volume's own frame, placed as the volume is */
    double pm[16];
    volume_get_transform(sv->volume, pm);
    if ((st = volume_set_bounds(sv->emission, emin, emax, WISP_BOUNDS_BOX)) ||
        (st = volume_set_transform(sv->emission, pm)) || (st = volume_commit(sv->emission)))
        return lib_fail(r, st, path);
    return WISP_STATUS_OK;
}

static wisp_status read_volume(const json_reader *r, const cJSON *jv, const char *path, wisp_scene *s,
                               size_t index)
{
    static const char *const keys[] = {"name",  "model", "bounds",      "params", "shape",
                                       "file",  "grid",  "level_set_to_fog", "optics",
                                       "self_shadow", "shadow", "transform", "weather_map",
                                       "emission_grid"};
    static const char *const bkeys[] = {"min", "max", "shape"};
    static const char *const bshapes[] = {"box", "sphere"};
    static const char *const shadows[] = {"density", "bounds", "none"};
    scene_volume *sv = &s->volumes[index];
    char p[JR_PATH_MAX];
    /* A model parameter written beside "model" instead of inside "params"
     * is the likeliest slip; say so rather than only "unknown key". */
    const cJSON *jm0 = cJSON_IsObject(jv) ? jr_get(jv, "model") : NULL;
    const char *m0 = cJSON_IsString(jm0) ? jm0->valuestring : "cloud";
    size_t pc = 0;
    if (cJSON_IsObject(jv) && model_lookup_param_count(m0, &pc) == WISP_STATUS_OK)
        for (const cJSON *c = jv->child; c; c = c->next) {
            size_t k = 0;
            while (k < COUNT(keys) && strcmp(keys[k], c->string))
                k++;
            if (k < COUNT(keys) || !strcmp(c->string, "comment"))
                continue;
            size_t near_key = 99;
            for (size_t j = 0; j < COUNT(keys); j++)
                if (jr_edit_distance(c->string, keys[j]) < near_key)
                    near_key = jr_edit_distance(c->string, keys[j]);
            for (size_t i = 0; i < pc; i++) {
                wisp_param_info pi;
                size_t dp = 99;
                if (model_lookup_param_info(m0, i, &pi) == WISP_STATUS_OK)
                    dp = jr_edit_distance(c->string, pi.name);
                if (dp <= strlen(c->string) / 3 + 1 && dp < near_key) {
                    jr_path_key(p, path, c->string);
                    return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                                 "unknown key; model parameters go inside \"params\": did you mean "
                                 "\"params\": {\"%s\": ...}?",
                                 pi.name);
                }
            }
        }
    wisp_status st = jr_check_object(r, jv, path, keys, COUNT(keys));
    if (!st)
        st = read_name(r, jv, path, s, index, sv->name);
    if (st)
        return st;

    /* The model. */
    const char *model = "cloud";
    const cJSON *jm = jr_get(jv, "model");
    jr_path_key(p, path, "model");
    if (jm) {
        if (!cJSON_IsString(jm))
            return jr_type_error(r, p, "a model name (a string)", jm);
        model = jm->valuestring;
    }
    size_t nm = density_model_count();
    const char *models[16];
    int found = 0;
    size_t model_index = 0;
    for (size_t i = 0; i < nm && i < 16; i++) {
        models[i] = model_lookup_name(i);
        if (!found && !strcmp(models[i], model))
            model_index = i, found = 1;
    }
    if (!found) {
        char sug[96], list[256];
        jr_suggest(model, models, nm < 16 ? nm : 16, sug, sizeof sug);
        jr_join(models, nm < 16 ? nm : 16, list, sizeof list);
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "unknown model \"%.60s\";%s the models are %s", model,
                     sug, list);
    }
    if ((st = volume_create(s->ctx, model, &sv->volume)))
        return lib_fail(r, st, path);
    s->volume_count = index + 1; /* from here the scene owns the volume */
    const unsigned caps = density_model_at(model_index)->flags;
    int is_cloud = (caps & DENSITY_TAKES_PRIMITIVES) != 0, is_grid = (caps & DENSITY_TAKES_GRID) != 0;

    if (jr_get(jv, "params")) {
        jr_path_key(p, path, "params");
        if ((st = read_params(r, jr_get(jv, "params"), p, sv->volume, model)))
            return st;
    }

    /* The cloud's implicit macro shape. */
    const cJSON *jsh = jr_get(jv, "shape");
    aabb extent = {v3(INFINITY, INFINITY, INFINITY), v3(-INFINITY, -INFINITY, -INFINITY)};
    int have_extent = 0, generated = 0;
    double gen_base = 0;
    if (jsh) {
        jr_path_key(p, path, "shape");
        if (!is_cloud)
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                         "only the cloud model has a macro shape (this volume's model is %s)", model);
        if (cJSON_IsObject(jsh)) {
            if ((st = scene_read_generated_shape(r, jsh, p, sv->volume, jr_get(jv, "params"), &extent, &gen_base)))
                return st;
            have_extent = generated = 1;
        } else if ((st = jr_need_array(r, jsh, p, "primitives {\"type\": \"sphere\"|\"ellipsoid\"|\"box\"|\"blob\", ...}, or {\"generate\": TYPE, ...}")))
            return st;
        size_t i = 0;
        for (const cJSON *c = generated ? NULL : jsh->child; c; c = c->next, i++) {
            char q[JR_PATH_MAX];
            jr_path_index(q, p, i);
            wisp_primitive prim;
            if ((st = read_primitive(r, c, q, &prim, &extent)))
                return st;
            prim.size = sizeof prim;
            if ((st = volume_add_primitive(sv->volume, &prim)))
                return lib_fail(r, st, q);
            have_extent = 1;
        }
    }

    /* The grid's data. */
    const cJSON *jf = jr_get(jv, "file");
    int have_grid_bounds = 0;
    double gmin[3], gmax[3];
    jr_path_key(p, path, "file");
    if (jf && !is_grid)
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                     "only the grid model reads a file (this volume's model is %s)", model);
    if (is_grid && !jf)
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path,
                     "a grid volume needs a \"file\" (a .df3 or .vdb, relative to the scene's folder)");
    /* Which grid of a .vdb: "density" unless named, and never another. */
    const cJSON *jg = jr_get(jv, "grid");
    const char *grid_name = "density";
    if (jg) {
        char q[JR_PATH_MAX];
        jr_path_key(q, path, "grid");
        if (!is_grid)
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, q,
                           "only the grid model reads a grid of a .vdb (this volume's model is %s)",
                           model);
        if (!cJSON_IsString(jg) || !*jg->valuestring)
            return jr_type_error(r, q, "the name of a float grid in the .vdb (default \"density\")", jg);
        if (cJSON_IsString(jf) && !has_suffix(jf->valuestring, ".vdb"))
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, q,
                           "a df3 holds one unnamed grid; \"grid\" names a grid of a .vdb file");
        grid_name = jg->valuestring;
    }
    const cJSON *jl = jr_get(jv, "level_set_to_fog");
    int level_set_to_fog = 0;
    if (jl) {
        char q[JR_PATH_MAX];
        jr_path_key(q, path, "level_set_to_fog");
        if (!cJSON_IsBool(jl))
            return jr_type_error(r, q, "true or false", jl);
        if (!is_grid || !cJSON_IsString(jf) || !has_suffix(jf->valuestring, ".vdb"))
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, q,
                           "only a grid volume reading a .vdb has a level set to convert");
        level_set_to_fog = cJSON_IsTrue(jl);
    }
    if (jf && (st = read_grid_file(r, jf, p, grid_name, level_set_to_fog, sv->volume,
                                   &have_grid_bounds, gmin, gmax)))
        return st;

    /* Bounds: given; else a .vdb's own; else the macro shape's extent grown
     * on every side by the cloud's displacement plus 5% of its size, room
     * for the noise to push the surface out; else the library's default
     * box [-1,1]^3. */
    double mn[3], mx[3];
    wisp_bounds_shape bshape = WISP_BOUNDS_BOX;
    volume_get_bounds(sv->volume, mn, mx);
    if (have_grid_bounds) {
        memcpy(mn, gmin, sizeof mn);
        memcpy(mx, gmax, sizeof mx);
    } else if (have_extent) {
        double disp = -1;
        if (volume_get_param(sv->volume, "displacement", &disp) != WISP_STATUS_OK)
            disp = -1;
        for (int a = 0; a < 3; a++) {
            double lo = v3_get(extent.min, a), hi = v3_get(extent.max, a);
            double m = disp >= 0 ? disp + 0.05 * (hi - lo) : 0.25 * (hi - lo);
            mn[a] = lo - m;
            mx[a] = hi + m;
        }
    }
    const cJSON *jb = jr_get(jv, "bounds");
    if (!strcmp(model, "cloud_layer")) {
        if ((st = scene_read_layer(r, jv, path, sv->volume, jb != NULL, mn, mx)))
            return st;
    } else if (jr_get(jv, "weather_map")) {
        jr_path_key(p, path, "weather_map");
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                       "only the cloud_layer model reads a weather map (this volume's model is %s)", model);
    }
    if (jb) {
        jr_path_key(p, path, "bounds");
        int sh = 0;
        st = jr_check_object(r, jb, p, bkeys, COUNT(bkeys));
        if (!st)
            st = jr_vecd(r, jb, p, "min", mn, NULL);
        if (!st)
            st = jr_vecd(r, jb, p, "max", mx, NULL);
        if (!st)
            st = jr_enum(r, jb, p, "shape", bshapes, COUNT(bshapes), &sh);
        if (st)
            return st;
        for (int a = 0; a < 3; a++)
            if (!(mn[a] < mx[a])) {
                char q[JR_PATH_MAX];
                jr_path_key(q, p, "max");
                return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, q,
                             "[%g, %g, %g] is not above min [%g, %g, %g] on %c; bounds need min < max on every axis",
                             mx[0], mx[1], mx[2], mn[0], mn[1], mn[2], "xyz"[a]);
            }
        bshape = sh ? WISP_BOUNDS_SPHERE : WISP_BOUNDS_BOX;
    }
    jr_path_key(p, path, "bounds");
    if ((st = volume_set_bounds(sv->volume, mn, mx, bshape)))
        return lib_fail(r, st, p);
    if (generated && (st = scene_generate_set_base(r, path, sv->volume, jr_get(jv, "params"), gen_base)))
        return st;
    if (jr_get(jv, "transform")) {
        double m[16];
        jr_path_key(p, path, "transform");
        if ((st = scene_read_transform(r, jr_get(jv, "transform"), p, m)))
            return st;
        double own[16]; /* a .vdb's own placement, if any, comes first */
        volume_get_transform(sv->volume, own);
        scene_transform_after(m, own);
        if ((st = volume_set_transform(sv->volume, m)))
            return lib_fail(r, st, p);
    }

    scene_optics_default(&sv->optics);
    sv->self_shadow = 1;
    sv->shadow = SHADOW_DENSITY;
    if (jr_get(jv, "optics")) {
        jr_path_key(p, path, "optics");
        if ((st = read_optics(r, jr_get(jv, "optics"), p, &sv->optics)))
            return st;
    }
    int sh = SHADOW_DENSITY;
    if ((st = jr_bool(r, jv, path, "self_shadow", &sv->self_shadow)) ||
        (st = jr_enum(r, jv, path, "shadow", shadows, COUNT(shadows), &sh)))
        return st;
    sv->shadow = (volume_shadow)sh;

    if ((st = volume_commit(sv->volume)))
        return lib_fail(r, st, path);
    emitter_default(&sv->emitter);
    if (jr_get(jv, "emission_grid")) {
        jr_path_key(p, path, "emission_grid");
        double bmin[3], bmax[3];
        volume_get_bounds(sv->volume, bmin, bmax);
        if (!have_grid_bounds) {
            memcpy(gmin, bmin, sizeof gmin);
            memcpy(gmax, bmax, sizeof gmax);
        }
        if ((st = read_emission_grid(r, jr_get(jv, "emission_grid"), p, jf, model, sv, gmin, gmax,
                                     bmin, bmax)))
            return st;
    }
    return WISP_STATUS_OK;
}

static wisp_status read_volumes(const json_reader *r, const cJSON *jvs, wisp_scene *s)
{
    if (!jvs)
        return WISP_STATUS_OK;
    wisp_status st = jr_need_array(r, jvs, "volumes", "volume objects");
    if (st)
        return st;
    size_t n = (size_t)cJSON_GetArraySize(jvs);
    if (n > VOLUMES_MAX)
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, "volumes",
                     "%zu volumes are more than the %d a scene may hold (every camera ray marches each)", n,
                     VOLUMES_MAX);
    if (n && !(s->volumes = calloc(n, sizeof *s->volumes)))
        return jr_fail(r, WISP_STATUS_OUT_OF_MEMORY, "volumes", "out of memory");
    size_t i = 0;
    for (const cJSON *c = jvs->child; c; c = c->next, i++) {
        char p[JR_PATH_MAX];
        jr_path_index(p, "volumes", i);
        if ((st = read_volume(r, c, p, s, i)))
            return st;
    }
    return WISP_STATUS_OK;
}

/* ------------------------------------------------------------------------ */
/* March settings                                                            */
/* ------------------------------------------------------------------------ */

/* A step: a length in metres > 0, or "auto" (stored as 0). */
static wisp_status rd_step(const json_reader *r, const cJSON *obj, const char *key, float *dst)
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
    return jr_float(r, obj, "march", key, dst, (jr_range){0, JR_NUM_MAX, 1, 0, "metres, or \"auto\""});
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
    return jr_int(r, obj, "march", "cache", dst, 1, 4096);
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
    march_settings *m = &s->march;
    int integ = (int)m->integrator, sh = (int)m->shadows;
    wisp_status st = jr_check_object(r, jm, "march", keys, COUNT(keys));
    if (!st)
        st = jr_enum(r, jm, "march", "integrator", integrators, COUNT(integrators), &integ);
    if (!st)
        st = rd_step(r, jm, "step", &m->step);
    if (!st)
        st = rd_step(r, jm, "shadow_step", &m->shadow_step);
    if (!st)
        st = jr_enum(r, jm, "march", "shadows", shadows, COUNT(shadows), &sh);
    if (!st)
        st = jr_int(r, jm, "march", "table_res", &m->table_res, 2, 1024);
    if (!st)
        st = jr_float(r, jm, "march", "termination", &m->termination,
                      (jr_range){0, 1, 0, 1, "a transmittance; 0 never stops early"});
    if (!st)
        st = jr_bool(r, jm, "march", "jitter", &m->jitter);
    if (!st)
        st = jr_bool(r, jm, "march", "skip", &m->skip);
    if (!st)
        st = rd_cache(r, jm, &m->cache_res);
    if (!st)
        st = jr_int(r, jm, "march", "max_bounces", &m->max_bounces, 1, 100000);
    if (!st && jr_get(jm, "seed")) {
        double seed;
        st = jr_int_value(r, jr_get(jm, "seed"), "march.seed", 0, 4294967295.0, &seed);
        if (!st)
            m->seed = (unsigned)seed;
    }
    if (!st)
        st = jr_float(r, jm, "march", "noise_target", &m->noise_target,
                      (jr_range){0, 1, 0, 1, "a relative standard error; 0 takes every sample"});
    /* multiple_scattering: true, false, or {"res": R, "paths": N} */
    const cJSON *jo = jr_get(jm, "multiple_scattering");
    if (!st && jo) {
        const char *op = "march.multiple_scattering";
        if (cJSON_IsBool(jo)) {
            m->ms_res = cJSON_IsTrue(jo) ? MARCH_MS_DEFAULT_RES : 0;
        } else if (cJSON_IsObject(jo)) {
            static const char *const okeys[] = {"res", "paths"};
            m->ms_res = MARCH_MS_DEFAULT_RES;
            st = jr_check_object(r, jo, op, okeys, COUNT(okeys));
            if (!st)
                st = jr_int(r, jo, op, "res", &m->ms_res, 2, 128);
            if (!st)
                st = jr_int(r, jo, op, "paths", &m->ms_paths, 1, 65536);
        } else {
            st = jr_type_error(r, op, "true, false or {\"res\": ..., \"paths\": ...}", jo);
        }
    }
    const cJSON *jp = jr_get(jm, "pov37");
    if (!st && jp) {
        st = jr_check_object(r, jp, "march.pov37", pkeys, COUNT(pkeys));
        if (!st)
            st = jr_int(r, jp, "march.pov37", "intervals", &m->pov37.intervals, 1, 1000);
        if (!st)
            st = jr_int(r, jp, "march.pov37", "samples", &m->pov37.samples, 1, 10000);
        if (!st)
            st = jr_int(r, jp, "march.pov37", "aa_level", &m->pov37.aa_level, 0, 16);
        if (!st)
            st = jr_float(r, jp, "march.pov37", "aa_threshold", &m->pov37.aa_threshold, JR_NONNEG);
        if (!st)
            st = jr_bool(r, jp, "march.pov37", "multiple_scattering", &m->pov37.multiple_scattering);
    }
    if (st)
        return st;
    m->integrator = (wisp_integrator)integ;
    m->shadows = (march_shadows)sh;
    return WISP_STATUS_OK;
}

/* ------------------------------------------------------------------------ */
/* The file                                                                  */
/* ------------------------------------------------------------------------ */

/* Line and column (1-based) of offset pos in text. */
static void line_col(const char *text, size_t pos, int *line, int *col)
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

static wisp_status syntax_error(const json_reader *r, const char *json, size_t len, const char *end)
{
    size_t pos = end && end >= json && end <= json + len ? (size_t)(end - json) : 0;
    /* cJSON points at or just after the offending token; show what is there. */
    while (pos > 0 && pos >= len)
        pos--;
    int line, col;
    line_col(json, pos, &line, &col);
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
static int too_deep(const char *json, size_t len, int max_depth, char path[JR_PATH_MAX], size_t *where)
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
    if (too_deep(json, len, SCENE_DEPTH_MAX, deep, &where)) {
        int line, col;
        line_col(json, where, &line, &col);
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
        return syntax_error(r, json, len, end);
    /* Anything after the top-level value other than white space is junk. */
    size_t pos = end ? (size_t)(end - json) : len;
    while (pos < len && isspace((unsigned char)json[pos]))
        pos++;
    wisp_status st = WISP_STATUS_OK;
    if (pos < len)
        st = syntax_error(r, json, len, json + pos);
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
        st = read_volumes(r, jr_get(root, "volumes"), s);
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
