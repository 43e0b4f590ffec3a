/* fuzz_build.c: the scene builder API (wisp_scene_create ... commit) driven
 * by a program decoded from the fuzzer's bytes.
 *
 * Each record is an opcode byte and its operands: set the camera, the
 * lights (0 to 3), the background, the image, the integrator, the march
 * settings, the sky (its texture, scale and sky light) or the view from raw
 * IEEE doubles, integers and edge values; add a volume (uniform or cloud,
 * with bounds and a density, under a name from the input or none) with
 * optics, or a solid; commit; or try a setter again.  The march settings'
 * costs (the multiple-scattering grid, the shadow table) are kept small, so
 * that a run stays fast; their ranges are the reader's, which fuzz_scene
 * drives.  Then the scene is committed if it
 * is not yet, probed and rendered tiny (fuzz_render.h).  Contracts checked
 * (wisp.h, "Building a scene without a file"):
 *   - a failed call says why (a message on the context);
 *   - after a successful commit every setter fails, and a second commit too;
 *   - a volume is the scene's only when add_volume succeeds (the harness
 *     destroys it otherwise, and ASan reports a double free or a leak);
 *   - a committed scene renders to a finite, non-negative pixel, and an
 *     uncommitted one is refused. */
#include "fuzz_render.h"

#include <float.h>

typedef struct reader {
    const uint8_t *p;
    size_t n;
} reader;

static unsigned rd_byte(reader *r)
{
    if (!r->n)
        return 0;
    r->n--;
    return *r->p++;
}

static const double edge_values[] = {0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 10.0, 179.9, 180.0, 1e-300,
                                     1e300, -1e300, DBL_MAX, 65536.0, 65537.0, 0.05, NAN,
                                     INFINITY, -INFINITY};
#define EDGE_COUNT (sizeof edge_values / sizeof edge_values[0])

/* An edge value, a raw double, or a small number (the common case). */
static double rd_value(reader *r)
{
    unsigned k = rd_byte(r);
    if (k < 64)
        return edge_values[k % EDGE_COUNT];
    if (k < 96) {
        uint64_t u = 0;
        for (int i = 0; i < 8; i++)
            u = u << 8 | rd_byte(r);
        double d;
        memcpy(&d, &u, sizeof d);
        return d;
    }
    return ((double)(int8_t)rd_byte(r)) / 8.0;
}

static void rd_vec(reader *r, double v[3])
{
    for (int a = 0; a < 3; a++)
        v[a] = rd_value(r);
}

static int rd_int(reader *r)
{
    unsigned k = rd_byte(r);
    static const int edges[] = {0, 1, -1, 2, 4, 65536, 65537, 2147483647, -2147483647 - 1};
    return k < 32 ? edges[k % 9] : (int)(k - 32) % 8;
}

static wisp_volume *make_volume(wisp_context *ctx, reader *r)
{
    wisp_volume *v = NULL;
    const char *model = rd_byte(r) & 1 ? "cloud" : "uniform";
    if (wisp_volume_create(ctx, model, &v) != WISP_STATUS_OK)
        return NULL;
    double lo[3], hi[3];
    rd_vec(r, lo);
    for (int a = 0; a < 3; a++)
        hi[a] = lo[a] + rd_value(r);
    (void)wisp_volume_set_bounds(v, lo, hi, rd_byte(r) & 1 ? WISP_BOUNDS_SPHERE : WISP_BOUNDS_BOX);
    (void)wisp_volume_set_param(v, "density", rd_value(r));
    if (!strcmp(model, "cloud")) {
        wisp_primitive p = {.size = sizeof p, .type = WISP_PRIM_SPHERE};
        for (int a = 0; a < 3; a++)
            p.center[a] = 0.5 * (lo[a] + hi[a]);
        p.radius = rd_value(r);
        (void)wisp_volume_add_primitive(v, &p);
    }
    return v;
}

/* Every setter once; after a commit each must fail, and say why. */
static void setters_fail(wisp_context *ctx, wisp_scene *s)
{
    wisp_camera_desc cam;
    wisp_camera_desc_default(&cam);
    wisp_light_desc light;
    wisp_light_desc_default(&light);
    double c[3] = {0.5, 0.5, 0.5};
    wisp_solid_desc solid;
    wisp_solid_desc_default(&solid);
    wisp_gardner_desc sky;
    wisp_gardner_desc_default(&sky);
    wisp_status st[] = {wisp_scene_set_camera(s, &cam), wisp_scene_set_lights(s, &light, 1),
                        wisp_scene_set_background(s, c, c), wisp_scene_set_image(s, 4, 4, 1),
                        wisp_scene_set_integrator(s, WISP_INTEGRATOR_EXACT),
                        wisp_scene_set_march(s, NULL), wisp_scene_add_solid(s, &solid),
                        wisp_scene_set_sky(s, &sky), wisp_scene_set_sky_scale(s, 1),
                        wisp_scene_set_sky_light(s, 0), wisp_scene_set_view(s, 0, 0),
                        wisp_scene_set_volume_emission(s, "volume0", NULL, NULL),
                        wisp_scene_commit(s)};
    for (size_t i = 0; i < sizeof st / sizeof st[0]; i++) {
        FUZZ_ASSERT(st[i] != WISP_STATUS_OK);
        FUZZ_ASSERT_MESSAGE(ctx, st[i]);
    }
}

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_limit_memory();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    reader r = {data, size};
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK)
        return 0;
    wisp_context_set_threads(ctx, 1);
    wisp_scene *s = NULL;
    FUZZ_ASSERT(wisp_scene_create(ctx, &s) == WISP_STATUS_OK && s);
    int committed = 0, volumes = 0;
    for (int op = 0; op < 32 && r.n; op++) {
        wisp_status st = WISP_STATUS_OK;
        switch (rd_byte(&r) % 12) {
        case 0: {
            wisp_camera_desc cam;
            wisp_camera_desc_default(&cam);
            cam.orthographic = rd_byte(&r) & 1;
            rd_vec(&r, cam.position);
            rd_vec(&r, cam.look_at);
            if (rd_byte(&r) & 1)
                rd_vec(&r, cam.up);
            cam.fov = rd_value(&r);
            cam.width = rd_value(&r);
            if (rd_byte(&r) == 255)
                cam.size = 1; /* a caller's struct of an unknown size */
            st = wisp_scene_set_camera(s, &cam);
            break;
        }
        case 1: {
            wisp_light_desc lights[3];
            size_t n = rd_byte(&r) % 4;
            for (size_t i = 0; i < n; i++) {
                wisp_light_desc_default(&lights[i]);
                lights[i].point = rd_byte(&r) & 1;
                rd_vec(&r, lights[i].direction);
                rd_vec(&r, lights[i].position);
                rd_vec(&r, lights[i].color);
                lights[i].fade_distance = rd_value(&r);
                lights[i].fade_power = rd_value(&r);
                lights[i].angle = rd_value(&r);
            }
            st = wisp_scene_set_lights(s, n ? lights : NULL, n);
            break;
        }
        case 2: {
            wisp_volume *v = make_volume(ctx, &r);
            if (!v)
                break;
            wisp_optics_desc o;
            wisp_optics_desc_default(&o);
            int with_optics = rd_byte(&r) & 1;
            if (with_optics) {
                rd_vec(&r, o.absorption);
                rd_vec(&r, o.scattering);
                rd_vec(&r, o.emission);
                o.extinction = rd_value(&r);
                o.phase = rd_byte(&r) % 8;
                for (int k = 0; k < 4; k++)
                    o.phase_params[k] = rd_value(&r);
                o.self_shadow = rd_byte(&r) % 3;
                o.shadow = rd_byte(&r) % 4;
            }
            char name[8] = {0};
            unsigned nb = rd_byte(&r) % 8;
            for (unsigned i = 0; i < nb && i < 7; i++)
                name[i] = (char)(rd_byte(&r) % 96 + 32);
            st = wisp_scene_add_volume(s, nb ? name : NULL, v, with_optics ? &o : NULL);
            if (st != WISP_STATUS_OK)
                wisp_volume_destroy(v); /* still the caller's on failure */
            else
                volumes++;
            break;
        }
        case 3: {
            double c[3], a[3];
            rd_vec(&r, c);
            rd_vec(&r, a);
            st = wisp_scene_set_background(s, c, a);
            break;
        }
        case 4:
            st = wisp_scene_set_image(s, rd_int(&r), rd_int(&r), rd_int(&r));
            break;
        case 5:
            st = wisp_scene_set_integrator(s, (wisp_integrator)(rd_byte(&r) % 4 - 1));
            break;
        case 6:
            st = wisp_scene_commit(s);
            if (committed)
                FUZZ_ASSERT(st != WISP_STATUS_OK);
            committed |= st == WISP_STATUS_OK;
            break;
        case 7: {
            wisp_march_desc m;
            wisp_march_desc_default(&m);
            m.integrator = (wisp_integrator)(rd_byte(&r) % 4);
            m.max_bounces = rd_int(&r);
            m.multiple_scattering_res = rd_int(&r) % 9;
            m.multiple_scattering_paths = rd_int(&r) % 5;
            m.noise_target = rd_value(&r);
            m.step = rd_value(&r);
            m.shadow_step = rd_value(&r);
            m.shadows = rd_byte(&r) % 4;
            m.table_res = rd_int(&r) % 17;
            m.termination = rd_value(&r);
            m.jitter = rd_int(&r);
            m.skip = rd_int(&r);
            m.cache = rd_int(&r) % 17;
            m.pov37.intervals = rd_int(&r) % 4;
            m.pov37.samples = rd_int(&r) % 8;
            m.pov37.aa_level = rd_int(&r);
            m.pov37.aa_threshold = rd_value(&r);
            m.pov37.multiple_scattering = rd_int(&r);
            if (rd_byte(&r) == 255)
                m.size = 1;
            st = wisp_scene_set_march(s, rd_byte(&r) == 254 ? NULL : &m);
            break;
        }
        case 8: {
            wisp_solid_desc d;
            wisp_solid_desc_default(&d);
            d.type = rd_int(&r) % 6;
            double *vs[] = {d.normal, d.center, d.min, d.max, d.base, d.cap, d.color, d.color1,
                            d.color2};
            for (size_t i = 0; i < sizeof vs / sizeof vs[0]; i++)
                if (rd_byte(&r) & 1)
                    rd_vec(&r, vs[i]);
            d.offset = rd_value(&r);
            d.radius = rd_value(&r);
            d.checker = rd_int(&r);
            d.checker_size = rd_value(&r);
            d.ambient = rd_value(&r);
            d.diffuse = rd_value(&r);
            d.phong = rd_value(&r);
            d.phong_size = rd_value(&r);
            st = wisp_scene_add_solid(s, &d);
            break;
        }
        case 9: {
            wisp_gardner_desc g;
            wisp_gardner_desc_default(&g);
            g.seed = (uint32_t)rd_int(&r);
            g.terms = rd_int(&r);
            g.frequency = (float)rd_value(&r);
            g.coverage = (float)rd_value(&r);
            g.sharpness = (float)rd_value(&r);
            for (int a = 0; a < 3; a++) {
                g.sky[a] = (float)rd_value(&r);
                g.cloud[a] = (float)rd_value(&r);
            }
            g.form = rd_int(&r);
            unsigned k = rd_byte(&r) % 4;
            st = k == 0 ? wisp_scene_set_sky(s, &g)
                 : k == 1 ? wisp_scene_set_sky(s, NULL)
                 : k == 2 ? wisp_scene_set_sky_scale(s, rd_value(&r))
                          : wisp_scene_set_sky_light(s, rd_int(&r));
            break;
        }
        case 10:
            st = wisp_scene_set_view(s, rd_value(&r), rd_int(&r));
            break;
        default:
            if (committed)
                setters_fail(ctx, s);
            break;
        }
        FUZZ_ASSERT_MESSAGE(ctx, st);
        fuzz_log(ctx, "builder call", st);
    }
    if (!committed) {
        /* not committed: a render is refused */
        wisp_render_options opt;
        wisp_render_options_default(&opt);
        opt.width = opt.height = opt.spp = 1;
        wisp_image *img = NULL;
        wisp_status rs = wisp_render(s, &opt, NULL, NULL, &img);
        FUZZ_ASSERT(rs != WISP_STATUS_OK && img == NULL);
        FUZZ_ASSERT_MESSAGE(ctx, rs);
        committed = wisp_scene_commit(s) == WISP_STATUS_OK;
    }
    if (committed) {
        FUZZ_ASSERT(wisp_scene_volume_count(s) == (size_t)volumes);
        for (size_t i = 0; i < wisp_scene_volume_count(s); i++)
            fuzz_probe_volume(ctx, wisp_scene_volume(s, i), 0.0);
        fuzz_render_tiny(ctx, s);
    }
    wisp_scene_destroy(s);
    wisp_context_destroy(ctx);
    return 0;
}
