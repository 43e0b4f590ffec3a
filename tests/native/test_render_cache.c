/* test_render_cache.c: the per-render density cache (march.cache,
 * march_cache.h).
 * - Grid volume: the cache's float sampler reads what the grid model reads
 *   (double, POV-Ray's rule) at random points, within float rounding:
 *   1e-5 of the grid's largest value.
 * - Cloud volume: at every voxel centre of the bake the cache returns the
 *   baked value (the bake is what the cache holds; only the float position
 *   can shift a centre by a rounding error: 1e-4 of the maximum), half the
 *   outer voxel's value on the bounds' faces (POV-Ray's reading of the
 *   export's zero-padded, half-voxel-shifted df3), and it is built with the
 *   export's voxel counts (pov_export.c's rule, 40 along the longest side).
 * - Renders: "off", "auto" and an explicit resolution parse and act; the
 *   cached exact render converges to the uncached one as the resolution
 *   grows (mean absolute difference falls by more than 2x from res 24 to 96;
 *   linear interpolation error falls as h^2, so 16x in theory, less where
 *   the noise is finer than a voxel), and at the automatic resolution it is
 *   within 0.01 of the uncached render (measured 0.0054 on
 *   examples/default.json at 640x360, docs/rendering.md).
 * - Empty-space skipping from the cache is exact for the cache: images are
 *   bit-identical with skip on and off with the cache on, and the exact
 *   integrator's view rays, which walk the empty-cell grid and step over
 *   empty runs, read fewer densities with it.
 * - Uniform volumes are never cached: the analytic tests keep their exact
 *   box edges.
 * - The batch sampler (AVX2 when the CPU has it) gives the scalar
 *   sampler's bits at 10^5 points in and around the bounds, NaN included,
 *   for a grid cache and a procedural one. */
#include <math.h>

#include "march.h"
#include "render_util.h"
#include "scene.h"

static const char *cloud_json =
    "{\"camera\": {\"type\": \"perspective\", \"position\": [0.5,-7,1.2], \"look_at\": [0,0,0],"
    " \"up\": [0,0,1], \"fov\": 40},"
    " \"image\": {\"width\": 48, \"height\": 36}, \"background\": [0.3,0.4,0.6], \"ambient\": [0.2,0.2,0.25],"
    " \"lights\": [{\"type\": \"directional\", \"direction\": [-0.5,0.2,-0.8], \"color\": [2,2,2]}],"
    " \"solids\": [{\"type\": \"plane\", \"normal\": [0,0,1], \"offset\": -2.1}],"
    " \"volumes\": [{\"model\": \"cloud\", \"bounds\": {\"min\": [-2,-1.5,-1.2], \"max\": [2,1.5,1.2]},"
    "  \"params\": {\"density\": 6, \"octaves\": 4, \"frequency\": 1.2, \"displacement\": 0.35, \"base\": 0},"
    "  \"shape\": [{\"type\": \"ellipsoid\", \"center\": [0,0,0], \"radii\": [1.4,0.9,0.7]},"
    "             {\"type\": \"blob\", \"center\": [0.6,0,0.4], \"radius\": 0.9, \"strength\": 1}],"
    "  \"optics\": {\"absorption\": 0.05, \"scattering\": 1, \"phase\": {\"type\": \"hg\", \"g\": 0.3}}}],"
    " \"march\": {\"shadows\": \"rays\", \"jitter\": false%s}}";

static const char *uniform_json =
    "{\"volumes\": [{\"model\": \"uniform\", \"params\": {\"density\": 1},"
    "  \"bounds\": {\"min\": [-1,0,-1], \"max\": [1,1,1]}}]}";

static wisp_scene *cloud_scene(wisp_context *ctx, const char *march_extra)
{
    char buf[4096];
    snprintf(buf, sizeof buf, cloud_json, march_extra);
    return ru_scene(ctx, buf);
}

static double mad(const wisp_image *a, const wisp_image *b)
{
    const float *pa = wisp_image_pixels_const(a), *pb = wisp_image_pixels_const(b);
    size_t n = (size_t)wisp_image_width(a) * (size_t)wisp_image_height(a) * 3;
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += fabs((double)pa[i] - pb[i]);
    return s / (double)n;
}

static int identical(const wisp_image *a, const wisp_image *b)
{
    size_t n = (size_t)wisp_image_width(a) * (size_t)wisp_image_height(a) * 3;
    return memcmp(wisp_image_pixels_const(a), wisp_image_pixels_const(b), n * sizeof(float)) == 0;
}

static check_rng rng = {12345u};

/* Batch against scalar, bit for bit, at points in and around box. */
static void check_batch(march_cache *c, aabb box, const char *what)
{
    enum { N = 100003 }; /* not a multiple of 8: the scalar tail runs too */
    float *x = malloc(4 * N * sizeof(float));
    if (!x) {
        CHECK(x != NULL);
        return;
    }
    float *y = x + N, *z = y + N, *out = z + N;
    vec3 lo = box.min, hi = box.max, ext = v3_sub(hi, lo);
    for (int i = 0; i < N; i++) {
        x[i] = lo.x + ext.x * (1.2f * check_rng_range(&rng, 0.0f, 1.0f) - 0.1f);
        y[i] = lo.y + ext.y * (1.2f * check_rng_range(&rng, 0.0f, 1.0f) - 0.1f);
        z[i] = lo.z + ext.z * (1.2f * check_rng_range(&rng, 0.0f, 1.0f) - 0.1f);
    }
    x[5] = NAN;
    y[17] = NAN;
    z[N - 2] = NAN;
    x[9] = hi.x; /* faces exactly */
    y[10] = lo.y;
    int avx2 = c->avx2;
    march_cache_sample_batch(c, box, N, x, y, z, out);
    c->avx2 = 0;
    int same = 1;
    for (int i = 0; i < N && same; i++) {
        float px = x[i] > lo.x ? (x[i] < hi.x ? x[i] : hi.x) : lo.x;
        float py = y[i] > lo.y ? (y[i] < hi.y ? y[i] : hi.y) : lo.y;
        float pz = z[i] > lo.z ? (z[i] < hi.z ? z[i] : hi.z) : lo.z;
        float want = march_cache_sample(c, px, py, pz);
        same = memcmp(&want, &out[i], sizeof want) == 0;
        if (!same)
            fprintf(stderr, "%s: point %d: batch %.9g, scalar %.9g\n", what, i, out[i], want);
    }
    c->avx2 = avx2;
    printf("%s: batch sampler (avx2 %d) equals the scalar one at %d points: %s\n", what, avx2, N,
           same ? "yes" : "no");
    CHECK(same);
    free(x);
}

static void test_grid(wisp_context *ctx)
{
    enum { NX = 7, NY = 5, NZ = 4 };
    float data[NX * NY * NZ];
    float mx = 0;
    for (int i = 0; i < NX * NY * NZ; i++) {
        data[i] = check_rng_range(&rng, 0.0f, 1.0f) * 3.0f;
        mx = data[i] > mx ? data[i] : mx;
    }
    wisp_volume *v = NULL;
    CHECK(wisp_volume_create(ctx, "grid", &v) == WISP_STATUS_OK);
    if (!v)
        return;
    double lo[3] = {-1, 0.5, -2}, hi[3] = {2, 1.5, 1};
    CHECK(wisp_volume_set_bounds(v, lo, hi, WISP_BOUNDS_BOX) == WISP_STATUS_OK);
    CHECK(wisp_volume_set_grid(v, NX, NY, NZ, data) == WISP_STATUS_OK);
    CHECK(wisp_volume_set_param(v, "density", 1.5) == WISP_STATUS_OK);
    CHECK(wisp_volume_commit(v) == WISP_STATUS_OK);
    CHECK(march_cache_wanted(v));
    march_cache c;
    CHECK(march_cache_build(&c, v, 0, 0.0f, NULL, NULL) == WISP_STATUS_OK);
    CHECK(c.node != NULL && c.n[0] == NX + 1 && c.n[1] == NY + 1 && c.n[2] == NZ + 1);
    double worst = 0;
    for (int k = 0; k < 20000 && c.node; k++) {
        float x = (float)(lo[0] + (hi[0] - lo[0]) * check_rng_range(&rng, 0.0f, 1.0f));
        float y = (float)(lo[1] + (hi[1] - lo[1]) * check_rng_range(&rng, 0.0f, 1.0f));
        float z = (float)(lo[2] + (hi[2] - lo[2]) * check_rng_range(&rng, 0.0f, 1.0f));
        double d = fabs((double)march_cache_sample(&c, x, y, z) -
                        v->model->density(v, v3(x, y, z), 0.0f));
        worst = d > worst ? d : worst;
    }
    printf("grid: cache vs model, worst of 20000 points %.3g (max value %.3g)\n", worst, mx * 1.5);
    CHECK(worst <= 1e-5 * mx * 1.5);
    if (c.node)
        check_batch(&c, v->bounds, "grid");
    march_cache_release(&c);
    wisp_volume_destroy(v);
    /* interpolate 0 (nearest) is left to the model */
    v = NULL;
    CHECK(wisp_volume_create(ctx, "grid", &v) == WISP_STATUS_OK);
    if (!v)
        return;
    CHECK(wisp_volume_set_grid(v, NX, NY, NZ, data) == WISP_STATUS_OK);
    CHECK(wisp_volume_set_param(v, "interpolate", 0) == WISP_STATUS_OK);
    CHECK(wisp_volume_commit(v) == WISP_STATUS_OK);
    CHECK(!march_cache_wanted(v));
    wisp_volume_destroy(v);
}

static void test_cloud_nodes(wisp_context *ctx)
{
    wisp_scene *s = cloud_scene(ctx, "");
    if (!s)
        return;
    const wisp_volume *v = s->volumes[0].volume;
    CHECK(march_cache_wanted(v));
    march_cache c;
    CHECK(march_cache_build(&c, v, 40, 0.0f, NULL, NULL) == WISP_STATUS_OK);
    /* bounds 4 x 3 x 2.4 at 40 along x: 40 x 30 x 24 voxels, plus the
     * zero border */
    CHECK(c.node && c.n[0] == 42 && c.n[1] == 32 && c.n[2] == 26);
    size_t n[3] = {40, 30, 24};
    float *baked = malloc(n[0] * n[1] * n[2] * sizeof *baked);
    CHECK(baked && wisp_bake_into(v, n[0], n[1], n[2], 0.0, NULL, NULL, baked) == WISP_STATUS_OK);
    if (c.node && baked) {
        float mx = 0;
        for (size_t i = 0; i < n[0] * n[1] * n[2]; i++)
            mx = baked[i] > mx ? baked[i] : mx;
        CHECK(mx > 1.0f); /* a real cloud, not an empty grid */
        const aabb b = v->bounds;
        vec3 h = v3((b.max.x - b.min.x) / 40.0f, (b.max.y - b.min.y) / 30.0f, (b.max.z - b.min.z) / 24.0f);
        double worst = 0, worst_face = 0;
        for (size_t k = 0; k < n[2]; k++)
            for (size_t j = 0; j < n[1]; j++)
                for (size_t i = 0; i < n[0]; i++) {
                    float x = b.min.x + ((float)i + 0.5f) * h.x, y = b.min.y + ((float)j + 0.5f) * h.y,
                          z = b.min.z + ((float)k + 0.5f) * h.z;
                    float want = baked[i + n[0] * (j + n[1] * k)];
                    double d = fabs((double)march_cache_sample(&c, x, y, z) - want);
                    worst = d > worst ? d : worst;
                    if (i == 0) { /* the -x face: half of voxel 0 and the zero border */
                        d = fabs((double)march_cache_sample(&c, b.min.x, y, z) - 0.5 * want);
                        worst_face = d > worst_face ? d : worst_face;
                    }
                }
        printf("cloud: cache at voxel centres vs bake, worst %.3g; on the -x face vs half, worst %.3g "
               "(max density %.3g)\n", worst, worst_face, mx);
        CHECK(worst <= 1e-4 * mx);
        CHECK(worst_face <= 1e-4 * mx);
        check_batch(&c, b, "cloud");
    }
    free(baked);
    march_cache_release(&c);
    wisp_scene_destroy(s);
}

static void test_renders(wisp_context *ctx)
{
    wisp_scene *off = cloud_scene(ctx, ", \"cache\": \"off\"");
    wisp_scene *aut = cloud_scene(ctx, ", \"cache\": \"auto\"");
    wisp_scene *r24 = cloud_scene(ctx, ", \"cache\": 24");
    wisp_scene *r96 = cloud_scene(ctx, ", \"cache\": 96");
    if (!off || !aut || !r24 || !r96)
        return;
    CHECK(off->march.cache_res == -1 && aut->march.cache_res == 0 && r24->march.cache_res == 24);
    march_ctx mc;
    CHECK(march_ctx_init(&mc, aut, WISP_INTEGRATOR_EXACT, 0.0f) == WISP_STATUS_OK);
    int auto_res = march_cache_res(&mc, 0);
    march_ctx_release(&mc);
    CHECK(march_ctx_init(&mc, aut, WISP_INTEGRATOR_POV37, 0.0f) == WISP_STATUS_OK);
    CHECK(march_cache_res(&mc, 0) == MARCH_CACHE_POV37_RES);
    march_ctx_release(&mc);
    /* auto, exact: a voxel per view step, the step 1/128 of the diagonal */
    double diag = sqrt(4.0 * 4.0 + 3.0 * 3.0 + 2.4 * 2.4);
    CHECK(auto_res == (int)ceil(4.0 / (diag / 128.0)));

    wisp_image *io = ru_render(ctx, off, WISP_INTEGRATOR_SCENE);
    wisp_image *ia = ru_render(ctx, aut, WISP_INTEGRATOR_SCENE);
    wisp_image *i24 = ru_render(ctx, r24, WISP_INTEGRATOR_SCENE);
    wisp_image *i96 = ru_render(ctx, r96, WISP_INTEGRATOR_SCENE);
    if (io && ia && i24 && i96) {
        double ma = mad(ia, io), m24 = mad(i24, io), m96 = mad(i96, io);
        printf("exact, cache vs none: auto (res %d) %.5f, res 24 %.5f, res 96 %.5f\n", auto_res, ma,
               m24, m96);
        CHECK(!identical(ia, io)); /* the cache is really read */
        CHECK(ma <= 0.01);
        CHECK(m96 * 2.0 < m24);
    }
    wisp_image_destroy(io);
    wisp_image_destroy(ia);
    wisp_image_destroy(i24);
    wisp_image_destroy(i96);

    /* skipping from the cache: identical images, exact and pov37; and with
     * exact the view rays really step over empty runs (fewer density reads) */
    for (int integ = 0; integ < 2; integ++) {
        wisp_integrator in = integ ? WISP_INTEGRATOR_POV37 : WISP_INTEGRATOR_EXACT;
        wisp_render_options opt;
        wisp_render_options_default(&opt);
        opt.integrator = in;
        wisp_render_stats st_on = {.size = sizeof st_on}, st_off = {.size = sizeof st_off};
        wisp_image *a = NULL, *b = NULL;
        aut->march.skip = 1;
        CHECK_OK(ctx, wisp_render_with_stats(aut, &opt, NULL, NULL, &a, &st_on));
        aut->march.skip = 0;
        CHECK_OK(ctx, wisp_render_with_stats(aut, &opt, NULL, NULL, &b, &st_off));
        if (a && b)
            CHECK(identical(a, b));
        printf("%s: density reads with skipping %llu, without %llu\n", integ ? "pov37" : "exact",
               (unsigned long long)st_on.density_samples, (unsigned long long)st_off.density_samples);
        if (!integ)
            CHECK(st_on.density_samples < st_off.density_samples);
        wisp_image_destroy(a);
        wisp_image_destroy(b);
    }
    aut->march.skip = 1;
    CHECK(march_ctx_init(&mc, aut, WISP_INTEGRATOR_EXACT, 0.0f) == WISP_STATUS_OK);
    size_t model_empty = mc.volumes[0].skip.empty_cells;
    CHECK(march_ctx_cache(&mc, NULL, NULL) == WISP_STATUS_OK);
    printf("empty cells: %zu from the model's bound, %zu from the cache\n", model_empty,
           mc.volumes[0].skip.empty_cells);
    CHECK(mc.volumes[0].cache.node != NULL);
    CHECK(mc.volumes[0].skip.empty_cells >= model_empty);
    march_ctx_release(&mc);

    wisp_scene_destroy(off);
    wisp_scene_destroy(aut);
    wisp_scene_destroy(r24);
    wisp_scene_destroy(r96);

    wisp_scene *u = ru_scene(ctx, uniform_json);
    if (u) {
        CHECK(!march_cache_wanted(u->volumes[0].volume));
        wisp_scene_destroy(u);
    }
}

int main(void)
{
    wisp_context *ctx;
    wisp_context_create(&ctx);
    wisp_context_set_threads(ctx, 2);
    test_grid(ctx);
    test_cloud_nodes(ctx);
    test_renders(ctx);
    wisp_context_destroy(ctx);
    return check_summary();
}
