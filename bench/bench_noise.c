/* bench_noise.c: points per second of wisp's noise against stb_perlin and
 * libnoise on the same points, one thread.
 *
 * Method.  N points from a fixed xorshift seed, so every library sees the
 * same points, in one of two layouts: "random", uniform in [-64, 64)^3 (no
 * two neighbours share a lattice cell: the worst case for caches and branch
 * prediction), or "ray", CHUNK consecutive samples 0.05 apart along each of
 * N / CHUNK rays with random origins in that cube and random directions (what
 * a ray marcher asks for: neighbours mostly share a cell).  A "pass" evaluates all N points and adds the
 * values to a double; the sums go to a volatile sink so no pass can be dropped
 * as dead code.  Each kernel is calibrated to about 40 ms per run; then in
 * each of R runs every kernel is timed once, round-robin, so a ratio between
 * two kernels is taken inside one run (drift and frequency changes hit both),
 * and the reported figure is the median over runs.  Times are the thread's
 * CPU time.  Batch kernels call
 * wisp_noise_eval_batch on chunks of CHUNK points, the size of a ray segment.
 *
 * Output: one JSON object on stdout (bench/bench.py reads it).
 * usage: bench_noise [runs] [points] [random|ray]
 * wisp picks its kernels at run time (AVX-512 VBMI, AVX2, portable C);
 * WISP_NOISE_SIMD=1 in the environment caps them at AVX2 and =0 forces the
 * portable C, to measure what a CPU without the wider instructions gets.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define STB_PERLIN_IMPLEMENTATION
#include <stb/stb_perlin.h>

#include "libnoise_peer.h"
#include "wisp/wisp.h"

#define CHUNK 256
#define OCTAVES 6
#define MAX_RUNS 64
#define TARGET_RUN_S 0.040

typedef struct points {
    size_t n;
    float *x, *y, *z;
} points;

typedef struct bench {
    points p;
    size_t grid[3]; /* the grid kernels' box: grid[0] grid[1] grid[2] = p.n points */
    float *grid_out;
    wisp_noise *wn[6]; /* improved/lattice x none/fbm/turbulence */
    libnoise_peer *ln;
} bench;

typedef double (*kernel_fn)(const bench *b, int which);

typedef struct kernel {
    const char *name; /* what is computed */
    const char *impl; /* which library and path */
    kernel_fn fn;
    int which;
    double reps;
    double ns[MAX_RUNS]; /* ns per point, one per run */
    double median_ns;
} kernel;

/* Thread CPU time, not wall time: the benchmark runs on one thread, and on a
 * shared machine CPU time leaves out the time other processes hold the core
 * (it still includes their effect on caches). */
static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(const double *v, int n)
{
    double t[MAX_RUNS];
    memcpy(t, v, (size_t)n * sizeof *t);
    qsort(t, (size_t)n, sizeof *t, cmp_double);
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

/* wisp, one call per point. */
static double k_wisp_single(const bench *b, int which)
{
    const wisp_noise *nz = b->wn[which];
    double s = 0.0;
    for (size_t i = 0; i < b->p.n; i++)
        s += wisp_noise_eval(nz, b->p.x[i], b->p.y[i], b->p.z[i]);
    return s;
}

/* wisp, CHUNK points per call. */
static double k_wisp_batch(const bench *b, int which)
{
    const wisp_noise *nz = b->wn[which];
    float out[CHUNK];
    double s = 0.0;
    for (size_t i = 0; i < b->p.n; i += CHUNK) {
        size_t m = b->p.n - i < CHUNK ? b->p.n - i : CHUNK;
        wisp_noise_eval_batch(nz, m, b->p.x + i, b->p.y + i, b->p.z + i, out);
        for (size_t j = 0; j < m; j++)
            s += out[j];
    }
    return s;
}

/* wisp, the p.n points of a box from (-1.3, 2.1, 5.7) at step 0.05 (a
 * ray marcher's step) in one wisp_noise_eval_grid call; not the layout's
 * points: the same figure in both layouts. */
static double k_wisp_grid(const bench *b, int which)
{
    static const float origin[3] = {-1.3f, 2.1f, 5.7f}, step[3] = {0.05f, 0.05f, 0.05f};
    wisp_noise_eval_grid(b->wn[which], origin, step, b->grid[0], b->grid[1], b->grid[2],
                         b->grid_out);
    return (double)b->grid_out[0] + (double)b->grid_out[b->p.n - 1];
}

static double k_stb(const bench *b, int which)
{
    double s = 0.0;
    const float *x = b->p.x, *y = b->p.y, *z = b->p.z;
    size_t n = b->p.n;
    switch (which) {
    case 0:
        for (size_t i = 0; i < n; i++)
            s += stb_perlin_noise3(x[i], y[i], z[i], 0, 0, 0);
        break;
    case 1:
        for (size_t i = 0; i < n; i++)
            s += stb_perlin_fbm_noise3(x[i], y[i], z[i], 2.0f, 0.5f, OCTAVES);
        break;
    default:
        for (size_t i = 0; i < n; i++)
            s += stb_perlin_turbulence_noise3(x[i], y[i], z[i], 2.0f, 0.5f, OCTAVES);
        break;
    }
    return s;
}

static double k_libnoise(const bench *b, int which)
{
    switch (which) {
    case 0: return libnoise_peer_perlin1(b->ln, b->p.n, b->p.x, b->p.y, b->p.z);
    case 1: return libnoise_peer_perlin6(b->ln, b->p.n, b->p.x, b->p.y, b->p.z);
    default: return libnoise_peer_billow6(b->ln, b->p.n, b->p.x, b->p.y, b->p.z);
    }
}

/* Kernel indices used by the ratios below. */
enum {
    K_IMP_S, K_IMP_B, K_IMP_G, K_FBM_S, K_FBM_B, K_FBM_G, K_TURB_S, K_TURB_B,
    K_LAT_S, K_LAT_B, K_LFBM_S, K_LFBM_B, K_LTURB_S, K_LTURB_B,
    K_STB_NOISE, K_STB_FBM, K_STB_TURB,
    K_LN_PERLIN1, K_LN_PERLIN6, K_LN_BILLOW6,
    K_COUNT
};

static kernel kernels[K_COUNT] = {
    [K_IMP_S] = {"improved Perlin", "wisp single", k_wisp_single, 0, 0, {0}, 0},
    [K_IMP_B] = {"improved Perlin", "wisp batch", k_wisp_batch, 0, 0, {0}, 0},
    [K_IMP_G] = {"improved Perlin", "wisp grid (box at step 0.05)", k_wisp_grid, 0, 0, {0}, 0},
    [K_FBM_S] = {"fBm 6 oct (improved)", "wisp single", k_wisp_single, 1, 0, {0}, 0},
    [K_FBM_B] = {"fBm 6 oct (improved)", "wisp batch", k_wisp_batch, 1, 0, {0}, 0},
    [K_FBM_G] = {"fBm 6 oct (improved)", "wisp grid (box at step 0.05)", k_wisp_grid, 1, 0, {0},
                 0},
    [K_TURB_S] = {"turbulence 6 oct (improved)", "wisp single", k_wisp_single, 2, 0, {0}, 0},
    [K_TURB_B] = {"turbulence 6 oct (improved)", "wisp batch", k_wisp_batch, 2, 0, {0}, 0},
    [K_LAT_S] = {"lattice (Ebert 64^3)", "wisp single", k_wisp_single, 3, 0, {0}, 0},
    [K_LAT_B] = {"lattice (Ebert 64^3)", "wisp batch", k_wisp_batch, 3, 0, {0}, 0},
    [K_LFBM_S] = {"fBm 6 oct (lattice)", "wisp single", k_wisp_single, 4, 0, {0}, 0},
    [K_LFBM_B] = {"fBm 6 oct (lattice)", "wisp batch", k_wisp_batch, 4, 0, {0}, 0},
    [K_LTURB_S] = {"turbulence 6 oct (lattice)", "wisp single", k_wisp_single, 5, 0, {0}, 0},
    [K_LTURB_B] = {"turbulence 6 oct (lattice)", "wisp batch", k_wisp_batch, 5, 0, {0}, 0},
    [K_STB_NOISE] = {"improved Perlin", "stb_perlin_noise3", k_stb, 0, 0, {0}, 0},
    [K_STB_FBM] = {"fBm 6 oct (improved)", "stb_perlin_fbm_noise3", k_stb, 1, 0, {0}, 0},
    [K_STB_TURB] = {"turbulence 6 oct (improved)", "stb_perlin_turbulence_noise3", k_stb, 2, 0,
                    {0}, 0},
    [K_LN_PERLIN1] = {"improved Perlin", "libnoise Perlin 1 oct", k_libnoise, 0, 0, {0}, 0},
    [K_LN_PERLIN6] = {"fBm 6 oct (improved)", "libnoise Perlin 6 oct", k_libnoise, 1, 0, {0}, 0},
    [K_LN_BILLOW6] = {"turbulence 6 oct (improved)", "libnoise Billow 6 oct", k_libnoise, 2, 0,
                      {0}, 0},
};

/* speedup = t(peer) / t(wisp), per run, median over runs; target 0 = none. */
static const struct ratio {
    const char *name;
    int wisp, peer;
    double target;
} ratios[] = {
    {"improved single vs stb_perlin_noise3", K_IMP_S, K_STB_NOISE, 0},
    {"improved batch vs stb_perlin_noise3", K_IMP_B, K_STB_NOISE, 0},
    {"fBm single vs stb_perlin_fbm_noise3", K_FBM_S, K_STB_FBM, 1.5},
    {"fBm batch vs stb_perlin_fbm_noise3", K_FBM_B, K_STB_FBM, 4.0},
    {"turbulence single vs stb_perlin_turbulence_noise3", K_TURB_S, K_STB_TURB, 0},
    {"turbulence batch vs stb_perlin_turbulence_noise3", K_TURB_B, K_STB_TURB, 0},
    {"improved single vs libnoise Perlin 1 oct", K_IMP_S, K_LN_PERLIN1, 0},
    {"fBm single vs libnoise Perlin 6 oct", K_FBM_S, K_LN_PERLIN6, 0},
    {"fBm batch vs libnoise Perlin 6 oct", K_FBM_B, K_LN_PERLIN6, 0},
    {"turbulence batch vs libnoise Billow 6 oct", K_TURB_B, K_LN_BILLOW6, 0},
};

static uint64_t xorshift(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

static double uniform(uint64_t *s) { return (double)(xorshift(s) >> 11) * 0x1p-53; }

static int make_noise(wisp_context *ctx, bench *b)
{
    const wisp_noise_basis basis[2] = {WISP_NOISE_IMPROVED, WISP_NOISE_LATTICE};
    const wisp_noise_fractal fr[3] = {WISP_FRACTAL_NONE, WISP_FRACTAL_FBM, WISP_FRACTAL_TURBULENCE};
    for (int i = 0; i < 6; i++) {
        wisp_noise_desc d;
        wisp_noise_desc_default(&d);
        d.basis = basis[i / 3];
        d.fractal = fr[i % 3];
        d.octaves = OCTAVES;
        d.lacunarity = 2.0f;
        d.gain = 0.5f;
        if (wisp_noise_create(ctx, &d, &b->wn[i]) != WISP_STATUS_OK) {
            fprintf(stderr, "bench_noise: %s\n", wisp_context_last_error(ctx));
            return -1;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 7;
    long npts = argc > 2 ? atol(argv[2]) : 65536;
    const char *layout = argc > 3 ? argv[3] : "random";
    int along_rays = !strcmp(layout, "ray");
    if (runs < 1 || runs > MAX_RUNS || npts < CHUNK || (!along_rays && strcmp(layout, "random"))) {
        fprintf(stderr, "usage: bench_noise [runs 1..%d] [points >= %d] [random|ray]\n", MAX_RUNS,
                CHUNK);
        return 2;
    }
    bench b;
    memset(&b, 0, sizeof b);
    b.p.n = (size_t)npts;
    b.p.x = malloc(b.p.n * sizeof(float));
    b.p.y = malloc(b.p.n * sizeof(float));
    b.p.z = malloc(b.p.n * sizeof(float));
    /* 64 x 32 x k when the points allow, else one row */
    if (b.p.n % 2048 == 0) {
        b.grid[0] = 64, b.grid[1] = 32, b.grid[2] = b.p.n / 2048;
    } else {
        b.grid[0] = b.p.n, b.grid[1] = 1, b.grid[2] = 1;
    }
    b.grid_out = malloc(b.p.n * sizeof(float));
    if (!b.p.x || !b.p.y || !b.p.z || !b.grid_out) {
        fprintf(stderr, "bench_noise: out of memory\n");
        return 1;
    }
    uint64_t seed = 0x9e3779b97f4a7c15ull;
    double ox = 0, oy = 0, oz = 0, dx = 0, dy = 0, dz = 0;
    for (size_t i = 0; i < b.p.n; i++) {
        double ux = uniform(&seed) * 128.0 - 64.0, uy = uniform(&seed) * 128.0 - 64.0,
               uz = uniform(&seed) * 128.0 - 64.0;
        if (!along_rays) {
            b.p.x[i] = (float)ux, b.p.y[i] = (float)uy, b.p.z[i] = (float)uz;
            continue;
        }
        if (i % CHUNK == 0) { /* a new ray: origin, and a direction in the unit ball, normalised */
            ox = ux, oy = uy, oz = uz;
            double l;
            do {
                dx = 2 * uniform(&seed) - 1, dy = 2 * uniform(&seed) - 1, dz = 2 * uniform(&seed) - 1;
                l = sqrt(dx * dx + dy * dy + dz * dz);
            } while (l < 1e-3 || l > 1.0);
            dx /= l, dy /= l, dz /= l;
        }
        double t = 0.05 * (double)(i % CHUNK);
        b.p.x[i] = (float)(ox + t * dx), b.p.y[i] = (float)(oy + t * dy), b.p.z[i] = (float)(oz + t * dz);
    }
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK || make_noise(ctx, &b) != 0)
        return 1;
    b.ln = libnoise_peer_create(OCTAVES);
    if (!b.ln)
        return 1;

    volatile double sink = 0.0;
    /* Calibration (also the warm-up): passes per run for ~TARGET_RUN_S. */
    for (int k = 0; k < K_COUNT; k++) {
        double t0 = now_s();
        int passes = 0;
        do {
            sink += kernels[k].fn(&b, kernels[k].which);
            passes++;
        } while (now_s() - t0 < 0.01);
        double per_pass = (now_s() - t0) / passes;
        kernels[k].reps = ceil(TARGET_RUN_S / per_pass);
    }
    for (int r = 0; r < runs; r++) {
        for (int k = 0; k < K_COUNT; k++) {
            int reps = (int)kernels[k].reps;
            double t0 = now_s();
            for (int i = 0; i < reps; i++)
                sink += kernels[k].fn(&b, kernels[k].which);
            double dt = now_s() - t0;
            kernels[k].ns[r] = 1e9 * dt / ((double)reps * (double)b.p.n);
        }
    }
    for (int k = 0; k < K_COUNT; k++)
        kernels[k].median_ns = median(kernels[k].ns, runs);

    printf("{\"bench\": \"noise\", \"layout\": \"%s\", \"points\": %zu, \"runs\": %d, "
           "\"chunk\": %d, \"octaves\": %d, \"sink\": %.17g,\n \"kernels\": [\n",
           layout, b.p.n, runs, CHUNK, OCTAVES, (double)sink);
    for (int k = 0; k < K_COUNT; k++) {
        printf("  {\"name\": \"%s\", \"impl\": \"%s\", \"median_ns\": %.4f, \"mpts\": %.3f, "
               "\"ns\": [",
               kernels[k].name, kernels[k].impl, kernels[k].median_ns,
               1e3 / kernels[k].median_ns);
        for (int r = 0; r < runs; r++)
            printf("%s%.4f", r ? ", " : "", kernels[k].ns[r]);
        printf("]}%s\n", k + 1 < K_COUNT ? "," : "");
    }
    printf(" ],\n \"ratios\": [\n");
    size_t nr = sizeof ratios / sizeof ratios[0];
    for (size_t i = 0; i < nr; i++) {
        double v[MAX_RUNS];
        for (int r = 0; r < runs; r++)
            v[r] = kernels[ratios[i].peer].ns[r] / kernels[ratios[i].wisp].ns[r];
        printf("  {\"name\": \"%s\", \"speedup\": %.4f, \"target\": %.2f}%s\n", ratios[i].name,
               median(v, runs), ratios[i].target, i + 1 < nr ? "," : "");
    }
    printf(" ]}\n");

    libnoise_peer_destroy(b.ln);
    for (int i = 0; i < 6; i++)
        wisp_noise_destroy(b.wn[i]);
    wisp_context_destroy(ctx);
    free(b.p.x);
    free(b.p.y);
    free(b.p.z);
    free(b.grid_out);
    return 0;
}
