/* density_uniform.c: model "uniform", a constant density inside the
 * volume's bounding shape, for analytic checks (Beer-Lambert through a box:
 * T = exp(-density * sigma * length)). */
#include "density.h"
#include "density_util.h"

enum { U_DENSITY, U_COUNT };

static const density_param_row uniform_params[U_COUNT] = {
    [U_DENSITY] = {"density", WISP_PARAM_FLOAT, 1.0, 0.0, 1e6, "1/m",
                   "constant density inside the bounds (extinction per metre per unit of the "
                   "volume's optics)"},
};

static wisp_status uniform_commit(wisp_volume *v, char *err, size_t errlen)
{
    (void)v;
    (void)err;
    (void)errlen;
    return WISP_STATUS_OK;
}

static void uniform_release(wisp_volume *v) { (void)v; }

static float uniform_density(const wisp_volume *v, vec3 p, float t)
{
    (void)t;
    if (!shape_bounds_inside(v->bounds_shape, v->bounds, p))
        return 0.0f;
    return density_param(v, U_DENSITY);
}

static float uniform_max(const wisp_volume *v, aabb box, float t)
{
    (void)t;
    aabb b = v->bounds;
    if (box.max.x < b.min.x || box.min.x > b.max.x || box.max.y < b.min.y ||
        box.min.y > b.max.y || box.max.z < b.min.z || box.min.z > b.max.z)
        return 0.0f;
    return density_param(v, U_DENSITY);
}

/* The density where box lies wholly inside the bounding shape, else 0:
 * both shapes are convex, so a box whose corners are inside is inside. */
static float uniform_min(const wisp_volume *v, aabb box, float t)
{
    (void)t;
    for (int c = 0; c < 8; c++) {
        vec3 p = v3(c & 1 ? box.max.x : box.min.x, c & 2 ? box.max.y : box.min.y,
                    c & 4 ? box.max.z : box.min.z);
        if (!shape_bounds_inside(v->bounds_shape, v->bounds, p))
            return 0.0f;
    }
    return density_param(v, U_DENSITY);
}

const density_model density_uniform_model = {
    .name = "uniform",
    .help = "constant density inside the bounds, for analytic tests",
    .params = uniform_params,
    .param_count = U_COUNT,
    .commit = uniform_commit,
    .release = uniform_release,
    .density = uniform_density,
    .density_batch = density_batch_by_points,
    .max_density = uniform_max,
    .min_density = uniform_min,
};
