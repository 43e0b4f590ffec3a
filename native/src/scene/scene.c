/* scene.c: layer 4, the defaults of every scene field and the scene's
 * lifetime.  docs/scene-format.md ("Defaults") documents each value set here;
 * change both together.  scene_json.c fills a scene from a file; render,
 * march and the POV-Ray export only read it. */
#include <stdlib.h>
#include <string.h>

#include "scene.h"

#include "texture2d.h"
#include "volume.h"

/* The camera looks +Y from the -Y side, 0.2 rad-ish (about 11 degrees) from
 * above: the front view of a cloud as the thesis's figures show them. */
vec3 scene_default_view_direction(void) { return v3_norm(v3(0.0f, 1.0f, -0.2f)); }

void scene_light_default(scene_light *l)
{
    memset(l, 0, sizeof *l);
    l->type = LIGHT_DIRECTIONAL;
    /* A sun above, in front of and to the left of the default camera (which
     * looks +Y, so its left is -X): the light travels +X, +Y and down, and
     * lights the side of the cloud the camera sees, leaving a shaded flank
     * on the right that shows the internal shadowing (thesis 4.2). */
    l->direction = v3_norm(v3(1.0f, 1.0f, -1.5f));
    l->position = v3(0.0f, 0.0f, 0.0f);
    l->color = v3(1.0f, 0.96f, 0.9f); /* a slightly warm sun */
    l->fade_distance = 0.0f;          /* no fade (POV-Ray's default) */
    l->fade_power = 2.0f;
    l->angle = 0.0f;                  /* a point-like sun */
}

void scene_optics_default(scene_optics *o)
{
    /* The rows of optics_table.c, grey. */
    const scene_optics_row *r = scene_optics_rows;
    float a = (float)r[SCENE_OPTICS_ABSORPTION].def, s = (float)r[SCENE_OPTICS_SCATTERING].def,
          e = (float)r[SCENE_OPTICS_EMISSION].def;
    o->absorption = v3(a, a, a);
    o->scattering = v3(s, s, s);
    o->emission = v3(e, e, e);
    o->extinction = (float)r[SCENE_OPTICS_EXTINCTION].def;
    phase_init(&o->phase, phase_kind_find(scene_optics_phase_default));
    phase_prepare(&o->phase);
}

void scene_material_default(scene_material *m)
{
    memset(m, 0, sizeof *m);
    m->pigment = PIGMENT_COLOR;
    m->color = v3(0.8f, 0.8f, 0.8f);
    m->color1 = v3(1.0f, 1.0f, 1.0f);
    m->color2 = v3(0.1f, 0.1f, 0.1f);
    m->checker_size = 1.0f;
    /* POV-Ray's default finish. */
    m->ambient = 0.1f;
    m->diffuse = 0.9f;
    m->phong = 0.0f;
    m->phong_size = 40.0f;
}

void scene_init_defaults(wisp_scene *s)
{
    wisp_context *ctx = s->ctx;
    memset(s, 0, sizeof *s);
    s->ctx = ctx;

    /* Placeholders: a scene file without a camera gets one that frames its
     * volumes (scene_json.c); these are what a scene with nothing to frame
     * keeps, the box [-1,1]^3 seen from the default direction. */
    s->camera.type = CAMERA_PERSPECTIVE;
    s->camera.look_at = v3(0.0f, 0.0f, 0.0f);
    s->camera.position = v3_madd(s->camera.look_at, scene_default_view_direction(), -6.0f);
    s->camera.up = v3(0.0f, 0.0f, 1.0f);
    s->camera.fov = 40.0f;
    s->camera.width = 4.0f;

    s->width = 640;
    s->height = 360;
    s->spp = 1;
    s->exposure = 0.0;
    s->view = WISP_VIEW_STANDARD;

    s->background.type = BACKGROUND_COLOR;
    s->background.color = v3(0.62f, 0.7f, 0.8f); /* soft blue-grey */
    texture2d_gardner_default(&s->background.sky);
    s->background.sky.size = sizeof s->background.sky;
    s->background.sky_scale = 1.0f;

    s->ambient = v3(0.1f, 0.1f, 0.1f);

    s->march.integrator = WISP_INTEGRATOR_EXACT;
    s->march.step = 0.0f;        /* auto */
    s->march.shadow_step = 0.0f; /* auto */
    s->march.shadows = SHADOWS_TABLE; /* 2x faster than rays on default.json, MAD 0.003 (docs/rendering.md) */
    s->march.table_res = 64;
    s->march.termination = 0.005f;
    s->march.jitter = 1;
    s->march.skip = 1;
    s->march.cache_res = 0; /* auto: bake costly volumes once per render (march_cache.h) */
    s->march.max_bounces = 64; /* Cycles' "full" volume bounces */
    s->march.ms_res = 0; /* single scattering, as the thesis and POV-Ray */
    s->march.ms_paths = 20;
    s->march.noise_target = 0.0f; /* every pixel takes all its samples */
 /* Cycles' default volume bounces are 0; 64 is its "full" */
    /* POV-Ray 3.7 media defaults (POVRAY.md 3.4). */
    s->march.pov37.intervals = 1;
    s->march.pov37.samples = 10;
    s->march.pov37.aa_level = 3;
    s->march.pov37.aa_threshold = 0.1f;
    s->march.pov37.multiple_scattering = 0; /* POV-Ray's single scattering */
}

void scene_destroy(wisp_scene *scene)
{
    if (!scene)
        return;
    for (size_t i = 0; i < scene->volume_count; i++) {
        volume_destroy(scene->volumes[i].volume);
        volume_destroy(scene->volumes[i].emission);
    }
    free(scene->volumes);
    free(scene->lights);
    free(scene->solids);
    free(scene->source_path);
    free(scene->base_dir);
    free(scene);
}
