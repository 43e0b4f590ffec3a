/* scene_build_emission.c: a grid volume's emission grid (fire), what
 * wisp_scene_set_volume_emission and a scene file's "emission_grid" both
 * set (scene_build.h): the emitter's fields checked against the scene_keys
 * rows, then the second grid checked and attached. */
#include "scene_build.h"

#include <stdio.h>
#include <string.h>

#include "context.h"
#include "scene_keys.h"
#include "struct_size.h"
#include "volume.h"

/* What a desc without a grid name is called in messages and the export. */
static const char default_grid_name[] = "emission";

void scene_build_emission_default(wisp_emission_desc *d)
{
    scene_emitter e;
    emitter_default(&e);
    memset(d, 0, sizeof *d);
    d->size = sizeof *d;
    d->mode = WISP_EMISSION_BLACKBODY;
    d->grid = NULL;
    d->temperature = e.temperature;
    d->intensity = e.intensity;
    d->tint[0] = e.tint.x, d->tint[1] = e.tint.y, d->tint[2] = e.tint.z;
    d->color[0] = e.color.x, d->color[1] = e.color.y, d->color[2] = e.color.z;
    d->strength = e.strength;
}

wisp_status scene_check_emission(const scene_site *site, const wisp_emission_desc *d,
                                 scene_emitter *out)
{
    wisp_status st;
    const char *name = d->grid ? d->grid : default_grid_name;
    size_t len = strlen(name);
    if (len == 0 || len >= EMITTER_GRID_MAX)
        return site_fail(site, "grid", "a grid's name needs 1 to %d characters (got %zu)",
                         EMITTER_GRID_MAX - 1, len);
    if (d->mode != WISP_EMISSION_BLACKBODY && d->mode != WISP_EMISSION_COLOR)
        return site_fail(site, "mode", "%d is not blackbody (0) or color (1)", d->mode);
    scene_emitter e;
    emitter_default(&e);
    snprintf(e.grid, sizeof e.grid, "%s", name);
    if (d->mode == WISP_EMISSION_COLOR) {
        if ((st = site_color(site, "color", d->color)) ||
            (st = site_range(site, "strength", d->strength, scene_key_emission_strength)))
            return st;
        e.kind = EMITTER_COLOR;
        e.color = v3((float)d->color[0], (float)d->color[1], (float)d->color[2]);
        e.strength = (float)d->strength;
    } else {
        if ((st = site_range(site, "temperature", d->temperature, scene_key_emission_temperature)) ||
            (st = site_range(site, "intensity", d->intensity, scene_key_emission_intensity)) ||
            (st = site_color(site, "tint", d->tint)))
            return st;
        e.kind = EMITTER_BLACKBODY;
        e.temperature = (float)d->temperature;
        e.intensity = (float)d->intensity;
        e.tint = v3((float)d->tint[0], (float)d->tint[1], (float)d->tint[2]);
    }
    *out = e;
    return WISP_STATUS_OK;
}

/* The checks on the grid and its volume that need no change to either. */
static wisp_status check_grid(const scene_site *site, const wisp_scene *s, size_t index,
                              const wisp_volume *grid)
{
    const scene_volume *sv = &s->volumes[index];
    if (strcmp(volume_model(sv->volume), "grid"))
        return site_fail(site, NULL,
                         "volume \"%s\" is a %s volume; only a grid volume has a second grid to "
                         "emit by",
                         sv->name, volume_model(sv->volume));
    if (strcmp(volume_model(grid), "grid"))
        return site_fail(site, "grid",
                         "a %s volume is not a grid; an emission grid is a \"grid\" model volume",
                         volume_model(grid));
    for (size_t i = 0; i < s->volume_count; i++)
        if (s->volumes[i].volume == grid || s->volumes[i].emission == grid)
            return site_fail(site, "grid", "this volume is already in the scene (%s of \"%s\")",
                             s->volumes[i].volume == grid ? "the volume" : "the emission grid",
                             s->volumes[i].name);
    return WISP_STATUS_OK;
}

wisp_status scene_set_volume_emission(const scene_site *site, wisp_scene *s, size_t index,
                                      wisp_volume *grid, const scene_emitter *e)
{
    wisp_status st = check_grid(site, s, index, grid);
    if (st)
        return st;
    scene_volume *sv = &s->volumes[index];
    double want[16], have[16];
    volume_get_transform(sv->volume, want);
    volume_get_transform(grid, have);
    if (!grid->committed || memcmp(want, have, sizeof want))
        return site_fail(site, "grid",
                         "the emission grid must be committed and placed by volume \"%s\"'s "
                         "transform",
                         sv->name);
    volume_destroy(sv->emission);
    sv->emission = grid;
    sv->emitter = *e;
    return WISP_STATUS_OK;
}

wisp_status scene_build_volume_emission(wisp_scene *s, const char *name, wisp_volume *grid,
                                        const wisp_emission_desc *emission)
{
    static const char *call = "wisp_scene_set_volume_emission";
    wisp_status st = scene_build_check(s, call);
    if (st)
        return st;
    if (!name || !grid)
        return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: %s is NULL", call,
                         name ? "grid" : "name");
    size_t index = 0;
    while (index < s->volume_count && strcmp(s->volumes[index].name, name))
        index++;
    if (index == s->volume_count)
        return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: the scene has no volume called \"%.100s\"", call, name);
    wisp_emission_desc d;
    scene_build_emission_default(&d);
    if (emission &&
        (st = struct_size_read(s->ctx, "wisp_emission_desc", &d, sizeof d, emission, sizeof d)))
        return st;
    scene_site site = scene_site_call(s->ctx, call);
    scene_emitter e;
    if ((st = scene_check_emission(&site, &d, &e)) || (st = check_grid(&site, s, index, grid)))
        return st;
    if (!grid->committed) {
        /* placed as the volume is; a commit that fails leaves the caller's
         * volume as it was */
        double own[16], m[16];
        volume_get_transform(grid, own);
        volume_get_transform(s->volumes[index].volume, m);
        if ((st = volume_set_transform(grid, m)))
            return st;
        if ((st = volume_commit(grid))) {
            volume_set_transform(grid, own);
            return st;
        }
    }
    return scene_set_volume_emission(&site, s, index, grid, &e);
}
