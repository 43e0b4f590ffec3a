/* density.c: the registry of density models (the order wisp_model_name()
 * lists them) and helpers the models share. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "density.h"
#include "density_util.h"

/* One row per model, each defined in its own file (density_<name>.c);
 * the order is the public index (wisp_model_name). */
extern const density_model density_uniform_model, density_gas_model, density_cloud_model,
    density_grid_model, density_cloud_layer_model;
static const density_model *const models[] = {
    &density_uniform_model,
    &density_gas_model,
    &density_cloud_model,
    &density_grid_model,
    &density_cloud_layer_model,
};

size_t density_model_count(void) { return sizeof models / sizeof models[0]; }

const density_model *density_model_at(size_t i)
{
    return i < density_model_count() ? models[i] : NULL;
}

const density_model *density_model_find(const char *name)
{
    if (!name)
        return NULL;
    for (size_t i = 0; i < density_model_count(); i++)
        if (strcmp(models[i]->name, name) == 0)
            return models[i];
    return NULL;
}

int density_param_index(const density_model *m, const char *name)
{
    if (!m || !name)
        return -1;
    for (size_t i = 0; i < m->param_count; i++)
        if (strcmp(m->params[i].name, name) == 0)
            return (int)i;
    return -1;
}

float density_octave_amplitude(float octaves, float gain)
{
    /* The same loop as noise.c's fractal sum, so the bound is tight. */
    int n = (int)octaves;
    float frac = octaves - (float)n;
    float sum = 0.0f, amp = 1.0f;
    for (int i = 0; i < n; i++) {
        sum += amp;
        amp *= gain;
    }
    if (frac > 0.0f)
        sum += frac * amp;
    return sum > 0.0f ? sum : 1.0f;
}

float density_sanitize(float d)
{
    if (!(d > 0.0f)) /* NaN and d <= 0 */
        return 0.0f;
    return d < FLT_MAX ? d : FLT_MAX;
}

void density_batch_by_points(const wisp_volume *v, size_t n, const float *x, const float *y,
                             const float *z, float t, float *out)
{
    for (size_t i = 0; i < n; i++)
        out[i] = v->model->density(v, v3(x[i], y[i], z[i]), t);
}
