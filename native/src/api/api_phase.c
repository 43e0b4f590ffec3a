/* api_phase.c: the API boundary for the phase-function table (wisp.h,
 * "Phase functions"): reads phase.h's table, checks indices and
 * parameters. */
#include <math.h>
#include <string.h>

#include "phase.h"
#include "struct_size.h"
#include "wisp/wisp.h"

size_t wisp_phase_count(void) { return phase_kind_count; }

wisp_status wisp_phase_get_info(size_t index, wisp_phase_info *out)
{
    if (!out || index >= phase_kind_count || out->size < sizeof *out)
        return WISP_STATUS_INVALID_ARGUMENT;
    const phase_kind *k = phase_kinds[index];
    size_t size = out->size;
    memset(out, 0, sizeof *out);
    out->size = size;
    out->name = k->name;
    out->title = k->title;
    out->help = k->help;
    out->pov_type = k->pov_type;
    out->param_count = (size_t)k->nparams;
    return WISP_STATUS_OK;
}

wisp_status wisp_phase_param_info(size_t index, size_t param, wisp_param_info *out)
{
    if (!out || index >= phase_kind_count || param >= (size_t)phase_kinds[index]->nparams)
        return WISP_STATUS_INVALID_ARGUMENT;
    const phase_param *pr = &phase_kinds[index]->params[param];
    const wisp_param_info row = {sizeof row, pr->name, WISP_PARAM_FLOAT, pr->def, pr->min,
                                 pr->max,    pr->unit, pr->help};
    return struct_size_write(NULL, "wisp_param_info", out, &row, sizeof row, sizeof row);
}

wisp_status wisp_phase_eval(size_t index, const double *params, size_t nparams, double alpha,
                            double *k)
{
    if (!k || index >= phase_kind_count || !(alpha >= -1.0 && alpha <= 1.0))
        return WISP_STATUS_INVALID_ARGUMENT;
    const phase_kind *kind = phase_kinds[index];
    if (nparams != (size_t)kind->nparams || (nparams && !params))
        return WISP_STATUS_INVALID_ARGUMENT;
    phase_fn f;
    phase_init(&f, kind);
    for (size_t i = 0; i < nparams; i++) {
        f.p[i] = (float)params[i];
        if (!phase_param_ok(&kind->params[i], f.p[i]))
            return WISP_STATUS_INVALID_ARGUMENT;
    }
    phase_prepare(&f);
    *k = phase_eval(&f, (float)alpha);
    return WISP_STATUS_OK;
}
