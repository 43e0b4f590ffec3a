/* test_reliability_api.c: hostile calls through the public API.  Each
 * case checks the status wisp.h documents, that a
 * failure leaves a message on the context, and that nothing crashes: NULL
 * handles and pointers, NaN/inf/huge arguments, sizes whose products
 * overflow or exceed the allocation limit (checked before allocating: the
 * test sets WISP_MAX_ALLOC to 64 MiB), setters after commit, non-finite
 * query points (density must stay >= 0 and finite: NaN must never reach the
 * marcher), and bad df3/PNG options. */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "check.h"
#include <wisp/wisp.h>

/* A failure with the expected status and a message. */
#define CHECK_FAILS(ctx, call, status)                                                      \
    do {                                                                                    \
        wisp_status s_ = (call);                                                            \
        CHECK(s_ == (status));                                                              \
        if (s_ != (status))                                                                 \
            fprintf(stderr, "  %s gave %s\n", #call, wisp_status_string(s_));               \
        else                                                                                \
            CHECK(wisp_context_last_error(ctx)[0] != '\0');                                 \
    } while (0)

static void test_null_handles(void)
{
    /* Destroying NULL is a no-op (STYLE.md 4); queries on NULL do not crash. */
    wisp_context_destroy(NULL);
    wisp_volume_destroy(NULL);
    wisp_grid_destroy(NULL);
    wisp_scene_destroy(NULL);
    wisp_image_destroy(NULL);
    wisp_noise_destroy(NULL);
    CHECK(wisp_context_create(NULL) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strcmp(wisp_context_last_error(NULL), "") == 0);
    CHECK(wisp_context_set_threads(NULL, 1) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_volume_set_param(NULL, "density", 1) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_volume_commit(NULL) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_volume_density(NULL, 0, 0, 0, 0) == 0.0f);
    CHECK(wisp_render(NULL, NULL, NULL, NULL, NULL) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_scene_volume_count(NULL) == 0);
    CHECK(wisp_status_string((wisp_status)12345) != NULL);
}

static void test_context(wisp_context *ctx)
{
    CHECK_FAILS(ctx, wisp_context_set_threads(ctx, -1), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(ctx, wisp_context_set_threads(ctx, 1 << 30), WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_context_threads(ctx) >= 1);
}

static void test_noise(wisp_context *ctx)
{
    wisp_noise_desc d;
    wisp_noise *n = NULL;
    const float bad_octaves[] = {0.0f, -1.0f, 16.5f, 1e30f, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad_octaves / sizeof *bad_octaves; i++) {
        wisp_noise_desc_default(&d);
        d.octaves = bad_octaves[i];
        CHECK_FAILS(ctx, wisp_noise_create(ctx, &d, &n), WISP_STATUS_INVALID_ARGUMENT);
    }
    wisp_noise_desc_default(&d);
    d.lacunarity = NAN;
    CHECK_FAILS(ctx, wisp_noise_create(ctx, &d, &n), WISP_STATUS_INVALID_ARGUMENT);
    wisp_noise_desc_default(&d);
    d.gain = -0.5f;
    CHECK_FAILS(ctx, wisp_noise_create(ctx, &d, &n), WISP_STATUS_INVALID_ARGUMENT);
    wisp_noise_desc_default(&d);
    d.basis = (wisp_noise_basis)77;
    CHECK_FAILS(ctx, wisp_noise_create(ctx, &d, &n), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(ctx, wisp_noise_create(ctx, NULL, &n), WISP_STATUS_INVALID_ARGUMENT);
    /* A valid noise at non-finite and huge points stays finite. */
    wisp_noise_desc_default(&d);
    d.fractal = WISP_FRACTAL_TURBULENCE;
    d.octaves = 16;
    CHECK_OK(ctx, wisp_noise_create(ctx, &d, &n));
    if (n) {
        const float pts[] = {NAN, INFINITY, -INFINITY, 1e30f, -1e30f, FLT_MAX, 3e9f};
        int finite = 1;
        for (size_t i = 0; i < sizeof pts / sizeof *pts; i++)
            finite &= isfinite(wisp_noise_eval(n, pts[i], 0.5f, pts[i]));
        CHECK(finite);
    }
    wisp_noise_destroy(n);
}

static void test_volume_params(wisp_context *ctx)
{
    wisp_volume *v = NULL;
    CHECK_FAILS(ctx, wisp_volume_create(ctx, "smoke", &v), WISP_STATUS_INVALID_ARGUMENT);
    CHECK(v == NULL);
    CHECK_FAILS(ctx, wisp_volume_create(ctx, NULL, &v), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_OK(ctx, wisp_volume_create(ctx, "gas", &v));
    if (!v)
        return;
    double before = -1, after = -1;
    CHECK_OK(ctx, wisp_volume_get_param(v, "octaves", &before));
    const double bad[] = {NAN, INFINITY, -INFINITY, 1e300, -1e300, 17, 0};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++)
        CHECK_FAILS(ctx, wisp_volume_set_param(v, "octaves", bad[i]), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_OK(ctx, wisp_volume_get_param(v, "octaves", &after));
    CHECK(after == before); /* unchanged by every failure */
    CHECK_FAILS(ctx, wisp_volume_set_param(v, "no_such_param", 1), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(ctx, wisp_volume_set_param(v, NULL, 1), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(ctx, wisp_volume_set_param(v, "", 1), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(ctx, wisp_volume_set_param(v, "seed", 2.5), WISP_STATUS_INVALID_ARGUMENT);

    /* Bounds: empty, inverted, NaN, infinite. */
    const double lo[3] = {0, 0, 0}, flat[3] = {1, 1, 0}, inv[3] = {-1, 1, 1};
    const double nanv[3] = {NAN, 1, 1}, infv[3] = {INFINITY, 1, 1};
    CHECK_FAILS(ctx, wisp_volume_set_bounds(v, lo, flat, WISP_BOUNDS_BOX), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(ctx, wisp_volume_set_bounds(v, lo, inv, WISP_BOUNDS_BOX), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(ctx, wisp_volume_set_bounds(v, lo, nanv, WISP_BOUNDS_BOX), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(ctx, wisp_volume_set_bounds(v, lo, infv, WISP_BOUNDS_SPHERE), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(ctx, wisp_volume_set_bounds(v, lo, lo, (wisp_bounds_shape)9), WISP_STATUS_INVALID_ARGUMENT);

    /* Primitives belong to the cloud model only. */
    wisp_primitive p;
    memset(&p, 0, sizeof p);
    p.size = sizeof p;
    p.type = WISP_PRIM_SPHERE;
    p.radius = 1;
    CHECK_FAILS(ctx, wisp_volume_add_primitive(v, &p), WISP_STATUS_INVALID_ARGUMENT);

    /* Setters after commit. */
    CHECK_OK(ctx, wisp_volume_commit(v));
    CHECK_FAILS(ctx, wisp_volume_set_param(v, "octaves", 3), WISP_STATUS_INVALID_ARGUMENT);
    const double hi[3] = {1, 1, 1};
    CHECK_FAILS(ctx, wisp_volume_set_bounds(v, lo, hi, WISP_BOUNDS_BOX), WISP_STATUS_INVALID_ARGUMENT);
    wisp_volume_destroy(v);
}

static void test_primitives(wisp_context *ctx)
{
    wisp_volume *v = NULL;
    CHECK_OK(ctx, wisp_volume_create(ctx, "cloud", &v));
    if (!v)
        return;
    wisp_primitive p;
    memset(&p, 0, sizeof p);
    p.size = sizeof p;
    p.type = WISP_PRIM_SPHERE;
    p.radius = 0; /* degenerate */
    CHECK_FAILS(ctx, wisp_volume_add_primitive(v, &p), WISP_STATUS_INVALID_ARGUMENT);
    p.radius = NAN;
    CHECK_FAILS(ctx, wisp_volume_add_primitive(v, &p), WISP_STATUS_INVALID_ARGUMENT);
    p.radius = 0.5;
    p.center[1] = INFINITY;
    CHECK_FAILS(ctx, wisp_volume_add_primitive(v, &p), WISP_STATUS_INVALID_ARGUMENT);
    memset(&p, 0, sizeof p);
    p.size = sizeof p;
    p.type = WISP_PRIM_BOX; /* zero thickness: min == max on z */
    p.min[0] = p.min[1] = -0.5;
    p.max[0] = p.max[1] = 0.5;
    CHECK_FAILS(ctx, wisp_volume_add_primitive(v, &p), WISP_STATUS_INVALID_ARGUMENT);
    p.type = (wisp_primitive_type)42;
    CHECK_FAILS(ctx, wisp_volume_add_primitive(v, &p), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(ctx, wisp_volume_add_primitive(v, NULL), WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_volume_primitive_count(v) == 0);
    wisp_volume_destroy(v);
}

/* Non-finite and far query points: every model returns 0 <= d < inf. */
static void test_density_at_hostile_points(wisp_context *ctx)
{
    static const float grid[8] = {0, 1, 0.5f, 0.25f, 1, 1, 0, 0.75f};
    const double pts[][3] = {{NAN, 0, 0},        {0, NAN, 0},          {0, 0, NAN},
                             {INFINITY, 0, 0},   {-INFINITY, 0, 0},    {1e300, 1e300, 1e300},
                             {-1e300, 0, 1e300}, {DBL_MAX, -DBL_MAX, 0}, {1e-320, -1e-320, 0},
                             {1, 1, 1},          {-1, -1, -1},         {0.999999999, 0, 0}};
    for (size_t m = 0; m < wisp_model_count(); m++) {
        wisp_volume *v = NULL;
        CHECK_OK(ctx, wisp_volume_create(ctx, wisp_model_name(m), &v));
        if (!v)
            continue;
        if (!strcmp(wisp_model_name(m), "grid"))
            CHECK_OK(ctx, wisp_volume_set_grid(v, 2, 2, 2, grid));
        CHECK_OK(ctx, wisp_volume_commit(v));
        int good = 1;
        for (size_t i = 0; i < sizeof pts / sizeof *pts; i++)
            for (double t = -1e300; t <= 1e300; t += 1e300) {
                float d = wisp_volume_density(v, pts[i][0], pts[i][1], pts[i][2], t);
                if (!(d >= 0.0f) || !isfinite(d)) {
                    fprintf(stderr, "%s: density(%g, %g, %g, t=%g) = %g\n", wisp_model_name(m),
                            pts[i][0], pts[i][1], pts[i][2], t, (double)d);
                    good = 0;
                }
            }
        /* A time of NaN or infinity as well. */
        const double times[] = {NAN, INFINITY, -INFINITY};
        for (size_t k = 0; k < 3; k++) {
            float d = wisp_volume_density(v, 0.1, 0.2, 0.3, times[k]);
            if (!(d >= 0.0f) || !isfinite(d)) {
                fprintf(stderr, "%s: density at t=%g is %g\n", wisp_model_name(m), times[k], (double)d);
                good = 0;
            }
        }
        CHECK(good);
        float xs[2] = {NAN, 0.5f}, ys[2] = {0, INFINITY}, zs[2] = {0, 0}, out[2] = {-1, -1};
        wisp_volume_density_batch(v, 2, xs, ys, zs, 0.0f, out);
        CHECK(out[0] >= 0 && isfinite(out[0]) && out[1] >= 0 && isfinite(out[1]));
        wisp_volume_density_batch(v, 0, NULL, NULL, NULL, 0.0f, NULL); /* n = 0: nothing */
        wisp_volume_destroy(v);
    }
}

static void test_grid_sizes(wisp_context *ctx)
{
    wisp_grid *g = NULL;
    CHECK(wisp_grid_byte_size(SIZE_MAX, 2, 1) == 0);
    CHECK(wisp_grid_byte_size((size_t)1 << 22, (size_t)1 << 22, (size_t)1 << 22) == 0);
    CHECK_FAILS(ctx, wisp_grid_create(ctx, SIZE_MAX, SIZE_MAX, 2, &g), WISP_STATUS_OUT_OF_MEMORY);
    CHECK(g == NULL);
    /* 2 GiB, above the 64 MiB WISP_MAX_ALLOC this test runs with. */
    CHECK_FAILS(ctx, wisp_grid_create(ctx, 1024, 1024, 512, &g), WISP_STATUS_OUT_OF_MEMORY);
    CHECK(strstr(wisp_context_last_error(ctx), "67108864") != NULL); /* names the limit */

    wisp_volume *v = NULL;
    CHECK_OK(ctx, wisp_volume_create(ctx, "uniform", &v));
    if (v) {
        CHECK_OK(ctx, wisp_volume_commit(v));
        CHECK_FAILS(ctx, wisp_bake(v, 0, 4, 4, 0, NULL, NULL, &g), WISP_STATUS_INVALID_ARGUMENT);
        CHECK_FAILS(ctx, wisp_bake(v, 4096, 4096, 4096, 0, NULL, NULL, &g), WISP_STATUS_OUT_OF_MEMORY);
        CHECK_FAILS(ctx, wisp_bake(v, SIZE_MAX, 3, 3, 0, NULL, NULL, &g), WISP_STATUS_OUT_OF_MEMORY);
        CHECK_FAILS(ctx, wisp_bake(v, 4, 4, 4, NAN, NULL, NULL, &g), WISP_STATUS_INVALID_ARGUMENT);
        CHECK_FAILS(ctx, wisp_bake_into(v, 4, 4, 4, 0, NULL, NULL, NULL), WISP_STATUS_INVALID_ARGUMENT);
        CHECK(g == NULL);
        wisp_volume_destroy(v);
    }
    /* Grid data with NaN or negative values. */
    CHECK_OK(ctx, wisp_volume_create(ctx, "grid", &v));
    if (v) {
        const float nan_data[2] = {0.5f, NAN}, neg[2] = {0.5f, -1.0f};
        CHECK_FAILS(ctx, wisp_volume_set_grid(v, 2, 1, 1, nan_data), WISP_STATUS_INVALID_ARGUMENT);
        CHECK_FAILS(ctx, wisp_volume_set_grid(v, 2, 1, 1, neg), WISP_STATUS_INVALID_ARGUMENT);
        CHECK_FAILS(ctx, wisp_volume_set_grid(v, SIZE_MAX, SIZE_MAX, 1, nan_data), WISP_STATUS_OUT_OF_MEMORY);
        CHECK_FAILS(ctx, wisp_volume_commit(v), WISP_STATUS_INVALID_ARGUMENT); /* no data */
        wisp_volume_destroy(v);
    }
}

static void test_images(wisp_context *ctx)
{
    wisp_image *img = NULL;
    CHECK_FAILS(ctx, wisp_image_create(ctx, 0, 10, &img), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(ctx, wisp_image_create(ctx, -5, 10, &img), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(ctx, wisp_image_create(ctx, 1 << 30, 1 << 30, &img), WISP_STATUS_OUT_OF_MEMORY);
    CHECK(img == NULL);
    CHECK_OK(ctx, wisp_image_create(ctx, 4, 3, &img));
    if (img) {
        CHECK_FAILS(ctx, wisp_image_write_png(img, NULL, 8, false), WISP_STATUS_INVALID_ARGUMENT);
        CHECK_FAILS(ctx, wisp_image_write_png(img, "", 8, false), WISP_STATUS_INVALID_ARGUMENT);
        CHECK_FAILS(ctx, wisp_image_write_png(img, "/tmp/wisp-reliability-x.png", 12, false),
                    WISP_STATUS_INVALID_ARGUMENT);
        CHECK(access("/tmp/wisp-reliability-x.png", F_OK) != 0);
        CHECK_FAILS(ctx, wisp_image_write_pfm(img, "/nonexistent-folder/x.pfm"), WISP_STATUS_IO);
        /* NaN and infinite pixels are written clipped, not as garbage. */
        float *px = wisp_image_pixels(img);
        px[0] = NAN, px[1] = INFINITY, px[2] = -INFINITY;
        char path[] = "/tmp/wisp-reliability-XXXXXX";
        int fd = mkstemp(path);
        if (fd >= 0) {
            close(fd);
            CHECK_OK(ctx, wisp_image_write_png(img, path, 8, false));
            wisp_image *back = NULL;
            CHECK_OK(ctx, wisp_image_read_png(ctx, path, false, &back));
            if (back) {
                const float *b = wisp_image_pixels_const(back);
                CHECK(isfinite(b[0]) && b[0] >= 0 && b[0] <= 1);
                CHECK(b[1] == 1.0f && b[2] == 0.0f);
            }
            wisp_image_destroy(back);
            unlink(path);
        }
        wisp_image_destroy(img);
    }
    CHECK_FAILS(ctx, wisp_image_read_png(ctx, "/nonexistent-folder/x.png", false, &img), WISP_STATUS_IO);
    CHECK_FAILS(ctx, wisp_image_read_png(ctx, "/dev/null", false, &img), WISP_STATUS_PARSE);
}

static void test_df3_api(wisp_context *ctx)
{
    wisp_grid *g = NULL;
    CHECK_FAILS(ctx, wisp_grid_read_df3(ctx, "/nonexistent-folder/x.df3", &g), WISP_STATUS_IO);
    /* An empty file is malformed; a device or a folder is refused too. */
    char empty[] = "/tmp/wisp-reliability-XXXXXX";
    int fd = mkstemp(empty);
    if (fd >= 0) {
        close(fd);
        CHECK_FAILS(ctx, wisp_grid_read_df3(ctx, empty, &g), WISP_STATUS_PARSE);
        unlink(empty);
    }
    CHECK(wisp_grid_read_df3(ctx, "/dev/null", &g) != WISP_STATUS_OK);
    CHECK(strstr(wisp_context_last_error(ctx), "/dev/null") != NULL);
    CHECK(wisp_grid_read_df3(ctx, "/tmp", &g) != WISP_STATUS_OK);
    CHECK(g == NULL);
    CHECK_OK(ctx, wisp_grid_create(ctx, 2, 2, 2, &g));
    if (!g)
        return;
    wisp_df3_options o;
    wisp_df3_options_default(&o);
    o.bits = 12;
    CHECK_FAILS(ctx, wisp_grid_write_df3(g, "/tmp/wisp-reliability.df3", &o), WISP_STATUS_INVALID_ARGUMENT);
    wisp_df3_options_default(&o);
    o.pad = -1;
    CHECK_FAILS(ctx, wisp_grid_write_df3(g, "/tmp/wisp-reliability.df3", &o), WISP_STATUS_INVALID_ARGUMENT);
    wisp_df3_options_default(&o);
    o.scale = NAN;
    CHECK_FAILS(ctx, wisp_grid_write_df3(g, "/tmp/wisp-reliability.df3", &o), WISP_STATUS_INVALID_ARGUMENT);
    wisp_df3_options_default(&o);
    o.pad = 40000; /* 2 + 80000 does not fit the 16-bit header */
    CHECK_FAILS(ctx, wisp_grid_write_df3(g, "/tmp/wisp-reliability.df3", &o), WISP_STATUS_INVALID_ARGUMENT);
    CHECK(access("/tmp/wisp-reliability.df3", F_OK) != 0);
    wisp_grid_destroy(g);
}

static void test_scene_api(wisp_context *ctx)
{
    wisp_scene *s = NULL;
    CHECK_FAILS(ctx, wisp_scene_parse(ctx, NULL, NULL, NULL, &s), WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_scene_parse(ctx, "{\"volumes\":[{\"model\":\"uniform\"}]}", NULL, NULL, NULL) ==
          WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_scene_load(ctx, "/nonexistent-folder/s.json", &s) != WISP_STATUS_OK);
    CHECK(strstr(wisp_context_last_error(ctx), "/nonexistent-folder/s.json") != NULL);
    CHECK(s == NULL);
    CHECK_OK(ctx, wisp_scene_parse(ctx, "{\"volumes\":[{\"name\":\"a\",\"model\":\"uniform\"}]}",
                                   NULL, NULL, &s));
    if (!s)
        return;
    size_t idx = 99;
    CHECK_FAILS(ctx, wisp_scene_find_volume(s, "b", &idx), WISP_STATUS_INVALID_ARGUMENT);
    CHECK_FAILS(ctx, wisp_scene_find_volume(s, NULL, &idx), WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_scene_volume(s, 5) == NULL);
    CHECK(wisp_scene_volume_name(s, 5) == NULL);
    wisp_render_options o;
    wisp_render_options_default(&o);
    wisp_image *img = NULL;
    o.width = 65537;
    CHECK_FAILS(ctx, wisp_render(s, &o, NULL, NULL, &img), WISP_STATUS_INVALID_ARGUMENT);
    wisp_render_options_default(&o);
    o.spp = -1;
    CHECK_FAILS(ctx, wisp_render(s, &o, NULL, NULL, &img), WISP_STATUS_INVALID_ARGUMENT);
    wisp_render_options_default(&o);
    o.integrator = (wisp_integrator)7;
    CHECK_FAILS(ctx, wisp_render(s, &o, NULL, NULL, &img), WISP_STATUS_INVALID_ARGUMENT);
    wisp_render_options_default(&o);
    o.time = NAN;
    CHECK_FAILS(ctx, wisp_render(s, &o, NULL, NULL, &img), WISP_STATUS_INVALID_ARGUMENT);
    wisp_render_options_default(&o);
    o.width = o.height = 16384; /* 3 GiB of floats, above the 64 MiB limit */
    CHECK_FAILS(ctx, wisp_render(s, &o, NULL, NULL, &img), WISP_STATUS_OUT_OF_MEMORY);
    CHECK(img == NULL);
    wisp_pov_options po;
    wisp_pov_options_default(&po);
    po.res = 0;
    CHECK_FAILS(ctx, wisp_export_pov(s, "/tmp/wisp-reliability.pov", &po, NULL, NULL),
                WISP_STATUS_INVALID_ARGUMENT);
    wisp_pov_options_default(&po);
    po.bits = 9;
    CHECK_FAILS(ctx, wisp_export_pov(s, "/tmp/wisp-reliability.pov", &po, NULL, NULL),
                WISP_STATUS_INVALID_ARGUMENT);
    CHECK(access("/tmp/wisp-reliability.pov", F_OK) != 0);
    wisp_scene_destroy(s);
}

int main(void)
{
    setenv("WISP_MAX_ALLOC", "67108864", 1);
    test_null_handles();
    wisp_context *ctx = NULL;
    CHECK_OK(ctx, wisp_context_create(&ctx));
    if (!ctx)
        return check_summary();
    test_context(ctx);
    test_noise(ctx);
    test_volume_params(ctx);
    test_primitives(ctx);
    test_density_at_hostile_points(ctx);
    test_grid_sizes(ctx);
    test_images(ctx);
    test_df3_api(ctx);
    test_scene_api(ctx);
    wisp_context_destroy(ctx);
    return check_summary();
}
