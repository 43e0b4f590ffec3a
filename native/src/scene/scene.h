/* scene.h: layer 4, the scene a render or an export reads: camera, image,
 * background, ambient, lights, solids with finishes, volumes with optics, and
 * the march settings.  scene_json.c fills it from a file (docs/scene-format.md
 * is the contract); render, march and pov_export only read it.  After
 * wisp_scene_load returns, a scene is immutable and may be read by many
 * threads. */
#ifndef WISP_SCENE_H
#define WISP_SCENE_H

#include <stddef.h>
#include "density.h"
#include "emitter.h"
#include "phase.h"
#include "vec.h"
#include "wisp/wisp.h"

#define SCENE_NAME_MAX 64

typedef enum camera_type { CAMERA_PERSPECTIVE = 0, CAMERA_ORTHOGRAPHIC = 1 } camera_type;

typedef struct scene_camera {
    camera_type type;
    vec3 position, look_at, up; /* up need not be orthogonal; default +Z */
    float fov;                  /* perspective: horizontal angle, degrees, (0, 180) */
    float width;                /* orthographic: image width in metres */
} scene_camera;

typedef enum light_type { LIGHT_DIRECTIONAL = 0, LIGHT_POINT = 1 } light_type;

typedef struct scene_light {
    light_type type;
    vec3 direction; /* directional: unit vector, the way the light travels */
    vec3 position;  /* point */
    vec3 color;
    float fade_distance, fade_power; /* point: POV-Ray fade, 2/(1+(d/fd)^fp); fd <= 0: none */
    float angle;    /* directional: angular diameter, degrees (Blender's sun angle); the
                     * path integrator draws directions over the disc, the others use
                     * its centre */
} scene_light;

typedef enum solid_type {
    SOLID_PLANE = 0,    /* points p with normal . p = offset */
    SOLID_SPHERE = 1,
    SOLID_BOX = 2,
    SOLID_CYLINDER = 3, /* capped, from base to cap */
    SOLID_DISC = 4
} solid_type;

typedef enum pigment_type { PIGMENT_COLOR = 0, PIGMENT_CHECKER = 1 } pigment_type;

typedef struct scene_material {
    pigment_type pigment;
    vec3 color;            /* PIGMENT_COLOR */
    vec3 color1, color2;   /* PIGMENT_CHECKER (figure 2.1) */
    float checker_size;    /* metres per tile (default 1) */
    float ambient, diffuse, phong, phong_size; /* POV-Ray finish; defaults 0.1 0.9 0 40 */
} scene_material;

typedef struct scene_solid {
    solid_type type;
    vec3 normal;   /* plane, disc: unit */
    float offset;  /* plane */
    vec3 center;   /* sphere, disc */
    float radius;  /* sphere, cylinder, disc */
    vec3 min, max; /* box */
    vec3 base, cap; /* cylinder */
    scene_material material;
} scene_solid;

/* ARCHITECTURE.md, the optical model: sigma_t = d (A + x S), sigma_s = d S,
 * epsilon = d E, per channel. */
typedef struct scene_optics {
    vec3 absorption, scattering, emission;
    float extinction; /* x, default 1 */
    phase_fn phase;   /* prepared (phase.h) */
} scene_optics;

/* The optics' defaults, one row per key of a scene file's "optics"
 * (optics_table.c): the scene file's default, the Blender panel's artist
 * default, the range (each channel) and what it is. */
enum {
    SCENE_OPTICS_ABSORPTION,
    SCENE_OPTICS_SCATTERING,
    SCENE_OPTICS_EMISSION,
    SCENE_OPTICS_EXTINCTION,
    SCENE_OPTICS_COUNT
};
typedef struct scene_optics_row {
    const char *name;
    double def, artist, min, max;
    const char *unit, *help;
} scene_optics_row;
extern const scene_optics_row scene_optics_rows[SCENE_OPTICS_COUNT];
/* The phase kind a volume without "phase" gets ("isotropic"), and the
 * panel's ("hg"). */
extern const char *const scene_optics_phase_default, *const scene_optics_phase_artist;

/* How a volume shadows solids (figure 3.4). */
typedef enum volume_shadow { SHADOW_DENSITY = 0, SHADOW_BOUNDS = 1, SHADOW_NONE = 2 } volume_shadow;

typedef struct scene_volume {
    char name[SCENE_NAME_MAX];
    wisp_volume *volume; /* committed, owned by the scene */
    scene_optics optics;
    int self_shadow;     /* attenuate light inside this volume (thesis 4.2) */
    volume_shadow shadow;
    /* Fire (emitter.h): the emission-only volume of a second grid of the
     * same file, committed and owned by the scene (NULL: none), and how
     * its values emit.  It neither absorbs nor scatters nor shadows;
     * the integrators march it as a volume of its own with its own bounds,
     * and the POV-Ray export writes it as an emitting media. */
    wisp_volume *emission;
    scene_emitter emitter;
} scene_volume;

typedef enum background_type { BACKGROUND_COLOR = 0, BACKGROUND_SKY = 1 } background_type;

typedef struct scene_background {
    background_type type;
    vec3 color;             /* BACKGROUND_COLOR; also the sky's colour below the horizon */
    wisp_gardner_desc sky;  /* BACKGROUND_SKY: Gardner texture on a dome */
    float sky_scale;        /* dome texture scale (default 1) */
} scene_background;

typedef enum march_shadows { SHADOWS_RAYS = 0, SHADOWS_NONE = 1, SHADOWS_TABLE = 2 } march_shadows;

typedef struct march_pov37 {
    int intervals;      /* default 1 */
    int samples;        /* default 10 */
    int aa_level;       /* default 3 */
    float aa_threshold; /* default 0.1 */
    int multiple_scattering; /* the exact integrator's multiple-scattering grid as isotropic
                              * emission, in the pov37 integrator and export-pov (default 0) */
} march_pov37;

/* Nodes along the longest side of the multiple-scattering grid when a
 * scene asks for it without a resolution, and its paths per node (scene.c):
 * the resolution, not the paths, limits the grid at optical depth 15 and
 * on a front-lit cumulus (docs/rendering.md, the approximation against
 * Cycles), so the time goes to nodes. */
#define MARCH_MS_DEFAULT_RES 40

typedef struct march_settings {
    wisp_integrator integrator; /* EXACT, POV37 or PATH */
    int max_bounces;            /* path: scattering events on a path at most; 1 is single
                                 * scattering (Cycles' volume bounces 0) */
    unsigned seed;              /* path: picks the random streams (two seeds measure noise) */
    int ms_res;                 /* exact: multiple-scattering light grid (march_msgrid.h),
                                 * nodes along the longest side; 0: single scattering */
    int ms_paths;               /* exact: light paths per grid node (march_msgrid.h) */
    float noise_target;         /* relative standard error at which a pixel stops taking
                                 * samples (render.c), in [0, 1); 0: every pixel takes spp */
    float step;                 /* view step, metres; 0 = auto from the bounds */
    float shadow_step;          /* shadow-ray step; 0 = auto */
    march_shadows shadows;
    int table_res;              /* shadow-table voxels along the longest side */
    float termination;          /* stop below this transmittance (default 0.005) */
    int jitter;                 /* jittered first step (exact integrator) */
    int skip;                   /* empty-space skipping on (default 1) */
    int cache_res;              /* density cache (march_cache.h): voxels along the longest
                                 * side; 0 auto (the default), -1 off */
    march_pov37 pov37;
} march_settings;

struct wisp_scene {
    wisp_context *ctx;
    scene_camera camera;
    int width, height, spp;
    double exposure;            /* PNG output: EV (image.exposure, default 0) */
    wisp_view view;             /* PNG output: image.view (default standard) */
    scene_background background;
    vec3 ambient;
    int sky_light;       /* the background lights the volumes, as Blender's world does
                          * (path: exactly; the others: not at all) */
    scene_light *lights;
    size_t light_count;
    scene_solid *solids;
    size_t solid_count;
    scene_volume *volumes;
    size_t volume_count;
    march_settings march;
    int building;      /* made by scene_build_create and not yet committed */
    char *source_path; /* the file it came from, or NULL */
    char *base_dir;    /* folder for relative files, or NULL */
};

/* Defaults of every field (docs/scene-format.md): a scene with no volumes. */
void scene_init_defaults(wisp_scene *s);
/* Frees a scene and the volumes it owns; NULL is a no-op (wisp_scene_destroy). */
void scene_destroy(wisp_scene *scene);
void scene_optics_default(scene_optics *o);
void scene_material_default(scene_material *m);

/* The light a scene file without "lights"
 * gets: a sun from above-front-left (docs/scene-format.md, "Defaults"). */
void scene_light_default(scene_light *l);
/* The default camera's view direction (unit, from the camera towards what it
 * frames): from the front (-Y side) looking +Y, slightly from above. */
vec3 scene_default_view_direction(void);

#endif
