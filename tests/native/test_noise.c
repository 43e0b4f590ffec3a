/* test_noise.c: layer 1 noise against a reference value, a checked-in golden
 * table, closed forms (lattice values and period, fractal sums) and
 * statistics; batch against single-point evaluation bit for bit.
 *
 *   test_noise                       run the checks
 *   test_noise --write-golden PATH   (re)write the golden table; a change of
 *                                    output must be a reviewed change
 *   test_noise --bench               print M points/s of the main forms */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <float.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "atomic_file.h"
#include "check.h"
#include "context.h"
#include "noise.h"

#define GOLDEN_REL "tests/native/golden/noise_golden.txt"
#define N_BASES 5
#define N_FRACTALS 3

static const char *basis_names[N_BASES] = {"improved", "perlin1985", "lattice", "worley_f1",
                                           "worley_f2f1"};
static const char *fractal_names[N_FRACTALS] = {"none", "fbm", "turbulence"};
static const uint32_t golden_seeds[2] = {0, 1234567};

/* Fixed points: integer, half-integer, negative, far from the origin. */
static const float golden_points[][3] = {
    {0.0f, 0.0f, 0.0f},       {0.5f, 0.25f, 0.125f},   {3.14f, 42.0f, 7.0f},
    {-1.75f, 2.5f, -3.25f},   {10.1f, -20.2f, 30.3f},  {0.9f, 0.1f, 0.7f},
    {100.37f, 7.77f, -64.5f}, {-0.001f, 0.001f, 5.0f}, {1234.5f, -987.25f, 0.0625f},
    {63.9f, 64.1f, -0.3f},
};
#define N_POINTS (sizeof golden_points / sizeof golden_points[0])

/* Test points: check.h's generator, seeded per file. */
static check_rng rng = {2463534242u};

static wisp_noise *make(wisp_context *ctx, int basis, int fractal, uint32_t seed)
{
    wisp_noise_desc d;
    wisp_noise_desc_default(&d);
    d.basis = (wisp_noise_basis)basis;
    d.fractal = (wisp_noise_fractal)fractal;
    d.seed = seed;
    d.octaves = 5.5f; /* exercises the fractional last octave */
    wisp_noise *n = NULL;
    CHECK_OK(ctx, wisp_noise_create(ctx, &d, &n));
    return n;
}

static int write_golden(const char *path)
{
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK)
        return 1;
    atomic_file f;
    if (atomic_file_open(ctx, &f, path) != WISP_STATUS_OK) {
        fprintf(stderr, "%s\n", wisp_context_last_error(ctx));
        wisp_context_destroy(ctx);
        return 1;
    }
    fprintf(f.fp, "# wisp noise golden values: basis fractal seed x y z value\n"
                  "# octaves 5.5, lacunarity 2, gain 0.5; written by test_noise --write-golden\n");
    for (int b = 0; b < N_BASES; b++)
        for (int fr = 0; fr < N_FRACTALS; fr++)
            for (int s = 0; s < 2; s++) {
                wisp_noise *n = make(ctx, b, fr, golden_seeds[s]);
                for (size_t i = 0; i < N_POINTS; i++) {
                    const float *p = golden_points[i];
                    fprintf(f.fp, "%s %s %u %.9g %.9g %.9g %.9g\n", basis_names[b],
                            fractal_names[fr], golden_seeds[s], p[0], p[1], p[2],
                            wisp_noise_eval(n, p[0], p[1], p[2]));
                }
                wisp_noise_destroy(n);
            }
    wisp_status st = atomic_file_commit(ctx, &f);
    if (st != WISP_STATUS_OK)
        fprintf(stderr, "%s\n", wisp_context_last_error(ctx));
    wisp_context_destroy(ctx);
    return st == WISP_STATUS_OK ? 0 : 1;
}

static int name_index(const char *const *names, int n, const char *s)
{
    for (int i = 0; i < n; i++)
        if (strcmp(names[i], s) == 0)
            return i;
    return -1;
}

/* Every line of the golden table, re-evaluated, within 1e-6. */
static void check_golden(wisp_context *ctx)
{
    const char *path = WISP_SOURCE_DIR "/" GOLDEN_REL;
    FILE *fp = fopen(path, "r");
    CHECK(fp != NULL);
    if (!fp) {
        fprintf(stderr, "cannot open %s\n", path);
        return;
    }
    char line[512];
    int rows = 0, bad = 0;
    double worst = 0.0;
    while (fgets(line, sizeof line, fp)) {
        if (line[0] == '#' || line[0] == '\n')
            continue;
        char bn[32], fn[32];
        unsigned seed;
        float x, y, z;
        double want;
        if (sscanf(line, "%31s %31s %u %f %f %f %lf", bn, fn, &seed, &x, &y, &z, &want) != 7) {
            bad++;
            continue;
        }
        int b = name_index(basis_names, N_BASES, bn),
            fr = name_index(fractal_names, N_FRACTALS, fn);
        if (b < 0 || fr < 0) {
            bad++;
            continue;
        }
        wisp_noise *n = make(ctx, b, fr, seed);
        double got = wisp_noise_eval(n, x, y, z);
        wisp_noise_destroy(n);
        double err = fabs(got - want);
        if (err > worst)
            worst = err;
        if (err > 1e-6)
            fprintf(stderr, "golden: %s %s seed %u (%g, %g, %g): got %.9g want %.9g\n", bn, fn,
                    seed, x, y, z, got, want);
        CHECK_NEAR(got, want, 1e-6);
        rows++;
    }
    fclose(fp);
    CHECK(bad == 0);
    CHECK(rows == N_BASES * N_FRACTALS * 2 * (int)N_POINTS);
    printf("golden: %d rows, worst |error| %.3g\n", rows, worst);
}

/* Perlin's reference ImprovedNoise.java (double precision) gives
 * noise(3.14, 42, 7) = 0.136919958784; seed 0 keeps his permutation. */
static void check_reference(wisp_context *ctx)
{
    wisp_noise *n = make(ctx, WISP_NOISE_IMPROVED, WISP_FRACTAL_NONE, 0);
    CHECK_NEAR(wisp_noise_eval(n, 3.14f, 42.0f, 7.0f), 0.136919958784, 2e-6);
    /* A peak that hill climbing found at 1.0203 before clamping: the
     * result must be clamped to the promised [-1, 1]. */
    CHECK(fabsf(wisp_noise_eval(n, 217.481354f, 167.465057f, 144.420456f)) == 1.0f);
    /* Gradient noise is 0 at every lattice point. */
    CHECK(wisp_noise_eval(n, 5.0f, -3.0f, 17.0f) == 0.0f);
    wisp_noise_destroy(n);
    n = make(ctx, WISP_NOISE_PERLIN1985, WISP_FRACTAL_NONE, 99);
    CHECK(wisp_noise_eval(n, -8.0f, 3.0f, 100.0f) == 0.0f);
    wisp_noise_destroy(n);
}

static void check_tables(void)
{
    static noise_tables t;
    const uint32_t seeds[3] = {0, 1, 0xdeadbeefu};
    for (int s = 0; s < 3; s++) {
        noise_tables_init(&t, seeds[s], 1);
        int seen[256] = {0}, dup_ok = 1;
        for (int i = 0; i < 256; i++) {
            seen[t.perm[i]]++;
            if (t.perm[i] != t.perm[i + 256])
                dup_ok = 0;
        }
        int perm_ok = 1;
        for (int i = 0; i < 256; i++)
            perm_ok &= seen[i] == 1;
        CHECK(perm_ok);
        CHECK(dup_ok);
        double worst = 0.0;
        for (int g = 0; g < 256; g++) {
            double l = sqrt((double)t.grad85[g][0] * t.grad85[g][0] +
                            (double)t.grad85[g][1] * t.grad85[g][1] +
                            (double)t.grad85[g][2] * t.grad85[g][2]);
            if (fabs(l - 1.0) > worst)
                worst = fabs(l - 1.0);
        }
        CHECK(worst < 1e-6);
        float lo = 1.0f, hi = -1.0f;
        double mean = 0.0;
        for (size_t i = 0; i < NOISE_LATTICE_N * NOISE_LATTICE_N * NOISE_LATTICE_N; i++) {
            lo = fminf(lo, t.lattice[i]);
            hi = fmaxf(hi, t.lattice[i]);
            mean += t.lattice[i];
        }
        mean /= (double)(NOISE_LATTICE_N * NOISE_LATTICE_N * NOISE_LATTICE_N);
        CHECK(lo >= -1.0f && hi <= 1.0f);
        /* 262144 uniform values on [-1, 1]: sd of the mean 0.0011. */
        CHECK_NEAR(mean, 0.0, 0.006);
        CHECK(lo < -0.999f && hi > 0.999f);
        noise_tables_release(&t);
    }
}

/* The gradient-row table of a seed, as noise.h defines it, against the
 * shared one: the tables of one seed share a single table; a seed beyond
 * the cache's slots, and a seed whose slot was taken over and built again,
 * still read exactly the definition. */
static int hash4_matches(const noise_tables *t)
{
    for (int Z = 0; Z < 256; Z++)
        for (int A = 0; A < 512; A++) {
            unsigned want = 0;
            if (A < 511) {
                const uint8_t *c0 = t->perm + t->perm[A] + Z, *c1 = t->perm + t->perm[A + 1] + Z;
                want = (unsigned)((c0[0] & 15) | (c0[1] & 15) << 4 | (c1[0] & 15) << 8 |
                                  (c1[1] & 15) << 12);
            }
            if (t->hash4[Z * 512 + A] != want)
                return 0;
        }
    return 1;
}

static void check_shared_rows(void)
{
    enum { N = 12 }; /* more seeds than the cache has slots */
    static noise_tables t[N], again;
    int ok = 1;
    for (int i = 0; i < N; i++) {
        noise_tables_init(&t[i], 900u + (uint32_t)i, 1);
        ok &= t[i].hash4 != NULL && hash4_matches(&t[i]);
    }
    CHECK(ok);
    noise_tables_init(&again, 900u, 1);
    CHECK(again.hash4 == t[0].hash4); /* one table per seed */
    noise_tables_release(&again);
    for (int i = 0; i < N; i++)
        noise_tables_release(&t[i]);
    CHECK(t[0].hash4 == NULL);
    /* every slot free: new seeds take them over and build their own rows */
    ok = 1;
    for (int i = 0; i < N; i++) {
        noise_tables_init(&t[i], 5000u + (uint32_t)i, 1);
        ok &= t[i].hash4 != NULL && hash4_matches(&t[i]);
    }
    CHECK(ok);
    for (int i = 0; i < N; i++)
        noise_tables_release(&t[i]);
}

/* Statistics of improved noise over 10^6 random points. */
static void check_improved_stats(void)
{
    static noise_tables t;
    noise_tables_init(&t, 42, 1);
    double sum = 0.0;
    float lo = 0.0f, hi = 0.0f;
    for (int i = 0; i < 1000000; i++) {
        float v = noise_improved(&t, v3(check_rng_range(&rng, -500, 500),
                                        check_rng_range(&rng, -500, 500),
                                        check_rng_range(&rng, -500, 500)));
        sum += v;
        lo = fminf(lo, v);
        hi = fmaxf(hi, v);
    }
    printf("improved: mean %.5f, min %.4f, max %.4f over 1e6 points\n", sum / 1e6, lo, hi);
    CHECK_NEAR(sum / 1e6, 0.0, 0.01);
    CHECK(lo >= -1.0f && hi <= 1.0f);
    /* The noise must actually vary: it reaches well beyond +-0.5. */
    CHECK(lo < -0.6f && hi > 0.6f);
}

/* Ranges of the other bases, and turbulence >= 0. */
static void check_ranges(void)
{
    static noise_tables t;
    noise_tables_init(&t, 7, 1);
    int ok85 = 1, okf1 = 1, okf2 = 1, okturb = 1, lip = 1;
    for (int i = 0; i < 100000; i++) {
        vec3 p = v3(check_rng_range(&rng, -50, 50), check_rng_range(&rng, -50, 50),
                    check_rng_range(&rng, -50, 50));
        float v = noise_perlin1985(&t, p);
        ok85 &= v >= -1.0f && v <= 1.0f;
        float f1 = noise_worley_f1(&t, p);
        /* One feature point per cell: the own cell's point is at most a
         * cell diagonal away. */
        okf1 &= f1 >= 0.0f && f1 <= sqrtf(3.0f);
        okf2 &= noise_worley_f2f1(&t, p) >= 0.0f;
        /* F1 is a distance function: 1-Lipschitz. */
        vec3 q =
            v3(p.x + check_rng_range(&rng, -0.1f, 0.1f), p.y + check_rng_range(&rng, -0.1f, 0.1f),
               p.z + check_rng_range(&rng, -0.1f, 0.1f));
        lip &= fabsf(noise_worley_f1(&t, q) - f1) <= v3_len(v3_sub(q, p)) + 1e-5f;
        for (int b = 0; b < N_BASES; b++)
            okturb &= noise_turbulence(&t, (wisp_noise_basis)b, p, 3.5f, 2.0f, 0.5f) >= 0.0f;
    }
    CHECK(ok85);
    CHECK(okf1);
    CHECK(okf2);
    CHECK(okturb);
    CHECK(lip);
}

/* Double-precision reference forms of the two gradient noises, written from
 * the papers (Perlin 2002's branchy grad(); Perlin 1985's s-curve and
 * gradient table), reading the library's permutation and gradients. */
static double ref_grad02(int hash, double x, double y, double z)
{
    int h = hash & 15;
    double u = h < 8 ? x : y, v = h < 4 ? y : (h == 12 || h == 14) ? x : z;
    return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}

static double ref_lerp(double t, double a, double b) { return a + t * (b - a); }

static double ref_gradient_noise(const noise_tables *t, int improved, double x, double y, double z)
{
    double fx = floor(x), fy = floor(y), fz = floor(z);
    int X = (int)fx & 255, Y = (int)fy & 255, Z = (int)fz & 255;
    x -= fx;
    y -= fy;
    z -= fz;
    double u, v, w;
    if (improved) {
        u = x * x * x * (x * (x * 6 - 15) + 10);
        v = y * y * y * (y * (y * 6 - 15) + 10);
        w = z * z * z * (z * (z * 6 - 15) + 10);
    } else {
        u = x * x * (3 - 2 * x);
        v = y * y * (3 - 2 * y);
        w = z * z * (3 - 2 * z);
    }
    double g[8];
    for (int c = 0; c < 8; c++) {
        int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
        int h = t->perm[t->perm[t->perm[X + dx] + Y + dy] + Z + dz];
        double px = x - dx, py = y - dy, pz = z - dz;
        g[c] = improved ? ref_grad02(h, px, py, pz)
                        : t->grad85[h][0] * px + t->grad85[h][1] * py + t->grad85[h][2] * pz;
    }
    double r = ref_lerp(w, ref_lerp(v, ref_lerp(u, g[0], g[1]), ref_lerp(u, g[2], g[3])),
                        ref_lerp(v, ref_lerp(u, g[4], g[5]), ref_lerp(u, g[6], g[7])));
    if (improved)
        r = r > 1.0 ? 1.0 : r < -1.0 ? -1.0 : r;
    return r;
}

static void check_gradient_reference(void)
{
    static noise_tables t;
    noise_tables_init(&t, 4242, 1);
    double worst02 = 0.0, worst85 = 0.0;
    for (int i = 0; i < 20000; i++) {
        vec3 p = v3(check_rng_range(&rng, -300, 300), check_rng_range(&rng, -300, 300),
                    check_rng_range(&rng, -300, 300));
        worst02 =
            fmax(worst02, fabs(noise_improved(&t, p) - ref_gradient_noise(&t, 1, p.x, p.y, p.z)));
        worst85 =
            fmax(worst85, fabs(noise_perlin1985(&t, p) - ref_gradient_noise(&t, 0, p.x, p.y, p.z)));
    }
    printf("gradient noise vs double reference: improved %.2g, 1985 %.2g\n", worst02, worst85);
    /* The float point is exact in double; only float arithmetic differs
     * (measured below 1e-6). */
    CHECK(worst02 < 1e-5);
    CHECK(worst85 < 1e-5);
}

/* Worley against the formula docs/noise.md gives for the feature points,
 * searched over 5x5x5 cells (a superset of the library's 3x3x3): F1 and F2
 * must agree except in the rare configurations where a point two cells
 * away is nearer. */
static uint32_t ref_mix32(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

static void ref_worley(uint32_t seed, vec3 p, double f[2])
{
    double d1 = 1e30, d2 = 1e30;
    int ix = (int)floorf(p.x), iy = (int)floorf(p.y), iz = (int)floorf(p.z);
    for (int k = iz - 2; k <= iz + 2; k++)
        for (int j = iy - 2; j <= iy + 2; j++)
            for (int i = ix - 2; i <= ix + 2; i++) {
                uint32_t h = ref_mix32((uint32_t)i * 0x8da6b343U ^
                                       ref_mix32((uint32_t)j * 0xd8163841U ^
                                                 ref_mix32((uint32_t)k * 0xcb1ab31fU ^
                                                           (seed + 0x68e31da4U))));
                double qx = i + (h >> 8) / 16777216.0;
                double qy = j + ((h * 0x9e3779b1U) >> 8) / 16777216.0;
                double qz = k + ((h * 0x85ebca77U) >> 8) / 16777216.0;
                double d = sqrt((qx - p.x) * (qx - p.x) + (qy - p.y) * (qy - p.y) +
                                (qz - p.z) * (qz - p.z));
                if (d < d1) {
                    d2 = d1;
                    d1 = d;
                } else if (d < d2) {
                    d2 = d;
                }
            }
    f[0] = d1;
    f[1] = d2;
}

static void check_worley_reference(void)
{
    static noise_tables t;
    const uint32_t seed = 77;
    noise_tables_init(&t, seed, 1);
    int n = 100000, miss1 = 0, miss2 = 0;
    double worst = 0.0;
    for (int i = 0; i < n; i++) {
        vec3 p = v3(check_rng_range(&rng, -40, 40), check_rng_range(&rng, -40, 40),
                    check_rng_range(&rng, -40, 40));
        double f[2];
        ref_worley(seed, p, f);
        double e1 = fabs(noise_worley_f1(&t, p) - f[0]);
        double e2 = fabs(noise_worley_f2f1(&t, p) - (f[1] - f[0]));
        if (e1 > 1e-5)
            miss1++;
        else if (e1 > worst)
            worst = e1;
        if (e1 <= 1e-5 && e2 > 1e-5)
            miss2++;
    }
    printf("worley: %d of %d F1 and %d F2-F1 differ from a 5x5x5 search; "
           "elsewhere |F1 error| <= %.2g\n", miss1, n, miss2, worst);
    CHECK(miss1 <= n / 10000); /* F1: at most 0.01 % (measured: none) */
    CHECK(miss2 <= n / 1000);  /* F2 - F1: at most 0.1 % (measured: 3 in 10^5) */
    CHECK(worst < 1e-5);
}

/* Ebert's lattice: the table value at integer points, period 64 exactly. */
static void check_lattice(void)
{
    static noise_tables t;
    noise_tables_init(&t, 2007, 1);
    int exact = 1, periodic = 1;
    for (int i = 0; i < 20000; i++) {
        int x = (int)(check_rng_next(&rng) % 400) - 200,
            y = (int)(check_rng_next(&rng) % 400) - 200,
            z = (int)(check_rng_next(&rng) % 400) - 200;
        int ix = ((x % 64) + 64) % 64, iy = ((y % 64) + 64) % 64, iz = ((z % 64) + 64) % 64;
        float want = t.lattice[ix + 64 * (iy + 64 * iz)];
        exact &= noise_lattice(&t, v3((float)x, (float)y, (float)z)) == want;
        /* Dyadic points k/256 in [-64, 64): p + 64 a is exact in float, so
         * the period must hold bit for bit. */
        float px = (float)((int)(check_rng_next(&rng) % 32768) - 16384) / 256.0f;
        float py = (float)((int)(check_rng_next(&rng) % 32768) - 16384) / 256.0f;
        float pz = (float)((int)(check_rng_next(&rng) % 32768) - 16384) / 256.0f;
        float v = noise_lattice(&t, v3(px, py, pz));
        int a = (int)(check_rng_next(&rng) % 7) - 3, b = (int)(check_rng_next(&rng) % 7) - 3,
            c = (int)(check_rng_next(&rng) % 7) - 3;
        periodic &= noise_lattice(&t, v3(px + 64.0f * a, py + 64.0f * b, pz + 64.0f * c)) == v;
    }
    CHECK(exact);
    CHECK(periodic);
    /* Midway between two lattice points along x: the average. */
    float m = noise_lattice(&t, v3(3.5f, 5.0f, 9.0f));
    float a = t.lattice[3 + 64 * (5 + 64 * 9)], b = t.lattice[4 + 64 * (5 + 64 * 9)];
    CHECK_NEAR(m, 0.5 * (a + b), 1e-7);
}

/* fBm and turbulence against their definition written out term by term. */
static void check_fractal_closed_form(void)
{
    static noise_tables t;
    noise_tables_init(&t, 5, 1);
    for (int b = 0; b < N_BASES; b++) {
        wisp_noise_basis bb = (wisp_noise_basis)b;
        vec3 p = v3(1.37f, -2.71f, 0.577f);
        float lac = 2.1f, g = 0.45f;
        double n0 = noise_basis_eval(&t, bb, p);
        double n1 = noise_basis_eval(&t, bb, v3_scale(p, lac));
        double n2 = noise_basis_eval(&t, bb, v3_scale(p, lac * lac));
        CHECK(noise_fbm(&t, bb, p, 1.0f, lac, g) == (float)n0);
        CHECK_NEAR(noise_fbm(&t, bb, p, 2.0f, lac, g), n0 + g * n1, 1e-6);
        CHECK_NEAR(noise_fbm(&t, bb, p, 2.25f, lac, g), n0 + g * n1 + 0.25 * g * g * n2, 1e-6);
        CHECK_NEAR(noise_turbulence(&t, bb, p, 2.25f, lac, g),
                   fabs(n0) + g * fabs(n1) + 0.25 * g * g * fabs(n2), 1e-6);
        /* Octaves below 1: the first octave scaled by the fraction. */
        CHECK_NEAR(noise_fbm(&t, bb, p, 0.5f, lac, g), 0.5 * n0, 1e-7);
    }
}

/* Batch == single, bit for bit, for every basis x fractal. */
static void check_batch(wisp_context *ctx)
{
    enum { N = 100000 };
    float *x = malloc(N * sizeof *x), *y = malloc(N * sizeof *y), *z = malloc(N * sizeof *z);
    float *out = malloc(N * sizeof *out);
    CHECK(x && y && z && out);
    if (!(x && y && z && out))
        goto done;
    for (int i = 0; i < N; i++) {
        x[i] = check_rng_range(&rng, -100, 100);
        y[i] = check_rng_range(&rng, -100, 100);
        z[i] = check_rng_range(&rng, -100, 100);
    }
    /* A few awkward inputs too: huge, infinite, NaN, negative zero. */
    x[0] = 3.0e9f;
    y[1] = INFINITY;
    z[2] = NAN;
    x[3] = -0.0f;
    for (int b = 0; b < N_BASES; b++)
        for (int fr = 0; fr < N_FRACTALS; fr++) {
            wisp_noise *n = make(ctx, b, fr, 31337);
            wisp_noise_eval_batch(n, N, x, y, z, out);
            int same = 1, finite = 1;
            for (int i = 0; i < N; i++) {
                float s = wisp_noise_eval(n, x[i], y[i], z[i]);
                same &= memcmp(&s, &out[i], sizeof s) == 0;
                finite &= isfinite(s);
            }
            if (!same)
                fprintf(stderr, "batch differs: %s %s\n", basis_names[b], fractal_names[fr]);
            CHECK(same);
            CHECK(finite);
            wisp_noise_destroy(n);
        }
done:
    free(x);
    free(y);
    free(z);
    free(out);
}

/* Seeds: different seeds differ, the same seed reproduces. */
static void check_seeds(wisp_context *ctx)
{
    for (int b = 0; b < N_BASES; b++) {
        wisp_noise *a = make(ctx, b, WISP_FRACTAL_NONE, 1);
        wisp_noise *a2 = make(ctx, b, WISP_FRACTAL_NONE, 1);
        wisp_noise *c = make(ctx, b, WISP_FRACTAL_NONE, 2);
        int differ = 0, same = 1;
        for (int i = 0; i < 1000; i++) {
            float px = check_rng_range(&rng, -10, 10), py = check_rng_range(&rng, -10, 10),
                  pz = check_rng_range(&rng, -10, 10);
            float va = wisp_noise_eval(a, px, py, pz);
            same &= va == wisp_noise_eval(a2, px, py, pz);
            differ += va != wisp_noise_eval(c, px, py, pz);
        }
        CHECK(same);
        CHECK(differ > 900);
        wisp_noise_destroy(a);
        wisp_noise_destroy(a2);
        wisp_noise_destroy(c);
    }
}

static void expect_reject(wisp_context *ctx, const wisp_noise_desc *d, const char *field)
{
    wisp_noise *n = (wisp_noise *)&n; /* must be reset to NULL */
    wisp_status s = wisp_noise_create(ctx, d, &n);
    CHECK(s == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(n == NULL);
    const char *msg = wisp_context_last_error(ctx);
    if (!strstr(msg, field))
        fprintf(stderr, "message \"%s\" does not name %s\n", msg, field);
    CHECK(strstr(msg, field) != NULL);
}

static void check_bad_desc(wisp_context *ctx)
{
    wisp_noise_desc d;
    wisp_noise_desc_default(&d);
    d.basis = (wisp_noise_basis)9;
    expect_reject(ctx, &d, "basis");
    wisp_noise_desc_default(&d);
    d.fractal = (wisp_noise_fractal)-1;
    expect_reject(ctx, &d, "fractal");
    const float bad_oct[] = {0.0f, -1.0f, 16.5f, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad_oct / sizeof bad_oct[0]; i++) {
        wisp_noise_desc_default(&d);
        d.octaves = bad_oct[i];
        expect_reject(ctx, &d, "octaves");
    }
    const float bad_pos[] = {0.0f, -2.0f, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad_pos / sizeof bad_pos[0]; i++) {
        wisp_noise_desc_default(&d);
        d.lacunarity = bad_pos[i];
        expect_reject(ctx, &d, "lacunarity");
        wisp_noise_desc_default(&d);
        d.gain = bad_pos[i];
        expect_reject(ctx, &d, "gain");
    }
    CHECK(wisp_noise_create(ctx, NULL, NULL) == WISP_STATUS_INVALID_ARGUMENT);
    /* The limits themselves are accepted. */
    wisp_noise_desc_default(&d);
    d.octaves = 16.0f;
    wisp_noise *n = NULL;
    CHECK_OK(ctx, wisp_noise_create(ctx, &d, &n));
    wisp_noise_destroy(n);
    wisp_noise_destroy(NULL);
    /* Valid but extreme parameters still give finite values. */
    const float gains[2] = {1e30f, 1e-30f}, lacs[2] = {1e30f, 1e-30f};
    int finite = 1;
    for (int b = 0; b < N_BASES; b++)
        for (int k = 0; k < 2; k++) {
            wisp_noise_desc_default(&d);
            d.basis = (wisp_noise_basis)b;
            d.fractal = k ? WISP_FRACTAL_TURBULENCE : WISP_FRACTAL_FBM;
            d.octaves = 16.0f;
            d.gain = gains[k];
            d.lacunarity = lacs[k];
            n = NULL;
            CHECK_OK(ctx, wisp_noise_create(ctx, &d, &n));
            for (int i = 0; i < 50; i++)
                finite &= isfinite(wisp_noise_eval(n, check_rng_range(&rng, -9, 9),
                                                   check_rng_range(&rng, -9, 9), 0.5f));
            wisp_noise_destroy(n);
        }
    CHECK(finite);
    /* The documented defaults. */
    wisp_noise_desc_default(&d);
    CHECK(d.basis == WISP_NOISE_IMPROVED && d.fractal == WISP_FRACTAL_NONE && d.seed == 0);
    CHECK(d.octaves == 6.0f && d.lacunarity == 2.0f && d.gain == 0.5f);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts); /* CPU time: the machine is shared */
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* M points/s of single and batch evaluation; prints only. */
static void bench(wisp_context *ctx, int n_points)
{
    float *x = malloc((size_t)n_points * sizeof *x), *y = malloc((size_t)n_points * sizeof *y);
    float *z = malloc((size_t)n_points * sizeof *z), *out = malloc((size_t)n_points * sizeof *out);
    float *cx = malloc((size_t)n_points * sizeof *cx), *cy = malloc((size_t)n_points * sizeof *cy);
    float *cz = malloc((size_t)n_points * sizeof *cz);
    if (!(x && y && z && out && cx && cy && cz))
        goto done;
    for (int i = 0; i < n_points; i++) {
        x[i] = check_rng_range(&rng, -100, 100);
        y[i] = check_rng_range(&rng, -100, 100);
        z[i] = check_rng_range(&rng, -100, 100);
    }
    memset(out, 0, (size_t)n_points * sizeof *out); /* fault the pages in before timing */
    struct { int basis, fractal; float octaves; const char *name; } cases[] = {
        {WISP_NOISE_IMPROVED, WISP_FRACTAL_NONE, 1, "improved"},
        {WISP_NOISE_PERLIN1985, WISP_FRACTAL_NONE, 1, "perlin1985"},
        {WISP_NOISE_LATTICE, WISP_FRACTAL_NONE, 1, "lattice"},
        {WISP_NOISE_WORLEY_F1, WISP_FRACTAL_NONE, 1, "worley_f1"},
        {WISP_NOISE_IMPROVED, WISP_FRACTAL_FBM, 6, "improved fbm 6 oct"},
        {WISP_NOISE_LATTICE, WISP_FRACTAL_TURBULENCE, 6, "lattice turbulence 6 oct"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        wisp_noise_desc d;
        wisp_noise_desc_default(&d);
        d.basis = (wisp_noise_basis)cases[c].basis;
        d.fractal = (wisp_noise_fractal)cases[c].fractal;
        d.octaves = cases[c].octaves;
        wisp_noise *n = NULL;
        if (wisp_noise_create(ctx, &d, &n) != WISP_STATUS_OK)
            continue;
        wisp_noise_eval_batch(n, (size_t)n_points, x, y, z, out); /* warm-up, untimed */
        double t0 = now_s();
        volatile float sink = 0.0f;
        for (int i = 0; i < n_points; i++)
            sink += wisp_noise_eval(n, x[i], y[i], z[i]);
        double t1 = now_s();
        wisp_noise_eval_batch(n, (size_t)n_points, x, y, z, out);
        double t2 = now_s();
        (void)sink;
        /* Coherent points, as along a marched ray (step 0.01), where the
         * tables stay in cache. */
        for (int i = 0; i < n_points; i++) {
            cx[i] = 0.3f + 0.006f * (float)(i % 100000);
            cy[i] = 1.7f + 0.0064f * (float)(i % 100000);
            cz[i] = -2.1f + 0.0048f * (float)(i % 100000);
        }
        double t3 = now_s();
        wisp_noise_eval_batch(n, (size_t)n_points, cx, cy, cz, out);
        double t4 = now_s();
        printf("bench: %-26s random: single %6.1f M/s, batch %6.1f M/s; along a ray: batch %6.1f "
               "M/s\n",
               cases[c].name, n_points / (t1 - t0) * 1e-6, n_points / (t2 - t1) * 1e-6,
               n_points / (t4 - t3) * 1e-6);
        wisp_noise_destroy(n);
    }
done:
    free(x);
    free(y);
    free(z);
    free(out);
    free(cx);
    free(cy);
    free(cz);
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--write-golden") == 0)
        return write_golden(argv[2]);
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK)
        return 1;
    if (argc == 2 && strcmp(argv[1], "--bench") == 0) {
        bench(ctx, 4000000);
        wisp_context_destroy(ctx);
        return 0;
    }
    check_reference(ctx);
    check_tables();
    check_shared_rows();
    check_golden(ctx);
    check_improved_stats();
    check_ranges();
    check_lattice();
    check_worley_reference();
    check_gradient_reference();
    check_fractal_closed_form();
    check_batch(ctx);
    check_seeds(ctx);
    check_bad_desc(ctx);
    wisp_context_destroy(ctx);
    return check_summary();
}
