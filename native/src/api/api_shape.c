/* api_shape.c: the API boundary for the primitive table (wisp.h,
 * "Implicit macro-shape primitives"): reads shape.h's rows, checks
 * indices and struct sizes. */
#include <string.h>

#include "shape.h"
#include "wisp/wisp.h"

size_t wisp_primitive_kind_count(void) { return shape_kind_count; }

wisp_status wisp_primitive_kind_get_info(size_t index, wisp_primitive_kind_info *out)
{
    if (!out || index >= shape_kind_count || out->size < sizeof *out)
        return WISP_STATUS_INVALID_ARGUMENT;
    const shape_kind *k = shape_kinds[index];
    size_t size = out->size;
    memset(out, 0, sizeof *out);
    out->size = size;
    out->name = k->name;
    out->title = k->title;
    out->help = k->help;
    out->key_count = (size_t)k->nkeys;
    return WISP_STATUS_OK;
}

wisp_status wisp_primitive_get_key(size_t index, size_t key, wisp_primitive_key_info *out)
{
    if (!out || index >= shape_kind_count || key >= (size_t)shape_kinds[index]->nkeys ||
        out->size < sizeof *out)
        return WISP_STATUS_INVALID_ARGUMENT;
    const shape_key *k = &shape_kinds[index]->keys[key];
    size_t size = out->size;
    memset(out, 0, sizeof *out);
    out->size = size;
    out->name = k->name;
    out->components = (size_t)k->components;
    out->default_value = k->def;
    out->min_value = k->min;
    out->max_value = k->max;
    out->min_exclusive = k->min_open;
    out->unit = k->unit;
    out->help = k->help;
    return WISP_STATUS_OK;
}
