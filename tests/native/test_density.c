/* test_density.c: the density models against their closed forms: uniform
 * exact; gas zero outside, edge falloff and rise dissipation as the exact
 * factors of docs/models.md, rising at rise_speed; cloud zero beyond the
 * reach of its displaced macro shape and positive deep inside; grid sampled
 * as POV-Ray 3.7 does (POVRAY.md 2); seeds; parameter tables; batch equal
 * to single points bit for bit. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "density.h"
#include "density_util.h"
#include "march_skip.h"
#include "wisp/wisp.h"

static wisp_context *ctx;

static wisp_volume *make(const char *model)
{
    wisp_volume *v = NULL;
    CHECK_OK(ctx, wisp_volume_create(ctx, model, &v));
    return v;
}

static void set(wisp_volume *v, const char *name, double value)
{
    CHECK_OK(ctx, wisp_volume_set_param(v, name, value));
}

static float D(const wisp_volume *v, double x, double y, double z, double t)
{
    return wisp_volume_density(v, x, y, z, t);
}

/* A small deterministic generator for test points (not the library's). */
static uint32_t rng = 12345u;
static double urand(void)
{
    rng = rng * 1664525u + 1013904223u;
    return (double)(rng >> 8) / 16777216.0;
}

static void test_uniform(void)
{
    wisp_volume *v = make("uniform");
    set(v, "density", 2.5);
    CHECK_OK(ctx, wisp_volume_commit(v));
    CHECK(D(v, 0, 0, 0, 0) == 2.5f);
    CHECK(D(v, 0.99, -0.99, 0.5, 7) == 2.5f);
    CHECK(D(v, 1.01, 0, 0, 0) == 0.0f);
    CHECK(D(v, 0, 0, -1.5, 0) == 0.0f);
    wisp_volume_destroy(v);

    /* Sphere bounds: the box's corner is outside the inscribed sphere. */
    v = make("uniform");
    double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    CHECK_OK(ctx, wisp_volume_set_bounds(v, lo, hi, WISP_BOUNDS_SPHERE));
    CHECK_OK(ctx, wisp_volume_commit(v));
    CHECK(D(v, 0.9, 0.9, 0.9, 0) == 0.0f);
    CHECK(D(v, 0.5, 0.5, 0.5, 0) == 1.0f);
    wisp_volume_destroy(v);
}

static void test_param_tables(void)
{
    CHECK(wisp_model_count() == 5); /* uniform, gas, cloud, grid, cloud_layer */
    for (size_t m = 0; m < wisp_model_count(); m++) {
        const char *name = wisp_model_name(m);
        CHECK(name != NULL && wisp_model_help(m) != NULL);
        size_t n = 0;
        CHECK(wisp_model_param_count(name, &n) == WISP_STATUS_OK && n > 0);
        for (size_t i = 0; i < n; i++) {
            wisp_param_info p = {.size = sizeof p};
            CHECK(wisp_model_param_info(name, i, &p) == WISP_STATUS_OK);
            CHECK(p.min_value <= p.default_value && p.default_value <= p.max_value);
            CHECK(p.help && strlen(p.help) > 10 && p.unit);
            if (p.type != WISP_PARAM_FLOAT)
                CHECK(p.default_value == floor(p.default_value));
            /* Every default is accepted and read back unchanged. */
            wisp_volume *v = make(name);
            double got = -1;
            CHECK_OK(ctx, wisp_volume_get_param(v, p.name, &got));
            CHECK(got == p.default_value);
            CHECK_OK(ctx, wisp_volume_set_param(v, p.name, p.default_value));
            wisp_volume_destroy(v);
        }
        wisp_param_info p = {.size = sizeof p};
        CHECK(wisp_model_param_info(name, n, &p) == WISP_STATUS_INVALID_ARGUMENT);
    }
    CHECK(wisp_model_name(5) == NULL);
    size_t n;
    CHECK(wisp_model_param_count("smoke", &n) == WISP_STATUS_INVALID_ARGUMENT);

    wisp_volume *v = NULL;
    CHECK(wisp_volume_create(ctx, "smoke", &v) == WISP_STATUS_INVALID_ARGUMENT && v == NULL);
    CHECK(strstr(wisp_context_last_error(ctx), "smoke") &&
          strstr(wisp_context_last_error(ctx), "cloud"));

    v = make("gas");
    CHECK(wisp_volume_set_param(v, "octaves", 40) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "gas.octaves: 40 is above the maximum 16"));
    CHECK(wisp_volume_set_param(v, "density", -1) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "below the minimum 0"));
    CHECK(wisp_volume_set_param(v, "power", NAN) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_volume_set_param(v, "power", INFINITY) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "not a finite number"));
    CHECK(wisp_volume_set_param(v, "seed", 1.5) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "not an integer"));
    CHECK(wisp_volume_set_param(v, "thickness", 1) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "'thickness'") &&
          strstr(wisp_context_last_error(ctx), "power") &&
          strstr(wisp_context_last_error(ctx), "rise_speed"));
    double val = 0;
    CHECK_OK(ctx, wisp_volume_get_param(v, "octaves", &val));
    CHECK(val == 5.0); /* the rejected 40 left the value alone */
    CHECK_OK(ctx, wisp_volume_commit(v));
    CHECK(wisp_volume_set_param(v, "octaves", 3) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "after commit"));
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    CHECK(wisp_volume_set_bounds(v, lo, hi, WISP_BOUNDS_BOX) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_volume_commit(v) == WISP_STATUS_INVALID_ARGUMENT);
    wisp_volume_destroy(v);

    /* Bounds and primitives are checked too. */
    v = make("cloud");
    double bad_hi[3] = {1, -1, 1};
    CHECK(wisp_volume_set_bounds(v, lo, bad_hi, WISP_BOUNDS_BOX) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "min.y"));
    wisp_primitive pr = {.size = sizeof(wisp_primitive)};
    pr.type = WISP_PRIM_SPHERE;
    pr.radius = -1;
    CHECK(wisp_volume_add_primitive(v, &pr) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(wisp_volume_primitive_count(v) == 0);
    wisp_volume_destroy(v);
    v = make("gas");
    pr.radius = 1;
    CHECK(wisp_volume_add_primitive(v, &pr) == WISP_STATUS_INVALID_ARGUMENT);
    wisp_volume_destroy(v);
}

/* Gas with every time effect off, for closed-form comparisons. */
static wisp_volume *gas(uint32_t seed, double falloff, double rise)
{
    wisp_volume *v = make("gas");
    set(v, "seed", seed);
    set(v, "edge_falloff", falloff);
    set(v, "edge_noise", 0);
    set(v, "rise_dissipation", rise);
    CHECK_OK(ctx, wisp_volume_commit(v));
    return v;
}

static void test_gas(void)
{
    /* 0 outside the bounds, positive somewhere inside. */
    wisp_volume *a = gas(3, 0.5, 0.8);
    int outside_zero = 1;
    double sum = 0;
    for (int i = 0; i < 200; i++) {
        double x = 4 * urand() - 2, y = 4 * urand() - 2, z = 4 * urand() - 2;
        float d = D(a, x, y, z, 0.3);
        if ((fabs(x) > 1 || fabs(y) > 1 || fabs(z) > 1) && d != 0.0f)
            outside_zero = 0;
        CHECK(d >= 0.0f && isfinite(d));
        sum += d;
    }
    CHECK(outside_zero);
    CHECK(sum > 0);

    /* Edge falloff: on / off is exactly 1 - exp(-(e/L)^2), e the distance to
     * the nearest face, so it decreases towards the edge. */
    wisp_volume *b = gas(3, 0.0, 0.8);
    double prev = 2;
    int monotone = 1, compared = 0;
    for (int i = 0; i <= 20; i++) {
        double x = 0.999 * i / 20.0; /* from the centre to the x face */
        float da = D(a, x, 0.1, -0.05, 0), db = D(b, x, 0.1, -0.05, 0);
        double e = fmin(1.0 - x, 0.9); /* the y face is 0.9 away */
        double want = 1.0 - exp(-(e / 0.5) * (e / 0.5));
        if (db > 1e-6f) {
            CHECK_NEAR(da / db, want, 2e-5 + 1e-5 * want);
            compared++;
        }
        if (want > prev)
            monotone = 0;
        prev = want;
    }
    CHECK(monotone && compared >= 15 && prev < 0.01); /* down to ~0 at the face */
    /* With edge_noise 1 the distance is scaled by 1 + (2g - 1) in [0, 2]:
     * the ratio stays within [0, 1 - exp(-(2e/L)^2)], so it still reaches 0
     * at the face, and it differs from the clean falloff. */
    wisp_volume *rough = make("gas");
    set(rough, "seed", 3);
    set(rough, "edge_noise", 1);
    set(rough, "rise_dissipation", 0.8);
    CHECK_OK(ctx, wisp_volume_commit(rough));
    int within = 1, rough_differs = 0;
    for (int i = 0; i <= 40; i++) {
        double x = 0.9999 * i / 40.0;
        float dr = D(rough, x, 0.1, -0.05, 0), db = D(b, x, 0.1, -0.05, 0);
        double e = fmin(1.0 - x, 0.9), u = 2 * e / 0.5;
        if (db > 1e-6f && (dr < 0 || dr / db > 1.0 - exp(-u * u) + 1e-5))
            within = 0;
        if (fabsf(dr - D(a, x, 0.1, -0.05, 0)) > 1e-4f)
            rough_differs++;
    }
    CHECK(within && rough_differs > 20);
    CHECK(D(rough, 0.99999, 0.1, -0.05, 0) < 1e-6f);
    wisp_volume_destroy(rough);
    wisp_volume_destroy(b);

    /* Rise dissipation: on / off is exactly 1 - r (e^h - 1)/(e - 1), h the
     * height in the bounds: it decreases with height. */
    b = gas(3, 0.5, 0.0);
    compared = 0;
    for (int i = 1; i < 20; i++) {
        double z = -1 + 2 * i / 20.0, h = (z + 1) / 2;
        float da = D(a, 0.05, -0.1, z, 0), db = D(b, 0.05, -0.1, z, 0);
        double want = 1.0 - 0.8 * (exp(h) - 1) / (exp(1.0) - 1);
        if (db > 1e-6f) {
            CHECK_NEAR(da / db, want, 2e-5);
            compared++;
        }
    }
    CHECK(compared >= 15);
    wisp_volume_destroy(b);

    /* Seeds: the same seed reproduces the field bit for bit, another seed
     * changes it almost everywhere. */
    wisp_volume *c = gas(3, 0.5, 0.8), *e = gas(4, 0.5, 0.8);
    int same = 1, differ = 0;
    for (int i = 0; i < 100; i++) {
        double x = 1.8 * urand() - 0.9, y = 1.8 * urand() - 0.9, z = 1.8 * urand() - 0.9;
        float d1 = D(a, x, y, z, 0), d2 = D(c, x, y, z, 0), d3 = D(e, x, y, z, 0);
        if (memcmp(&d1, &d2, sizeof d1) != 0)
            same = 0;
        if (d1 != d3)
            differ++;
    }
    CHECK(same);
    CHECK(differ >= 95);
    wisp_volume_destroy(c);
    wisp_volume_destroy(e);

    /* Time: with swirl 0 and no position-dependent factors, the pattern at
     * time t is the pattern at time 0 moved up by rise_speed t. */
    wisp_volume *r = make("gas");
    set(r, "edge_falloff", 0);
    set(r, "rise_dissipation", 0);
    set(r, "swirl", 0);
    set(r, "rise_speed", 0.25);
    set(r, "frequency", 1.0);
    CHECK_OK(ctx, wisp_volume_commit(r));
    int moved = 0;
    for (int i = 0; i < 50; i++) {
        double x = 1.6 * urand() - 0.8, y = 1.6 * urand() - 0.8, z = 0.8 * urand() - 0.2;
        float now = D(r, x, y, z, 2.0), before = D(r, x, y, z - 0.5, 0.0);
        CHECK_NEAR(now, before, 1e-3 * (1.0 + before));
        if (fabsf(D(r, x, y, z, 0.0) - now) > 1e-3f)
            moved++;
    }
    CHECK(moved >= 40);
    wisp_volume_destroy(r);
    /* Swirl turns it: with swirl on, t = 1 differs from the pure rise. */
    wisp_volume *s = make("gas");
    set(s, "rise_speed", 0);
    set(s, "swirl", 0.5);
    CHECK_OK(ctx, wisp_volume_commit(s));
    CHECK(D(s, 0.5, 0.2, 0.1, 1.0) != D(s, 0.5, 0.2, 0.1, 0.0));
    CHECK(D(s, 0.0, 0.0, 0.1, 1.0) == D(s, 0.0, 0.0, 0.1, 0.0)); /* the axis is fixed */
    wisp_volume_destroy(s);

    /* Veins change the field; amplitude 0 is off. */
    wisp_volume *vn = make("gas");
    set(vn, "seed", 3);
    set(vn, "vein_amplitude", 0.5);
    CHECK_OK(ctx, wisp_volume_commit(vn));
    differ = 0;
    for (int i = 0; i < 50; i++) {
        double x = 1.6 * urand() - 0.8, y = 1.6 * urand() - 0.8, z = 1.6 * urand() - 0.8;
        if (D(vn, x, y, z, 0) != D(a, x, y, z, 0))
            differ++;
    }
    CHECK(differ >= 45);
    wisp_volume_destroy(vn);
    wisp_volume_destroy(a);
}

static wisp_volume *sphere_cloud(uint32_t seed, double displacement)
{
    wisp_volume *v = make("cloud");
    double lo[3] = {-2, -2, -2}, hi[3] = {2, 2, 2};
    CHECK_OK(ctx, wisp_volume_set_bounds(v, lo, hi, WISP_BOUNDS_BOX));
    wisp_primitive p = {.size = sizeof(wisp_primitive)};
    p.type = WISP_PRIM_SPHERE;
    p.radius = 0.5;
    CHECK_OK(ctx, wisp_volume_add_primitive(v, &p));
    set(v, "seed", seed);
    set(v, "displacement", displacement);
    set(v, "base", 0);
    CHECK_OK(ctx, wisp_volume_commit(v));
    return v;
}

static void test_cloud(void)
{
    /* Displacement 0.1 m moves the lookup by at most 0.1 A = 0.19375 m per
     * axis (A = 1.9375 for 5 octaves, gain 0.5), so |q| <= 0.336 m near the
     * centre: inside the sphere's full-field core (r < 0.7 R = 0.35 m), f = 1
     * and the density is positive.  Beyond 0.5 + 0.34 m from the centre
     * every displaced point is outside the sphere, f = 0, density 0. */
    wisp_volume *c = sphere_cloud(7, 0.1);
    for (int i = 0; i < 50; i++) {
        double x = 0.01 * (urand() - 0.5), y = 0.01 * (urand() - 0.5), z = 0.01 * (urand() - 0.5);
        CHECK(D(c, x, y, z, 0) > 0.0f);
    }
    int zero = 1;
    for (int i = 0; i < 300; i++) {
        double th = 2 * 3.14159265 * urand(), ph = acos(2 * urand() - 1), r = 0.85 + urand();
        float d = D(c, r * sin(ph) * cos(th), r * sin(ph) * sin(th), r * cos(ph), urand());
        if (d != 0.0f)
            zero = 0;
    }
    CHECK(zero);
    CHECK(D(c, 3, 0, 0, 0) == 0.0f); /* outside the bounds */

    /* Seeds near the surface, where the noise decides. */
    wisp_volume *c2 = sphere_cloud(7, 0.3), *c3 = sphere_cloud(7, 0.3), *c4 = sphere_cloud(8, 0.3);
    int same = 1, differ = 0, n = 0;
    for (int i = 0; i < 200; i++) {
        double th = 2 * 3.14159265 * urand(), ph = acos(2 * urand() - 1), r = 0.4;
        double x = r * sin(ph) * cos(th), y = r * sin(ph) * sin(th), z = r * cos(ph);
        float a = D(c2, x, y, z, 0), b = D(c3, x, y, z, 0), d = D(c4, x, y, z, 0);
        if (memcmp(&a, &b, sizeof a) != 0)
            same = 0;
        if (a != d)
            differ++;
        if (a > 0 || d > 0)
            n++;
    }
    CHECK(same);
    CHECK(n > 50 && differ > n * 8 / 10);

    /* Time: the wind moves the noise, so the field changes with t. */
    differ = 0;
    for (int i = 0; i < 100; i++) {
        double th = 2 * 3.14159265 * urand(), ph = acos(2 * urand() - 1), r = 0.4;
        double x = r * sin(ph) * cos(th), y = r * sin(ph) * sin(th), z = r * cos(ph);
        if (D(c2, x, y, z, 0) != D(c2, x, y, z, 1.5))
            differ++;
    }
    CHECK(differ > 50);
    wisp_volume_destroy(c);
    wisp_volume_destroy(c2);
    wisp_volume_destroy(c3);
    wisp_volume_destroy(c4);

    /* The default cloud on the default bounds: a visible puff, not a fog.
     * 32^3 samples: some but not most voxels are cloud, the core reaches
     * the density parameter (10/m), and the optical depth of the densest
     * vertical column is of order 1-30 at extinction 1. */
    wisp_volume *dc = make("cloud");
    CHECK_OK(ctx, wisp_volume_commit(dc));
    const int N = 32;
    size_t nonzero = 0;
    double maxd = 0, max_tau = 0;
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) {
            double tau = 0;
            for (int k = 0; k < N; k++) {
                float d = D(dc, -1 + (i + 0.5) * 2 / N, -1 + (j + 0.5) * 2 / N,
                            -1 + (k + 0.5) * 2 / N, 0);
                nonzero += d > 0;
                if (d > maxd)
                    maxd = d;
                tau += d * 2.0 / N;
            }
            if (tau > max_tau)
                max_tau = tau;
        }
    double frac = (double)nonzero / (N * N * N);
    CHECK(frac > 0.03 && frac < 0.5);
    CHECK(maxd > 5 && maxd <= 10.0f);
    CHECK(max_tau > 1 && max_tau < 30);
    /* Nothing below the flat base (base 0.2: z < -0.6) and at the faces. */
    CHECK(D(dc, 0, 0, -0.62, 0) == 0.0f);
    CHECK(D(dc, 0.99, 0.99, 0.99, 0) == 0.0f);
    wisp_volume_destroy(dc);
}

/* V(i,j,k) = 1 + i + 10 j + 100 k, so every voxel is distinct. */
static float vox(int i, int j, int k) { return (float)(1 + i + 10 * j + 100 * k); }

static wisp_volume *grid(int mode, double density)
{
    float data[4 * 3 * 2];
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 3; j++)
            for (int i = 0; i < 4; i++)
                data[i + 4 * (j + 3 * k)] = vox(i, j, k);
    wisp_volume *v = make("grid");
    /* Bounds [-1,3] x [0,3] x [1,3]: E = ((x+1)/4, y/3, (z-1)/2). */
    double lo[3] = {-1, 0, 1}, hi[3] = {3, 3, 3};
    CHECK_OK(ctx, wisp_volume_set_bounds(v, lo, hi, WISP_BOUNDS_BOX));
    CHECK_OK(ctx, wisp_volume_set_grid(v, 4, 3, 2, data));
    set(v, "interpolate", mode);
    set(v, "density", density);
    CHECK_OK(ctx, wisp_volume_commit(v));
    return v;
}

/* World point of unit-cube point E. */
static double wx(double e) { return -1 + 4 * e; }
static double wy(double e) { return 3 * e; }
static double wz(double e) { return 1 + 2 * e; }

static void test_grid(void)
{
    wisp_volume *g0 = grid(0, 1.0);
    /* Mode 0: V[floor(E N)], voxel i covering [i/N, (i+1)/N). */
    CHECK(D(g0, wx(0.0), wy(0.0), wz(0.0), 0) == vox(0, 0, 0));
    CHECK(D(g0, wx(0.30), wy(0.40), wz(0.60), 0) == vox(1, 1, 1));
    CHECK(D(g0, wx(0.2499), wy(0.9), wz(0.49), 0) == vox(0, 2, 0));
    CHECK(D(g0, wx(0.25), wy(2.0 / 3.0 + 1e-6), wz(0.5), 0) == vox(1, 2, 1));
    CHECK(D(g0, wx(0.999), wy(0.999), wz(0.999), 0) == vox(3, 2, 1));
    /* Half-open: E = 1 on any axis, or below 0, reads 0. */
    CHECK(D(g0, wx(1.0), wy(0.5), wz(0.5), 0) == 0.0f);
    CHECK(D(g0, wx(0.5), wy(1.0), wz(0.5), 0) == 0.0f);
    CHECK(D(g0, wx(0.5), wy(0.5), wz(1.0), 0) == 0.0f);
    CHECK(D(g0, wx(-0.001), wy(0.5), wz(0.5), 0) == 0.0f);
    wisp_volume_destroy(g0);

    /* Mode 1: per axis lerp(V[i], V[(i+1) mod N], f), u = E N.  Closed
     * forms: V is affine in i, j, k away from the wrap, so at interior
     * points the trilinear value is 1 + u_x + 10 u_y + 100 u_z exactly. */
    wisp_volume *g1 = grid(1, 1.0);
    double ex = 0.3, ey = 0.4, ez = 0.2; /* u = 1.2, 1.2, 0.4 */
    CHECK_NEAR(D(g1, wx(ex), wy(ey), wz(ez), 0), 1 + 1.2 + 12 + 40, 1e-4);
    /* Sample i sits at E = i/N (half a voxel below mode 0's centre). */
    CHECK_NEAR(D(g1, wx(0.5), wy(1.0 / 3.0), wz(0.0), 0), vox(2, 1, 0), 1e-4);
    /* The last cell wraps to V[0]: x in cell 3 with f = 0.5 blends V[3] and
     * V[0]; y in cell 2 (f = 0.25) blends V[2] and V[0]; z cell 1 (f = 0.5)
     * blends V[1] and V[0]. */
    {
        double fx = 0.5, fy = 0.25, fz = 0.5; /* E = 3.5/4, 2.25/3, 1.5/2 */
        int i0 = 3, i1 = 0, j0 = 2, j1 = 0, k0 = 1, k1 = 0;
        double want = 0;
        for (int c = 0; c < 8; c++) {
            int i = c & 1 ? i1 : i0, j = c & 2 ? j1 : j0, k = c & 4 ? k1 : k0;
            double w = (c & 1 ? fx : 1 - fx) * (c & 2 ? fy : 1 - fy) * (c & 4 ? fz : 1 - fz);
            want += w * vox(i, j, k);
        }
        CHECK_NEAR(D(g1, wx(3.5 / 4), wy(2.25 / 3), wz(1.5 / 2), 0), want, 1e-4);
        /* x alone in the wrap cell, y and z on samples: (V[3] + V[0]) / 2. */
        CHECK_NEAR(D(g1, wx(3.5 / 4), wy(1.0 / 3.0), wz(0.5), 0),
                   0.5 * (vox(3, 1, 1) + vox(0, 1, 1)), 1e-4);
    }
    CHECK(D(g1, wx(1.0), wy(0.5), wz(0.5), 0) == 0.0f);
    wisp_volume_destroy(g1);

    /* The density parameter multiplies. */
    wisp_volume *g2 = grid(0, 0.5);
    CHECK(D(g2, wx(0.30), wy(0.40), wz(0.60), 0) == 0.5f * vox(1, 1, 1));
    wisp_volume_destroy(g2);

    /* No data: commit says what to do; an empty (zero-size) grid reads 0. */
    wisp_volume *g3 = make("grid");
    CHECK(wisp_volume_commit(g3) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "wisp_volume_set_grid"));
    CHECK_OK(ctx, wisp_volume_set_grid(g3, 0, 4, 4, NULL));
    CHECK_OK(ctx, wisp_volume_commit(g3));
    CHECK(D(g3, 0, 0, 0, 0) == 0.0f);
    wisp_volume_destroy(g3);
    /* Negative or NaN grid values are refused with their index. */
    wisp_volume *g4 = make("grid");
    float bad[8] = {0, 1, 2, -1, 0, 0, 0, 0};
    CHECK(wisp_volume_set_grid(g4, 2, 2, 2, bad) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "index 3"));
    wisp_volume_destroy(g4);
}

static void test_batch(void)
{
    const char *models[] = {"uniform", "gas", "cloud", "grid"};
    enum { N = 600 };
    static float x[N], y[N], z[N], out[N];
    for (int i = 0; i < N; i++) {
        x[i] = (float)(3 * urand() - 1.5);
        y[i] = (float)(3 * urand() - 1.5);
        z[i] = (float)(3 * urand() - 1.5);
    }
    for (int m = 0; m < 4; m++) {
        wisp_volume *v = make(models[m]);
        if (m == 3) {
            float data[27];
            for (int i = 0; i < 27; i++)
                data[i] = (float)urand();
            CHECK_OK(ctx, wisp_volume_set_grid(v, 3, 3, 3, data));
        }
        CHECK_OK(ctx, wisp_volume_commit(v));
        const float t = 0.75f;
        wisp_volume_density_batch(v, N, x, y, z, t, out);
        int same = 1, positive = 0;
        for (int i = 0; i < N; i++) {
            float d = wisp_volume_density(v, x[i], y[i], z[i], t);
            if (memcmp(&d, &out[i], sizeof d) != 0)
                same = 0;
            positive += d > 0;
        }
        CHECK(same);
        CHECK(positive > 10); /* the comparison covers real values, not only zeros */
        wisp_volume_destroy(v);
    }
}

/* Per-primitive culling (density_cloud.c's reaches) against the union-box
 * cull alone, which evaluates the noise and the displaced field everywhere
 * in the union box: the same bits at every point, single and batch, and
 * every skip cell that max_density calls empty reads 0 at every sampled
 * point of it with the per-primitive cull off. */
static void check_tight_cull(wisp_volume *v, double t, int points, size_t *culled_out,
                             size_t *empty_tight, size_t *empty_loose)
{
    double lo[3], hi[3];
    wisp_volume_get_bounds(v, lo, hi);
    enum { B = 512 };
    float x[B], y[B], z[B], tight_b[B];
    size_t mismatches = 0, batch_mismatches = 0, culled = 0;
    for (int done = 0; done < points; done += B) {
        for (int i = 0; i < B; i++) {
            x[i] = (float)(lo[0] + (hi[0] - lo[0]) * urand());
            y[i] = (float)(lo[1] + (hi[1] - lo[1]) * urand());
            z[i] = (float)(lo[2] + (hi[2] - lo[2]) * urand());
        }
        density_cloud_set_tight(v, 1);
        wisp_volume_density_batch(v, B, x, y, z, (float)t, tight_b);
        for (int i = 0; i < B; i++) {
            density_cloud_set_tight(v, 1);
            float a = wisp_volume_density(v, x[i], y[i], z[i], t);
            density_cloud_set_tight(v, 0);
            float b = wisp_volume_density(v, x[i], y[i], z[i], t);
            if (memcmp(&a, &b, sizeof a) != 0)
                mismatches++;
            if (memcmp(&tight_b[i], &b, sizeof b) != 0)
                batch_mismatches++;
            if (b == 0.0f)
                culled++;
        }
    }
    CHECK(mismatches == 0);
    CHECK(batch_mismatches == 0);
    *culled_out = culled;

    /* The skip grid as the marcher builds it, tight and loose. */
    march_skip sk_t, sk_l;
    density_cloud_set_tight(v, 1);
    CHECK(march_skip_build(&sk_t, v, v->bounds, (float)t));
    density_cloud_set_tight(v, 0);
    CHECK(march_skip_build(&sk_l, v, v->bounds, (float)t));
    *empty_tight = sk_t.empty_cells;
    *empty_loose = sk_l.empty_cells;
    CHECK(sk_t.empty_cells >= sk_l.empty_cells);
    size_t nonzero = 0;
    if (sk_t.empty) {
        vec3 size = v3_sub(v->bounds.max, v->bounds.min);
        for (int k = 0; k < sk_t.n[2]; k++)
            for (int j = 0; j < sk_t.n[1]; j++)
                for (int i = 0; i < sk_t.n[0]; i++) {
                    size_t at = ((size_t)k * sk_t.n[1] + j) * sk_t.n[0] + i;
                    if (!sk_t.empty[at])
                        continue;
                    for (int s = 0; s < 16; s++) {
                        float px = v->bounds.min.x + size.x * ((float)i + (float)urand()) / sk_t.n[0];
                        float py = v->bounds.min.y + size.y * ((float)j + (float)urand()) / sk_t.n[1];
                        float pz = v->bounds.min.z + size.z * ((float)k + (float)urand()) / sk_t.n[2];
                        if (wisp_volume_density(v, px, py, pz, t) != 0.0f)
                            nonzero++;
                    }
                }
    }
    CHECK(nonzero == 0);
    density_cloud_set_tight(v, 1);
    march_skip_release(&sk_t);
    march_skip_release(&sk_l);
}

static void test_cloud_reaches(void)
{
    /* The showcase cumulus: 8 primitives, displacement 0.9. */
    wisp_scene *scene = NULL;
    CHECK_OK(ctx, wisp_scene_load(ctx, WISP_SOURCE_DIR "/examples/default.json", &scene));
    if (!scene)
        return;
    wisp_volume *v = (wisp_volume *)wisp_scene_volume(scene, 0);
    size_t culled, et, el;
    check_tight_cull(v, 0.0, 65536, &culled, &et, &el);
    printf("default.json: %zu of 65536 random points read 0; skip cells empty: %zu "
           "per-primitive, %zu union box\n", culled, et, el);
    check_tight_cull(v, 3.7, 16384, &culled, &et, &el);
    wisp_scene_destroy(scene);

    /* Every primitive kind (a negative blob carves, a rounded box), the
     * Worley basis (|D| up to 3.5 A, offset by A/2) and sphere bounds. */
    /* coverage 0.9: th_lo = 0 (whole supports); 0.3: th_lo = 0.3 (shrunk
     * to where a term can lift the union above it). */
    for (int run = 0; run < 4; run++) {
        const int basis = run % 2 ? 3 : 0;
        const double coverage = run < 2 ? 0.9 : 0.3;
        wisp_volume *c = make("cloud");
        double lo[3] = {-3, -3, -2}, hi[3] = {3, 3, 2};
        CHECK_OK(ctx, wisp_volume_set_bounds(c, lo, hi,
                                             basis ? WISP_BOUNDS_SPHERE : WISP_BOUNDS_BOX));
        set(c, "basis", basis);
        set(c, "displacement", 0.15);
        set(c, "base", 0.0);
        set(c, "coverage", coverage);
        wisp_primitive p[5] = {{0}};
        for (int i = 0; i < 5; i++)
            p[i].size = sizeof p[i];
        p[0].type = WISP_PRIM_SPHERE;
        p[0].center[0] = -1.5; p[0].radius = 0.6;
        p[1].type = WISP_PRIM_ELLIPSOID;
        p[1].center[0] = 1.2; p[1].center[1] = 1.0; p[1].center[2] = 0.3;
        p[1].radii[0] = 1.1; p[1].radii[1] = 0.4; p[1].radii[2] = 0.5;
        p[2].type = WISP_PRIM_BOX;
        p[2].min[0] = 0.5; p[2].min[1] = -2.0; p[2].min[2] = -1.0;
        p[2].max[0] = 1.5; p[2].max[1] = -1.2; p[2].max[2] = -0.2;
        p[2].rounding = 0.2;
        p[3].type = WISP_PRIM_BLOB;
        p[3].center[1] = 1.6; p[3].center[2] = -0.8; p[3].radius = 0.9; p[3].strength = 1.4;
        p[4].type = WISP_PRIM_BLOB;
        p[4].center[1] = 1.4; p[4].center[2] = -0.8; p[4].radius = 0.5; p[4].strength = -1.0;
        for (int i = 0; i < 5; i++)
            CHECK_OK(ctx, wisp_volume_add_primitive(c, &p[i]));
        CHECK_OK(ctx, wisp_volume_commit(c));
        check_tight_cull(c, 0.5, 65536, &culled, &et, &el);
        /* Small primitives in big bounds: most of the union box is clear
         * of every reach. */
        CHECK(et > el);
        wisp_volume_destroy(c);
    }
}

int main(void)
{
    wisp_context_create(&ctx);
    test_uniform();
    test_param_tables();
    test_gas();
    test_cloud();
    test_grid();
    test_batch();
    test_cloud_reaches();
    wisp_context_destroy(ctx);
    return check_summary();
}
