/* density_inputs.c: the model_state of the models whose own inputs are a
 * primitive list (density_prims) or grid data (density_grid_data): the
 * create, destroy and access rows their density_model names (density.h).
 * The volume's setters (volume.c) fill them; the model reads them at
 * commit and evaluation. */
#include <stdlib.h>

#include "density.h"
#include "grid.h"

void *density_prims_create(void) { return calloc(1, sizeof(density_prims)); }

void density_prims_destroy(void *model_state)
{
    density_prims *p = model_state;
    if (p)
        free(p->items);
    free(p);
}

density_prims *density_prims_of(const wisp_volume *v) { return v->model_state; }

void *density_grid_data_create(void)
{
    density_grid_data *g = calloc(1, sizeof *g);
    if (g)
        g->source = g->sampling = GRID_SAMPLE_POV_DF3;
    return g;
}

void density_grid_data_destroy(void *model_state)
{
    density_grid_data *g = model_state;
    if (g)
        free(g->values);
    free(g);
}

density_grid_data *density_grid_data_of(const wisp_volume *v) { return v->model_state; }
