/* test_df3.c: df3 files as POVRAY.md section 1 describes them: header and
 * big-endian data byte by byte, write/read round trips within half a
 * quantisation step, the file-size rule, POV-Ray's own spiral.df3, and
 * failed writes that leave no file and keep the old one. */
#define _DEFAULT_SOURCE
#include <dirent.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "wisp/wisp.h"

static wisp_context *ctx;
static char dir[] = "/tmp/wisp_test_df3_XXXXXX";

static const char *path_in(const char *name)
{
    static char buf[4][256];
    static int k;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
    return buf[k];
}


static void spit(const char *path, const unsigned char *b, size_t n)
{
    FILE *f = fopen(path, "wb");
    fwrite(b, 1, n, f);
    fclose(f);
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* Files in the test folder whose name holds ".tmp." (atomic_file's temporaries). */
static int leftover_temporaries(void)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)))
        if (strstr(e->d_name, ".tmp."))
            n++;
    if (d)
        closedir(d);
    return n;
}

static wisp_grid *tiny(void)
{
    /* 2 x 3 x 1, values chosen to land on exact integers at scale 1. */
    wisp_grid *g;
    CHECK_OK(ctx, wisp_grid_create(ctx, 2, 3, 1, &g));
    float v[6] = {0.0f, 1.0f, 0.5f, 0.25f, 2.0f, -1.0f};
    memcpy(wisp_grid_data(g), v, sizeof v);
    return g;
}

static void test_bytes(void)
{
    wisp_grid *g = tiny();
    wisp_df3_options o;
    wisp_df3_options_default(&o);
    CHECK(o.bits == 16 && o.scale == 0.0 && o.pad == 0);
    o.scale = 1.0;
    /* 8 bits: round(clamp(v,0,1) 255): 0, 255, 128 (127.5 rounds up), 64
     * (63.75), 255 (clipped), 0 (clipped). */
    o.bits = 8;
    CHECK_OK(ctx, wisp_grid_write_df3(g, path_in("b8.df3"), &o));
    size_t n;
    unsigned char *b = check_slurp(path_in("b8.df3"), &n);
    const unsigned char want8[] = {0, 2, 0, 3, 0, 1, 0, 255, 128, 64, 255, 0};
    CHECK(n == sizeof want8 && memcmp(b, want8, n) == 0);
    free(b);
    /* 16 bits, big-endian: 32767.5 -> 32768 = 0x8000, 16383.75 -> 16384 = 0x4000. */
    o.bits = 16;
    CHECK_OK(ctx, wisp_grid_write_df3(g, path_in("b16.df3"), &o));
    b = check_slurp(path_in("b16.df3"), &n);
    const unsigned char want16[] = {0, 2, 0, 3, 0, 1, 0, 0, 0xff, 0xff, 0x80, 0x00,
                                    0x40, 0x00, 0xff, 0xff, 0, 0};
    CHECK(n == sizeof want16 && memcmp(b, want16, n) == 0);
    free(b);
    /* 32 bits: 0.5 (2^32 - 1) = 2147483647.5 -> 2^31 = 0x80000000;
     * 0.25 (2^32 - 1) = 1073741823.75 -> 2^30 = 0x40000000. */
    o.bits = 32;
    CHECK_OK(ctx, wisp_grid_write_df3(g, path_in("b32.df3"), &o));
    b = check_slurp(path_in("b32.df3"), &n);
    const unsigned char want32[] = {0, 2, 0, 3, 0, 1, 0, 0, 0, 0, 0xff, 0xff, 0xff, 0xff,
                                    0x80, 0, 0, 0, 0x40, 0, 0, 0, 0xff, 0xff, 0xff, 0xff,
                                    0, 0, 0, 0};
    CHECK(n == sizeof want32 && memcmp(b, want32, n) == 0);
    free(b);
    /* Scale 0 = the grid's maximum (2): 1 -> 128 at 8 bits. */
    o.bits = 8;
    o.scale = 0.0;
    CHECK_OK(ctx, wisp_grid_write_df3(g, path_in("max.df3"), &o));
    b = check_slurp(path_in("max.df3"), &n);
    CHECK(n == 12 && b[7] == 128 && b[10] == 255 && b[8] == 64);
    free(b);
    /* Padding: zero voxels on every side, the data in the middle. */
    o.pad = 1;
    o.scale = 2.0;
    CHECK_OK(ctx, wisp_grid_write_df3(g, path_in("pad.df3"), &o));
    b = check_slurp(path_in("pad.df3"), &n);
    CHECK(n == 6 + 4 * 5 * 3);
    CHECK(b[1] == 4 && b[3] == 5 && b[5] == 3);
    if (n == 66) {
        size_t nonzero = 0;
        for (size_t i = 6; i < n; i++)
            nonzero += b[i] != 0;
        CHECK(nonzero == 4); /* 1, 0.5, 0.25, 2 */
        /* voxel (x=1, y=1, z=0) of the data is (2, 2, 1) in the file: 0.25/2 -> 32 */
        CHECK(b[6 + 2 + 4 * (2 + 5 * 1)] == 32);
        CHECK(b[6 + 2 + 4 * (1 + 5 * 1)] == 128); /* data (1,0,0) = 1.0 */
    }
    free(b);
    wisp_grid_destroy(g);
}

/* The straightforward conversion, as the writer first had it: u = v k,
 * round half up after clamping, big-endian byte by byte. */
static void reference_bytes(const float *v, size_t n, int bits, double scale, unsigned char *out)
{
    const int bytes = bits / 8;
    const double maxint = bits == 32 ? 4294967295.0 : (double)((1u << bits) - 1u);
    const double k = maxint / scale;
    for (size_t i = 0; i < n; i++) {
        double u = (double)v[i] * k;
        uint32_t q = 0;
        if (u > 0.0)
            q = u >= maxint ? (uint32_t)maxint : (uint32_t)(u + 0.5);
        for (int b = bytes - 1; b >= 0; b--) {
            out[i * (size_t)bytes + (size_t)b] = (unsigned char)(q & 0xffu);
            q >>= 8;
        }
    }
}

/* Awkward values at pseudo-random places in the first 2400 voxels (so each
 * meets every lane of the 8-value blocks and the scalar tail of a row of
 * nx: checked), random values in [-0.1, 1.1] 65535 elsewhere. */
static void fill_awkward(float *d, size_t N, size_t nx)
{
    const float special[] = {0.0f, -0.0f, 1.0f, -1.0f, 1e-45f, 1.17549435e-38f, 1e-40f,
                             -1e-40f, INFINITY, -INFINITY, NAN, -NAN, 0.5f, 1.5f, 2.5f,
                             127.5f, 128.5f, 254.5f, 255.0f, 255.5f, 256.0f, 32767.5f, 32768.5f,
                             65534.5f, 65535.0f, 65535.5f, 65536.0f, 1e9f, 4294967295.0f,
                             4294967296.0f, 3e38f, -3e38f, 0.49999997f, 0.50000006f,
                             1.4999999f, 1.5000001f};
    enum { NS = sizeof special / sizeof special[0] };
    unsigned lanes[NS] = {0}; /* bit l: met lane l; bit 8: met the tail */
    const size_t vec_end = nx / 8 * 8;
    uint32_t r = 99u;
    for (size_t i = 0; i < N; i++) {
        r = r * 1664525u + 1013904223u;
        if (i < 2400) {
            size_t j = (r >> 16) % NS, x = i % nx;
            d[i] = special[j];
            lanes[j] |= x < vec_end ? 1u << (x % 8) : 1u << 8;
        } else {
            d[i] = ((float)(r >> 8) / 16777216.0f * 1.2f - 0.1f) * 65535.0f;
        }
    }
    for (size_t j = 0; j < NS; j++)
        CHECK(lanes[j] == 0x1ffu);
}

/* The writer's (vectorised) conversion against reference_bytes on awkward
 * values: 0 and -0, the maximum and beyond, infinities, NaN, negatives,
 * denormals, exact halves of a level and their float neighbours, then
 * random values; rows of 37 (not a multiple of the 8-value blocks), with
 * and without padding, an explicit scale and the grid's maximum. */
static void test_bytes_awkward(void)
{
    enum { NX = 37, NY = 5, NZ = 21, N = NX * NY * NZ };
    wisp_grid *g = NULL;
    CHECK_OK(ctx, wisp_grid_create(ctx, NX, NY, NZ, &g));
    if (!g)
        return;
    float *d = wisp_grid_data(g);
    unsigned char *want = malloc(6 + (size_t)N * 4);
    const int widths[3] = {8, 16, 32};
    for (int w = 0; w < 3; w++) {
        const int bits = widths[w];
        const double maxint = bits == 32 ? 4294967295.0 : (double)((1u << bits) - 1u);
        /* scale = maxint: k = 1, so the halves above are exact halves of a
         * level; 1: almost everything clips; 0: the grid's maximum, which
         * the writer picks (values above 1e5, infinities included, are
         * first set to 70000, else the maximum is +inf and every level 0). */
        const double scales[3] = {maxint, 1.0, 0.0};
        for (int si = 0; si < 3; si++) {
            fill_awkward(d, N, NX);
            if (scales[si] == 0.0)
                for (size_t i = 0; i < N; i++)
                    if (d[i] > 1e5f)
                        d[i] = 70000.0f;
            wisp_df3_options o;
            wisp_df3_options_default(&o);
            o.bits = bits;
            o.scale = scales[si];
            o.pad = si == 1 ? 2 : 0;
            CHECK_OK(ctx, wisp_grid_write_df3(g, path_in("awk.df3"), &o));
            size_t n;
            unsigned char *b = check_slurp(path_in("awk.df3"), &n);
            const size_t sx = NX + 2 * (size_t)o.pad, sy = NY + 2 * (size_t)o.pad,
                         sz = NZ + 2 * (size_t)o.pad, bytes = (size_t)bits / 8;
            CHECK(n == 6 + sx * sy * sz * bytes);
            if (!b || n != 6 + sx * sy * sz * bytes) {
                free(b);
                continue;
            }
            double scale = scales[si];
            if (scale == 0.0) {
                float m = 0.0f;
                for (size_t i = 0; i < N; i++)
                    if (d[i] > m)
                        m = d[i];
                scale = m > 0.0f ? (double)m : 1.0;
            }
            size_t bad = 0;
            for (size_t z = 0; z < sz; z++)
                for (size_t y = 0; y < sy; y++) {
                    const unsigned char *got = b + 6 + bytes * sx * (y + sy * z);
                    size_t p = (size_t)o.pad;
                    int inside = z >= p && z < p + NZ && y >= p && y < p + NY;
                    memset(want, 0, sx * bytes);
                    if (inside)
                        reference_bytes(d + NX * ((y - p) + NY * (z - p)), NX, bits, scale,
                                        want + p * bytes);
                    bad += memcmp(got, want, sx * bytes) != 0;
                }
            CHECK(bad == 0);
            free(b);
        }
    }
    free(want);
    wisp_grid_destroy(g);
}

static void test_round_trip(void)
{
    wisp_grid *g;
    const size_t nx = 7, ny = 5, nz = 3;
    CHECK_OK(ctx, wisp_grid_create(ctx, nx, ny, nz, &g));
    float *d = wisp_grid_data(g);
    uint32_t r = 99;
    for (size_t i = 0; i < nx * ny * nz; i++) {
        r = r * 1664525u + 1013904223u;
        d[i] = 2.0f * (float)(r >> 8) / 16777216.0f; /* in [0, 2) */
    }
    const int bits[3] = {8, 16, 32};
    for (int b = 0; b < 3; b++) {
        wisp_df3_options o;
        wisp_df3_options_default(&o);
        o.bits = bits[b];
        o.scale = 2.0;
        const char *p = path_in("rt.df3");
        CHECK_OK(ctx, wisp_grid_write_df3(g, p, &o));
        size_t n;
        unsigned char *raw = check_slurp(p, &n);
        CHECK(n == 6 + nx * ny * nz * (size_t)(bits[b] / 8));
        free(raw);
        wisp_grid *h = NULL;
        CHECK_OK(ctx, wisp_grid_read_df3(ctx, p, &h));
        if (!h)
            continue;
        size_t dims[3];
        wisp_grid_dims(h, dims);
        CHECK(dims[0] == nx && dims[1] == ny && dims[2] == nz);
        double lo[3], hi[3];
        wisp_grid_bounds(h, lo, hi);
        CHECK(lo[0] == 0 && lo[2] == 0 && hi[1] == 1 && hi[2] == 1);
        /* Read values are integer/max, so value * scale is within half a
         * step of the original (plus float rounding). */
        double step = 2.0 / (bits[b] == 32 ? 4294967295.0 : (double)((1u << bits[b]) - 1));
        double worst = 0;
        for (size_t i = 0; i < nx * ny * nz; i++) {
            double e = fabs(wisp_grid_data(h)[i] * 2.0 - d[i]);
            if (e > worst)
                worst = e;
        }
        CHECK(worst <= 0.5 * step + 4e-7);
        CHECK(worst > 0 || bits[b] == 32);
        wisp_grid_destroy(h);
    }
    wisp_grid_destroy(g);
}

static void test_size_rule(void)
{
    /* A 2x2x2 header followed by 8 (8-bit), 16 (16-bit) or 32 (32-bit)
     * bytes reads; 9 bytes (one trailing) or 7 (truncated) does not. */
    unsigned char b[6 + 33] = {0, 2, 0, 2, 0, 2};
    for (int i = 6; i < 6 + 33; i++)
        b[i] = (unsigned char)(i * 37);
    const size_t good[3] = {8, 16, 32};
    for (int k = 0; k < 3; k++) {
        spit(path_in("s.df3"), b, 6 + good[k]);
        wisp_grid *g = NULL;
        CHECK_OK(ctx, wisp_grid_read_df3(ctx, path_in("s.df3"), &g));
        if (g) {
            /* first voxel: bytes 6.. big-endian over the width */
            uint64_t q = 0, w = good[k] / 8;
            for (uint64_t i = 0; i < w; i++)
                q = q << 8 | b[6 + i];
            double max = w == 1 ? 255.0 : w == 2 ? 65535.0 : 4294967295.0;
            CHECK_NEAR(wisp_grid_data(g)[0], (double)q / max, 1e-7);
        }
        wisp_grid_destroy(g);
    }
    const size_t bad[4] = {9, 7, 17, 0};
    for (int k = 0; k < 4; k++) {
        spit(path_in("s.df3"), b, 6 + bad[k]);
        wisp_grid *g = (wisp_grid *)b;
        CHECK(wisp_grid_read_df3(ctx, path_in("s.df3"), &g) == WISP_STATUS_PARSE && g == NULL);
        const char *m = wisp_context_last_error(ctx);
        CHECK(strstr(m, "invalid density file size") && strstr(m, "s.df3") &&
              strstr(m, "2 x 2 x 2"));
    }
    /* Truncated header. */
    spit(path_in("h.df3"), b, 4);
    wisp_grid *g = NULL;
    CHECK(wisp_grid_read_df3(ctx, path_in("h.df3"), &g) == WISP_STATUS_PARSE);
    CHECK(strstr(wisp_context_last_error(ctx), "truncated df3 header"));
    /* A zero size: POV-Ray reads density 0; here an empty grid. */
    unsigned char z[6] = {0, 0, 0, 5, 0, 5};
    spit(path_in("z.df3"), z, 6);
    CHECK_OK(ctx, wisp_grid_read_df3(ctx, path_in("z.df3"), &g));
    size_t dims[3] = {9, 9, 9};
    wisp_grid_dims(g, dims);
    CHECK(dims[0] == 0 && dims[1] == 5 && dims[2] == 5);
    wisp_grid_destroy(g);
    /* A missing file names itself. */
    CHECK(wisp_grid_read_df3(ctx, path_in("none.df3"), &g) == WISP_STATUS_IO);
    CHECK(strstr(wisp_context_last_error(ctx), "none.df3"));
}

static void test_spiral(void)
{
    const char *p = "/usr/share/povray-3.7/include/spiral.df3";
    if (!exists(p)) {
        printf("SKIP spiral.df3: %s is absent (Debian package povray-includes)\n", p);
        return;
    }
    size_t n;
    unsigned char *raw = check_slurp(p, &n);
    CHECK(n == 6 + 50 * 50 * 5); /* 8-bit by the size rule */
    wisp_grid *g = NULL;
    CHECK_OK(ctx, wisp_grid_read_df3(ctx, p, &g));
    if (g && raw) {
        size_t dims[3];
        wisp_grid_dims(g, dims);
        CHECK(dims[0] == 50 && dims[1] == 50 && dims[2] == 5);
        int exact = 1;
        float max = 0;
        for (size_t i = 0; i < 50 * 50 * 5; i++) {
            float v = wisp_grid_data(g)[i];
            if (v != (float)(raw[6 + i] / 255.0))
                exact = 0;
            if (v > max)
                max = v;
        }
        CHECK(exact);
        CHECK(max > 0.5f && max <= 1.0f);
        /* The volume "grid" loads it and samples voxel (i,j,k) at its centre
         * with interpolate 0. */
        wisp_volume *v;
        CHECK_OK(ctx, wisp_volume_create(ctx, "grid", &v));
        CHECK_OK(ctx, wisp_volume_load_df3(v, p));
        CHECK_OK(ctx, wisp_volume_set_param(v, "interpolate", 0));
        CHECK_OK(ctx, wisp_volume_commit(v));
        /* default bounds [-1,1]^3: voxel centre x = -1 + (i + 0.5) 2/50 */
        int i = 20, j = 31, k = 2;
        float want = wisp_grid_data(g)[i + 50 * (j + 50 * k)];
        CHECK(wisp_volume_density(v, -1 + (i + 0.5) * 0.04, -1 + (j + 0.5) * 0.04,
                                  -1 + (k + 0.5) * 0.4, 0) == want);
        wisp_volume_destroy(v);
    }
    free(raw);
    wisp_grid_destroy(g);
}

static void test_failed_writes(void)
{
    wisp_grid *g;
    CHECK_OK(ctx, wisp_grid_create(ctx, 16, 16, 16, &g));
    for (size_t i = 0; i < 16 * 16 * 16; i++)
        wisp_grid_data(g)[i] = 0.5f;
    /* A folder that does not exist: an I/O error naming the path, no file. */
    const char *missing = path_in("no/such/folder/x.df3");
    CHECK(wisp_grid_write_df3(g, missing, NULL) == WISP_STATUS_IO);
    CHECK(strstr(wisp_context_last_error(ctx), "no/such/folder/x.df3"));
    CHECK(!exists(missing));

    /* A write that fails half-way (the file-size limit stands in for a full
     * disk: the 8 KiB file cannot grow past 1 KiB) keeps the old file intact
     * and leaves no temporary.  (Not /dev/full: as root, the temp-and-rename
     * would replace the device node.) */
    const char *old = path_in("old.df3");
    const unsigned char before[] = "previous contents";
    spit(old, before, sizeof before);
    struct rlimit saved, small;
    getrlimit(RLIMIT_FSIZE, &saved);
    small = saved;
    small.rlim_cur = 1024;
    void (*prev)(int) = signal(SIGXFSZ, SIG_IGN);
    CHECK(setrlimit(RLIMIT_FSIZE, &small) == 0);
    wisp_status s = wisp_grid_write_df3(g, old, NULL);
    setrlimit(RLIMIT_FSIZE, &saved);
    signal(SIGXFSZ, prev);
    CHECK(s == WISP_STATUS_IO);
    CHECK(strstr(wisp_context_last_error(ctx), "old.df3"));
    size_t n;
    unsigned char *after = check_slurp(old, &n);
    CHECK(n == sizeof before && memcmp(after, before, n) == 0);
    free(after);
    CHECK(leftover_temporaries() == 0);
    /* Without the limit the same write succeeds and replaces it. */
    CHECK_OK(ctx, wisp_grid_write_df3(g, old, NULL));
    after = check_slurp(old, &n);
    CHECK(n == 6 + 2 * 4096);
    free(after);

    /* Bad options and sizes that do not fit 16 bits: clear errors, no file. */
    wisp_df3_options o;
    wisp_df3_options_default(&o);
    o.bits = 12;
    CHECK(wisp_grid_write_df3(g, path_in("bits.df3"), &o) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "8, 16 or 32"));
    o.bits = 8;
    o.scale = -1;
    CHECK(wisp_grid_write_df3(g, path_in("bits.df3"), &o) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(!exists(path_in("bits.df3")));
    wisp_grid_destroy(g);
    CHECK_OK(ctx, wisp_grid_create(ctx, 65535, 1, 1, &g));
    wisp_df3_options_default(&o);
    CHECK_OK(ctx, wisp_grid_write_df3(g, path_in("wide.df3"), &o));
    o.pad = 1;
    CHECK(wisp_grid_write_df3(g, path_in("wider.df3"), &o) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strstr(wisp_context_last_error(ctx), "16-bit") &&
          strstr(wisp_context_last_error(ctx), "65537"));
    CHECK(!exists(path_in("wider.df3")));
    wisp_grid_destroy(g);
    CHECK(leftover_temporaries() == 0);
}

static void cleanup(void)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char p[512];
    while (d && (e = readdir(d))) {
        if (e->d_name[0] == '.')
            continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        unlink(p);
    }
    if (d)
        closedir(d);
    rmdir(dir);
}

int main(void)
{
    wisp_context_create(&ctx);
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    test_bytes();
    test_bytes_awkward();
    test_round_trip();
    test_size_rule();
    test_spiral();
    test_failed_writes();
    cleanup();
    wisp_context_destroy(ctx);
    return check_summary();
}
