/* fuzz_make_seeds.c: writes the seed corpora of fuzz_pfm, fuzz_png,
 * fuzz_vdb and fuzz_weather: small valid files made by wisp's own writers,
 * plus the PNG layouts wisp reads but does not write (grey at 1, 2, 4, 8
 * and 16 bits, grey + alpha, palette with transparency, RGBA, interlaced),
 * made with libpng, a grey big-endian PFM, and grey weather maps (coverage
 * codes below and across a layer's threshold, one map larger than
 * fuzz_weather's 4096-texel type-map limit).
 *
 *   fuzz_make_seeds DIR    writes DIR/pfm/, DIR/png/, DIR/vdb/, DIR/weather/
 *                          (the folders must exist; the .vdb seeds need the
 *                          OpenVDB module)
 *
 * The files are checked in under tests/fuzz/seeds/ (read by the runs and
 * replays beside the minimised corpus/, never minimised themselves); run
 * this again (build/tests/fuzz/fuzz_make_seeds tests/fuzz/seeds) when a
 * writer changes. */
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <wisp/wisp.h>

static char out_dir[3000];

static const char *path_of(const char *sub, const char *name)
{
    static char p[4096];
    snprintf(p, sizeof p, "%s/%s/%s", out_dir, sub, name);
    return p;
}

static void check(wisp_context *ctx, wisp_status s, const char *what)
{
    if (s != WISP_STATUS_OK) {
        fprintf(stderr, "fuzz_make_seeds: %s: %s\n", what, wisp_context_last_error(ctx));
        exit(1);
    }
}

/* An image whose pixels are a ramp, so no two channels are alike. */
static wisp_image *ramp(wisp_context *ctx, int w, int h)
{
    wisp_image *im = NULL;
    check(ctx, wisp_image_create(ctx, w, h, &im), "image");
    float *p = wisp_image_pixels(im);
    for (int i = 0; i < w * h * 3; i++)
        p[i] = (float)i / (float)(w * h * 3);
    return im;
}

/* A w x h PNG of libpng's colour type and bit depth, values a ramp. */
static void write_png_layout(const char *name, int w, int h, int type, int depth, int interlace)
{
    FILE *f = fopen(path_of("png", name), "wb");
    if (!f) {
        perror(name);
        exit(1);
    }
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png))) {
        fprintf(stderr, "fuzz_make_seeds: libpng failed on %s\n", name);
        exit(1);
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, depth, type, interlace,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (type == PNG_COLOR_TYPE_PALETTE) {
        png_color pal[4] = {{0, 0, 0}, {255, 0, 0}, {0, 255, 0}, {40, 80, 250}};
        png_set_PLTE(png, info, pal, 4);
        png_byte alpha[2] = {0, 128};
        png_set_tRNS(png, info, alpha, 2, NULL);
    }
    png_write_info(png, info);
    int channels = type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_PALETTE ? 1
                   : type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
                   : type == PNG_COLOR_TYPE_RGB ? 3 : 4;
    size_t rowbytes = ((size_t)w * (size_t)channels * (size_t)depth + 7) / 8;
    png_bytep *rows = calloc((size_t)h, sizeof *rows);
    unsigned max = (1u << depth) - 1, k = 0;
    for (int y = 0; y < h; y++) {
        rows[y] = calloc(rowbytes, 1);
        for (size_t s = 0; s < (size_t)w * (size_t)channels; s++, k++) {
            unsigned v = type == PNG_COLOR_TYPE_PALETTE ? k % 4 : (k * 37u) % (max + 1);
            if (depth == 16) {
                rows[y][2 * s] = (png_byte)(v >> 8);
                rows[y][2 * s + 1] = (png_byte)v;
            } else if (depth == 8) {
                rows[y][s] = (png_byte)v;
            } else {
                size_t bit = s * (size_t)depth;
                rows[y][bit / 8] |= (png_byte)(v << (8 - depth - bit % 8));
            }
        }
    }
    png_write_image(png, rows);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    for (int y = 0; y < h; y++)
        free(rows[y]);
    free(rows);
    fclose(f);
}

/* A grey PFM ("Pf"), big-endian (positive scale), 3 x 2. */
static void write_grey_pfm(void)
{
    FILE *f = fopen(path_of("pfm", "grey_be_3x2.pfm"), "wb");
    if (!f) {
        perror("grey pfm");
        exit(1);
    }
    fprintf(f, "Pf\n3 2\n1.0\n");
    for (int i = 0; i < 6; i++) {
        float v = 0.25f * (float)i;
        unsigned char b[4];
        unsigned u;
        memcpy(&u, &v, 4);
        b[0] = (unsigned char)(u >> 24), b[1] = (unsigned char)(u >> 16);
        b[2] = (unsigned char)(u >> 8), b[3] = (unsigned char)u;
        fwrite(b, 1, 4, f);
    }
    fclose(f);
}

/* A w x h grey PNG (8 or 16 bits) for fuzz_weather: codes rising from 0 to
 * top across the map, row by row. */
static void write_weather_map(const char *name, int w, int h, int depth, unsigned top)
{
    FILE *f = fopen(path_of("weather", name), "wb");
    if (!f) {
        perror(name);
        exit(1);
    }
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png))) {
        fprintf(stderr, "fuzz_make_seeds: libpng failed on %s\n", name);
        exit(1);
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, depth, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    size_t bpp = depth == 16 ? 2 : 1, n = (size_t)w * (size_t)h;
    png_bytep row = malloc((size_t)w * bpp);
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w; x++) {
            size_t k = (size_t)y * (size_t)w + (size_t)x;
            unsigned v = n > 1 ? (unsigned)((double)top * (double)k / (double)(n - 1) + 0.5) : top;
            if (depth == 16) {
                row[2 * x] = (png_byte)(v >> 8);
                row[2 * x + 1] = (png_byte)v;
            } else {
                row[x] = (png_byte)v;
            }
        }
        png_write_row(png, row);
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(row);
    fclose(f);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: fuzz_make_seeds DIR\n");
        return 2;
    }
    snprintf(out_dir, sizeof out_dir, "%s", argv[1]);
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK)
        return 1;

    wisp_image *a = ramp(ctx, 1, 1), *b = ramp(ctx, 3, 2);
    check(ctx, wisp_image_write_pfm(a, path_of("pfm", "rgb_1x1.pfm")), "pfm");
    check(ctx, wisp_image_write_pfm(b, path_of("pfm", "rgb_3x2.pfm")), "pfm");
    write_grey_pfm();
    check(ctx, wisp_image_write_png(b, path_of("png", "rgb8_srgb_3x2.png"), 8, false), "png");
    check(ctx, wisp_image_write_png(b, path_of("png", "rgb16_linear_3x2.png"), 16, true), "png");
    check(ctx, wisp_image_write_png(a, path_of("png", "rgb8_linear_1x1.png"), 8, true), "png");
    wisp_image_destroy(a);
    wisp_image_destroy(b);
    write_png_layout("grey1_5x3.png", 5, 3, PNG_COLOR_TYPE_GRAY, 1, PNG_INTERLACE_NONE);
    write_png_layout("grey2_3x2.png", 3, 2, PNG_COLOR_TYPE_GRAY, 2, PNG_INTERLACE_NONE);
    write_png_layout("grey4_3x2.png", 3, 2, PNG_COLOR_TYPE_GRAY, 4, PNG_INTERLACE_NONE);
    write_png_layout("grey8_2x2.png", 2, 2, PNG_COLOR_TYPE_GRAY, 8, PNG_INTERLACE_NONE);
    write_png_layout("grey16_2x2.png", 2, 2, PNG_COLOR_TYPE_GRAY, 16, PNG_INTERLACE_NONE);
    write_png_layout("greyalpha8_2x2.png", 2, 2, PNG_COLOR_TYPE_GRAY_ALPHA, 8, PNG_INTERLACE_NONE);
    write_png_layout("palette2_trns_4x2.png", 4, 2, PNG_COLOR_TYPE_PALETTE, 2, PNG_INTERLACE_NONE);
    write_png_layout("rgba16_2x2.png", 2, 2, PNG_COLOR_TYPE_RGB_ALPHA, 16, PNG_INTERLACE_NONE);
    write_png_layout("rgb8_adam7_9x9.png", 9, 9, PNG_COLOR_TYPE_RGB, 8, PNG_INTERLACE_ADAM7);

    if (wisp_has_openvdb()) {
        static const size_t dims[][3] = {{2, 2, 2}, {3, 1, 2}, {1, 1, 1}};
        static const char *const names[] = {"grid_2x2x2.vdb", "grid_3x1x2_nonuniform.vdb", "grid_1x1x1.vdb"};
        for (int g = 0; g < 3; g++) {
            wisp_grid *grid = NULL;
            check(ctx, wisp_grid_create(ctx, dims[g][0], dims[g][1], dims[g][2], &grid), "grid");
            float *v = wisp_grid_data(grid);
            size_t n = dims[g][0] * dims[g][1] * dims[g][2];
            for (size_t i = 0; i < n; i++)
                v[i] = 0.125f * (float)(i + 1);
            double lo[3] = {-1.0, -0.5, 0.0}, hi[3] = {1.0, 0.5, 2.0 + g};
            wisp_grid_set_bounds(grid, lo, hi);
            check(ctx, wisp_grid_write_vdb(grid, path_of("vdb", names[g])), "vdb");
            wisp_grid_destroy(grid);
        }
    } else {
        fprintf(stderr, "fuzz_make_seeds: no OpenVDB module; .vdb seeds not written\n");
    }
    write_weather_map("dark8_4x4.png", 4, 4, 8, 120);      /* every texel below 0.5 */
    write_weather_map("ramp8_8x6.png", 8, 6, 8, 255);       /* clear to covered */
    write_weather_map("ramp16_5x3.png", 5, 3, 16, 65535);
    write_weather_map("ramp8_70x65.png", 70, 65, 8, 255);   /* > 4096 texels */
    wisp_context_destroy(ctx);
    return 0;
}
