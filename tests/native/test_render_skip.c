/* test_render_skip.c: empty-space skipping (march.skip, march_skip.h) never
 * changes a pixel.
 * - A small cloud (one ellipsoid of radius 0.6, displacement 0.1, reach
 *   about 0.78 m) in 4 m bounds: most of the 32^3 cells are provably empty
 *   (the model's max_density is 0 there), and skipping is really in use (a
 *   ray through the bounds skips samples).
 * - Images with skip on and off are bit-identical for exact and pov37, with
 *   shadow rays and with shadow tables, with the density cache (cells from
 *   the cache) and without it (cells from the model's bound), over a plane
 *   that receives the cloud's shadow: a skipped sample gets exactly the 0 the model would
 *   have returned, so identity (not a tolerance) is the right check.
 * - A uniform volume has no empty cell (its bound is its density over its
 *   bounds), so the analytic tests (test_render_beer, _scatter, _table) run
 *   unchanged with skipping on: their grid is empty by construction. */
#include <math.h>

#include "march.h"
#include "render_util.h"
#include "scene.h"

static const char *cloud_json =
    "{\"camera\": {\"type\": \"perspective\", \"position\": [0.5,-7,1.2], \"look_at\": [0,0,0],"
    " \"up\": [0,0,1], \"fov\": 45},"
    " \"image\": {\"width\": 40, \"height\": 32}, \"background\": [0.3,0.4,0.6], \"ambient\": [0.2,0.2,0.25],"
    " \"lights\": [{\"type\": \"directional\", \"direction\": [-0.5,0.2,-0.8], \"color\": [2,2,2]},"
    "              {\"type\": \"point\", \"position\": [1.5,-1.5,1.8], \"color\": [0.5,0.4,0.3]}],"
    " \"solids\": [{\"type\": \"plane\", \"normal\": [0,0,1], \"offset\": -2.1}],"
    " \"volumes\": [{\"model\": \"cloud\", \"bounds\": {\"min\": [-2,-2,-2], \"max\": [2,2,2]},"
    "  \"params\": {\"density\": 8, \"octaves\": 3, \"displacement\": 0.1, \"base\": 0},"
    "  \"shape\": [{\"type\": \"ellipsoid\", \"center\": [0,0,0], \"radii\": [0.6,0.6,0.6]}],"
    "  \"optics\": {\"absorption\": 0.05, \"scattering\": 1, \"phase\": {\"type\": \"hg\", \"g\": 0.3}}}],"
    " \"march\": {\"table_res\": 24, \"pov37\": {\"intervals\": 2, \"samples\": 4, \"aa_level\": 2}}}";

static const char *uniform_json =
    "{\"camera\": {\"type\": \"orthographic\", \"position\": [0,-5,0], \"look_at\": [0,0,0],"
    " \"up\": [0,0,1], \"width\": 1.0}, \"image\": {\"width\": 4, \"height\": 4},"
    " \"volumes\": [{\"model\": \"uniform\", \"params\": {\"density\": 1},"
    "  \"bounds\": {\"min\": [-1,0,-1], \"max\": [1,1,1]}}]}";

static wisp_image *render(wisp_context *ctx, wisp_scene *s, int skip, march_shadows sh,
                          wisp_integrator integ)
{
    s->march.skip = skip;
    s->march.shadows = sh;
    return ru_render(ctx, s, integ);
}

int main(void)
{
    wisp_context *ctx;
    wisp_context_create(&ctx);
    wisp_context_set_threads(ctx, 2);
    wisp_scene *s = ru_scene(ctx, cloud_json);
    if (s) {
        CHECK(s->march.skip == 1); /* on by default */
        march_ctx mc;
        CHECK(march_ctx_init(&mc, s, WISP_INTEGRATOR_EXACT, 0.0f) == WISP_STATUS_OK);
        const march_skip *sk = &mc.volumes[0].skip;
        size_t cells = (size_t)sk->n[0] * (size_t)sk->n[1] * (size_t)sk->n[2];
        printf("skip grid %dx%dx%d, %zu of %zu cells empty\n", sk->n[0], sk->n[1], sk->n[2],
               sk->empty_cells, cells);
        CHECK(sk->empty != NULL);
        /* reach [-0.775, 0.775]^3 of a 4 m box: at least 7/8 of the cells */
        CHECK(sk->empty_cells > cells * 7 / 8 && sk->empty_cells < cells);
        march_scratch sc;
        CHECK(march_scratch_init(&sc, &mc));
        vec3 c = march_ray(&mc, &sc, v3(0, -7, 0), v3(0, 1, 0), 1.0f);
        printf("axis ray: %llu of %llu samples skipped, radiance %g %g %g\n",
               (unsigned long long)sc.count.skipped_samples,
               (unsigned long long)sc.count.density_samples, c.x, c.y, c.z);
        CHECK(sc.count.skipped_samples > sc.count.density_samples / 2);
        march_scratch_release(&sc);
        march_ctx_release(&mc);

        const march_shadows modes[2] = {SHADOWS_RAYS, SHADOWS_TABLE};
        const wisp_integrator integ[2] = {WISP_INTEGRATOR_EXACT, WISP_INTEGRATOR_POV37};
        /* with the density cache (auto, the default: cells from the cache)
         * and without it (cells from the model's bound) */
        for (int cache = 0; cache < 2; cache++)
        for (int i = 0; i < 2; i++)
            for (int m = 0; m < 2; m++) {
                s->march.cache_res = cache ? -1 : 0;
                wisp_image *on = render(ctx, s, 1, modes[m], integ[i]);
                wisp_image *off = render(ctx, s, 0, modes[m], integ[i]);
                if (on && off) {
                    const float *p = wisp_image_pixels_const(on), *q = wisp_image_pixels_const(off);
                    size_t n = 40 * 32 * 3, same = 0;
                    double sum = 0;
                    for (size_t k = 0; k < n; k++) {
                        same += memcmp(&p[k], &q[k], sizeof(float)) == 0;
                        sum += p[k];
                    }
                    printf("%s, %s, cache %s: %zu of %zu values identical with skip on/off, mean %.4f\n",
                           i ? "pov37" : "exact", m ? "table" : "rays", cache ? "off" : "auto",
                           same, n, sum / (double)n);
                    CHECK(same == n);
                    CHECK(sum / (double)n > 0.05); /* a real picture, not black */
                }
                wisp_image_destroy(on);
                wisp_image_destroy(off);
            }
        wisp_scene_destroy(s);
    }
    s = ru_scene(ctx, uniform_json);
    if (s) {
        march_ctx mc;
        CHECK(march_ctx_init(&mc, s, WISP_INTEGRATOR_EXACT, 0.0f) == WISP_STATUS_OK);
        CHECK(mc.volumes[0].skip.empty == NULL);
        march_ctx_release(&mc);
        wisp_scene_destroy(s);
    }
    wisp_context_destroy(ctx);
    return check_summary();
}
