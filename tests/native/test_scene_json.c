/* test_scene_json.c: the scene-file contract (docs/scene-format.md).
 * 1. The smallest scene gets every documented default.
 * 2. A full scene reads back field by field, numbers exactly (as floats).
 * 3. Every error path returns the documented status and a message that
 *    names the file and the JSON path. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "scene.h"
#include "wisp/wisp.h"

#define F(x) ((float)(x))
#define CHECK_VEC(v, a, b, c) \
    do {                      \
        CHECK((v).x == F(a)); \
        CHECK((v).y == F(b)); \
        CHECK((v).z == F(c)); \
    } while (0)

static wisp_scene *parse(wisp_context *ctx, const char *json)
{
    wisp_scene *s = NULL;
    wisp_status st = wisp_scene_parse(ctx, json, WISP_SOURCE_DIR "/tests/data", "t.json", &s);
    if (st)
        fprintf(stderr, "parse failed: %s: %s\n", wisp_status_string(st), wisp_context_last_error(ctx));
    return s;
}

static void test_smallest(wisp_context *ctx)
{
    wisp_scene *s = parse(ctx, "{\"volumes\":[{\"model\":\"cloud\"}]}");
    CHECK(s != NULL);
    if (!s)
        return;
    CHECK(wisp_scene_volume_count(s) == 1);
    CHECK(!strcmp(wisp_scene_volume_name(s, 0), "volume0"));
    CHECK(!strcmp(wisp_volume_model(wisp_scene_volume(s, 0)), "cloud"));
    size_t w, h;
    wisp_scene_image_size(s, &w, &h);
    CHECK(w == 640 && h == 360 && s->spp == 1);

    /* Model parameters: each at its table default. */
    size_t n = 0;
    CHECK_OK(ctx, wisp_model_param_count("cloud", &n));
    CHECK(n > 0);
    for (size_t i = 0; i < n; i++) {
        wisp_param_info pi = {.size = sizeof pi};
        double v = -12345;
        CHECK_OK(ctx, wisp_model_param_info("cloud", i, &pi));
        CHECK_OK(ctx, wisp_volume_get_param(wisp_scene_volume(s, 0), pi.name, &v));
        CHECK(v == pi.default_value);
    }
    /* Bounds: the library's default box [-1,1]^3. */
    double mn[3], mx[3];
    wisp_volume_get_bounds(wisp_scene_volume(s, 0), mn, mx);
    for (int a = 0; a < 3; a++)
        CHECK(mn[a] == -1 && mx[a] == 1);

    /* Camera: perspective, fov 40, up +Z, looking at the centre of the
     * bounds along (0, 1, -0.2) from where the bounding sphere (radius
     * sqrt 3) fits the vertical half-angle atan(tan 20deg * 360/640) with
     * 15% margin. */
    CHECK(s->camera.type == CAMERA_PERSPECTIVE);
    CHECK(s->camera.fov == 40.0f);
    CHECK_VEC(s->camera.up, 0, 0, 1);
    CHECK_VEC(s->camera.look_at, 0, 0, 0);
    double hy = atan(tan(20.0 * 3.14159265358979323846 / 180.0) * 360.0 / 640.0);
    double dist = 1.15 * sqrt(3.0) / sin(hy);
    double dl = sqrt(1.04);
    CHECK_NEAR(s->camera.position.x, 0.0, 1e-6);
    CHECK_NEAR(s->camera.position.y, -dist / dl, 1e-4);
    CHECK_NEAR(s->camera.position.z, 0.2 * dist / dl, 1e-4);

    /* Background, ambient, the default sun. */
    CHECK(s->background.type == BACKGROUND_COLOR);
    CHECK_VEC(s->background.color, 0.62, 0.7, 0.8);
    CHECK_VEC(s->ambient, 0.1, 0.1, 0.1);
    CHECK(s->light_count == 1);
    CHECK(s->lights[0].type == LIGHT_DIRECTIONAL);
    double l = sqrt(1 + 1 + 2.25);
    CHECK_NEAR(s->lights[0].direction.x, 1 / l, 1e-6);
    CHECK_NEAR(s->lights[0].direction.y, 1 / l, 1e-6);
    CHECK_NEAR(s->lights[0].direction.z, -1.5 / l, 1e-6);
    CHECK_VEC(s->lights[0].color, 1, 0.96, 0.9);
    CHECK(s->solid_count == 0);

    /* Optics: a white cloud. */
    const scene_volume *v = &s->volumes[0];
    CHECK_VEC(v->optics.scattering, 1, 1, 1);
    CHECK_VEC(v->optics.absorption, 0.05, 0.05, 0.05);
    CHECK_VEC(v->optics.emission, 0, 0, 0);
    CHECK(v->optics.extinction == 1.0f && v->optics.phase.kind == &phase_isotropic);
    CHECK(v->self_shadow == 1 && v->shadow == SHADOW_DENSITY);

    /* March. */
    CHECK(s->march.integrator == WISP_INTEGRATOR_EXACT);
    CHECK(s->march.step == 0 && s->march.shadow_step == 0);
    CHECK(s->march.shadows == SHADOWS_TABLE && s->march.table_res == 64);
    CHECK(s->march.termination == 0.005f && s->march.jitter == 1 && s->march.skip == 1);
    CHECK(s->march.cache_res == 0); /* auto */
    CHECK(s->march.pov37.intervals == 1 && s->march.pov37.samples == 10);
    CHECK(s->march.pov37.aa_level == 3 && s->march.pov37.aa_threshold == 0.1f);
    wisp_scene_destroy(s);

    /* "lights": [] is darkness, not the default sun; no volumes is valid. */
    s = parse(ctx, "{\"lights\": []}");
    CHECK(s && s->light_count == 0 && wisp_scene_volume_count(s) == 0);
    wisp_scene_destroy(s);
}

static const char *full_scene =
    "{\"camera\": {\"type\": \"orthographic\", \"position\": [1.5, -7.25, 2.125], \"look_at\": [0.5, 0.25, 1],"
    "             \"up\": [0, 0.125, 1], \"width\": 6.5},"
    " \"image\": {\"width\": 321, \"height\": 123, \"spp\": 4},"
    " \"background\": {\"color\": [0.25, 0.5, 0.75], \"sky\": {\"texture\": \"gardner\", \"seed\": 4000000000,"
    "     \"coverage\": 0.375, \"sharpness\": 0.625, \"frequency\": 3.5, \"terms\": 9,"
    "     \"sky\": [0.1, 0.2, 0.9], \"cloud\": 0.95, \"scale\": 2.5}},"
    " \"ambient\": [0.05, 0.06, 0.07],"
    " \"lights\": [{\"type\": \"directional\", \"direction\": [0, 0, -2], \"color\": [2, 1.5, 1]},"
    "            {\"type\": \"point\", \"position\": [3, 4, 5], \"color\": 0.5, \"fade_distance\": 2.5,"
    "             \"fade_power\": 1.5}],"
    " \"solids\": [{\"type\": \"plane\", \"normal\": [0, 0, 3], \"offset\": -0.5,"
    "              \"material\": {\"color\": {\"texture\": \"checker\", \"color1\": [1, 0.5, 0.25],"
    "                                        \"color2\": 0.125, \"size\": 0.75},"
    "                            \"ambient\": 0.2, \"diffuse\": 0.7, \"phong\": 0.5, \"phong_size\": 20}},"
    "            {\"type\": \"sphere\", \"center\": [1, 2, 3], \"radius\": 0.5},"
    "            {\"type\": \"box\", \"min\": [-1, -2, -3], \"max\": [1, 2, 3], \"material\": {\"color\": [0.3, 0.2, 0.1]}},"
    "            {\"type\": \"cylinder\", \"base\": [0, 0, 0], \"cap\": [0, 0, 0.8], \"radius\": 0.25},"
    "            {\"type\": \"disc\", \"center\": [0, 0, 1], \"normal\": [0, 2, 0], \"radius\": 1.25}],"
    " \"volumes\": [{\"name\": \"steam\", \"model\": \"gas\", \"bounds\": {\"min\": [-0.5, -0.5, 0], \"max\": [0.5, 0.5, 2],"
    "                \"shape\": \"sphere\"}, \"params\": {\"seed\": 7, \"octaves\": 5.5, \"density\": 3},"
    "               \"optics\": {\"absorption\": [0.1, 0.2, 0.3], \"scattering\": 0.75, \"emission\": [0, 0.5, 1],"
    "                           \"extinction\": 0.5, \"phase\": {\"type\": \"hg\", \"g\": -0.25}},"
    "               \"self_shadow\": false, \"shadow\": \"bounds\", \"comment\": \"a note\"},"
    "             {\"model\": \"uniform\", \"params\": {\"density\": 0.5}, \"optics\": {\"phase\": \"rayleigh\"},"
    "              \"shadow\": \"none\"},"
    "             {\"name\": \"c\", \"shape\": [{\"type\": \"sphere\", \"center\": [0, 0, 1], \"radius\": 1},"
    "                                     {\"type\": \"ellipsoid\", \"center\": [1, 0, 1], \"radii\": [1, 0.5, 0.25]},"
    "                                     {\"type\": \"box\", \"min\": [0, 0, 0], \"max\": [1, 1, 1], \"rounding\": 0.25},"
    "                                     {\"type\": \"blob\", \"center\": [0, 1, 1], \"radius\": 0.5, \"strength\": -0.5}],"
    "              \"params\": {\"displacement\": 0.5}}],"
    " \"march\": {\"integrator\": \"pov37\", \"step\": 0.025, \"shadow_step\": \"auto\", \"shadows\": \"table\","
    "            \"table_res\": 48, \"termination\": 0.01, \"jitter\": false, \"skip\": false, \"cache\": 40,"
    "            \"pov37\": {\"intervals\": 2, \"samples\": 20, \"aa_level\": 4, \"aa_threshold\": 0.05}}}";

static void test_full(wisp_context *ctx)
{
    wisp_scene *s = parse(ctx, full_scene);
    CHECK(s != NULL);
    if (!s)
        return;
    CHECK(s->camera.type == CAMERA_ORTHOGRAPHIC);
    CHECK_VEC(s->camera.position, 1.5, -7.25, 2.125);
    CHECK_VEC(s->camera.look_at, 0.5, 0.25, 1);
    CHECK_VEC(s->camera.up, 0, 0.125, 1);
    CHECK(s->camera.width == 6.5f);
    CHECK(s->width == 321 && s->height == 123 && s->spp == 4);

    CHECK(s->background.type == BACKGROUND_SKY);
    CHECK_VEC(s->background.color, 0.25, 0.5, 0.75);
    CHECK(s->background.sky.seed == 4000000000u);
    CHECK(s->background.sky.coverage == 0.375f && s->background.sky.sharpness == 0.625f);
    CHECK(s->background.sky.frequency == 3.5f && s->background.sky.terms == 9);
    CHECK(s->background.sky.sky[0] == F(0.1) && s->background.sky.sky[1] == F(0.2) &&
          s->background.sky.sky[2] == F(0.9));
    CHECK(s->background.sky.cloud[0] == F(0.95) && s->background.sky.cloud[2] == F(0.95));
    CHECK(s->background.sky_scale == 2.5f);
    CHECK_VEC(s->ambient, 0.05, 0.06, 0.07);

    CHECK(s->light_count == 2);
    CHECK(s->lights[0].type == LIGHT_DIRECTIONAL);
    CHECK_VEC(s->lights[0].direction, 0, 0, -1); /* normalised */
    CHECK_VEC(s->lights[0].color, 2, 1.5, 1);
    CHECK(s->lights[1].type == LIGHT_POINT);
    CHECK_VEC(s->lights[1].position, 3, 4, 5);
    CHECK_VEC(s->lights[1].color, 0.5, 0.5, 0.5);
    CHECK(s->lights[1].fade_distance == 2.5f && s->lights[1].fade_power == 1.5f);

    CHECK(s->solid_count == 5);
    const scene_solid *o = s->solids;
    CHECK(o[0].type == SOLID_PLANE);
    CHECK_VEC(o[0].normal, 0, 0, 1);
    CHECK(o[0].offset == -0.5f);
    CHECK(o[0].material.pigment == PIGMENT_CHECKER);
    CHECK_VEC(o[0].material.color1, 1, 0.5, 0.25);
    CHECK_VEC(o[0].material.color2, 0.125, 0.125, 0.125);
    CHECK(o[0].material.checker_size == 0.75f);
    CHECK(o[0].material.ambient == 0.2f && o[0].material.diffuse == 0.7f);
    CHECK(o[0].material.phong == 0.5f && o[0].material.phong_size == 20.0f);
    CHECK(o[1].type == SOLID_SPHERE && o[1].radius == 0.5f);
    CHECK_VEC(o[1].center, 1, 2, 3);
    /* A solid without a material gets the default one. */
    CHECK(o[1].material.pigment == PIGMENT_COLOR && o[1].material.ambient == 0.1f &&
          o[1].material.diffuse == 0.9f && o[1].material.phong == 0 && o[1].material.phong_size == 40.0f);
    CHECK_VEC(o[1].material.color, 0.8, 0.8, 0.8);
    CHECK(o[2].type == SOLID_BOX);
    CHECK_VEC(o[2].min, -1, -2, -3);
    CHECK_VEC(o[2].max, 1, 2, 3);
    CHECK_VEC(o[2].material.color, 0.3, 0.2, 0.1);
    CHECK(o[3].type == SOLID_CYLINDER && o[3].radius == 0.25f);
    CHECK_VEC(o[3].cap, 0, 0, 0.8);
    CHECK(o[4].type == SOLID_DISC && o[4].radius == 1.25f);
    CHECK_VEC(o[4].normal, 0, 1, 0);
    CHECK_VEC(o[4].center, 0, 0, 1);

    CHECK(wisp_scene_volume_count(s) == 3);
    size_t idx = 99;
    CHECK_OK(ctx, wisp_scene_find_volume(s, "c", &idx));
    CHECK(idx == 2);
    CHECK(wisp_scene_find_volume(s, "nope", &idx) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "nope") != NULL);
    CHECK(!strcmp(wisp_scene_volume_name(s, 1), "volume1"));
    const scene_volume *v = s->volumes;
    CHECK(!strcmp(v[0].name, "steam"));
    double p = 0, mn[3], mx[3];
    CHECK_OK(ctx, wisp_volume_get_param(v[0].volume, "seed", &p));
    CHECK(p == 7);
    CHECK_OK(ctx, wisp_volume_get_param(v[0].volume, "octaves", &p));
    CHECK(p == 5.5);
    CHECK_OK(ctx, wisp_volume_get_param(v[0].volume, "density", &p));
    CHECK(p == 3);
    wisp_volume_get_bounds(v[0].volume, mn, mx);
    CHECK(mn[0] == -0.5 && mn[1] == -0.5 && mn[2] == 0 && mx[0] == 0.5 && mx[1] == 0.5 && mx[2] == 2);
    CHECK(v[0].volume->bounds_shape == WISP_BOUNDS_SPHERE);
    CHECK_VEC(v[0].optics.absorption, 0.1, 0.2, 0.3);
    CHECK_VEC(v[0].optics.scattering, 0.75, 0.75, 0.75);
    CHECK_VEC(v[0].optics.emission, 0, 0.5, 1);
    CHECK(v[0].optics.extinction == 0.5f && v[0].optics.phase.kind == &phase_hg && v[0].optics.phase.p[0] == -0.25f);
    CHECK(v[0].self_shadow == 0 && v[0].shadow == SHADOW_BOUNDS);
    CHECK(v[1].optics.phase.kind == &phase_rayleigh && v[1].shadow == SHADOW_NONE && v[1].self_shadow == 1);
    CHECK_OK(ctx, wisp_volume_get_param(v[1].volume, "density", &p));
    CHECK(p == 0.5);
    /* The cloud without bounds: its shape's extent [-1,2]x[-1,1.5]x[0,2]
     * grown by displacement 0.5 plus 5% of the extent per axis. */
    CHECK(wisp_volume_primitive_count(v[2].volume) == 4);
    wisp_volume_get_bounds(v[2].volume, mn, mx);
    CHECK_NEAR(mn[0], -1 - 0.5 - 0.05 * 3, 1e-6);
    CHECK_NEAR(mx[0], 2 + 0.5 + 0.05 * 3, 1e-6);
    CHECK_NEAR(mn[1], -1 - 0.5 - 0.05 * 2.5, 1e-6);
    CHECK_NEAR(mx[1], 1.5 + 0.5 + 0.05 * 2.5, 1e-6);
    CHECK_NEAR(mn[2], 0 - 0.5 - 0.05 * 2, 1e-6);
    CHECK_NEAR(mx[2], 2 + 0.5 + 0.05 * 2, 1e-6);

    CHECK(s->march.integrator == WISP_INTEGRATOR_POV37);
    CHECK(s->march.step == 0.025f && s->march.shadow_step == 0);
    CHECK(s->march.shadows == SHADOWS_TABLE && s->march.table_res == 48);
    CHECK(s->march.termination == 0.01f && s->march.jitter == 0 && s->march.skip == 0);
    CHECK(s->march.cache_res == 40);
    CHECK(s->march.pov37.intervals == 2 && s->march.pov37.samples == 20);
    CHECK(s->march.pov37.aa_level == 4 && s->march.pov37.aa_threshold == 0.05f);
    wisp_scene_destroy(s);
}

/* Each bad scene: its status and text the message must contain (the JSON
 * path, and for some the reason). */
static const struct bad {
    const char *json;
    wisp_status status;
    const char *expect;
} bad[] = {
    {"{\"volumes\": [{\"model\": \"cloud\",}]}", WISP_STATUS_PARSE, "t.json:1:"},
    {"{\"camera\": {\"fov\": NaN}}", WISP_STATUS_PARSE, "no NaN"},
    {"{\"camera\": {\"fov\": 1e999}}", WISP_STATUS_INVALID_ARGUMENT, "camera.fov: is not a finite"},
    {"[1, 2]", WISP_STATUS_INVALID_ARGUMENT, "a scene object"},
    {"{} x", WISP_STATUS_PARSE, "t.json:1:4"},
    {"{\"volume\": []}", WISP_STATUS_INVALID_ARGUMENT, "volume: unknown key; did you mean \"volumes\"?"},
    {"{\"volumes\": [{\"model\": \"clod\"}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].model: unknown model \"clod\"; did you mean \"cloud\"?"},
    {"{\"volumes\": [{\"model\": 3}]}", WISP_STATUS_INVALID_ARGUMENT, "volumes[0].model: expected a model name"},
    {"{\"volumes\": [{\"parms\": {}}]}", WISP_STATUS_INVALID_ARGUMENT, "volumes[0].parms: unknown key"},
    {"{\"volumes\": [{\"params\": {\"octaves\": 40}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "t.json:1: volumes[0].params.octaves: 40 is above the maximum 16"},
    {"{\"volumes\": [{\"params\": {\"octave\": 4}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].params.octave: the cloud model has no parameter \"octave\"; did you mean \"octaves\"?"},
    {"{\"volumes\": [{\"params\": {\"power\": 2}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].params.power: the cloud model has no parameter \"power\"; it belongs to the gas model"},
    {"{\"volumes\": [{\"densty\": 2}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].densty: unknown key; model parameters go inside \"params\""},
    {"", WISP_STATUS_PARSE, "t.json: the file is empty"},
    {"{\"volumes\": [{\"params\": {\"seed\": 2.5}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].params.seed: 2.5 is not a whole number"},
    {"{\"volumes\": [{\"params\": {\"seed\": \"7\"}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].params.seed: expected a number, got the string \"7\""},
    {"{\"volumes\": [{\"params\": {\"density\": -1}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].params.density: -1 is below the minimum 0"},
    {"{\"volumes\": [{\"name\": \"a\"}, {\"name\": \"a\"}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[1].name: the name \"a\" is already used by volumes[0]"},
    {"{\"volumes\": [{\"name\": \"volume1\"}, {}]}", WISP_STATUS_INVALID_ARGUMENT, "volumes[1]: the name \"volume1\""},
    {"{\"volumes\": [{\"name\": \"a/b\"}]}", WISP_STATUS_INVALID_ARGUMENT, "volumes[0].name:"},
    {"{\"volumes\": [{\"bounds\": {\"min\": [0, 0, 0], \"max\": [1, 0, 1]}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].bounds.max:"},
    {"{\"volumes\": [{\"bounds\": {\"min\": [0, 0], \"max\": [1, 1, 1]}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].bounds.min: expected an array of 3 numbers"},
    {"{\"volumes\": [{\"bounds\": {\"shape\": \"cone\"}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].bounds.shape: unknown value \"cone\""},
    {"{\"volumes\": [{\"shape\": [{\"type\": \"sphere\", \"radius\": 0}]}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].shape[0].radius: 0 must be greater than 0"},
    {"{\"volumes\": [{\"shape\": [{\"type\": \"torus\"}]}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].shape[0].type: unknown value \"torus\""},
    {"{\"volumes\": [{\"shape\": [{\"type\": \"box\", \"radius\": 1}]}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].shape[0].radius: unknown key"},
    {"{\"volumes\": [{\"model\": \"gas\", \"shape\": []}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].shape: only the cloud model"},
    {"{\"volumes\": [{\"model\": \"grid\"}]}", WISP_STATUS_INVALID_ARGUMENT, "volumes[0]: a grid volume needs a \"file\""},
    {"{\"volumes\": [{\"model\": \"grid\", \"file\": \"missing.df3\"}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].file: cannot open \"missing.df3\""},
    {"{\"volumes\": [{\"model\": \"grid\", \"file\": \"x.png\"}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].file: \"x.png\": the grid model reads .df3 or .vdb"},
    {"{\"volumes\": [{\"optics\": {\"scattering\": [1, -0.5, 1]}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].optics.scattering[1]: -0.5 is negative"},
    {"{\"volumes\": [{\"optics\": {\"phase\": {\"type\": \"isotropic\", \"g\": 0.5}}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].optics.phase.g: the \"isotropic\" phase (isotropic) has no parameters"},
    {"{\"volumes\": [{\"optics\": {\"phase\": {\"type\": \"dual_hg\", \"weight\": 1.5}}}]}",
     WISP_STATUS_INVALID_ARGUMENT, "volumes[0].optics.phase.weight: 1.5 is above the maximum 1"},
    {"{\"volumes\": [{\"optics\": {\"phase\": {\"type\": \"hg_draine\", \"diameter\": 60}}}]}",
     WISP_STATUS_INVALID_ARGUMENT, "volumes[0].optics.phase.diameter: 60 is above the maximum 50"},
    {"{\"volumes\": [{\"optics\": {\"phase\": {\"type\": \"hg_draine\", \"g\": 0.5}}}]}",
     WISP_STATUS_INVALID_ARGUMENT, "volumes[0].optics.phase.g: the \"hg_draine\" phase (water droplets (HG + Draine)) has the parameters \"diameter\""},
    {"{\"volumes\": [{\"optics\": {\"phase\": {\"type\": \"hg\", \"g\": 1}}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].optics.phase.g: 1 must be less than 1"},
    {"{\"volumes\": [{\"self_shadow\": 1}]}", WISP_STATUS_INVALID_ARGUMENT,
     "volumes[0].self_shadow: expected true or false"},
    {"{\"volumes\": [{\"shadow\": \"soft\"}]}", WISP_STATUS_INVALID_ARGUMENT, "volumes[0].shadow: unknown value"},
    {"{\"volumes\": {}}", WISP_STATUS_INVALID_ARGUMENT, "volumes: expected an array"},
    {"{\"camera\": {\"fov\": 0}}", WISP_STATUS_INVALID_ARGUMENT, "camera.fov: 0 must be greater than 0"},
    {"{\"camera\": {\"fov\": 180}}", WISP_STATUS_INVALID_ARGUMENT, "camera.fov: 180 must be less than 180"},
    {"{\"camera\": {\"position\": [0, 0, 5], \"look_at\": [0, 0, 0]}}", WISP_STATUS_INVALID_ARGUMENT,
     "camera.up: the camera looks along its up vector"},
    {"{\"camera\": {\"position\": [1, 1, 1], \"look_at\": [1, 1, 1]}}", WISP_STATUS_INVALID_ARGUMENT,
     "camera.look_at: is the camera's position"},
    {"{\"camera\": {\"up\": [0, 0, 0]}}", WISP_STATUS_INVALID_ARGUMENT, "camera.up: is the zero vector"},
    {"{\"camera\": {\"type\": \"fisheye\"}}", WISP_STATUS_INVALID_ARGUMENT, "camera.type: unknown value \"fisheye\""},
    {"{\"camera\": {\"width\": 3}}", WISP_STATUS_INVALID_ARGUMENT, "camera.width: only an orthographic camera"},
    {"{\"camera\": {\"type\": \"orthographic\", \"width\": -3}}", WISP_STATUS_INVALID_ARGUMENT,
     "camera.width: -3 must be greater than 0"},
    {"{\"image\": {\"width\": 0}}", WISP_STATUS_INVALID_ARGUMENT, "image.width: 0 is below the minimum 1"},
    {"{\"image\": {\"height\": 20000}}", WISP_STATUS_INVALID_ARGUMENT, "image.height: 20000 is above the maximum 16384"},
    {"{\"image\": {\"spp\": 1.5}}", WISP_STATUS_INVALID_ARGUMENT, "image.spp: 1.5 is not a whole number"},
    {"{\"image\": {\"widht\": 10}}", WISP_STATUS_INVALID_ARGUMENT, "image.widht: unknown key; did you mean \"width\"?"},
    {"{\"background\": [0.5, -0.1, 0.5]}", WISP_STATUS_INVALID_ARGUMENT, "background[1]: -0.1 is negative"},
    {"{\"background\": \"blue\"}", WISP_STATUS_INVALID_ARGUMENT, "background: expected a colour"},
    {"{\"background\": {\"sky\": {\"texture\": \"perlin\"}}}", WISP_STATUS_INVALID_ARGUMENT,
     "background.sky.texture: unknown value \"perlin\""},
    {"{\"background\": {\"sky\": {\"coverage\": 2}}}", WISP_STATUS_INVALID_ARGUMENT,
     "background.sky.coverage: 2 is above the maximum 1"},
    {"{\"background\": {\"sky\": {\"terms\": 17}}}", WISP_STATUS_INVALID_ARGUMENT,
     "background.sky.terms: 17 is above the maximum 16"},
    {"{\"background\": {\"color\": [0, 0, 0]}}", WISP_STATUS_INVALID_ARGUMENT, "background: an object background needs"},
    {"{\"ambient\": -1}", WISP_STATUS_INVALID_ARGUMENT, "ambient: -1 is negative"},
    {"{\"lights\": [{\"type\": \"spot\"}]}", WISP_STATUS_INVALID_ARGUMENT,
     "lights[0].type: unknown value \"spot\"; expected one of directional, point"},
    {"{\"lights\": [{\"type\": \"directional\", \"direction\": [0, 0, 0]}]}", WISP_STATUS_INVALID_ARGUMENT,
     "lights[0].direction: is the zero vector"},
    {"{\"lights\": [{\"type\": \"directional\", \"position\": [0, 0, 1]}]}", WISP_STATUS_INVALID_ARGUMENT,
     "lights[0].position: a directional light has no position"},
    {"{\"lights\": [{\"type\": \"point\"}]}", WISP_STATUS_INVALID_ARGUMENT, "lights[0]: a point light needs a \"position\""},
    {"{\"lights\": [{\"type\": \"point\", \"position\": [0, 0, 1], \"direction\": [0, 0, 1]}]}",
     WISP_STATUS_INVALID_ARGUMENT, "lights[0].direction: a point light"},
    {"{\"lights\": [{\"type\": \"point\", \"position\": [0, 0, 1], \"fade_power\": 0}]}", WISP_STATUS_INVALID_ARGUMENT,
     "lights[0].fade_power: 0 must be greater than 0"},
    {"{\"lights\": [{\"color\": [1, 1, -1]}]}", WISP_STATUS_INVALID_ARGUMENT, "lights[0].color[2]: -1 is negative"},
    {"{\"solids\": [{\"type\": \"torus\"}]}", WISP_STATUS_INVALID_ARGUMENT, "solids[0].type: unknown value \"torus\""},
    {"{\"solids\": [{\"radius\": 1}]}", WISP_STATUS_INVALID_ARGUMENT, "solids[0]: a solid needs a \"type\""},
    {"{\"solids\": [{\"type\": \"plane\", \"radius\": 1}]}", WISP_STATUS_INVALID_ARGUMENT,
     "solids[0].radius: unknown key; valid keys here: type, normal, offset, material"},
    {"{\"solids\": [{\"type\": \"sphere\", \"radius\": -2}]}", WISP_STATUS_INVALID_ARGUMENT,
     "solids[0].radius: -2 must be greater than 0"},
    {"{\"solids\": [{\"type\": \"cylinder\", \"base\": [1, 1, 1], \"cap\": [1, 1, 1]}]}", WISP_STATUS_INVALID_ARGUMENT,
     "solids[0].cap: is the same point as base"},
    {"{\"solids\": [{\"type\": \"box\", \"min\": [0, 0, 0], \"max\": [1, 1, -1]}]}", WISP_STATUS_INVALID_ARGUMENT,
     "solids[0].max:"},
    {"{\"solids\": [{\"type\": \"plane\", \"material\": {\"color\": [0.5, 0.5, -0.5]}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "solids[0].material.color[2]: -0.5 is negative"},
    {"{\"solids\": [{\"type\": \"plane\", \"material\": {\"color\": {\"texture\": \"marble\"}}}]}",
     WISP_STATUS_INVALID_ARGUMENT, "solids[0].material.color.texture: unknown value \"marble\""},
    {"{\"solids\": [{\"type\": \"plane\", \"material\": {\"diffuse\": -1}}]}", WISP_STATUS_INVALID_ARGUMENT,
     "solids[0].material.diffuse: -1 is below the minimum 0"},
    {"{\"march\": {\"integrator\": \"rk4\"}}", WISP_STATUS_INVALID_ARGUMENT, "march.integrator: unknown value \"rk4\""},
    {"{\"march\": {\"step\": 0}}", WISP_STATUS_INVALID_ARGUMENT, "march.step: 0 must be greater than 0"},
    {"{\"march\": {\"step\": \"fast\"}}", WISP_STATUS_INVALID_ARGUMENT, "march.step: expected a length in metres or \"auto\""},
    {"{\"march\": {\"cache\": \"fast\"}}", WISP_STATUS_INVALID_ARGUMENT, "march.cache: expected \"auto\", \"off\" or a resolution, got \"fast\""},
    {"{\"march\": {\"cache\": 0}}", WISP_STATUS_INVALID_ARGUMENT, "march.cache: 0 is below the minimum 1"},
    {"{\"march\": {\"cache\": true}}", WISP_STATUS_INVALID_ARGUMENT, "march.cache: expected \"auto\", \"off\" or a resolution (voxels)"},
    {"{\"march\": {\"termination\": 1}}", WISP_STATUS_INVALID_ARGUMENT, "march.termination: 1 must be less than 1"},
    {"{\"march\": {\"pov37\": {\"samples\": 0}}}", WISP_STATUS_INVALID_ARGUMENT,
     "march.pov37.samples: 0 is below the minimum 1"},
    {"{\"march\": {\"pov37\": {\"aa\": 1}}}", WISP_STATUS_INVALID_ARGUMENT, "march.pov37.aa: unknown key"},
    {"{\"image\": {\"width\": 10}, \"image\": {\"width\": 20}}", WISP_STATUS_INVALID_ARGUMENT,
     "image: the key appears twice"},
    {"{\"comment\": 5}", WISP_STATUS_INVALID_ARGUMENT, "comment: expected a string"},
};

static void test_bad(wisp_context *ctx)
{
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        wisp_scene *s = (wisp_scene *)1;
        wisp_status st = wisp_scene_parse(ctx, bad[i].json, WISP_SOURCE_DIR "/tests/data", "t.json", &s);
        const char *msg = wisp_context_last_error(ctx);
        int ok = st == bad[i].status && s == NULL && strstr(msg, bad[i].expect) && !strncmp(msg, "t.json", 6);
        CHECK(ok);
        if (!ok)
            fprintf(stderr, "  bad[%zu] %s\n    status %s, message: %s\n    expected %s, containing: %s\n", i,
                    bad[i].json, wisp_status_string(st), msg, wisp_status_string(bad[i].status), bad[i].expect);
    }
}

/* Messages give the line of the offending key or array element. */
static void test_line_numbers(wisp_context *ctx)
{
    static const struct {
        const char *json, *expect;
    } cases[] = {
        {"{\n  \"volumes\": [\n    {\"model\": \"cloud\"},\n    {\"model\": \"gas\",\n"
         "     \"params\": {\n        \"seed\": 1,\n        \"octaves\": 40}}]}",
         "t.json:7: volumes[1].params.octaves: 40 is above the maximum 16"},
        {"{\"background\": [0.5,\n 0.5,\n -1]}", "t.json:3: background[2]: -1 is negative"},
        {"{\"lights\": [{},\n\n {\"type\": \"spot\"}]}", "t.json:3: lights[1].type: unknown value"},
        {"{\"a\": {\"b\": 1},\n \"camera\": {}}", "t.json:1: a: unknown key"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        wisp_scene *s = NULL;
        wisp_status st = wisp_scene_parse(ctx, cases[i].json, NULL, "t.json", &s);
        int ok = st == WISP_STATUS_INVALID_ARGUMENT && strstr(wisp_context_last_error(ctx), cases[i].expect);
        CHECK(ok);
        if (!ok)
            fprintf(stderr, "  line case %zu: %s\n    want: %s\n", i, wisp_context_last_error(ctx), cases[i].expect);
        wisp_scene_destroy(s);
    }
}

/* WISP_MAX_ALLOC bounds the image a scene may ask for. */
static void test_image_memory(wisp_context *ctx)
{
    setenv("WISP_MAX_ALLOC", "1000000", 1);
    wisp_scene *s = NULL;
    wisp_status st = wisp_scene_parse(ctx, "{\"image\": {\"width\": 1000, \"height\": 1000}}", NULL, "t.json", &s);
    CHECK(st == WISP_STATUS_INVALID_ARGUMENT && s == NULL);
    CHECK(strstr(wisp_context_last_error(ctx), "t.json:1: image: 1000x1000 needs") != NULL);
    /* 100 x 100 x 12 bytes = 120000 fits. */
    st = wisp_scene_parse(ctx, "{\"image\": {\"width\": 100, \"height\": 100}}", NULL, "t.json", &s);
    CHECK(st == WISP_STATUS_OK && s != NULL);
    wisp_scene_destroy(s);
    unsetenv("WISP_MAX_ALLOC");
}

/* Loading from a file: relative grid files resolve against its folder, and
 * a missing scene file is a bad argument naming it. */
static void test_load(wisp_context *ctx)
{
    wisp_scene *s = NULL;
    wisp_status st = wisp_scene_load(ctx, WISP_SOURCE_DIR "/tests/data/no-such-scene.json", &s);
    CHECK(st == WISP_STATUS_INVALID_ARGUMENT && s == NULL);
    CHECK(strstr(wisp_context_last_error(ctx), "no-such-scene.json") != NULL);
    st = wisp_scene_load(ctx, WISP_SOURCE_DIR "/examples/minimal.json", &s);
    CHECK(st == WISP_STATUS_OK && s && wisp_scene_volume_count(s) == 1);
    wisp_scene_destroy(s);
    s = NULL;
    st = wisp_scene_load(ctx, WISP_SOURCE_DIR "/examples/default.json", &s);
    CHECK(st == WISP_STATUS_OK && s && wisp_scene_volume_count(s) >= 1);
    if (st)
        fprintf(stderr, "  default.json: %s\n", wisp_context_last_error(ctx));
    wisp_scene_destroy(s);
    s = NULL;
    /* tests/data/bad/truncated.df3 sits beside bad/truncated_df3.json. */
    st = wisp_scene_load(ctx, WISP_SOURCE_DIR "/tests/data/bad/truncated_df3.json", &s);
    CHECK(st != WISP_STATUS_OK && s == NULL);
    CHECK(strstr(wisp_context_last_error(ctx), "volumes[0].file") != NULL);
}

/* Nesting deeper than 32 levels is refused with the path that leads there;
 * more than 1024 volumes are refused before any is built; a UTF-8 BOM is
 * accepted. */
static void test_limits(wisp_context *ctx)
{
    char json[1024];
    size_t n = 0;
    n += (size_t)snprintf(json + n, sizeof json - n, "{\"volumes\":[{\"model\":\"uniform\",\"params\":");
    for (int i = 0; i < 40; i++)
        n += (size_t)snprintf(json + n, sizeof json - n, "{\"a\":");
    n += (size_t)snprintf(json + n, sizeof json - n, "1");
    for (int i = 0; i < 40; i++)
        n += (size_t)snprintf(json + n, sizeof json - n, "}");
    snprintf(json + n, sizeof json - n, "}]}");
    wisp_scene *s = NULL;
    wisp_status st = wisp_scene_parse(ctx, json, NULL, "t.json", &s);
    CHECK(st == WISP_STATUS_PARSE && s == NULL);
    CHECK(strstr(wisp_context_last_error(ctx), "volumes[0].params.a.a") != NULL);
    CHECK(strstr(wisp_context_last_error(ctx), "nested deeper than 32") != NULL);

    size_t cap = 16 + 3 * 1025;
    char *many = malloc(cap);
    if (many) {
        size_t k = (size_t)snprintf(many, cap, "{\"volumes\":[");
        for (int i = 0; i < 1025; i++)
            k += (size_t)snprintf(many + k, cap - k, "%s{}", i ? "," : "");
        snprintf(many + k, cap - k, "]}");
        st = wisp_scene_parse(ctx, many, NULL, "t.json", &s);
        CHECK(st == WISP_STATUS_INVALID_ARGUMENT && s == NULL);
        CHECK(strstr(wisp_context_last_error(ctx), "t.json:1: volumes: 1025 volumes") != NULL);
        free(many);
    }

    s = parse(ctx, "\xEF\xBB\xBF{\"comment\": \"BOM and comments are fine\", \"ambient\": 0.25}");
    CHECK(s != NULL && s->ambient.y == 0.25f);
    wisp_scene_destroy(s);
}

/* A grid's relative file resolves against base_dir; with interpolate 0 the
 * density at a voxel centre is that voxel's stored value times "density". */
static void test_grid_relative(wisp_context *ctx)
{
    wisp_grid *g = NULL;
    CHECK_OK(ctx, wisp_grid_create(ctx, 2, 2, 2, &g));
    if (!g)
        return;
    float *d = wisp_grid_data(g);
    for (int i = 0; i < 8; i++)
        d[i] = (float)i / 7.0f;
    wisp_df3_options opt;
    wisp_df3_options_default(&opt);
    opt.bits = 16;
    opt.scale = 1.0;
    CHECK_OK(ctx, wisp_grid_write_df3(g, WISP_BINARY_DIR "/test_scene_json.df3", &opt));
    wisp_grid_destroy(g);
    wisp_scene *s = NULL;
    CHECK_OK(ctx, wisp_scene_parse(ctx,
                                   "{\"volumes\": [{\"model\": \"grid\", \"file\": \"test_scene_json.df3\","
                                   " \"bounds\": {\"min\": [0, 0, 0], \"max\": [2, 2, 2]},"
                                   " \"params\": {\"density\": 3, \"interpolate\": 0}}]}",
                                   WISP_BINARY_DIR, "g.json", &s));
    if (!s)
        return;
    const wisp_volume *v = wisp_scene_volume(s, 0);
    /* Voxel (1, 0, 1) holds 5/7, quantised to 16 bits. */
    double want = 3.0 * floor(5.0 / 7.0 * 65535.0 + 0.5) / 65535.0;
    CHECK_NEAR(wisp_volume_density(v, 1.5, 0.5, 1.5, 0.0), want, 1e-5);
    wisp_scene_destroy(s);
}

int main(void)
{
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx))
        return 1;
    test_smallest(ctx);
    test_full(ctx);
    test_bad(ctx);
    test_image_memory(ctx);
    test_load(ctx);
    test_limits(ctx);
    test_line_numbers(ctx);
    test_grid_relative(ctx);
    wisp_context_destroy(ctx);
    return check_summary();
}
