/* scene_build.c: a scene made piece by piece rather than read from a file
 * (scene_build.h).  Each setter checks what the scene reader checks for the
 * same keys (docs/scene-format.md gives the ranges) and changes nothing on
 * failure; commit ends the building. */
#include "scene_build.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "context.h"
#include "scene_keys.h"
#include "struct_size.h"
#include "volume.h"

/* As the reader's limit: every camera ray marches each volume. */
#define BUILD_VOLUMES_MAX 1024
#define BUILD_LIGHTS_MAX 4096

wisp_status scene_build_check(const wisp_scene *s, const char *call)
{
    if (!s)
        return WISP_STATUS_INVALID_ARGUMENT;
    if (!s->building)
        return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: the scene is committed (or was loaded) and cannot change", call);
    return WISP_STATUS_OK;
}

static vec3 to_v3(const double v[3]) { return v3((float)v[0], (float)v[1], (float)v[2]); }

void scene_build_camera_default(wisp_camera_desc *c)
{
    wisp_scene s;
    memset(&s, 0, sizeof s);
    scene_init_defaults(&s);
    memset(c, 0, sizeof *c);
    c->size = sizeof *c;
    c->orthographic = s.camera.type == CAMERA_ORTHOGRAPHIC;
    const vec3 *v[3] = {&s.camera.position, &s.camera.look_at, &s.camera.up};
    double *d[3] = {c->position, c->look_at, c->up};
    for (int k = 0; k < 3; k++) {
        d[k][0] = v[k]->x;
        d[k][1] = v[k]->y;
        d[k][2] = v[k]->z;
    }
    c->fov = s.camera.fov;
    c->width = s.camera.width;
}

void scene_build_light_default(wisp_light_desc *d)
{
    scene_light l;
    scene_light_default(&l);
    memset(d, 0, sizeof *d);
    d->size = sizeof *d;
    d->point = l.type == LIGHT_POINT;
    d->direction[0] = l.direction.x;
    d->direction[1] = l.direction.y;
    d->direction[2] = l.direction.z;
    d->position[0] = l.position.x;
    d->position[1] = l.position.y;
    d->position[2] = l.position.z;
    d->color[0] = l.color.x;
    d->color[1] = l.color.y;
    d->color[2] = l.color.z;
    d->fade_distance = l.fade_distance;
    d->fade_power = l.fade_power;
    d->angle = l.angle;
}

void scene_build_optics_default(wisp_optics_desc *d)
{
    scene_optics o;
    scene_optics_default(&o);
    memset(d, 0, sizeof *d);
    d->size = sizeof *d;
    const vec3 *v[3] = {&o.absorption, &o.scattering, &o.emission};
    double *t[3] = {d->absorption, d->scattering, d->emission};
    for (int k = 0; k < 3; k++) {
        t[k][0] = v[k]->x;
        t[k][1] = v[k]->y;
        t[k][2] = v[k]->z;
    }
    d->extinction = o.extinction;
    d->phase = phase_kind_index(o.phase.kind);
    for (int i = 0; i < o.phase.kind->nparams; i++)
        d->phase_params[i] = o.phase.p[i];
    d->self_shadow = 1;
    d->shadow = 0;
}

wisp_status scene_build_create(wisp_context *ctx, wisp_scene **out)
{
    wisp_scene *s = calloc(1, sizeof *s);
    if (!s)
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "wisp_scene_create: out of memory");
    s->ctx = ctx;
    scene_init_defaults(s);
    /* A scene file without "lights" gets the default sun; so does this. */
    s->lights = malloc(sizeof *s->lights);
    if (!s->lights) {
        free(s);
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "wisp_scene_create: out of memory");
    }
    scene_light_default(&s->lights[0]);
    s->light_count = 1;
    s->building = 1;
    *out = s;
    return WISP_STATUS_OK;
}

wisp_status scene_set_camera(const scene_site *site, wisp_scene *s, const wisp_camera_desc *c)
{
    wisp_status st;
    if ((st = site_vec(site, "position", c->position)) || (st = site_vec(site, "look_at", c->look_at)) ||
        (st = site_vec(site, "up", c->up)))
        return st;
    scene_camera sc = s->camera;
    sc.type = c->orthographic ? CAMERA_ORTHOGRAPHIC : CAMERA_PERSPECTIVE;
    sc.position = to_v3(c->position);
    sc.look_at = to_v3(c->look_at);
    sc.up = to_v3(c->up);
    if (!(v3_len(sc.up) > 0))
        return site_fail(site, "up", "is the zero vector");
    if (c->orthographic) {
        if ((st = site_range(site, "width", c->width, scene_key_camera_width)))
            return st;
        sc.width = (float)c->width;
    } else {
        if ((st = site_range(site, "fov", c->fov, scene_key_camera_fov)))
            return st;
        sc.fov = (float)c->fov;
    }
    vec3 dir = v3_sub(sc.look_at, sc.position);
    float dl = v3_len(dir), ul = v3_len(sc.up);
    if (!(dl > 0))
        return site_fail(site, "look_at",
                         "is the camera's position [%g, %g, %g]; the camera needs a direction to look in",
                         sc.position.x, sc.position.y, sc.position.z);
    if (!(v3_len(v3_cross(v3_scale(dir, 1.0f / dl), v3_scale(sc.up, 1.0f / ul))) > 1e-4f))
        return site_fail(site, "up",
                         "the camera looks along its up vector [%g, %g, %g] (from [%g, %g, %g] to [%g, "
                         "%g, %g]), so the image has no up; choose an up that is not parallel to the view",
                         sc.up.x, sc.up.y, sc.up.z, sc.position.x, sc.position.y, sc.position.z,
                         sc.look_at.x, sc.look_at.y, sc.look_at.z);
    s->camera = sc;
    return WISP_STATUS_OK;
}

wisp_status scene_build_camera(wisp_scene *s, const wisp_camera_desc *cam)
{
    static const char *call = "wisp_scene_set_camera";
    wisp_status st = scene_build_check(s, call);
    if (st)
        return st;
    if (!cam)
        return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: cam is NULL", call);
    wisp_camera_desc c;
    scene_build_camera_default(&c);
    if ((st = struct_size_read(s->ctx, "wisp_camera_desc", &c, sizeof c, cam, sizeof c)))
        return st;
    scene_site site = scene_site_call(s->ctx, call);
    return scene_set_camera(&site, s, &c);
}

/* field, or "lights[i].field" for a builder call, whose site names the call */
static const char *light_field(char buf[JR_PATH_MAX], const char *prefix, const char *field)
{
    snprintf(buf, JR_PATH_MAX, "%s%s", prefix, field);
    return buf;
}

wisp_status scene_set_light(const scene_site *site, const char *prefix, const wisp_light_desc *in,
                            scene_light *l)
{
    const wisp_light_desc *d = in;
    char f[JR_PATH_MAX];
    wisp_status st;
    scene_light_default(l);
    if ((st = site_color(site, light_field(f, prefix, "color"), d->color)))
        return st;
    l->color = to_v3(d->color);
    if (d->point) {
        if ((st = site_vec(site, light_field(f, prefix, "position"), d->position)) ||
            (st = site_range(site, light_field(f, prefix, "fade_distance"), d->fade_distance,
                             scene_key_fade_distance)) ||
            (st = site_range(site, light_field(f, prefix, "fade_power"), d->fade_power,
                             scene_key_fade_power)))
            return st;
        l->type = LIGHT_POINT;
        l->position = to_v3(d->position);
        l->fade_distance = (float)d->fade_distance;
        l->fade_power = (float)d->fade_power;
        return WISP_STATUS_OK;
    }
    if ((st = site_range(site, light_field(f, prefix, "angle"), d->angle, scene_key_sun_angle)) ||
        (st = site_vec(site, light_field(f, prefix, "direction"), d->direction)))
        return st;
    double len = sqrt(d->direction[0] * d->direction[0] + d->direction[1] * d->direction[1] +
                      d->direction[2] * d->direction[2]);
    if (!(len > 1e-12))
        return site_fail(site, light_field(f, prefix, "direction"),
                         "is the zero vector; a direction needs a length");
    l->type = LIGHT_DIRECTIONAL;
    /* normalised in double, then rounded; the default sun's direction (a
     * file's light without "direction", wisp_light_desc_default's) is a unit
     * vector in float already and is kept as it is, which renormalising
     * would move by an ulp */
    const vec3 def = l->direction;
    if (d->direction[0] != def.x || d->direction[1] != def.y || d->direction[2] != def.z)
        l->direction = v3((float)(d->direction[0] / len), (float)(d->direction[1] / len),
                          (float)(d->direction[2] / len));
    l->angle = (float)d->angle;
    return WISP_STATUS_OK;
}

static wisp_status build_light(wisp_context *ctx, size_t i, const wisp_light_desc *in,
                               scene_light *l)
{
    static const char *call = "wisp_scene_set_lights";
    wisp_light_desc d;
    scene_build_light_default(&d);
    wisp_status st = struct_size_read(ctx, "wisp_light_desc", &d, sizeof d, in, sizeof d);
    if (st)
        return st;
    char prefix[48];
    snprintf(prefix, sizeof prefix, "lights[%zu].", i);
    scene_site site = scene_site_call(ctx, call);
    return scene_set_light(&site, prefix, &d, l);
}

wisp_status scene_build_lights(wisp_scene *s, const wisp_light_desc *lights, size_t count)
{
    wisp_status st = scene_build_check(s, "wisp_scene_set_lights");
    if (st)
        return st;
    if (count > BUILD_LIGHTS_MAX || (count && !lights))
        return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "wisp_scene_set_lights: %zu lights %s", count,
                         count > BUILD_LIGHTS_MAX ? "are more than 4096" : "from a NULL array");
    scene_light *ls = count ? calloc(count, sizeof *ls) : NULL;
    if (count && !ls)
        return wisp_fail(s->ctx, WISP_STATUS_OUT_OF_MEMORY, "wisp_scene_set_lights: out of memory");
    for (size_t i = 0; i < count; i++)
        if ((st = build_light(s->ctx, i, &lights[i], &ls[i]))) {
            free(ls);
            return st;
        }
    free(s->lights);
    s->lights = ls;
    s->light_count = count;
    return WISP_STATUS_OK;
}

static int name_char_ok(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
}

wisp_status scene_set_optics(const scene_site *site, const wisp_optics_desc *d, scene_optics *o,
                             int *self_shadow, volume_shadow *shadow)
{
    wisp_status st;
    scene_optics_default(o);
    if ((st = site_color(site, "optics.absorption", d->absorption)) ||
        (st = site_color(site, "optics.scattering", d->scattering)) ||
        (st = site_color(site, "optics.emission", d->emission)) ||
        (st = site_range(site, "optics.extinction", d->extinction, scene_key_extinction)))
        return st;
    if (d->phase >= phase_kind_count)
        return site_fail(site, "optics.phase", "%zu is not a row of the phase table (0..%zu)",
                         d->phase, phase_kind_count - 1);
    if (d->self_shadow != 0 && d->self_shadow != 1)
        return site_fail(site, "self_shadow", "%d is not 0 (false) or 1 (true)", d->self_shadow);
    if (d->shadow < 0 || d->shadow > 2)
        return site_fail(site, "shadow", "%d is not density (0), bounds (1) or none (2)", d->shadow);
    const phase_kind *k = phase_kinds[d->phase];
    phase_init(&o->phase, k);
    for (int i = 0; i < k->nparams; i++) {
        const phase_param *pr = &k->params[i];
        char f[JR_PATH_MAX];
        snprintf(f, sizeof f, "optics.phase.%s", pr->name);
        if ((st = site_range(site, f, d->phase_params[i],
                             (jr_range){pr->min, pr->max, pr->min_open, pr->max_open, pr->help})))
            return st;
        o->phase.p[i] = (float)d->phase_params[i];
    }
    phase_prepare(&o->phase);
    o->absorption = to_v3(d->absorption);
    o->scattering = to_v3(d->scattering);
    o->emission = to_v3(d->emission);
    o->extinction = (float)d->extinction;
    *self_shadow = d->self_shadow;
    *shadow = (volume_shadow)d->shadow;
    return WISP_STATUS_OK;
}

static wisp_status build_optics(wisp_context *ctx, const wisp_optics_desc *in, scene_optics *o,
                                int *self_shadow, volume_shadow *shadow)
{
    static const char *call = "wisp_scene_add_volume";
    wisp_optics_desc d;
    scene_build_optics_default(&d);
    wisp_status st;
    if (in && (st = struct_size_read(ctx, "wisp_optics_desc", &d, sizeof d, in, sizeof d)))
        return st;
    scene_site site = scene_site_call(ctx, call);
    return scene_set_optics(&site, &d, o, self_shadow, shadow);
}

wisp_status scene_build_add_volume(wisp_scene *s, const char *name, wisp_volume *volume,
                                   const wisp_optics_desc *optics)
{
    static const char *call = "wisp_scene_add_volume";
    wisp_status st = scene_build_check(s, call);
    if (st)
        return st;
    if (!volume)
        return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: volume is NULL", call);
    if (s->volume_count >= BUILD_VOLUMES_MAX)
        return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: a scene holds at most %d volumes", call, BUILD_VOLUMES_MAX);
    for (size_t i = 0; i < s->volume_count; i++)
        if (s->volumes[i].volume == volume)
            return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT,
                             "%s: this volume is already in the scene as \"%s\"", call,
                             s->volumes[i].name);
    scene_volume sv;
    memset(&sv, 0, sizeof sv);
    if (name) {
        size_t len = strlen(name);
        if (len == 0 || len >= SCENE_NAME_MAX)
            return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT,
                             "%s: a name needs 1 to %d characters (got %zu)", call,
                             SCENE_NAME_MAX - 1, len);
        for (size_t i = 0; i < len; i++)
            if (!name_char_ok(name[i]) || (i == 0 && name[i] == '.'))
                return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT,
                                 "%s: \"%s\": names may use letters, digits, '_', '-' and '.' (not "
                                 "first), as they become parts of file names",
                                 call, name);
        memcpy(sv.name, name, len + 1);
    } else {
        snprintf(sv.name, sizeof sv.name, "volume%zu", s->volume_count);
    }
    for (size_t i = 0; i < s->volume_count; i++)
        if (!strcmp(s->volumes[i].name, sv.name))
            return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT,
                             "%s: the name \"%s\" is already used by volume %zu; names must be "
                             "unique", call, sv.name, i);
    if ((st = build_optics(s->ctx, optics, &sv.optics, &sv.self_shadow, &sv.shadow)))
        return st;
    if (!volume->committed && (st = volume_commit(volume)))
        return st;
    scene_volume *vs = realloc(s->volumes, (s->volume_count + 1) * sizeof *vs);
    if (!vs)
        return wisp_fail(s->ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory", call);
    sv.volume = volume;
    vs[s->volume_count++] = sv;
    s->volumes = vs;
    return WISP_STATUS_OK;
}

wisp_status scene_build_background(wisp_scene *s, const double color[3], const double ambient[3])
{
    static const char *call = "wisp_scene_set_background";
    wisp_status st = scene_build_check(s, call);
    if (st)
        return st;
    if (!color || !ambient)
        return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: %s is NULL", call,
                         color ? "ambient" : "color");
    scene_site site = scene_site_call(s->ctx, call);
    if ((st = site_color(&site, "color", color)) || (st = site_color(&site, "ambient", ambient)))
        return st;
    s->background.color = to_v3(color);
    s->ambient = to_v3(ambient);
    return WISP_STATUS_OK;
}

wisp_status scene_build_image(wisp_scene *s, size_t width, size_t height, int spp)
{
    static const char *call = "wisp_scene_set_image";
    wisp_status st = scene_build_check(s, call);
    if (st)
        return st;
    if (width < 1 || height < 1 || width > 65536 || height > 65536 || spp < 1 || spp > 65536)
        return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: %zu x %zu pixels and %d samples: each must be 1..65536", call, width,
                         height, spp);
    s->width = (int)width;
    s->height = (int)height;
    s->spp = spp;
    return WISP_STATUS_OK;
}

wisp_status scene_build_integrator(wisp_scene *s, wisp_integrator integrator)
{
    static const char *call = "wisp_scene_set_integrator";
    wisp_status st = scene_build_check(s, call);
    if (st)
        return st;
    if (integrator != WISP_INTEGRATOR_EXACT && integrator != WISP_INTEGRATOR_POV37 &&
        integrator != WISP_INTEGRATOR_PATH)
        return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: %d is not exact (0), pov37 (1) or path (2)", call, (int)integrator);
    s->march.integrator = integrator;
    return WISP_STATUS_OK;
}

wisp_status scene_set_view(const scene_site *site, wisp_scene *s, double exposure, int view)
{
    wisp_status st = site_range(site, "exposure", exposure, scene_key_exposure);
    if (st)
        return st;
    if (view != WISP_VIEW_STANDARD && view != WISP_VIEW_FILMIC)
        return site_fail(site, "view", "%d is not standard (0) or filmic (1)", view);
    s->exposure = exposure;
    s->view = (wisp_view)view;
    return WISP_STATUS_OK;
}

wisp_status scene_build_view(wisp_scene *s, double exposure, int view)
{
    static const char *call = "wisp_scene_set_view";
    wisp_status st = scene_build_check(s, call);
    if (st)
        return st;
    scene_site site = scene_site_call(s->ctx, call);
    return scene_set_view(&site, s, exposure, view);
}

wisp_status scene_set_sky(const scene_site *site, wisp_scene *s, const wisp_gardner_desc *g)
{
    if (!g) {
        s->background.type = BACKGROUND_COLOR;
        return WISP_STATUS_OK;
    }
    const double sky[3] = {g->sky[0], g->sky[1], g->sky[2]};
    const double cloud[3] = {g->cloud[0], g->cloud[1], g->cloud[2]};
    wisp_status st;
    if ((st = site_range(site, "coverage", g->coverage, scene_key_sky_coverage)) ||
        (st = site_range(site, "sharpness", g->sharpness, scene_key_sky_coverage)) ||
        (st = site_range(site, "frequency", g->frequency, scene_key_sky_frequency)) ||
        (st = site_int(site, "terms", g->terms, scene_key_sky_terms.lo, scene_key_sky_terms.hi)) ||
        (st = site_color(site, "sky", sky)) || (st = site_color(site, "cloud", cloud)))
        return st;
    if (g->form != WISP_GARDNER_PERIODIC && g->form != WISP_GARDNER_PEACHEY)
        return site_fail(site, "form", "%d is not periodic (0) or peachey (1)", g->form);
    s->background.sky = *g;
    s->background.sky.size = sizeof *g;
    s->background.type = BACKGROUND_SKY;
    return WISP_STATUS_OK;
}

wisp_status scene_build_sky(wisp_scene *s, const wisp_gardner_desc *sky)
{
    static const char *call = "wisp_scene_set_sky";
    wisp_status st = scene_build_check(s, call);
    if (st)
        return st;
    wisp_gardner_desc g;
    memcpy(&g, &s->background.sky, sizeof g);
    /* the struct has had its size field from its first sized version on */
    if (sky && (st = struct_size_read(s->ctx, "wisp_gardner_desc", &g, sizeof g, sky, sizeof g)))
        return st;
    scene_site site = scene_site_call(s->ctx, call);
    return scene_set_sky(&site, s, sky ? &g : NULL);
}

wisp_status scene_set_sky_scale(const scene_site *site, wisp_scene *s, double scale)
{
    wisp_status st = site_range(site, "scale", scale, scene_key_sky_scale);
    if (!st)
        s->background.sky_scale = (float)scale;
    return st;
}

wisp_status scene_build_sky_scale(wisp_scene *s, double scale)
{
    static const char *call = "wisp_scene_set_sky_scale";
    wisp_status st = scene_build_check(s, call);
    if (st)
        return st;
    scene_site site = scene_site_call(s->ctx, call);
    return scene_set_sky_scale(&site, s, scale);
}

wisp_status scene_build_sky_light(wisp_scene *s, int on)
{
    static const char *call = "wisp_scene_set_sky_light";
    wisp_status st = scene_build_check(s, call);
    if (st)
        return st;
    if (on != 0 && on != 1)
        return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: on: %d is not 0 (false) or 1 (true)", call, on);
    s->sky_light = on;
    return WISP_STATUS_OK;
}

wisp_status scene_build_commit(wisp_scene *s)
{
    wisp_status st = scene_build_check(s, "wisp_scene_commit");
    if (st)
        return st;
    s->building = 0;
    return WISP_STATUS_OK;
}
