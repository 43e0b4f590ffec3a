/* test_scene_build.c: a scene made with the builder calls renders the same
 * bits as the scene file that states the same things (the peer is the JSON
 * reader; tolerance 0: both give the renderer the same numbers), with the
 * exact and the path integrator; and the builder's rules: no render before
 * commit, no change after it, a refused volume stays the caller's. */
#include <string.h>

#include "check.h"
#include <wisp/wisp.h>

static const char *json =
    "{\"camera\": {\"position\": [0.5, -4, 1], \"look_at\": [0, 0, 0.2], \"up\": [0, 0, 1],"
    "  \"fov\": 35},"
    " \"image\": {\"width\": 32, \"height\": 20, \"spp\": 2},"
    " \"background\": [0.3, 0.4, 0.6], \"ambient\": [0.05, 0.05, 0.08],"
    " \"lights\": [{\"type\": \"directional\", \"direction\": [1, 0.5, -2], \"color\": [1, 0.9, 0.8],"
    "              \"angle\": 2},"
    "             {\"type\": \"point\", \"position\": [-2, -1, 2], \"color\": [3, 3, 3],"
    "              \"fade_distance\": 2, \"fade_power\": 1.5}],"
    " \"march\": {\"integrator\": \"%s\"},"
    " \"volumes\": [{\"name\": \"puff\", \"model\": \"cloud\", \"params\": {\"seed\": 7, \"octaves\": 4},"
    "   \"bounds\": {\"min\": [-1, -1, -0.6], \"max\": [1, 1, 1]},"
    "   \"shape\": [{\"type\": \"sphere\", \"center\": [0, 0, 0.1], \"radius\": 0.7},"
    "             {\"type\": \"blob\", \"center\": [0.4, 0, 0.3], \"radius\": 0.5, \"strength\": 1}],"
    "   \"optics\": {\"absorption\": [0.1, 0.1, 0.1], \"scattering\": [2, 2, 2],"
    "              \"phase\": {\"type\": \"hg\", \"g\": 0.4}},"
    "   \"shadow\": \"bounds\"}]}";

static size_t phase_index(const char *name)
{
    for (size_t i = 0; i < wisp_phase_count(); i++) {
        wisp_phase_info info = {.size = sizeof info};
        if (wisp_phase_get_info(i, &info) == WISP_STATUS_OK && !strcmp(info.name, name))
            return i;
    }
    return (size_t)-1;
}

static wisp_volume *puff(wisp_context *ctx)
{
    wisp_volume *v = NULL;
    CHECK_OK(ctx, wisp_volume_create(ctx, "cloud", &v));
    CHECK_OK(ctx, wisp_volume_set_param(v, "seed", 7));
    CHECK_OK(ctx, wisp_volume_set_param(v, "octaves", 4));
    const double lo[3] = {-1, -1, -0.6}, hi[3] = {1, 1, 1};
    CHECK_OK(ctx, wisp_volume_set_bounds(v, lo, hi, WISP_BOUNDS_BOX));
    wisp_primitive p = {.size = sizeof p, .type = WISP_PRIM_SPHERE, .center = {0, 0, 0.1},
                        .radius = 0.7};
    CHECK_OK(ctx, wisp_volume_add_primitive(v, &p));
    wisp_primitive b = {.size = sizeof b, .type = WISP_PRIM_BLOB, .center = {0.4, 0, 0.3},
                        .radius = 0.5, .strength = 1};
    CHECK_OK(ctx, wisp_volume_add_primitive(v, &b));
    return v;
}

static wisp_scene *build(wisp_context *ctx, wisp_integrator integ)
{
    wisp_scene *s = NULL;
    CHECK_OK(ctx, wisp_scene_create(ctx, &s));
    if (!s)
        return NULL;
    wisp_camera_desc cam;
    wisp_camera_desc_default(&cam);
    double pos[3] = {0.5, -4, 1}, at[3] = {0, 0, 0.2};
    memcpy(cam.position, pos, sizeof pos);
    memcpy(cam.look_at, at, sizeof at);
    cam.fov = 35;
    CHECK_OK(ctx, wisp_scene_set_camera(s, &cam));
    CHECK_OK(ctx, wisp_scene_set_image(s, 32, 20, 2));
    const double bg[3] = {0.3, 0.4, 0.6}, amb[3] = {0.05, 0.05, 0.08};
    CHECK_OK(ctx, wisp_scene_set_background(s, bg, amb));
    wisp_light_desc l[2];
    wisp_light_desc_default(&l[0]);
    wisp_light_desc_default(&l[1]);
    l[0].direction[0] = 1, l[0].direction[1] = 0.5, l[0].direction[2] = -2;
    l[0].color[0] = 1, l[0].color[1] = 0.9, l[0].color[2] = 0.8;
    l[0].angle = 2;
    l[1].point = 1;
    l[1].position[0] = -2, l[1].position[1] = -1, l[1].position[2] = 2;
    l[1].color[0] = l[1].color[1] = l[1].color[2] = 3;
    l[1].fade_distance = 2;
    l[1].fade_power = 1.5;
    CHECK_OK(ctx, wisp_scene_set_lights(s, l, 2));
    CHECK_OK(ctx, wisp_scene_set_integrator(s, integ));
    wisp_optics_desc o;
    wisp_optics_desc_default(&o);
    o.absorption[0] = o.absorption[1] = o.absorption[2] = 0.1;
    o.scattering[0] = o.scattering[1] = o.scattering[2] = 2;
    o.phase = phase_index("hg");
    o.phase_params[0] = 0.4;
    o.shadow = 1;
    wisp_volume *v = puff(ctx);
    CHECK_OK(ctx, wisp_scene_add_volume(s, "puff", v, &o));
    return s;
}

static int same_image(const wisp_image *a, const wisp_image *b)
{
    if (!a || !b || wisp_image_width(a) != wisp_image_width(b) ||
        wisp_image_height(a) != wisp_image_height(b))
        return 0;
    size_t n = (size_t)wisp_image_width(a) * (size_t)wisp_image_height(a) * 3;
    return memcmp(wisp_image_pixels_const(a), wisp_image_pixels_const(b), n * sizeof(float)) == 0;
}

/* The new descriptors' size rule, NULL and the sky's reset: a struct whose
 * size is 0 (not filled by its _default) is refused with a message naming
 * the struct; set_march(NULL) is the defaults; set_sky(NULL) is the plain
 * colour again (the picture of a scene that never had a sky, exactly);
 * wisp_texture_gardner reads a desc of unknown size as the defaults. */
static void sized_structs(wisp_context *ctx)
{
    wisp_scene *s = NULL, *plain = NULL;
    CHECK_OK(ctx, wisp_scene_create(ctx, &s));
    CHECK_OK(ctx, wisp_scene_create(ctx, &plain));
    wisp_march_desc m;
    wisp_march_desc_default(&m);
    CHECK(m.size == sizeof m && m.table_res == 64 && m.shadows == 2 && m.cache == 0);
    m.size = 0;
    CHECK(wisp_scene_set_march(s, &m) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "wisp_march_desc: size 0") != NULL);
    CHECK_OK(ctx, wisp_scene_set_march(s, NULL));
    wisp_solid_desc so;
    memset(&so, 0, sizeof so);
    CHECK(wisp_scene_add_solid(s, &so) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "wisp_solid_desc: size 0") != NULL);
    CHECK(wisp_scene_add_solid(s, NULL) == WISP_STATUS_INVALID_ARGUMENT);
    wisp_solid_desc_default(&so);
    so.type = 7;
    CHECK(wisp_scene_add_solid(s, &so) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "wisp_scene_add_solid: type: 7 is not plane") != NULL);
    wisp_gardner_desc g;
    wisp_gardner_desc_default(&g);
    CHECK(g.size == sizeof g && g.terms == 7);
    g.size = 3;
    CHECK(wisp_scene_set_sky(s, &g) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "wisp_gardner_desc: size 3") != NULL);
    float a[3], b[3];
    wisp_texture_gardner(&g, 0.3f, 0.7f, a);
    wisp_texture_gardner(NULL, 0.3f, 0.7f, b);
    CHECK(memcmp(a, b, sizeof a) == 0);
    wisp_gardner_desc_default(&g);
    g.coverage = 0.8f;
    CHECK_OK(ctx, wisp_scene_set_sky(s, &g));
    CHECK_OK(ctx, wisp_scene_set_sky(s, NULL));
    CHECK(wisp_scene_set_sky_light(s, 2) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_scene_set_view(s, 0, 2) == WISP_STATUS_INVALID_ARGUMENT); /* linear has no key */
    CHECK_OK(ctx, wisp_scene_set_image(s, 16, 10, 1));
    CHECK_OK(ctx, wisp_scene_set_image(plain, 16, 10, 1));
    CHECK_OK(ctx, wisp_scene_commit(s));
    CHECK_OK(ctx, wisp_scene_commit(plain));
    wisp_image *x = NULL, *y = NULL;
    CHECK_OK(ctx, wisp_render(s, NULL, NULL, NULL, &x));
    CHECK_OK(ctx, wisp_render(plain, NULL, NULL, NULL, &y));
    CHECK(same_image(x, y));
    wisp_image_destroy(x);
    wisp_image_destroy(y);
    wisp_scene_destroy(s);
    wisp_scene_destroy(plain);
}

/* A grid-model volume over [-1, 1]^3 whose 4^3 voxels read value. */
static wisp_volume *cube_grid(wisp_context *ctx, float value, int commit)
{
    float data[64];
    for (int i = 0; i < 64; i++)
        data[i] = value;
    wisp_volume *v = NULL;
    CHECK_OK(ctx, wisp_volume_create(ctx, "grid", &v));
    const double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    CHECK_OK(ctx, wisp_volume_set_bounds(v, lo, hi, WISP_BOUNDS_BOX));
    CHECK_OK(ctx, wisp_volume_set_grid(v, 4, 4, 4, data));
    if (commit)
        CHECK_OK(ctx, wisp_volume_commit(v));
    return v;
}

static float image_max(const wisp_image *im, int channel)
{
    float mx = 0;
    for (size_t i = 0; im && i < 16 * 10; i++)
        mx = wisp_image_pixels_const(im)[3 * i + channel] > mx ? wisp_image_pixels_const(im)[3 * i + channel] : mx;
    return mx;
}

/* The emission grid's call: each bad value fails naming the call and the
 * field, leaves the scene as it was (it renders as a scene that never had
 * the call) and the grid with the caller, uncommitted; a good call makes
 * the smoke glow. */
static void emission_grid(wisp_context *ctx)
{
    wisp_scene *s = NULL, *plain = NULL;
    CHECK_OK(ctx, wisp_scene_create(ctx, &s));
    CHECK_OK(ctx, wisp_scene_create(ctx, &plain));
    wisp_scene *both[2] = {s, plain};
    for (int k = 0; k < 2; k++) {
        CHECK_OK(ctx, wisp_scene_set_image(both[k], 16, 10, 1));
        CHECK_OK(ctx, wisp_scene_add_volume(both[k], "smoke", cube_grid(ctx, 0.5f, 1), NULL));
        CHECK_OK(ctx, wisp_scene_add_volume(both[k], "puff", puff(ctx), NULL));
    }
    wisp_volume *flame = cube_grid(ctx, 1.5f, 0);
    wisp_volume *cloud = puff(ctx);
    wisp_emission_desc e;
    wisp_emission_desc_default(&e);
    CHECK(e.size == sizeof e && e.mode == WISP_EMISSION_BLACKBODY && e.temperature == 1000 &&
          e.intensity == 1 && e.strength == 1 && e.tint[1] == 1 && e.color[2] == 1 && !e.grid);
    struct {
        const char *what, *message;
        int mode;
        double strength, intensity, temperature;
        size_t size;
        const char *volume;
        int cloud_grid;
    } bad[] = {
        {"negative strength", "wisp_scene_set_volume_emission: strength: -1 ", 1, -1, 1, 1000,
         sizeof e, "smoke", 0},
        {"intensity above 1", "wisp_scene_set_volume_emission: intensity: 1.5 ", 0, 1, 1.5, 1000,
         sizeof e, "smoke", 0},
        {"intensity below 0", "wisp_scene_set_volume_emission: intensity: -0.25 ", 0, 1, -0.25,
         1000, sizeof e, "smoke", 0},
        {"temperature 0", "wisp_scene_set_volume_emission: temperature: 0 ", 0, 1, 1, 0, sizeof e,
         "smoke", 0},
        {"a mode", "wisp_scene_set_volume_emission: mode: 2 is not blackbody (0) or color (1)", 2,
         1, 1, 1000, sizeof e, "smoke", 0},
        {"a bad size", "wisp_emission_desc: size 0", 0, 1, 1, 1000, 0, "smoke", 0},
        {"a non-grid volume", "wisp_scene_set_volume_emission: volume \"puff\" is a cloud volume",
         0, 1, 1, 1000, sizeof e, "puff", 0},
        {"a non-grid emission grid",
         "wisp_scene_set_volume_emission: grid: a cloud volume is not a grid", 0, 1, 1, 1000,
         sizeof e, "smoke", 1},
        {"no such volume", "wisp_scene_set_volume_emission: the scene has no volume called \"fire\"",
         0, 1, 1, 1000, sizeof e, "fire", 0},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        wisp_emission_desc d = e;
        d.mode = bad[i].mode;
        d.strength = bad[i].strength;
        d.intensity = bad[i].intensity;
        d.temperature = bad[i].temperature;
        d.size = bad[i].size;
        wisp_status st = wisp_scene_set_volume_emission(s, bad[i].volume,
                                                        bad[i].cloud_grid ? cloud : flame, &d);
        CHECK(st == WISP_STATUS_INVALID_ARGUMENT);
        if (!strstr(wisp_context_last_error(ctx), bad[i].message))
            printf("%s: got \"%s\", want \"%s\"\n", bad[i].what, wisp_context_last_error(ctx),
                   bad[i].message);
        CHECK(strstr(wisp_context_last_error(ctx), bad[i].message) != NULL);
    }
    /* a committed grid placed elsewhere than its volume */
    wisp_volume *moved = cube_grid(ctx, 1.5f, 0);
    const double shift[16] = {1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    CHECK_OK(ctx, wisp_volume_set_transform(moved, shift));
    CHECK_OK(ctx, wisp_volume_commit(moved));
    CHECK(wisp_scene_set_volume_emission(s, "smoke", moved, NULL) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "grid: the emission grid must be committed and "
                                               "placed by volume \"smoke\"'s transform") != NULL);
    /* the scene's own volume as its emission grid */
    CHECK(wisp_scene_set_volume_emission(s, "smoke", (wisp_volume *)wisp_scene_volume(s, 0), NULL) ==
          WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "grid: this volume is already in the scene") != NULL);
    /* nothing changed: the refused grid is still the caller's and uncommitted
     * (its bounds may still be set), and the scene renders as the plain one */
    const double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    CHECK_OK(ctx, wisp_volume_set_bounds(flame, lo, hi, WISP_BOUNDS_BOX));
    CHECK(wisp_scene_volume_count(s) == 2);
    wisp_scene *ref = NULL;
    CHECK_OK(ctx, wisp_scene_create(ctx, &ref));
    CHECK_OK(ctx, wisp_scene_set_image(ref, 16, 10, 1));
    CHECK_OK(ctx, wisp_scene_add_volume(ref, "smoke", cube_grid(ctx, 0.5f, 1), NULL));
    CHECK_OK(ctx, wisp_scene_add_volume(ref, "puff", puff(ctx), NULL));
    CHECK_OK(ctx, wisp_scene_commit(ref));
    /* a good call, twice: the second grid replaces the first */
    wisp_emission_desc c = e;
    c.mode = WISP_EMISSION_COLOR;
    c.grid = "flame";
    c.color[0] = 4, c.color[1] = 1, c.color[2] = 0;
    CHECK_OK(ctx, wisp_scene_set_volume_emission(s, "smoke", cube_grid(ctx, 1.0f, 0), &c));
    CHECK_OK(ctx, wisp_scene_set_volume_emission(s, "smoke", flame, &c));
    CHECK_OK(ctx, wisp_scene_commit(s));
    CHECK_OK(ctx, wisp_scene_commit(plain));
    wisp_image *a = NULL, *b = NULL, *r = NULL;
    CHECK_OK(ctx, wisp_render(s, NULL, NULL, NULL, &a));
    CHECK_OK(ctx, wisp_render(plain, NULL, NULL, NULL, &b));
    CHECK_OK(ctx, wisp_render(ref, NULL, NULL, NULL, &r));
    CHECK(same_image(b, r));
    /* the colour mode's red is 4 times its green per unit of the grid: the
     * glow adds more red than green where the smoke is */
    CHECK(image_max(a, 0) - image_max(b, 0) > 0.05f);
    CHECK(image_max(a, 0) - image_max(b, 0) > 2.0f * (image_max(a, 1) - image_max(b, 1)));
    CHECK(wisp_scene_set_volume_emission(s, "smoke", moved, NULL) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "wisp_scene_set_volume_emission: the scene is committed") != NULL);
    wisp_image_destroy(a);
    wisp_image_destroy(b);
    wisp_image_destroy(r);
    wisp_volume_destroy(moved);
    wisp_volume_destroy(cloud);
    wisp_scene_destroy(s);
    wisp_scene_destroy(plain);
    wisp_scene_destroy(ref);
}

int main(void)
{
    wisp_context *ctx = NULL;
    CHECK(wisp_context_create(&ctx) == WISP_STATUS_OK);
    wisp_context_set_threads(ctx, 2);
    const char *names[2] = {"exact", "path"};
    const wisp_integrator integ[2] = {WISP_INTEGRATOR_EXACT, WISP_INTEGRATOR_PATH};
    for (int k = 0; k < 2; k++) {
        char text[4096];
        snprintf(text, sizeof text, json, names[k]);
        wisp_scene *from_file = NULL;
        CHECK_OK(ctx, wisp_scene_parse(ctx, text, NULL, "build.json", &from_file));
        wisp_scene *built = build(ctx, integ[k]);
        if (!from_file || !built)
            return check_summary();
        wisp_image *none = NULL;
        CHECK(wisp_render(built, NULL, NULL, NULL, &none) == WISP_STATUS_INVALID_ARGUMENT);
        CHECK(none == NULL && strstr(wisp_context_last_error(ctx), "wisp_scene_commit"));
        CHECK_OK(ctx, wisp_scene_commit(built));
        wisp_image *a = NULL, *b = NULL;
        CHECK_OK(ctx, wisp_render(from_file, NULL, NULL, NULL, &a));
        CHECK_OK(ctx, wisp_render(built, NULL, NULL, NULL, &b));
        CHECK(same_image(a, b));
        /* not a black picture that matches trivially: the cloud is lit */
        float mx = 0;
        for (size_t i = 0; a && i < 32 * 20 * 3; i++)
            mx = wisp_image_pixels_const(a)[i] > mx ? wisp_image_pixels_const(a)[i] : mx;
        CHECK(mx > 0.5f);
        size_t w = 0, h = 0;
        wisp_scene_image_size(built, &w, &h);
        CHECK(w == 32 && h == 20);
        CHECK(wisp_scene_volume_count(built) == 1 && !strcmp(wisp_scene_volume_name(built, 0), "puff"));
        wisp_image_destroy(a);
        wisp_image_destroy(b);
        /* committed: every setter refuses */
        CHECK(wisp_scene_set_image(built, 8, 8, 1) == WISP_STATUS_INVALID_ARGUMENT);
        CHECK(strstr(wisp_context_last_error(ctx), "committed") != NULL);
        CHECK(wisp_scene_set_lights(from_file, NULL, 0) == WISP_STATUS_INVALID_ARGUMENT);
        wisp_scene_destroy(from_file);
        wisp_scene_destroy(built);
    }
    /* refusals change nothing and leave the volume with the caller */
    wisp_scene *s = NULL;
    CHECK_OK(ctx, wisp_scene_create(ctx, &s));
    wisp_volume *v = puff(ctx);
    CHECK(wisp_scene_add_volume(s, ".bad", v, NULL) == WISP_STATUS_INVALID_ARGUMENT);
    wisp_optics_desc o;
    wisp_optics_desc_default(&o);
    o.phase = phase_index("hg");
    o.phase_params[0] = 1.0; /* g's bound 1 is open */
    CHECK(wisp_scene_add_volume(s, "a", v, &o) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "wisp_scene_add_volume: optics.phase.g: 1 must be less than 1") != NULL);
    CHECK(wisp_scene_volume_count(s) == 0);
    CHECK_OK(ctx, wisp_scene_add_volume(s, NULL, v, NULL));
    CHECK(!strcmp(wisp_scene_volume_name(s, 0), "volume0"));
    CHECK(wisp_scene_add_volume(s, "again", v, NULL) == WISP_STATUS_INVALID_ARGUMENT);
    wisp_camera_desc cam;
    wisp_camera_desc_default(&cam);
    cam.fov = 180;
    CHECK(wisp_scene_set_camera(s, &cam) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "wisp_scene_set_camera: fov: 180 must be less than 180") != NULL);
    wisp_light_desc l;
    wisp_light_desc_default(&l);
    l.direction[0] = l.direction[1] = l.direction[2] = 0;
    CHECK(wisp_scene_set_lights(s, &l, 1) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_scene_set_image(s, 0, 10, 1) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_scene_set_integrator(s, (wisp_integrator)9) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK_OK(ctx, wisp_scene_commit(s));
    CHECK(wisp_scene_commit(s) == WISP_STATUS_INVALID_ARGUMENT);
    wisp_scene_destroy(s);
    sized_structs(ctx);
    emission_grid(ctx);
    wisp_context_destroy(ctx);
    return check_summary();
}
