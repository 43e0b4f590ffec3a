/* test_steam.c: the gas model's Ebert steam (falloff 1, directionless veins,
 * dissipation above the base moved by the turbulence), with figure 3.3's
 * steam parameters and bounds (examples/fig3_3_cocoa_steam.json), against
 * the shape Ebert's steam_slab1 describes:
 * - radially symmetric about the column's axis: the mean density on a ring
 *   towards the box's faces equals that towards its corners within 3
 *   standard errors over 32 seeds (measured -0.105, +0.083, +0.060 of the
 *   ring's mean, 2.0, 1.2 and 1.1 standard errors, at 0.3, 0.6, 0.85 of the
 *   radius), where the box falloff at 0.85 m differs by -1.04 (8.9 standard
 *   errors);
 * - no vertical seam: the projected density, averaged over height, has no
 *   narrow line in x (a second difference over 0.05 m) beyond 3 times the
 *   same measure of its noise: over 16 seeds line 0.0087 against noise
 *   0.0078 (the noise: half the difference of two sets of 8 seeds); for the
 *   figure's seed 4, 0.038 against 0.043 (the noise: half the difference of
 *   the lower and upper halves of the column, which a seam through every
 *   height would leave alike).  The old figure's box falloff with directed
 *   veins measures 0.38 against 0.21 for seed 4, printed for comparison;
 * - the width (density-weighted RMS radius of a horizontal slice, 8 seeds)
 *   grows with height, 0.32, 0.37, 0.44, 0.54 m at 0.3, 0.5, 0.7, 0.9 of the
 *   height, and the slice's total density falls, 0.161, 0.144, 0.076, 0.008.
 * The numbers are printed as they are measured. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "wisp/wisp.h"

static wisp_context *ctx;
static const double PI = 3.14159265358979323846;

/* Figure 3.3's steam (or, box != 0, the same with the box falloff and
 * directed veins of the old figure), seed s. */
static wisp_volume *steam(uint32_t seed, int box)
{
    wisp_volume *v = NULL;
    CHECK_OK(ctx, wisp_volume_create(ctx, "gas", &v));
    const double lo[3] = {-1.0, -1.0, 0.3}, hi[3] = {1.0, 1.0, 3.3};
    CHECK_OK(ctx, wisp_volume_set_bounds(v, lo, hi, WISP_BOUNDS_BOX));
    const char *names[] = {"seed", "density", "frequency", "octaves", "power", "base_width",
                           "edge_falloff", "edge_noise", "rise_dissipation", "rise_start",
                           "rise_noise"};
    const double values[] = {seed, 30, 0.9, 6, 3.5, 0.4, 0.5, 1.0, 1.0, 0.05, 0.3};
    for (int i = 0; i < 11; i++)
        CHECK_OK(ctx, wisp_volume_set_param(v, names[i], values[i]));
    if (box) {
        CHECK_OK(ctx, wisp_volume_set_param(v, "vein_amplitude", 2.0));
    } else {
        CHECK_OK(ctx, wisp_volume_set_param(v, "falloff", 1));
        CHECK_OK(ctx, wisp_volume_set_param(v, "veins", 1));
    }
    CHECK_OK(ctx, wisp_volume_commit(v));
    return v;
}

enum { SEEDS = 32 };
static const double Z0 = 0.3, ZH = 3.0; /* bounds' bottom and height */

/* Per seed, (mean towards the faces - mean towards the corners) / ring mean
 * on rings of radius rho R(h) (the box falloff: rho) at eight heights h, sectors 20 degrees wide
 * about 0, 90, 180, 270 and 45, 135, 225, 315 degrees.  Returns the mean
 * over the seeds; *se gets its standard error. */
static double ring_anisotropy(int box, double rho, double *se)
{
    double a[SEEDS], mean = 0.0;
    for (int k = 0; k < SEEDS; k++) {
        wisp_volume *v = steam((uint32_t)(k + 1), box);
        double face = 0, corner = 0, all = 0;
        for (int hz = 1; hz <= 8; hz++) {
            const double h = 0.1 * hz, z = Z0 + h * ZH;
            /* rho R(h) (R_top = 1) for the column; for the box rho itself */
            const double r = box ? rho : rho * (0.4 + 0.6 * h);
            for (int j = 0; j < 72; j++) {
                const double th = (j + 0.5) * (PI / 36.0);
                const double d = wisp_volume_density(v, r * cos(th), r * sin(th), z, 0.0);
                const double deg = fmod((j + 0.5) * 5.0, 90.0);
                if (deg < 10.0 || deg > 80.0)
                    face += d;
                else if (fabs(deg - 45.0) < 10.0)
                    corner += d;
                all += d;
            }
        }
        /* both sectors hold 8 x 4 x 4 = 128 samples of the 8 x 72 = 576 */
        a[k] = all > 0 ? (face - corner) / 128.0 / (all / 576.0) : 0.0;
        mean += a[k] / SEEDS;
        wisp_volume_destroy(v);
    }
    double var = 0.0;
    for (int k = 0; k < SEEDS; k++)
        var += (a[k] - mean) * (a[k] - mean) / (SEEDS - 1);
    *se = sqrt(var / SEEDS);
    return mean;
}

static void check_rings(void)
{
    const double rho[] = {0.3, 0.6, 0.85};
    for (int i = 0; i < 3; i++) {
        double se, se_box;
        const double a = ring_anisotropy(0, rho[i], &se);
        const double b = ring_anisotropy(1, rho[i], &se_box);
        printf("ring at %.2f R: faces - corners = %+.4f (se %.4f) axis falloff, %+.4f (se %.4f) "
               "box falloff\n", rho[i], a, se, b, se_box);
        CHECK(fabs(a) < 3.0 * se + 1e-9);
        if (rho[i] > 0.8)
            CHECK(b < -3.0 * se_box); /* the box's faces are nearer than its corners */
    }
}

enum { NX = 81, NY = 61, NZ = 32 };

/* Projected density along y, averaged over the heights [z0, z1) (fractions
 * of the bounds' height) and over the seeds [k0, k1): m[i] at
 * x = -1 + 2 i / (NX - 1). */
static void projected_z(int box, int k0, int k1, double z0, double z1, double m[NX])
{
    for (int i = 0; i < NX; i++)
        m[i] = 0.0;
    for (int k = k0; k < k1; k++) {
        wisp_volume *v = steam((uint32_t)(k + 1), box);
        for (int iz = 0; iz < NZ; iz++) {
            const double z = Z0 + (z0 + (z1 - z0) * (iz + 0.5) / NZ) * ZH;
            for (int i = 0; i < NX; i++) {
                const double x = -1.0 + 2.0 * i / (NX - 1);
                double sum = 0.0;
                for (int j = 0; j < NY; j++)
                    sum += wisp_volume_density(v, x, -1.0 + 2.0 * (j + 0.5) / NY, z, 0.0);
                m[i] += sum * (2.0 / NY) / (NZ * (k1 - k0));
            }
        }
        wisp_volume_destroy(v);
    }
}

static void projected(int box, int k0, int k1, double m[NX])
{
    projected_z(box, k0, k1, 0.1, 0.9, m);
}

/* Largest |m[i] - (m[i - 2] + m[i + 2]) / 2|: a line 0.05 m wide or so. */
static double line_strength(const double m[NX])
{
    double worst = 0.0;
    for (int i = 2; i + 2 < NX; i++)
        worst = fmax(worst, fabs(m[i] - 0.5 * (m[i - 2] + m[i + 2])));
    return worst;
}

static void check_no_seam(void)
{
    double a[NX], b[NX], half[NX], peak = 0.0;
    projected(0, 0, 8, a);
    projected(0, 8, 16, b);
    for (int i = 0; i < NX; i++) {
        half[i] = 0.5 * (a[i] - b[i]); /* the noise of the mean of all seeds */
        a[i] = 0.5 * (a[i] + b[i]);
        peak = fmax(peak, a[i]);
    }
    const double line = line_strength(a), noise = line_strength(half);
    printf("projected column: line %.4f, noise %.4f, peak %.3f\n", line, noise, peak);
    CHECK(line < 3.0 * noise + 0.002 * peak);
    /* The box falloff with directed veins, for comparison. */
    projected(1, 0, 8, a);
    projected(1, 8, 16, b);
    for (int i = 0; i < NX; i++) {
        half[i] = 0.5 * (a[i] - b[i]);
        a[i] = 0.5 * (a[i] + b[i]);
    }
    printf("box falloff, directed veins: line %.4f, noise %.4f\n", line_strength(a),
           line_strength(half));
    /* The figure's own seed: a seam runs through every height, so it shows
     * in both halves of the column's height alike; the noise is their
     * difference. */
    for (int box = 0; box < 2; box++) {
        projected_z(box, 3, 4, 0.1, 0.5, a);
        projected_z(box, 3, 4, 0.5, 0.9, b);
        double top = 0.0;
        for (int i = 0; i < NX; i++) {
            half[i] = 0.5 * (a[i] - b[i]);
            a[i] = 0.5 * (a[i] + b[i]);
            top = fmax(top, a[i]);
        }
        const double l1 = line_strength(a), n1 = line_strength(half);
        printf("seed 4, %s: line %.4f, noise %.4f, peak %.3f\n",
               box ? "box falloff, directed veins" : "Ebert's steam", l1, n1, top);
        if (!box)
            CHECK(l1 < 3.0 * n1 + 0.002 * top);
    }
}

/* Width and total density of horizontal slices at heights h. */
static void check_width_and_total(void)
{
    const double hs[] = {0.3, 0.5, 0.7, 0.9};
    double width[4] = {0}, total[4] = {0};
    for (int k = 0; k < 8; k++) {
        wisp_volume *v = steam((uint32_t)(k + 1), 0);
        for (int l = 0; l < 4; l++) {
            double w = 0.0, m = 0.0;
            for (int i = 0; i < 61; i++)
                for (int j = 0; j < 61; j++) {
                    const double x = -1.0 + (i + 0.5) / 30.5, y = -1.0 + (j + 0.5) / 30.5;
                    const double d = wisp_volume_density(v, x, y, Z0 + hs[l] * ZH, 0.0);
                    m += d;
                    w += d * (x * x + y * y);
                }
            total[l] += m * (2.0 / 61) * (2.0 / 61) / 8;
            width[l] += sqrt(w / m) / 8;
        }
        wisp_volume_destroy(v);
    }
    for (int l = 0; l < 4; l++)
        printf("slice at %.2f of the height: RMS radius %.3f m, total %.3f /m\n", hs[l], width[l],
               total[l]);
    for (int l = 0; l + 1 < 4; l++) {
        CHECK(width[l + 1] > width[l]);
        CHECK(total[l + 1] < total[l]);
    }
}

/* The batch path gives the single-point bits for Ebert's steam too. */
static void check_batch(void)
{
    wisp_volume *v = steam(4, 0);
    enum { N = 500 };
    float x[N], y[N], z[N], out[N];
    for (int i = 0; i < N; i++) {
        x[i] = -1.1f + 2.2f * (float)((i * 37) % N) / N;
        y[i] = -1.1f + 2.2f * (float)((i * 91) % N) / N;
        z[i] = 0.2f + 3.2f * (float)i / N;
    }
    wisp_volume_density_batch(v, N, x, y, z, 0.7f, out);
    int same = 1, nonzero = 0;
    for (int i = 0; i < N; i++) {
        same &= out[i] == wisp_volume_density(v, x[i], y[i], z[i], 0.7);
        nonzero += out[i] > 0.0f;
    }
    CHECK(same && nonzero > 50);
    wisp_volume_destroy(v);
}

int main(void)
{
    CHECK(wisp_context_create(&ctx) == WISP_STATUS_OK);
    check_batch();
    check_rings();
    check_no_seam();
    check_width_and_total();
    wisp_context_destroy(ctx);
    return check_summary();
}
