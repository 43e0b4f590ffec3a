/* api_optics.c: the API boundary for the optics' defaults (wisp.h, "The
 * optics' defaults"): reads scene.h's rows, checks indices and sizes. */
#include <string.h>

#include "scene.h"
#include "wisp/wisp.h"

size_t wisp_optics_count(void) { return SCENE_OPTICS_COUNT; }

wisp_status wisp_optics_get_info(size_t index, wisp_optics_info *out)
{
    if (!out || index >= SCENE_OPTICS_COUNT || out->size < sizeof *out)
        return WISP_STATUS_INVALID_ARGUMENT;
    const scene_optics_row *r = &scene_optics_rows[index];
    size_t size = out->size;
    memset(out, 0, sizeof *out);
    out->size = size;
    out->name = r->name;
    out->default_value = r->def;
    out->artist_default = r->artist;
    out->min_value = r->min;
    out->max_value = r->max;
    out->unit = r->unit;
    out->help = r->help;
    return WISP_STATUS_OK;
}

const char *wisp_optics_default_phase(int artist)
{
    return artist ? scene_optics_phase_artist : scene_optics_phase_default;
}
