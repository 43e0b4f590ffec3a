/* test_texture2d.c: the checker against its closed form, Gardner's clouds
 * for determinism, colour range, seed effect and monotone coverage; the
 * Peachey form's covered fraction against its coverage. */
#include <string.h>

#include "check.h"
#include "texture2d.h"

static const float C1[3] = {0.9f, 0.1f, 0.2f}, C2[3] = {0.05f, 0.3f, 0.7f};

static int is_c(const float o[3], const float c[3])
{
    return o[0] == c[0] && o[1] == c[1] && o[2] == c[2];
}

static void check_checker(void)
{
    float o[3];
    /* n = 8: cell (0,0) is c1, (1,0) c2, (1,1) c1. */
    wisp_texture_checker(0.01f, 0.01f, 8.0f, C1, C2, o);
    CHECK(is_c(o, C1));
    wisp_texture_checker(0.2f, 0.01f, 8.0f, C1, C2, o); /* floor(1.6) = 1 */
    CHECK(is_c(o, C2));
    wisp_texture_checker(0.2f, 0.2f, 8.0f, C1, C2, o);
    CHECK(is_c(o, C1));
    wisp_texture_checker(0.99f, 0.01f, 8.0f, C1, C2, o); /* floor(7.92) = 7: odd */
    CHECK(is_c(o, C2));
    /* Negative coordinates continue the pattern (floor, not truncation):
     * floor(-0.8) = -1, odd. */
    wisp_texture_checker(-0.1f, 0.01f, 8.0f, C1, C2, o);
    CHECK(is_c(o, C2));
    wisp_texture_checker(-0.1f, -0.1f, 8.0f, C1, C2, o);
    CHECK(is_c(o, C1));
    /* Exhaustive against the closed form at cell centres, n = 5. */
    int ok = 1;
    for (int i = -7; i < 12; i++)
        for (int j = -7; j < 12; j++) {
            float s = (i + 0.5f) / 5.0f, t = (j + 0.5f) / 5.0f;
            wisp_texture_checker(s, t, 5.0f, C1, C2, o);
            int even = ((i + j) % 2 + 2) % 2 == 0;
            ok &= is_c(o, even ? C1 : C2);
        }
    CHECK(ok);
    /* Fraction of c1 over a fine sampling of the unit square: 1/2 for even n. */
    int n1 = 0, total = 0;
    for (int i = 0; i < 400; i++)
        for (int j = 0; j < 400; j++) {
            wisp_texture_checker((i + 0.5f) / 400.0f, (j + 0.5f) / 400.0f, 4.0f, C1, C2, o);
            n1 += is_c(o, C1);
            total++;
        }
    CHECK_NEAR((double)n1 / total, 0.5, 1e-12);
}

/* Mean cloud fraction over a 128^2 sampling of the unit square: the blue
 * channel's position between sky and cloud. */
static double cloud_fraction(const wisp_gardner_desc *d)
{
    double sum = 0.0;
    for (int i = 0; i < 128; i++)
        for (int j = 0; j < 128; j++) {
            float o[3];
            wisp_texture_gardner(d, (i + 0.5f) / 128.0f, (j + 0.5f) / 128.0f, o);
            sum += (o[0] - d->sky[0]) / (d->cloud[0] - d->sky[0]);
        }
    return sum / (128.0 * 128.0);
}

static void check_gardner(void)
{
    wisp_gardner_desc d;
    wisp_gardner_desc_default(&d);
    /* The documented defaults. */
    CHECK(d.seed == 0 && d.terms == 7 && d.frequency == 2.0f && d.coverage == 0.5f &&
          d.sharpness == 0.4f);
    CHECK(d.sky[0] == 0.32f && d.sky[1] == 0.52f && d.sky[2] == 0.86f);
    CHECK(d.cloud[0] == 1.0f && d.cloud[1] == 1.0f && d.cloud[2] == 1.0f);

    /* Deterministic, in the colour range sky..cloud per channel, and the
     * colour lies on the segment sky -> cloud (one blend factor). */
    int det = 1, range = 1, on_line = 1, has_sky = 0, has_cloud = 0;
    for (int i = 0; i < 5000; i++) {
        float s = (float)(i % 71) / 71.0f * 3.0f - 1.0f, t = (float)(i / 71) / 71.0f * 3.0f - 1.0f;
        float a[3], b[3];
        wisp_texture_gardner(&d, s, t, a);
        wisp_texture_gardner(&d, s, t, b);
        det &= memcmp(a, b, sizeof a) == 0;
        float f[3];
        for (int k = 0; k < 3; k++) {
            float lo = fminf(d.sky[k], d.cloud[k]), hi = fmaxf(d.sky[k], d.cloud[k]);
            range &= a[k] >= lo - 1e-6f && a[k] <= hi + 1e-6f;
            f[k] = (a[k] - d.sky[k]) / (d.cloud[k] - d.sky[k]);
        }
        on_line &= fabsf(f[0] - f[1]) < 1e-5f && fabsf(f[0] - f[2]) < 1e-5f;
        has_sky |= f[0] < 0.01f;
        has_cloud |= f[0] > 0.99f;
    }
    CHECK(det);
    CHECK(range);
    CHECK(on_line);
    CHECK(has_sky);   /* default coverage: some clear sky ... */
    CHECK(has_cloud); /* ... and some solid cloud */

    /* Coverage: 0 is all sky, 1 all cloud, and the mean cloud fraction
     * rises with coverage and tracks it (the threshold follows the field's
     * measured quantiles; within 0.08). */
    double prev = -1.0;
    int monotone = 1;
    for (int c = 0; c <= 10; c++) {
        d.coverage = c / 10.0f;
        double fr = cloud_fraction(&d);
        if (c == 0)
            CHECK(fr == 0.0);
        if (c == 10)
            CHECK_NEAR(fr, 1.0, 1e-6);
        CHECK_NEAR(fr, d.coverage, 0.08);
        monotone &= fr > prev;
        prev = fr;
    }
    CHECK(monotone);

    /* The seed changes the pattern, the same seed repeats it. */
    wisp_gardner_desc_default(&d);
    wisp_gardner_desc e = d;
    e.seed = 12345;
    int differ = 0;
    for (int i = 0; i < 400; i++) {
        float a[3], b[3];
        float s = (i % 20) / 20.0f, t = (i / 20) / 20.0f;
        wisp_texture_gardner(&d, s, t, a);
        wisp_texture_gardner(&e, s, t, b);
        differ += a[0] != b[0];
    }
    CHECK(differ > 100);

    /* Sharpness: a sharper edge leaves fewer half-cloud pixels. */
    wisp_gardner_desc_default(&d);
    int soft_mid = 0, sharp_mid = 0;
    for (int i = 0; i < 128 * 128; i++) {
        float s = (i % 128) / 128.0f, t = (i / 128) / 128.0f, o[3];
        d.sharpness = 0.0f;
        wisp_texture_gardner(&d, s, t, o);
        float f = (o[0] - d.sky[0]) / (d.cloud[0] - d.sky[0]);
        soft_mid += f > 0.1f && f < 0.9f;
        d.sharpness = 1.0f;
        wisp_texture_gardner(&d, s, t, o);
        f = (o[0] - d.sky[0]) / (d.cloud[0] - d.sky[0]);
        sharp_mid += f > 0.1f && f < 0.9f;
    }
    CHECK(sharp_mid * 3 < soft_mid);

    /* Period 2 / frequency in s and t (every f_i is a multiple of the base
     * frequency, the phase shifts sin(pi f_i .) have period 2 / f_i). */
    wisp_gardner_desc_default(&d);
    d.frequency = 2.5f;
    double worst = 0.0;
    for (int i = 0; i < 300; i++) {
        float s = (i % 17) / 17.0f, t = (i / 17) / 17.0f, a[3], b[3], c[3];
        wisp_texture_gardner(&d, s, t, a);
        wisp_texture_gardner(&d, s + 0.8f, t, b);
        wisp_texture_gardner(&d, s, t - 0.8f, c);
        worst = fmax(worst, fmax(fabs(a[0] - b[0]), fabs(a[0] - c[0])));
    }
    printf("gardner: period error %.3g\n", worst);
    CHECK(worst < 1e-4); /* float sin of arguments up to ~2 pi 160 */

    /* Out-of-range fields are clamped, not trusted: finite output. */
    wisp_gardner_desc_default(&d);
    d.terms = 99;
    d.coverage = NAN;
    float o[3];
    wisp_texture_gardner(&d, 0.3f, INFINITY, o);
    CHECK(isfinite(o[0]) && isfinite(o[1]) && isfinite(o[2]));
    wisp_texture_gardner(NULL, 0.3f, 0.4f, o); /* NULL: the defaults */
    CHECK(isfinite(o[0]));
}

/* The Peachey form over a wide sky (s, t in [-40, 40] at frequency 1: 80
 * periods of the first term, 200^2 points), for few and many terms and two
 * seeds.  Its covered fraction, the share of the sky that is more cloud than
 * sky (cloud fraction c > 1/2, where the field exceeds its measured quantile
 * Q(1 - coverage)), is within 0.03 of coverage over 0.1-0.9 (measured worst
 * 0.0039).  The mean of c carries the soft edge's asymmetry too: within 0.05
 * (measured worst 0.038, at coverage 0.9, where the edge reaches into the
 * field's skewed low end). */
static void check_peachey_coverage(void)
{
    wisp_gardner_desc d;
    wisp_gardner_desc_default(&d);
    d.form = WISP_GARDNER_PEACHEY;
    d.frequency = 1.0f;
    const int terms[] = {3, 5, 8, 12};
    const uint32_t seeds[] = {5, 77};
    double worst = 0.0, worst_mean = 0.0;
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 2; b++)
            for (int c = 1; c <= 9; c++) {
                d.terms = terms[a];
                d.seed = seeds[b];
                d.coverage = c / 10.0f;
                double sum = 0.0, covered = 0.0;
                for (int i = 0; i < 200; i++)
                    for (int j = 0; j < 200; j++) {
                        float o[3];
                        wisp_texture_gardner(&d, (i + 0.5f) * 0.4f - 40.0f, (j + 0.5f) * 0.4f - 40.0f, o);
                        double f = (o[0] - d.sky[0]) / (d.cloud[0] - d.sky[0]);
                        sum += f;
                        covered += f > 0.5;
                    }
                worst = fmax(worst, fabs(covered / 40000.0 - d.coverage));
                worst_mean = fmax(worst_mean, fabs(sum / 40000.0 - d.coverage));
                CHECK_NEAR(covered / 40000.0, d.coverage, 0.03);
                CHECK_NEAR(sum / 40000.0, d.coverage, 0.05);
            }
    printf("peachey: covered fraction within %.4f of coverage, mean cloud fraction within %.4f\n",
           worst, worst_mean);
    /* Not periodic: moved by the periodic form's period 2/f, or by the first
     * term's 1/f, the pattern differs at most points of a half-covered sky. */
    d.coverage = 0.5f;
    d.terms = 7;
    int moved2 = 0, moved1 = 0;
    for (int i = 0; i < 400; i++) {
        float s = (i % 20) * 0.37f, t = (i / 20) * 0.41f, a[3], b[3], e[3];
        wisp_texture_gardner(&d, s, t, a);
        wisp_texture_gardner(&d, s + 2.0f, t, b);
        wisp_texture_gardner(&d, s + 1.0f, t, e);
        moved2 += fabsf(a[0] - b[0]) > 0.02f;
        moved1 += fabsf(a[0] - e[0]) > 0.02f;
    }
    printf("peachey: %d and %d of 400 points differ when moved by 2/f and 1/f\n", moved2, moved1);
    CHECK(moved2 > 200 && moved1 > 200);
}

int main(void)
{
    check_checker();
    check_gardner();
    check_peachey_coverage();
    return check_summary();
}
