/* test_batch_simd.c: the batch (vectorised) noise and density paths against
 * their single-point forms, bit for bit, on the dispatched kernels (AVX2
 * where the CPU has it) and on the portable fallback.
 *
 *   test_batch_simd           run the checks (10^5 points per case)
 *   test_batch_simd --bench   points/s single vs batch, one thread, CPU time,
 *                             medians of 5 (not run by ctest)
 *
 * Points include awkward ones: negatives, exact integers, -0, values near
 * the bounds (+-1 and one ulp either side), beyond 2^24 (the noise's wrap),
 * huge, tiny and non-finite. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime, setenv */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "check.h"
#include "density.h"
#include "density_util.h"
#include "noise.h"

#define STB_PERLIN_IMPLEMENTATION
#include <stb/stb_perlin.h>

#define N_POINTS 100000

/* Test points: check.h's generator, seeded per file. */
static check_rng rng = {88172645u};

/* One coordinate: mostly uniform in [-span, span], with awkward values mixed in. */
static float awkward(float span)
{
    static const float special[] = {
        0.0f, -0.0f, 1.0f, -1.0f, 2.0f, -3.0f, 63.0f, 64.0f, -64.0f, 255.0f, 256.0f, 0.5f,
        -0.5f, 1e-30f, -1e-30f, 16777215.0f, 16777216.0f, -16777217.0f, 3.3e7f, -1e12f, 1e30f,
        FLT_MAX, -FLT_MAX, INFINITY, -INFINITY, NAN,
    };
    uint32_t r = check_rng_next(&rng) % 100;
    if (r < 70)
        return check_rng_range(&rng, -span, span);
    if (r < 80) /* exact integers */
        return (float)((int)(check_rng_next(&rng) % 401) - 200);
    if (r < 88) { /* near the default bounds [-1, 1] */
        float b = (check_rng_next(&rng) & 1) ? 1.0f : -1.0f;
        int k = (int)(check_rng_next(&rng) % 3) - 1;
        return k == 0 ? b : nextafterf(b, k > 0 ? INFINITY : -INFINITY);
    }
    if (r < 94) /* large but finite */
        return check_rng_range(&rng, -1e8f, 1e8f);
    return special[check_rng_next(&rng) % (sizeof special / sizeof special[0])];
}

static void make_points(size_t n, float span, float *x, float *y, float *z)
{
    for (size_t i = 0; i < n; i++) {
        x[i] = awkward(span);
        y[i] = awkward(span);
        z[i] = awkward(span);
    }
}

static uint32_t bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

/* Number of indices where a and b differ in any bit; prints the first. */
static size_t count_mismatch(const char *what, size_t n, const float *x, const float *y,
                             const float *z, const float *a, const float *b)
{
    size_t bad = 0;
    for (size_t i = 0; i < n; i++)
        if (bits(a[i]) != bits(b[i])) {
            if (bad == 0)
                fprintf(stderr, "%s: point %zu (%.9g, %.9g, %.9g): single %.9g, batch %.9g\n",
                        what, i, x[i], y[i], z[i], a[i], b[i]);
            bad++;
        }
    return bad;
}

static const char *basis_names[5] = {"improved", "perlin1985", "lattice", "worley_f1",
                                     "worley_f2f1"};
static const char *path_names[3] = {"base", "avx2", "avx512"};

/* The single-point forms on kernel level `level` against the portable C
 * (NOISE_SIMD_BASE), bit for bit: the intrinsics kernels must not change
 * a value (check_noise then ties each level's batch to its single point). */
static void check_levels(noise_tables *t, int level, size_t n, const float *x, const float *y,
                         const float *z, float *a, float *b)
{
    /* (octaves, lacunarity, gain): the defaults' fractional case, a
     * lacunarity that is not a power of two (no exact shortcut for the
     * frequencies), and counts of 10 and 13 octaves (more than 8 lanes). */
    static const float params[4][3] = {
        {5.5f, 2.0f, 0.5f}, {7.0f, 1.9f, 0.6f}, {9.5f, 2.0f, 0.5f}, {12.25f, 2.1f, 0.45f}};
    for (int k = 0; k < 4 * 5; k++) {
        const int ps = k / 5, bi = k % 5;
        const float oct = params[ps][0], lac = params[ps][1], gain = params[ps][2];
        wisp_noise_basis B = (wisp_noise_basis)bi;
        /* the Worley bases have no vector kernels: the defaults suffice */
        if (ps > 0 && (B == WISP_NOISE_WORLEY_F1 || B == WISP_NOISE_WORLEY_F2F1))
            continue;
        for (int form = 0; form < 3; form++) {
            for (int pass = 0; pass < 2; pass++) {
                float *o = pass ? b : a;
                t->simd = pass ? NOISE_SIMD_BASE : level;
                for (size_t i = 0; i < n; i++) {
                    vec3 p = v3(x[i], y[i], z[i]);
                    o[i] = form == 0   ? noise_basis_eval(t, B, p)
                           : form == 1 ? noise_fbm(t, B, p, oct, lac, gain)
                                       : noise_turbulence(t, B, p, oct, lac, gain);
                }
            }
            char what[128];
            snprintf(what, sizeof what, "%s form %d (%g oct, lac %g): %s vs base",
                     basis_names[bi], form, oct, lac, path_names[level]);
            size_t bad = count_mismatch(what, n, x, y, z, a, b);
            CHECK(bad == 0);
        }
    }
}

/* Every basis x {none, fBm, turbulence} x {noise.h's sums, the models'
 * rotated sums}, batch against single point, on the given kernel level. */
static void check_noise(noise_tables *t, int simd, size_t n, const float *x, const float *y,
                        const float *z, float *a, float *b)
{
    const float oct = 5.5f, lac = 2.0f, gain = 0.5f;
    t->simd = simd;
    for (int bi = 0; bi < 5; bi++) {
        wisp_noise_basis B = (wisp_noise_basis)bi;
        char what[128];
        for (int form = 0; form < 5; form++) {
            for (size_t i = 0; i < n; i++) {
                vec3 p = v3(x[i], y[i], z[i]);
                switch (form) {
                case 0: a[i] = noise_basis_eval(t, B, p); break;
                case 1: a[i] = noise_fbm(t, B, p, oct, lac, gain); break;
                case 2: a[i] = noise_turbulence(t, B, p, oct, lac, gain); break;
                case 3: a[i] = noise_fbm_rotated(t, B, p, oct, lac, gain); break;
                default: a[i] = noise_turbulence_rotated(t, B, p, oct, lac, gain); break;
                }
            }
            static const char *form_names[5] = {"basis", "noise_fbm", "noise_turbulence",
                                                "density_fbm", "density_turbulence"};
            switch (form) {
            case 0: noise_basis_batch(t, B, n, x, y, z, b); break;
            case 1: noise_fbm_batch(t, B, n, x, y, z, oct, lac, gain, b); break;
            case 2: noise_turbulence_batch(t, B, n, x, y, z, oct, lac, gain, b); break;
            case 3: noise_fbm_rotated_batch(t, B, n, x, y, z, oct, lac, gain, b); break;
            default: noise_turbulence_rotated_batch(t, B, n, x, y, z, oct, lac, gain, b); break;
            }
            snprintf(what, sizeof what, "%s %s (%s)", basis_names[bi], form_names[form],
                     path_names[simd]);
            size_t bad = count_mismatch(what, n, x, y, z, a, b);
            CHECK(bad == 0);
            if (bad)
                fprintf(stderr, "  %s: %zu of %zu points differ\n", what, bad, n);
        }
    }
}

/* A committed volume of a model with a few parameters set (name, value
 * pairs, NULL-terminated). */
static wisp_volume *make_volume(wisp_context *ctx, const char *model, wisp_bounds_shape shape,
                                const char *const *names, const double *values)
{
    wisp_volume *v = NULL;
    CHECK_OK(ctx, wisp_volume_create(ctx, model, &v));
    if (!v)
        return NULL;
    const double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    CHECK_OK(ctx, wisp_volume_set_bounds(v, lo, hi, shape));
    for (size_t i = 0; names && names[i]; i++)
        CHECK_OK(ctx, wisp_volume_set_param(v, names[i], values[i]));
    if (strcmp(model, "grid") == 0) {
        enum { G = 9 };
        static float data[G * G * G];
        for (size_t i = 0; i < G * G * G; i++)
            data[i] = check_rng_range(&rng, 0.0f, 3.0f);
        CHECK_OK(ctx, wisp_volume_set_grid(v, G, G, G, data));
    }
    CHECK_OK(ctx, wisp_volume_commit(v));
    return v;
}

typedef struct model_case {
    const char *label, *model;
    wisp_bounds_shape shape;
    float t;
    const char *names[6];
    double values[6];
} model_case;

static const model_case model_cases[] = {
    {"uniform box", "uniform", WISP_BOUNDS_BOX, 0.0f, {NULL}, {0}},
    {"uniform sphere", "uniform", WISP_BOUNDS_SPHERE, 0.0f, {"density", NULL}, {2.5}},
    {"gas default", "gas", WISP_BOUNDS_BOX, 0.0f, {NULL}, {0}},
    {"gas t=1.3 sphere", "gas", WISP_BOUNDS_SPHERE, 1.3f, {"seed", NULL}, {77}},
    {"gas veins improved", "gas", WISP_BOUNDS_BOX, 0.7f,
     {"vein_amplitude", "basis", "octaves", NULL}, {0.5, 0, 4.25}},
    {"gas perlin1985", "gas", WISP_BOUNDS_BOX, 0.0f, {"basis", NULL}, {1}},
    {"gas worley", "gas", WISP_BOUNDS_BOX, 0.0f, {"basis", "octaves", NULL}, {3, 3}},
    {"cloud default", "cloud", WISP_BOUNDS_BOX, 0.0f, {NULL}, {0}},
    {"cloud t=2 lattice", "cloud", WISP_BOUNDS_BOX, 2.0f, {"basis", "wind_y", NULL}, {2, 0.3}},
    {"cloud no wisps sphere", "cloud", WISP_BOUNDS_SPHERE, 0.5f,
     {"wispiness", "coverage", NULL}, {0, 0.8}},
    {"cloud worley f2f1", "cloud", WISP_BOUNDS_BOX, 0.0f, {"basis", "octaves", NULL}, {4, 3}},
    {"grid trilinear", "grid", WISP_BOUNDS_BOX, 0.0f, {NULL}, {0}},
    {"grid nearest", "grid", WISP_BOUNDS_BOX, 0.0f, {"interpolate", NULL}, {0}},
};
#define N_MODEL_CASES (sizeof model_cases / sizeof model_cases[0])

/* Every model case: the model's density_batch (what the marcher calls)
 * and the public batch against density() per point.  The kernel level is
 * chosen by the environment at commit (WISP_NOISE_SIMD). */
static void check_models(wisp_context *ctx, const char *path, size_t n, const float *x,
                         const float *y, const float *z, float *a, float *b)
{
    for (size_t c = 0; c < N_MODEL_CASES; c++) {
        const model_case *mc = &model_cases[c];
        wisp_volume *v = make_volume(ctx, mc->model, mc->shape, mc->names, mc->values);
        if (!v)
            continue;
        for (size_t i = 0; i < n; i++)
            a[i] = v->model->density(v, v3(x[i], y[i], z[i]), mc->t);
        v->model->density_batch(v, n, x, y, z, mc->t, b);
        char what[128];
        snprintf(what, sizeof what, "%s density_batch (%s)", mc->label, path);
        size_t bad = count_mismatch(what, n, x, y, z, a, b);
        CHECK(bad == 0);
        /* The public entry point too, on a length that is not a multiple of
         * any chunk. */
        size_t m = n - 37;
        wisp_volume_density_batch(v, m, x, y, z, mc->t, b);
        snprintf(what, sizeof what, "%s wisp_volume_density_batch (%s)", mc->label, path);
        CHECK(count_mismatch(what, m, x, y, z, a, b) == 0);
        /* The case must exercise the noise: some points inside are non-zero. */
        size_t nonzero = 0;
        for (size_t i = 0; i < n; i++)
            nonzero += a[i] > 0.0f;
        CHECK(nonzero > 100);
        wisp_volume_destroy(v);
    }
}

/* ---- bench ---------------------------------------------------------------- */

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static volatile float bench_sink;

typedef struct bench_job {
    int kind; /* 0 basis, 1 noise_fbm, 2 stb fbm, 3 density single, 4 density batch */
    int batch;
    const noise_tables *t;
    wisp_noise_basis basis;
    const wisp_volume *v;
} bench_job;

static void run_job(const bench_job *j, size_t n, const float *x, const float *y, const float *z,
                    float *out)
{
    const float oct = 6.0f, lac = 2.0f, gain = 0.5f;
    switch (j->kind) {
    case 0:
        if (j->batch)
            noise_basis_batch(j->t, j->basis, n, x, y, z, out);
        else
            for (size_t i = 0; i < n; i++)
                out[i] = noise_basis_eval(j->t, j->basis, v3(x[i], y[i], z[i]));
        break;
    case 1:
        if (j->batch)
            noise_fbm_batch(j->t, j->basis, n, x, y, z, oct, lac, gain, out);
        else
            for (size_t i = 0; i < n; i++)
                out[i] = noise_fbm(j->t, j->basis, v3(x[i], y[i], z[i]), oct, lac, gain);
        break;
    case 2:
        for (size_t i = 0; i < n; i++)
            out[i] = stb_perlin_fbm_noise3(x[i], y[i], z[i], lac, gain, 6);
        break;
    default:
        if (j->batch) {
            /* as the marcher: chunks of 64 along its sample arrays */
            for (size_t i = 0; i < n; i += 64)
                j->v->model->density_batch(j->v, n - i < 64 ? n - i : 64, x + i, y + i, z + i,
                                           0.0f, out + i);
        } else {
            for (size_t i = 0; i < n; i++)
                out[i] = j->v->model->density(j->v, v3(x[i], y[i], z[i]), 0.0f);
        }
        break;
    }
    float s = 0.0f;
    for (size_t i = 0; i < n; i++)
        s += out[i];
    bench_sink = s;
}

/* Median over 5 runs of points per second (CPU time of this thread). */
static double bench_rate(const bench_job *j, size_t n, const float *x, const float *y,
                         const float *z, float *out)
{
    double r[5];
    run_job(j, n, x, y, z, out); /* warm the caches */
    for (int k = 0; k < 5; k++) {
        double t0 = cpu_now();
        run_job(j, n, x, y, z, out);
        r[k] = (double)n / (cpu_now() - t0);
    }
    qsort(r, 5, sizeof r[0], cmp_double);
    return r[2];
}

static int bench(void)
{
    enum { NB = 1 << 16 };
    float *x = malloc(NB * sizeof *x), *y = malloc(NB * sizeof *y), *z = malloc(NB * sizeof *z);
    float *gx = malloc(NB * sizeof *x), *gy = malloc(NB * sizeof *y), *gz = malloc(NB * sizeof *z);
    float *out = malloc(NB * sizeof *out);
    static noise_tables t;
    if (!x || !y || !z || !gx || !gy || !gz || !out)
        return 1;
    /* Noise points: random in a 64-cell box; model points: random in the
     * bounds [-1, 1]^3. */
    for (size_t i = 0; i < NB; i++) {
        x[i] = check_rng_range(&rng, -32.0f, 32.0f);
        y[i] = check_rng_range(&rng, -32.0f, 32.0f);
        z[i] = check_rng_range(&rng, -32.0f, 32.0f);
        gx[i] = check_rng_range(&rng, -1.0f, 1.0f);
        gy[i] = check_rng_range(&rng, -1.0f, 1.0f);
        gz[i] = check_rng_range(&rng, -1.0f, 1.0f);
    }
    noise_tables_init(&t, 0, 1);
    const int best = t.simd;
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK)
        return 1;
    printf("| form | single M/s | batch %s M/s | batch/single | batch base M/s | base/single |\n",
           path_names[best]);
    printf("|---|---|---|---|---|---|\n");
    const struct {
        const char *label;
        int kind;
        wisp_noise_basis basis;
        const char *model;
    } rows[] = {
        {"lattice", 0, WISP_NOISE_LATTICE, NULL},
        {"improved", 0, WISP_NOISE_IMPROVED, NULL},
        {"fBm 6 oct (improved)", 1, WISP_NOISE_IMPROVED, NULL},
        {"fBm 6 oct (lattice)", 1, WISP_NOISE_LATTICE, NULL},
        {"gas density (defaults)", 3, WISP_NOISE_LATTICE, "gas"},
        {"cloud density (defaults)", 3, WISP_NOISE_IMPROVED, "cloud"},
    };
    double stb = 0.0, fbm_single = 0.0, fbm_batch = 0.0;
    for (size_t r = 0; r < sizeof rows / sizeof rows[0]; r++) {
        double rate[3];
        wisp_volume *v = NULL;
        for (int path = 0; path < 3; path++) {
            /* path 0 single, 1 batch on the best kernels, 2 batch on the base */
            int simd = path == 2 ? NOISE_SIMD_BASE : best;
            const int model = rows[r].model != NULL;
            if (model) {
                if (path == 2)
                    setenv("WISP_NOISE_SIMD", "0", 1);
                else
                    unsetenv("WISP_NOISE_SIMD");
                if (v)
                    wisp_volume_destroy(v);
                v = make_volume(ctx, rows[r].model, WISP_BOUNDS_BOX, NULL, NULL);
            }
            t.simd = simd;
            bench_job j = {model ? 4 : rows[r].kind, path > 0, &t, rows[r].basis, v};
            if (model && path == 0)
                j.kind = 3;
            rate[path] =
                model ? bench_rate(&j, NB, gx, gy, gz, out) : bench_rate(&j, NB, x, y, z, out);
        }
        unsetenv("WISP_NOISE_SIMD");
        if (v)
            wisp_volume_destroy(v);
        printf("| %s | %.2f | %.2f | %.2f | %.2f | %.2f |\n", rows[r].label, rate[0] * 1e-6,
               rate[1] * 1e-6, rate[1] / rate[0], rate[2] * 1e-6, rate[2] / rate[0]);
        if (r == 2) {
            bench_job j = {2, 0, &t, WISP_NOISE_IMPROVED, NULL};
            stb = bench_rate(&j, NB, x, y, z, out);
            fbm_single = rate[0];
            fbm_batch = rate[1];
        }
    }
    printf("\nstb_perlin_fbm_noise3 (6 oct): %.2f M/s; wisp fBm improved single %.2fx, batch "
           "%.2fx of stb\n",
           stb * 1e-6, fbm_single / stb, fbm_batch / stb);
    wisp_context_destroy(ctx);
    free(x), free(y), free(z), free(gx), free(gy), free(gz), free(out);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--bench") == 0)
        return bench();

    const size_t n = N_POINTS;
    float *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *z = malloc(n * sizeof *z);
    float *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    static noise_tables t;
    CHECK(x && y && z && a && b);
    if (!x || !y || !z || !a || !b)
        return check_summary();

    /* The dispatch picks AVX2 exactly when the CPU has it (x86). */
    unsetenv("WISP_NOISE_SIMD");
    noise_tables_init(&t, 1234567u, 1);
#if defined(__x86_64__) || defined(__i386__)
    __builtin_cpu_init();
    {
        int want = NOISE_SIMD_BASE;
        if (__builtin_cpu_supports("avx2"))
            want = NOISE_SIMD_AVX2;
        if (want == NOISE_SIMD_AVX2 && __builtin_cpu_supports("avx512f") &&
            __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vbmi") &&
            __builtin_cpu_supports("avx512vl"))
            want = NOISE_SIMD_AVX512;
        CHECK(t.simd == want);
    }
#endif
    const int best = t.simd;
    printf("dispatched batch kernels: %s\n", path_names[best]);
    setenv("WISP_NOISE_SIMD", "0", 1);
    noise_tables t0;
    noise_tables_init(&t0, 1234567u, 1);
    CHECK(t0.simd == NOISE_SIMD_BASE); /* the environment forces the fallback */
    noise_tables_release(&t0);
    setenv("WISP_NOISE_SIMD", "1", 1);
    noise_tables_init(&t0, 1234567u, 1);
    CHECK(t0.simd == (best < NOISE_SIMD_AVX2 ? best : NOISE_SIMD_AVX2)); /* caps at AVX2 */
    noise_tables_release(&t0);
    unsetenv("WISP_NOISE_SIMD");

    /* Improved noise's gradients, computed from the hash bits, are the 16
     * rows of Perlin's reference table (12 cube edges, four repeated). */
    static const float rows[16][3] = {
        {1, 1, 0},  {-1, 1, 0},  {1, -1, 0}, {-1, -1, 0}, {1, 0, 1},  {-1, 0, 1},
        {1, 0, -1}, {-1, 0, -1}, {0, 1, 1},  {0, -1, 1},  {0, 1, -1}, {0, -1, -1},
        {1, 1, 0},  {0, -1, 1},  {-1, 1, 0}, {0, -1, -1},
    };
    int rows_ok = 1;
    for (int h = 0; h < 512; h++) {
        float g[3];
        noise_grad02_row(h, g);
        rows_ok &= g[0] == rows[h & 15][0] && g[1] == rows[h & 15][1] && g[2] == rows[h & 15][2];
    }
    CHECK(rows_ok);

    /* Noise over a wide span (many periods, the wrap) and a narrow one. */
    make_points(n, 300.0f, x, y, z);
    for (int level = best; level >= NOISE_SIMD_BASE; level--)
        check_noise(&t, level, n, x, y, z, a, b);
    for (int level = best; level > NOISE_SIMD_BASE; level--)
        check_levels(&t, level, n, x, y, z, a, b);
    t.simd = best;
    /* Tables made without improved noise's gradient rows: its AVX2 kernels
     * give way to the portable ones, with the same bits. */
    static noise_tables bare;
    noise_tables_init(&bare, 1234567u, 0);
    CHECK(bare.hash4 == NULL && bare.simd == best);
    check_noise(&bare, best, n, x, y, z, a, b);
    noise_tables_release(&bare);

    /* Models: points around the bounds [-1, 1]^3. */
    wisp_context *ctx = NULL;
    CHECK_OK(ctx, wisp_context_create(&ctx));
    make_points(n, 1.3f, x, y, z);
    check_models(ctx, path_names[best], n, x, y, z, a, b);
    setenv("WISP_NOISE_SIMD", "0", 1);
    check_models(ctx, "base", n, x, y, z, a, b);
    unsetenv("WISP_NOISE_SIMD");
    wisp_context_destroy(ctx);

    free(x), free(y), free(z), free(a), free(b);
    return check_summary();
}
