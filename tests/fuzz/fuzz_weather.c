/* fuzz_weather.c: a cloud layer's weather map (the "weather_map" key of a
 * "cloud_layer" volume, scene/scene_layer.c, over io/'s libpng reader) on
 * arbitrary bytes.
 *
 * The bytes are written as map.png in the target's folder, and a fixed
 * scene whose one cloud_layer volume names it is parsed from that folder,
 * so the map goes the whole way a user's does: file checks, the PNG read,
 * the greyscale check, the flip into the volume's map, the layer's commit
 * (coverage threshold, the type map at the map's size when the map is
 * small), its density and max_density over the map's texels.  The same
 * bytes are also read with wisp_image_read_png, which says what the scene
 * reader must do.  Contracts checked:
 *   - an unreadable PNG fails the parse with "is not a readable PNG", a
 *     readable one with a pixel whose red, green and blue differ fails with
 *     "is not greyscale", both at the JSON path volumes[0].weather_map; a
 *     grey one parses;
 *   - a parsed layer's density is >= 0 and finite everywhere probed
 *     (fuzz_common.h), and 0 at every point of a 4x4x4 lattice (t = 0 and
 *     t = 2.5, wind included) when every texel lies below the coverage
 *     threshold 1 - coverage (docs/models.md: a texel at or below it holds
 *     no cloud);
 *   - the tiny capped render of fuzz_scene (fuzz_render.h) gives a finite,
 *     non-negative pixel.
 * Maps of more than 4096 texels are read with type_variation 0: the type
 * map is made at the weather map's size, tens of noise calls a texel, which
 * for a large map is seconds, not a finding. */
#include "fuzz_render.h"

#define LAYER_SCENE(TYPE_VARIATION)                                                               \
    "{\"image\": {\"width\": 4, \"height\": 3},"                                                  \
    " \"camera\": {\"type\": \"perspective\", \"position\": [-30, -400, 20],"                    \
    "   \"look_at\": [0, 0, 30], \"fov\": 50},"                                                   \
    " \"lights\": [{\"type\": \"directional\", \"direction\": [0.3, 0.5, -0.8]}],"              \
    " \"volumes\": [{\"name\": \"sky\", \"model\": \"cloud_layer\", \"weather_map\": \"map.png\"," \
    "   \"params\": {\"density\": 0.5, \"coverage\": 0.5, \"base\": 0, \"top\": 60,"             \
    "     \"noise_scale\": 40, \"detail_scale\": 8, \"wind_x\": 3, \"wind_y\": -2,"                \
    "     \"type_variation\": " TYPE_VARIATION "},"                                                \
    "   \"bounds\": {\"min\": [-100, -80, 0], \"max\": [100, 80, 60]},"                          \
    "   \"optics\": {\"absorption\": 0.02, \"scattering\": 1}}]}"

static const char *const scene_small = LAYER_SCENE("0.5");
static const char *const scene_large = LAYER_SCENE("0");
#define COVERAGE 0.5
#define SMALL_MAP_TEXELS 4096

static char map_path[600];

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_limit_memory();
    snprintf(map_path, sizeof map_path, "%s/map.png", fuzz_tmpdir());
    return 0;
}

/* The parse failed: the message must name the weather map's JSON path and
 * say what is wrong with it. */
static void expect_map_error(wisp_context *ctx, wisp_status s, const char *what)
{
    const char *msg = wisp_context_last_error(ctx);
    if (s == WISP_STATUS_OK || !strstr(msg, "volumes[0].weather_map") || !strstr(msg, what)) {
        fprintf(stderr, "weather map: status %s, message \"%s\"; expected a failure saying \"%s\"\n",
                wisp_status_string(s), msg, what);
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!map_path[0])
        LLVMFuzzerInitialize(NULL, NULL);
    fuzz_write_file(map_path, data, size);
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK)
        return 0;
    wisp_context_set_threads(ctx, 1);
    wisp_image *im = NULL;
    wisp_status rs = wisp_image_read_png(ctx, map_path, false, &im);
    FUZZ_ASSERT_MESSAGE(ctx, rs);
    int grey = rs == WISP_STATUS_OK;
    size_t w = 0, h = 0;
    float top = -INFINITY;
    if (grey) {
        w = wisp_image_width(im), h = wisp_image_height(im);
        const float *px = wisp_image_pixels_const(im);
        for (size_t i = 0; i < w * h; i++) {
            if (px[3 * i] != px[3 * i + 1] || px[3 * i + 1] != px[3 * i + 2])
                grey = 0;
            top = px[3 * i] > top ? px[3 * i] : top;
        }
    }
    const char *json = w * h <= SMALL_MAP_TEXELS ? scene_small : scene_large;
    wisp_scene *scene = NULL;
    wisp_status s = wisp_scene_parse(ctx, json, fuzz_tmpdir(), "weather.json", &scene);
    fuzz_log(ctx, "wisp_scene_parse", s);
    if (rs != WISP_STATUS_OK) {
        expect_map_error(ctx, s, "is not a readable PNG");
    } else if (!grey) {
        expect_map_error(ctx, s, "is not greyscale");
    } else {
        if (s != WISP_STATUS_OK) {
            fprintf(stderr, "a grey %zu x %zu weather map was refused: %s\n", w, h, wisp_context_last_error(ctx));
            abort();
        }
        const wisp_volume *v = wisp_scene_volume(scene, 0);
        FUZZ_ASSERT(v != NULL && !strcmp(wisp_volume_model(v), "cloud_layer"));
        fuzz_probe_volume(ctx, v, 0.0);
        if (top < (float)(1.0 - COVERAGE) - 1e-3f) {
            /* every texel below the threshold (with a margin for the
             * bilinear weights' rounding): no cloud anywhere */
            double lo[3], hi[3];
            wisp_volume_get_bounds(v, lo, hi);
            for (int t = 0; t < 2; t++)
                for (int k = 0; k < 64; k++) {
                    double f[3] = {(k % 4 + 0.5) / 4, (k / 4 % 4 + 0.5) / 4, (k / 16 + 0.5) / 4};
                    double x = lo[0] + f[0] * (hi[0] - lo[0]), y = lo[1] + f[1] * (hi[1] - lo[1]);
                    double z = lo[2] + f[2] * (hi[2] - lo[2]);
                    float d = wisp_volume_density(v, x, y, z, 2.5 * t);
                    if (d != 0.0f) {
                        fprintf(stderr, "map max %g below %g, but density(%g, %g, %g, t=%g) = %g\n",
                                (double)top, 1.0 - COVERAGE, x, y, z, 2.5 * t, (double)d);
                        abort();
                    }
                }
        }
        fuzz_render_tiny(ctx, scene);
        wisp_scene_destroy(scene);
    }
    wisp_image_destroy(im);
    wisp_context_destroy(ctx);
    return 0;
}
