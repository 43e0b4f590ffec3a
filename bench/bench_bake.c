/* bench_bake.c: voxels per second of wisp_bake for a 256^3 cloud with 1 and
 * 2 threads, and the bandwidth of wisp_grid_write_df3 for the baked grid.
 *
 * The cloud is the first volume of the scene given as argv[1]
 * (examples/default.json from bench/run.sh); without one, or if it does not
 * load, a cloud volume with the model's default parameters over one sphere
 * primitive is made through the API.  In each run the 1-thread and the
 * 2-thread bake are timed back to back, so their ratio is taken in one run;
 * figures are medians over runs.  The df3 write is timed separately (16 bit,
 * the exporter's default) from the in-memory grid: MB/s = file bytes / s.
 * Peak memory is the process's VmHWM from /proc/self/status.
 *
 * Output: one JSON object on stdout (bench/bench.py reads it).
 * usage: bench_bake [scene.json|-] [res] [runs] [out.df3] [bake_runs]
 * bake_runs (default runs) is the number of 1-and-2-thread bake pairs; with 0
 * the grid is baked once with 2 threads and only the df3 write is timed
 * (bench.py then takes the thread scaling from `wisp bake --threads`).
 * CPU time of the process (all threads) is reported beside wall time: on a
 * shared machine it shows the work done while the wall clock shows the load.
 * "ceiling_2" is what the machine allowed in the same minute: the wall time
 * of one thread doing a fixed arithmetic loop over that of two threads doing
 * half of it each (no memory, no sharing: 2.0 on two free cores), the median
 * of as many measurements as bake runs.  A 1T/2T bake ratio near it means
 * the bake scales as far as the machine lets anything scale.
 */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "wisp/wisp.h"

#define MAX_RUNS 32

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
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

/* Peak resident set of this process in kB (VmHWM), -1 if unknown. */
static long peak_rss_kb(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    if (!f)
        return -1;
    char line[256];
    long kb = -1;
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, "VmHWM:", 6))
            kb = strtol(line + 6, NULL, 10);
    fclose(f);
    return kb;
}

/* The ceiling's loop: a dependent multiply-add chain the compiler cannot
 * shorten (the result is stored to a volatile). */
static volatile double spin_sink;

static void *spin(void *arg)
{
    const long n = *(const long *)arg;
    double x = 1.0;
    for (long i = 0; i < n; i++)
        x = x * 1.0000001 + 1e-9;
    spin_sink = x;
    return NULL;
}

/* Wall time of one thread spinning n over that of two spinning n/2 each. */
static double parallel_ceiling(long n)
{
    double t0 = now_s();
    spin(&n);
    double one = now_s() - t0;
    long half = n / 2;
    pthread_t th;
    t0 = now_s();
    if (pthread_create(&th, NULL, spin, &half) != 0)
        return 0.0;
    spin(&half);
    pthread_join(th, NULL);
    double two = now_s() - t0;
    return two > 0.0 ? one / two : 0.0;
}

/* A cloud made through the API: the model's defaults over one sphere. */
static const wisp_volume *make_cloud(wisp_context *ctx, wisp_volume **owned)
{
    wisp_volume *v = NULL;
    if (wisp_volume_create(ctx, "cloud", &v) != WISP_STATUS_OK)
        return NULL;
    const double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    wisp_primitive p;
    memset(&p, 0, sizeof p);
    p.size = sizeof p;
    p.type = WISP_PRIM_SPHERE;
    p.radius = 0.7;
    if (wisp_volume_set_bounds(v, lo, hi, WISP_BOUNDS_BOX) != WISP_STATUS_OK ||
        wisp_volume_add_primitive(v, &p) != WISP_STATUS_OK ||
        wisp_volume_commit(v) != WISP_STATUS_OK) {
        wisp_volume_destroy(v);
        return NULL;
    }
    *owned = v;
    return v;
}

int main(int argc, char **argv)
{
    const char *scene_path = argc > 1 ? argv[1] : "-";
    long res = argc > 2 ? atol(argv[2]) : 256;
    int runs = argc > 3 ? atoi(argv[3]) : 5;
    const char *out_path = argc > 4 ? argv[4] : "bench_bake.df3";
    int bake_runs = argc > 5 ? atoi(argv[5]) : runs;
    if (res < 8 || res > 2048 || runs < 1 || runs > MAX_RUNS || bake_runs < 0 ||
        bake_runs > MAX_RUNS) {
        fprintf(stderr,
                "usage: bench_bake [scene.json|-] [res 8..2048] [runs 1..%d] [out.df3] "
                "[bake_runs 0..%d]\n",
                MAX_RUNS, MAX_RUNS);
        return 2;
    }
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK)
        return 1;
    wisp_scene *scene = NULL;
    wisp_volume *owned = NULL;
    const wisp_volume *vol = NULL;
    const char *source = "API cloud (defaults, one sphere r=0.7 in [-1,1]^3)";
    if (strcmp(scene_path, "-") != 0) {
        if (wisp_scene_load(ctx, scene_path, &scene) == WISP_STATUS_OK &&
            wisp_scene_volume_count(scene) > 0) {
            vol = wisp_scene_volume(scene, 0);
            source = scene_path;
        } else {
            fprintf(stderr, "bench_bake: %s: %s; using the API cloud\n", scene_path,
                    wisp_context_last_error(ctx));
        }
    }
    if (!vol)
        vol = make_cloud(ctx, &owned);
    if (!vol) {
        fprintf(stderr, "bench_bake: cannot make a cloud: %s\n", wisp_context_last_error(ctx));
        return 1;
    }
    size_t n = (size_t)res;
    double voxels = (double)n * (double)n * (double)n;
    double t1[MAX_RUNS] = {0}, t2[MAX_RUNS] = {0}, c1[MAX_RUNS] = {0}, c2[MAX_RUNS] = {0};
    double sp[MAX_RUNS] = {0}, tw[MAX_RUNS], ceil2[MAX_RUNS] = {0};
    wisp_grid *keep = NULL;
    int pairs = bake_runs > 0 ? bake_runs : 1;
    for (int r = 0; r < pairs; r++) {
        for (int threads = bake_runs > 0 ? 1 : 2; threads <= 2; threads++) {
            wisp_context_set_threads(ctx, threads);
            wisp_grid *g = NULL;
            double t0 = now_s(), q0 = cpu_s();
            wisp_status s = wisp_bake(vol, n, n, n, 0.0, NULL, NULL, &g);
            double dt = now_s() - t0, dq = cpu_s() - q0;
            if (s != WISP_STATUS_OK) {
                fprintf(stderr, "bench_bake: wisp_bake: %s\n", wisp_context_last_error(ctx));
                return 1;
            }
            (threads == 1 ? t1 : t2)[r] = dt;
            (threads == 1 ? c1 : c2)[r] = dq;
            if (!keep)
                keep = g;
            else
                wisp_grid_destroy(g);
        }
        sp[r] = t1[r] > 0 ? t1[r] / t2[r] : 0.0;
        ceil2[r] = parallel_ceiling(200000000L); /* about 0.4 s on one free core */
    }
    /* Check that the bake is not trivially empty: a cloud has density. */
    const float *d = wisp_grid_data_const(keep);
    double sum = 0.0;
    for (size_t i = 0; i < n * n * n; i++)
        sum += d[i];

    wisp_df3_options opt;
    wisp_df3_options_default(&opt);
    opt.bits = 16;
    for (int r = 0; r < runs; r++) {
        double t0 = now_s();
        wisp_status s = wisp_grid_write_df3(keep, out_path, &opt);
        tw[r] = now_s() - t0;
        if (s != WISP_STATUS_OK) {
            fprintf(stderr, "bench_bake: wisp_grid_write_df3: %s\n", wisp_context_last_error(ctx));
            return 1;
        }
    }
    struct stat st;
    double bytes = stat(out_path, &st) == 0 ? (double)st.st_size : 6.0 + 2.0 * voxels;
    remove(out_path);

    double m1 = median(t1, pairs), m2 = median(t2, pairs), mw = median(tw, runs);
    double q1 = median(c1, pairs), q2 = median(c2, pairs);
    printf("{\"bench\": \"bake\", \"source\": \"%s\", \"res\": %ld, \"runs\": %d, "
           "\"voxels\": %.0f, \"density_mean\": %.6g,\n",
           source, res, runs, voxels, sum / voxels);
    printf(" \"bake_runs\": %d, \"t1_s\": %.4f, \"t2_s\": %.4f, \"cpu1_s\": %.4f, "
           "\"cpu2_s\": %.4f, \"mvox_s_1\": %.3f, \"mvox_s_2\": %.3f, \"speedup_2\": %.4f,\n",
           bake_runs, m1, m2, q1, q2, m1 > 0 ? voxels / m1 / 1e6 : 0.0, voxels / m2 / 1e6,
           median(sp, pairs));
    printf(" \"ceiling_2\": %.4f,\n", median(ceil2, pairs));
    printf(" \"df3_bytes\": %.0f, \"df3_write_s\": %.4f, \"df3_mb_s\": %.1f, \"peak_rss_kb\": %ld}\n",
           bytes, mw, bytes / mw / 1e6, peak_rss_kb());
    wisp_grid_destroy(keep);
    wisp_volume_destroy(owned);
    wisp_scene_destroy(scene);
    wisp_context_destroy(ctx);
    return 0;
}
