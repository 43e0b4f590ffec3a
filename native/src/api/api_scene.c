/* api_scene.c: the API boundary of the scene section: loading a scene file,
 * parsing a string, and the read-only accessors.  Arguments are checked
 * here; scene_json.c assumes them valid. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "context.h"
#include "scene.h"
#include "scene_build.h"
#include "scene_json.h"

/* A scene file is text a person wrote; anything this large is a mistake
 * (a grid given as a scene, say) and is refused before it is read. */
#define SCENE_FILE_MAX ((size_t)64 << 20)

/* The folder part of path ("." when there is none), newly allocated. */
static char *folder_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        return strdup(".");
    if (slash == path)
        return strdup("/");
    size_t n = (size_t)(slash - path);
    char *d = malloc(n + 1);
    if (d) {
        memcpy(d, path, n);
        d[n] = '\0';
    }
    return d;
}

static wisp_status scene_load(wisp_context *ctx, const char *path, long frame, wisp_scene **out);

wisp_status wisp_scene_load(wisp_context *ctx, const char *path, wisp_scene **out)
{
    return scene_load(ctx, path, -1, out);
}

wisp_status wisp_scene_load_frame(wisp_context *ctx, const char *path, long frame, wisp_scene **out)
{
    if (frame < 0) {
        if (out)
            *out = NULL;
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: frame %ld is negative", path ? path : "",
                         frame);
    }
    return scene_load(ctx, path, frame, out);
}

static wisp_status scene_load(wisp_context *ctx, const char *path, long frame, wisp_scene **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !path || !out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "wisp_scene_load: NULL argument");
    wisp_clear_error(ctx);
    struct stat st;
    if (stat(path, &st) != 0) {
        int e = errno;
        return wisp_fail(ctx, e == ENOENT || e == ENOTDIR ? WISP_STATUS_INVALID_ARGUMENT : WISP_STATUS_IO,
                         "%s: cannot open the scene file: %s", path, strerror(e));
    }
    if (S_ISDIR(st.st_mode))
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: is a folder, not a scene file", path);
    if (st.st_size < 0 || (unsigned long long)st.st_size > SCENE_FILE_MAX)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: %lld bytes is too large for a scene file (limit %zu MiB)", path,
                         (long long)st.st_size, SCENE_FILE_MAX >> 20);
    FILE *f = fopen(path, "rb");
    if (!f)
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot open the scene file: %s", path, strerror(errno));
    size_t cap = (size_t)st.st_size + 1, len = 0;
    char *text = malloc(cap);
    if (!text) {
        fclose(f);
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory reading it", path);
    }
    len = fread(text, 1, cap - 1, f);
    int err = ferror(f);
    fclose(f);
    if (err) {
        free(text);
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: read error", path);
    }
    text[len] = '\0';
    char *dir = folder_of(path);
    if (!dir) {
        free(text);
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory", path);
    }
    wisp_status s = scene_json_parse_frame(ctx, text, len, dir, path, path, frame, out);
    free(dir);
    free(text);
    return s;
}

wisp_status wisp_scene_parse(wisp_context *ctx, const char *json, const char *base_dir,
                             const char *name, wisp_scene **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !json || !out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "wisp_scene_parse: NULL argument");
    wisp_clear_error(ctx);
    return scene_json_parse(ctx, json, strlen(json), base_dir ? base_dir : ".",
                            name ? name : "<string>", NULL, out);
}

void wisp_scene_destroy(wisp_scene *scene) { scene_destroy(scene); }

size_t wisp_scene_volume_count(const wisp_scene *scene) { return scene ? scene->volume_count : 0; }

const wisp_volume *wisp_scene_volume(const wisp_scene *scene, size_t index)
{
    return scene && index < scene->volume_count ? scene->volumes[index].volume : NULL;
}

const char *wisp_scene_volume_name(const wisp_scene *scene, size_t index)
{
    return scene && index < scene->volume_count ? scene->volumes[index].name : NULL;
}

wisp_status wisp_scene_find_volume(const wisp_scene *scene, const char *name, size_t *index)
{
    if (!scene || !name || !index)
        return WISP_STATUS_INVALID_ARGUMENT;
    for (size_t i = 0; i < scene->volume_count; i++)
        if (!strcmp(scene->volumes[i].name, name)) {
            *index = i;
            return WISP_STATUS_OK;
        }
    char list[WISP_ERROR_MAX / 2];
    size_t used = 0;
    list[0] = '\0';
    for (size_t i = 0; i < scene->volume_count && used + 4 < sizeof list; i++) {
        int n = snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", scene->volumes[i].name);
        if (n < 0)
            break;
        used += (size_t)n;
    }
    if (used >= sizeof list)
        used = sizeof list - 1;
    return wisp_fail(scene->ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: no volume named \"%s\" (%s%s)",
                     scene->source_path ? scene->source_path : "scene", name,
                     scene->volume_count ? "volumes: " : "the scene has no volumes", list);
}

void wisp_scene_image_size(const wisp_scene *scene, size_t *width, size_t *height)
{
    if (width)
        *width = scene ? (size_t)scene->width : 0;
    if (height)
        *height = scene ? (size_t)scene->height : 0;
}

void wisp_scene_set_seed(wisp_scene *scene, uint32_t seed)
{
    if (scene)
        scene->march.seed = seed;
}

void wisp_scene_image_view(const wisp_scene *scene, double *exposure, wisp_view *view)
{
    if (exposure)
        *exposure = scene ? scene->exposure : 0.0;
    if (view)
        *view = scene ? scene->view : WISP_VIEW_STANDARD;
}

/* ---- building (scene_build.c) --------------------------------------------- */

void wisp_camera_desc_default(wisp_camera_desc *cam)
{
    if (cam)
        scene_build_camera_default(cam);
}

void wisp_light_desc_default(wisp_light_desc *light)
{
    if (light)
        scene_build_light_default(light);
}

void wisp_optics_desc_default(wisp_optics_desc *optics)
{
    if (optics)
        scene_build_optics_default(optics);
}

wisp_status wisp_scene_create(wisp_context *ctx, wisp_scene **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "wisp_scene_create: NULL argument");
    return scene_build_create(ctx, out);
}

wisp_status wisp_scene_set_camera(wisp_scene *scene, const wisp_camera_desc *cam)
{
    return scene_build_camera(scene, cam);
}

wisp_status wisp_scene_set_lights(wisp_scene *scene, const wisp_light_desc *lights, size_t count)
{
    return scene_build_lights(scene, lights, count);
}

wisp_status wisp_scene_add_volume(wisp_scene *scene, const char *name, wisp_volume *volume,
                                  const wisp_optics_desc *optics)
{
    return scene_build_add_volume(scene, name, volume, optics);
}

void wisp_emission_desc_default(wisp_emission_desc *emission)
{
    if (emission)
        scene_build_emission_default(emission);
}

wisp_status wisp_scene_set_volume_emission(wisp_scene *scene, const char *name, wisp_volume *grid,
                                           const wisp_emission_desc *emission)
{
    return scene_build_volume_emission(scene, name, grid, emission);
}

wisp_status wisp_scene_set_background(wisp_scene *scene, const double color[3],
                                      const double ambient[3])
{
    return scene_build_background(scene, color, ambient);
}

wisp_status wisp_scene_set_image(wisp_scene *scene, size_t width, size_t height, int spp)
{
    return scene_build_image(scene, width, height, spp);
}

wisp_status wisp_scene_set_integrator(wisp_scene *scene, wisp_integrator integrator)
{
    return scene_build_integrator(scene, integrator);
}

void wisp_march_desc_default(wisp_march_desc *march)
{
    if (march)
        scene_build_march_default(march);
}

wisp_status wisp_scene_set_march(wisp_scene *scene, const wisp_march_desc *march)
{
    return scene_build_march(scene, march);
}

void wisp_solid_desc_default(wisp_solid_desc *solid)
{
    if (solid)
        scene_build_solid_default(solid);
}

wisp_status wisp_scene_add_solid(wisp_scene *scene, const wisp_solid_desc *solid)
{
    return scene_build_add_solid(scene, solid);
}

wisp_status wisp_scene_set_view(wisp_scene *scene, double exposure, int view)
{
    return scene_build_view(scene, exposure, view);
}

wisp_status wisp_scene_set_sky(wisp_scene *scene, const wisp_gardner_desc *sky)
{
    return scene_build_sky(scene, sky);
}

wisp_status wisp_scene_set_sky_scale(wisp_scene *scene, double scale)
{
    return scene_build_sky_scale(scene, scale);
}

wisp_status wisp_scene_set_sky_light(wisp_scene *scene, int on)
{
    return scene_build_sky_light(scene, on);
}

wisp_status wisp_scene_commit(wisp_scene *scene) { return scene_build_commit(scene); }
