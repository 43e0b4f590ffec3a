/* model_lookup.c: the density models' parameter tables read by model name
 * or index (model_lookup.h). */
#include "model_lookup.h"

#include "density.h"

const char *model_lookup_name(size_t i)
{
    const density_model *m = density_model_at(i);
    return m ? m->name : NULL;
}

const char *model_lookup_help(size_t i)
{
    const density_model *m = density_model_at(i);
    return m ? m->help : NULL;
}

wisp_status model_lookup_param_count(const char *model, size_t *count)
{
    const density_model *m = density_model_find(model);
    if (!m || !count)
        return WISP_STATUS_INVALID_ARGUMENT;
    *count = m->param_count;
    return WISP_STATUS_OK;
}

wisp_status model_lookup_param_info(const char *model, size_t index, wisp_param_info *out)
{
    const density_model *m = density_model_find(model);
    if (!m || !out || index >= m->param_count)
        return WISP_STATUS_INVALID_ARGUMENT;
    const density_param_row *r = &m->params[index];
    *out = (wisp_param_info){sizeof *out, r->name,    r->type, r->default_value, r->min_value,
                             r->max_value, r->unit, r->help};
    return WISP_STATUS_OK;
}

const char *model_lookup_param_choice(const char *model, size_t index, size_t value)
{
    const density_model *m = density_model_find(model);
    if (!m || index >= m->param_count || m->params[index].type != WISP_PARAM_ENUM ||
        !m->param_choices || !m->param_choices[index] || (double)value > m->params[index].max_value)
        return NULL;
    const char *const *names = m->param_choices[index];
    for (size_t i = 0; names[i]; i++)
        if (i == value)
            return names[i];
    return NULL;
}
