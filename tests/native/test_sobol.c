/* test_sobol.c: the Owen-scrambled Sobol' points (sobol.h) against the
 * properties that make them worth using and safe to use, and the streams'
 * given values (rng_give):
 *   - the unscrambled points are the (t, m, s)-nets Sobol's construction
 *     guarantees: each dimension a (0, 1)-sequence, dimensions 0 and 1 a
 *     (0, 2)-sequence (every aligned block of 2^m points puts exactly one
 *     point in each of the 2^m boxes of every shape 2^-a x 2^-(m-a));
 *   - the scrambled points keep those nets for any key (index shuffle and
 *     coordinate scramble are nested uniform scrambles);
 *   - a point is uniform over [0, 1)^4 across keys, with its coordinates
 *     independent (chi-square over the 4^4 boxes of the top two digits):
 *     what keeps the path integrator unbiased; a scramble that left the
 *     first digit alone would put all four coordinates in the same half;
 *   - points of different groups of one pixel are independent (pairs of
 *     first coordinates, chi-square over 16 x 16 boxes). */
#include <math.h>
#include <string.h>

#include "check.h"
#include "march_path.h"
#include "rng.h"
#include "sobol.h"

/* Whether points 0 .. 2^m - 1 of coordinate pair (x, y) put exactly one
 * point in every box 2^-a x 2^-(m-a), for every a. */
static int net2(const uint32_t *x, const uint32_t *y, int m)
{
    static int count[1 << 12];
    for (int a = 0; a <= m; a++) {
        int b = m - a, n = 1 << m;
        memset(count, 0, sizeof(int) * (size_t)n);
        for (int i = 0; i < n; i++) {
            uint32_t cx = a ? x[i] >> (32 - a) : 0, cy = b ? y[i] >> (32 - b) : 0;
            count[(cx << b) | cy]++;
        }
        for (int c = 0; c < n; c++)
            if (count[c] != 1)
                return 0;
    }
    return 1;
}

/* Whether points 0 .. 2^m - 1 of x put one point in each interval 2^-m. */
static int net1(const uint32_t *x, int m)
{
    static int count[1 << 12];
    int n = 1 << m;
    memset(count, 0, sizeof(int) * (size_t)n);
    for (int i = 0; i < n; i++)
        count[m ? x[i] >> (32 - m) : 0]++;
    for (int c = 0; c < n; c++)
        if (count[c] != 1)
            return 0;
    return 1;
}

/* The chi-square statistic's bound for dof degrees of freedom at a
 * one-sided probability of about 1e-6 (Wilson and Hilferty 1931, z 4.75). */
static double chi2_bound(double dof)
{
    double z = 4.75, h = 2.0 / (9.0 * dof);
    return dof * pow(1.0 - h + z * sqrt(h), 3.0);
}

#define M 12
static uint32_t pts[SOBOL_DIMS][1 << M];

static void nets(const char *what, uint32_t key, int scrambled)
{
    for (int i = 0; i < (1 << M); i++) {
        uint32_t u[SOBOL_DIMS];
        if (scrambled)
            sobol_owen4((uint32_t)i, key, SOBOL_DIMS, u);
        for (int d = 0; d < SOBOL_DIMS; d++)
            pts[d][i] = scrambled ? u[d] : sobol_plain((uint32_t)i, d);
    }
    int ok1 = 1, ok2 = 1;
    for (int m = 0; m <= M; m++) {
        for (int d = 0; d < SOBOL_DIMS; d++)
            ok1 &= net1(pts[d], m);
        ok2 &= net2(pts[0], pts[1], m);
    }
    printf("%s (key %08x): (0,1)-sequence in each dimension %s, (0,2)-sequence in 0 and 1 %s, up to 2^%d points\n",
           what, key, ok1 ? "yes" : "NO", ok2 ? "yes" : "NO", M);
    CHECK(ok1);
    CHECK(ok2);
}

int main(void)
{
    nets("plain", 0, 0);
    for (uint32_t k = 0; k < 4; k++)
        nets("scrambled", (uint32_t)rng_mix64(k + 1), 1);
    /* unscrambled point 0 is the origin: the scramble must move it */
    CHECK(sobol_plain(0, 0) == 0 && sobol_plain(0, 3) == 0);

    /* one point across keys: uniform and independent coordinates */
    const int K = 1 << 15;
    static int box[256];
    const uint32_t idx[3] = {0, 1, 37};
    for (int t = 0; t < 3; t++) {
        memset(box, 0, sizeof box);
        for (int k = 0; k < K; k++) {
            uint32_t u[SOBOL_DIMS];
            sobol_owen4(idx[t], (uint32_t)rng_mix64((uint64_t)k * 7919u + 11u), SOBOL_DIMS, u);
            int c = 0;
            for (int d = 0; d < SOBOL_DIMS; d++)
                c = c * 4 + (int)(u[d] >> 30);
            box[c]++;
        }
        double e = K / 256.0, chi = 0.0;
        for (int c = 0; c < 256; c++)
            chi += (box[c] - e) * (box[c] - e) / e;
        printf("point %u over %d keys, 4^4 boxes of the top two digits: chi-square %.1f (255 dof, bound %.1f)\n",
               idx[t], K, chi, chi2_bound(255));
        CHECK(chi < chi2_bound(255));
    }

    /* groups of one pixel: the first coordinates of groups 0 and 1 (a pixel
     * position and a first phase direction), and 1 and 2, independent */
    for (int g = 0; g < 2; g++) {
        memset(box, 0, sizeof box);
        for (int k = 0; k < K; k++) {
            path_ld ld = {(uint32_t)(k & 63), (uint32_t)rng_mix64((uint64_t)k + 99u), -1, {0}};
            uint32_t a = sobol_owen(ld.index, 0, path_ld_key(&ld, g));
            uint32_t b = sobol_owen(ld.index, 0, path_ld_key(&ld, g + 1));
            box[(a >> 28) * 16 + (b >> 28)]++;
        }
        double e = K / 256.0, chi = 0.0;
        for (int c = 0; c < 256; c++)
            chi += (box[c] - e) * (box[c] - e) / e;
        printf("groups %d and %d, 16 x 16 boxes: chi-square %.1f (255 dof, bound %.1f)\n", g, g + 1, chi,
               chi2_bound(255));
        CHECK(chi < chi2_bound(255));
    }

    /* a stream hands out its given values first, then goes on as before */
    rng_stream a = rng_stream_at(3, 4, 5, 6, 7), b = a;
    const uint32_t given[3] = {11u, 22u, 0xffffff00u};
    rng_give(&a, given, 3);
    CHECK(rng_u32(&a) == 11u);
    CHECK(rng_u32(&a) == 22u);
    CHECK(rng_01(&a) == (float)(0xffffff00u >> 8) * 0x1p-24f);
    int same = 1;
    for (int i = 0; i < 100; i++)
        same &= rng_u32(&a) == rng_u32(&b);
    CHECK(same);
    return check_summary();
}
