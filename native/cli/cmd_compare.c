/* cmd_compare.c: wisp compare A B [--tolerance T] [--diff DIFF.png
 * [--amplify K]] [--side-by-side SBS.png] [--srgb|--linear]: compares two
 * images (PNG, EXR or PFM) and prints machine-readable "key: value" lines:
 *   width, height, mae_r/g/b, mae (mean over channels), max_error_r/g/b,
 *   max_error, rmse, within_tolerance (fraction of pixels whose every channel
 *   differs by at most the tolerance), tolerance.
 * PNG values are compared as stored, code / (2^bits - 1) (a 16-bit linear
 * PNG gives linear values; POV-Ray's +FN16 File_Gamma=1.0 renders too);
 * --srgb decodes sRGB first.  EXR and PFM are linear.  Exit 0 after a comparison,
 * 1 when the sizes differ, 2 on bad usage or unreadable files. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"

static int has_ext(const char *path, const char *ext)
{
    size_t n = strlen(path);
    return n > 4 && !strcasecmp(path + n - 4, ext);
}

static wisp_status read_any(wisp_context *ctx, const char *path, int srgb, wisp_image **out)
{
    if (has_ext(path, ".pfm"))
        return wisp_image_read_pfm(ctx, path, out);
    if (has_ext(path, ".exr"))
        return wisp_image_read_exr(ctx, path, out);
    return wisp_image_read_png(ctx, path, srgb != 0, out);
}

int cmd_compare(int argc, char **argv)
{
    const char *a_path = NULL, *b_path = NULL, *diff_path = NULL, *sbs_path = NULL;
    double tol = 0.01, amplify = 10.0;
    int srgb = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--tolerance") || !strcmp(a, "--amplify")) {
            double v;
            if (!val || !cli_parse_double(val, &v) || !(v >= 0) || !isfinite(v)) {
                cli_error("compare", "%s needs a number >= 0", a);
                return CLI_USAGE;
            }
            if (a[2] == 't')
                tol = v;
            else
                amplify = v;
            i++;
        } else if (!strcmp(a, "--diff") || !strcmp(a, "--side-by-side")) {
            if (!val) {
                cli_error("compare", "%s needs a file name", a);
                return CLI_USAGE;
            }
            if (a[2] == 'd')
                diff_path = val;
            else
                sbs_path = val;
            i++;
        } else if (!strcmp(a, "--srgb")) {
            srgb = 1;
        } else if (!strcmp(a, "--linear")) {
            srgb = 0;
        } else if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            fprintf(stdout, "usage: wisp compare A.(png|exr|pfm) B.(png|exr|pfm) [--tolerance 0.01]\n"
                            "                    [--diff DIFF.png [--amplify 10]] [--side-by-side SBS.png]\n"
                            "                    [--srgb | --linear]\n");
            return CLI_OK;
        } else if (a[0] == '-' && a[1]) {
            cli_error("compare", "unknown option %s", a);
            return CLI_USAGE;
        } else if (!a_path) {
            a_path = a;
        } else if (!b_path) {
            b_path = a;
        } else {
            cli_error("compare", "unexpected argument \"%s\" (two images only)", a);
            return CLI_USAGE;
        }
    }
    if (!a_path || !b_path) {
        cli_error("compare", "needs two images: wisp compare A.png B.png");
        return CLI_USAGE;
    }
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK)
        return CLI_FAIL;
    wisp_image *A = NULL, *B = NULL;
    wisp_status s = read_any(ctx, a_path, srgb, &A);
    if (s == WISP_STATUS_OK)
        s = read_any(ctx, b_path, srgb, &B);
    if (s != WISP_STATUS_OK) {
        cli_error("compare", "%s", wisp_context_last_error(ctx));
        wisp_image_destroy(A);
        wisp_context_destroy(ctx);
        return CLI_USAGE;
    }
    /* images are at most INT_MAX on a side (wisp_image_create) */
    int w = (int)wisp_image_width(A), h = (int)wisp_image_height(A);
    if ((size_t)w != wisp_image_width(B) || (size_t)h != wisp_image_height(B)) {
        cli_error("compare", "sizes differ: %s is %dx%d, %s is %zux%zu", a_path, w, h, b_path,
                  wisp_image_width(B), wisp_image_height(B));
        wisp_image_destroy(A);
        wisp_image_destroy(B);
        wisp_context_destroy(ctx);
        return CLI_FAIL;
    }
    const float *pa = wisp_image_pixels_const(A), *pb = wisp_image_pixels_const(B);
    size_t n = (size_t)w * (size_t)h;
    double sum[3] = {0, 0, 0}, mx[3] = {0, 0, 0}, sq = 0;
    size_t within = 0;
    for (size_t k = 0; k < n; k++) {
        int ok = 1;
        for (int c = 0; c < 3; c++) {
            double d = fabs((double)pa[3 * k + c] - (double)pb[3 * k + c]);
            if (d != d)
                d = INFINITY;
            sum[c] += d;
            sq += d * d;
            if (d > mx[c])
                mx[c] = d;
            if (d > tol)
                ok = 0;
        }
        within += (size_t)ok;
    }
    printf("width: %d\nheight: %d\n", w, h);
    const char rgb[3] = {'r', 'g', 'b'};
    for (int c = 0; c < 3; c++)
        printf("mae_%c: %.8g\n", rgb[c], sum[c] / (double)n);
    printf("mae: %.8g\n", (sum[0] + sum[1] + sum[2]) / (3.0 * (double)n));
    for (int c = 0; c < 3; c++)
        printf("max_error_%c: %.8g\n", rgb[c], mx[c]);
    printf("max_error: %.8g\n", fmax(mx[0], fmax(mx[1], mx[2])));
    printf("rmse: %.8g\n", sqrt(sq / (3.0 * (double)n)));
    printf("within_tolerance: %.8g\n", (double)within / (double)n);
    printf("tolerance: %.8g\n", tol);

    int rc = CLI_OK;
    if (diff_path || sbs_path) {
        wisp_image *D = NULL, *S = NULL;
        s = wisp_image_create(ctx, (size_t)w, (size_t)h, &D);
        if (s == WISP_STATUS_OK) {
            float *pd = wisp_image_pixels(D);
            for (size_t k = 0; k < 3 * n; k++)
                pd[k] = (float)(fabs((double)pa[k] - (double)pb[k]) * amplify);
            if (diff_path)
                s = wisp_image_write_png(D, diff_path, 8, !srgb);
        }
        if (s == WISP_STATUS_OK && sbs_path) {
            s = wisp_image_create(ctx, 3 * (size_t)w, (size_t)h, &S);
            if (s == WISP_STATUS_OK) {
                float *ps = wisp_image_pixels(S);
                const float *src[3] = {pa, pb, wisp_image_pixels_const(D)};
                for (int y = 0; y < h; y++)
                    for (int p = 0; p < 3; p++)
                        memcpy(ps + ((size_t)y * 3 * w + (size_t)p * w) * 3,
                               src[p] + (size_t)y * w * 3, (size_t)w * 3 * sizeof(float));
                s = wisp_image_write_png(S, sbs_path, 8, !srgb);
            }
        }
        if (s != WISP_STATUS_OK) {
            cli_error("compare", "%s", wisp_context_last_error(ctx));
            rc = CLI_FAIL;
        }
        wisp_image_destroy(D);
        wisp_image_destroy(S);
    }
    wisp_image_destroy(A);
    wisp_image_destroy(B);
    wisp_context_destroy(ctx);
    return rc;
}
