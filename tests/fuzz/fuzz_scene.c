/* fuzz_scene.c: the scene JSON reader on arbitrary bytes.
 *
 * wisp_scene_parse() gets the input as a NUL-terminated string with a base
 * folder that holds two small df3 files (grid.df3, x.df3), so that "grid"
 * volumes with a relative "file" can succeed.  A parsed scene is then used as
 * a caller would: every volume probed and baked 2x2x2 (fuzz_common.h), names
 * looked up, the image size read, and a one-pixel render with coarsened
 * march settings (below).  fuzz_scene_mutator.c is its structure-aware
 * mutator.
 *
 * Built for libFuzzer, the library is compiled with smaller set-up tables
 * and step caps (tests/fuzz/CMakeLists.txt says which), so a committed cloud
 * and its render cost microseconds, not tens of milliseconds; the replay
 * build uses the library as shipped. */
#include "fuzz_render.h"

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
        fuzz_render_tiny(ctx, scene);
        wisp_scene_destroy(scene);
    }
    wisp_context_destroy(ctx);
    free(json);
    return 0;
}
