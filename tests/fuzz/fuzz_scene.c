/* fuzz_scene.c: the scene JSON reader on arbitrary bytes.
 *
 * wisp_scene_parse() gets the input as a NUL-terminated string with a base
 * folder that holds two small df3 files (grid.df3, x.df3), so that "grid"
 * volumes with a relative "file" can succeed.  A parsed scene is then used as
 * a caller would: every volume probed and baked 3x3x3 (fuzz_common.h), names
 * looked up, the image size read, and a one-pixel render with coarsened
 * march settings (below).  fuzz_scene_mutator.c is its structure-aware
 * mutator.
 *
 * Built for libFuzzer, the library is compiled with smaller set-up tables
 * (tests/fuzz/CMakeLists.txt: cloud culling cells and empty-space cells 4 a
 * side, noise lattice 8), so a committed cloud costs microseconds, not tens
 * of milliseconds; the replay build uses the library as shipped. */
#include "fuzz_common.h"

#include "scene.h"

static bool fuzz_progress(void *user, double done)
{
    (void)done;
    int *calls = user;
    return ++*calls < 64;
}

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_limit_memory();
    char path[600];
    snprintf(path, sizeof path, "%s/grid.df3", fuzz_tmpdir());
    fuzz_write_small_df3(path, 4, 3, 2);
    snprintf(path, sizeof path, "%s/x.df3", fuzz_tmpdir());
    fuzz_write_small_df3(path, 2, 2, 2);
    return 0;
}

/* The render of a parsed scene is capped so that it costs well under a
 * millisecond whatever the file asks for: it exists to reach the marcher's
 * code (integrators, shadows, tables, caches, skipping, solids, sky) with
 * the scene's settings, not to make a picture.  The harness owns the scene,
 * so it may coarsen its settings: at most RENDER_STEPS view steps and
 * shadow steps across the largest volume, a density cache of
 * RENDER_CACHE_RES voxels along the longest side whatever size (or auto) the
 * scene asks for (off stays off), shadow tables of at most
 * RENDER_TABLE_RES, POV-Ray 3.7 sampling of at most 4 samples, 2 intervals
 * and one level of refinement, and a 1x1 image with one sample.
 * Scenes with more lights, volumes or solids than a few are parsed and
 * probed but not rendered. */
#define RENDER_STEPS 8.0f
#define RENDER_CACHE_RES 4
#define RENDER_TABLE_RES 4

static void coarsen_march(wisp_scene *s)
{
    float diag = 0.0f;
    for (size_t i = 0; i < s->volume_count; i++) {
        double lo[3], hi[3], d = 0;
        wisp_volume_get_bounds(s->volumes[i].volume, lo, hi);
        for (int a = 0; a < 3; a++)
            d += (hi[a] - lo[a]) * (hi[a] - lo[a]);
        if ((float)sqrt(d) > diag)
            diag = (float)sqrt(d);
    }
    march_settings *m = &s->march;
    float coarse = diag / RENDER_STEPS;
    if (coarse > 0.0f && isfinite(coarse)) {
        if (!(m->step >= coarse))
            m->step = coarse;
        if (!(m->shadow_step >= coarse))
            m->shadow_step = coarse;
    }
    if (m->cache_res >= 0)
        m->cache_res = RENDER_CACHE_RES;
    if (m->table_res > RENDER_TABLE_RES)
        m->table_res = RENDER_TABLE_RES;
    if (m->pov37.samples > 4)
        m->pov37.samples = 4;
    if (m->pov37.intervals > 2)
        m->pov37.intervals = 2;
    if (m->pov37.aa_level > 2)
        m->pov37.aa_level = 2;
    /* the multiple-scattering grid (exact, or pov37 with its
     * multiple_scattering, which takes the default res when none is set) */
    if (m->ms_res > 4 || (m->ms_res == 0 && m->pov37.multiple_scattering))
        m->ms_res = 4;
    if (m->ms_paths > 2)
        m->ms_paths = 2;
}

static bool render_is_small(const wisp_scene *s)
{
    return s->light_count <= 4 && s->volume_count <= 4 && s->solid_count <= 8;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *json = malloc(size + 1);
    if (!json)
        return 0;
    memcpy(json, data, size);
    json[size] = '\0';
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK) {
        free(json);
        return 0;
    }
    wisp_context_set_threads(ctx, 1);
    wisp_scene *scene = NULL;
    wisp_status s = wisp_scene_parse(ctx, json, fuzz_tmpdir(), "fuzz.json", &scene);
    FUZZ_ASSERT_MESSAGE(ctx, s);
    fuzz_log(ctx, "wisp_scene_parse", s);
    if (s == WISP_STATUS_OK) {
        FUZZ_ASSERT(scene != NULL);
        size_t n = wisp_scene_volume_count(scene);
        for (size_t i = 0; i < n; i++) {
            const wisp_volume *v = wisp_scene_volume(scene, i);
            const char *name = wisp_scene_volume_name(scene, i);
            FUZZ_ASSERT(v != NULL && name != NULL);
            size_t found = n;
            FUZZ_ASSERT(wisp_scene_find_volume(scene, name, &found) == WISP_STATUS_OK);
            FUZZ_ASSERT(found <= i && !strcmp(wisp_scene_volume_name(scene, found), name));
            fuzz_probe_volume(ctx, v, 0.0);
            double lo[3], hi[3];
            wisp_volume_get_bounds(v, lo, hi);
            fuzz_check_density(v, 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]), 2.5);
        }
        size_t w = 0, h = 0;
        wisp_scene_image_size(scene, &w, &h);
        FUZZ_ASSERT(w > 0 && h > 0);
        if (render_is_small(scene)) {
            coarsen_march(scene);
            wisp_render_options opt;
            wisp_render_options_default(&opt);
            opt.width = 1, opt.height = 1, opt.spp = 1;
            int calls = 0;
            wisp_image *img = NULL;
            wisp_status r = wisp_render(scene, &opt, fuzz_progress, &calls, &img);
            FUZZ_ASSERT_MESSAGE(ctx, r);
            fuzz_log(ctx, "wisp_render", r);
            if (r == WISP_STATUS_OK) {
                FUZZ_ASSERT(wisp_image_width(img) == 1 && wisp_image_height(img) == 1);
                const float *px = wisp_image_pixels_const(img);
                for (int k = 0; k < 3; k++)
                    FUZZ_ASSERT(isfinite(px[k]) && px[k] >= 0.0f);
            }
            wisp_image_destroy(img);
        }
        wisp_scene_destroy(scene);
    }
    wisp_context_destroy(ctx);
    free(json);
    return 0;
}
