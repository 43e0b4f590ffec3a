/* test_png_interlace.c: wisp_image_read_png on Adam7-interlaced files.
 *
 * An interlaced PNG stores its pixels in seven passes; libpng only puts
 * them back in place when the reader asks it to (png_set_interlace_handling)
 * and keeps every row between passes.  Each case writes the same pixels
 * with libpng twice, interlaced and not, for 8- and 16-bit RGB and 8-bit
 * grey, at sizes that leave some passes empty (1x1, 2x3) or partial (9x7):
 *   - the plain file reads back as code / (2^bits - 1) exactly (the reader's
 *     documented mapping; the codes are known);
 *   - the interlaced file reads back bit-identical to the plain one. */
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <wisp/wisp.h>

#include "check.h"

/* Code of sample s (x, y, channel flattened) at bit depth bits. */
static unsigned code_of(size_t s, int bits) { return (unsigned)((s * 7919u + 13u) % (bits == 16 ? 65536u : 256u)); }

static int write_png(const char *path, int w, int h, int type, int bits, int interlace)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    int channels = type == PNG_COLOR_TYPE_RGB ? 3 : 1, bytes = bits / 8;
    png_bytep buf = malloc((size_t)w * (size_t)h * (size_t)channels * (size_t)bytes);
    if (!png || !info || !buf || setjmp(png_jmpbuf(png))) {
        fclose(f);
        free(buf);
        return 0;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, bits, type, interlace,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    size_t n = (size_t)w * (size_t)h * (size_t)channels;
    for (size_t s = 0; s < n; s++) {
        unsigned c = code_of(s, bits);
        if (bits == 16) {
            buf[2 * s] = (png_byte)(c >> 8); /* PNG is big-endian */
            buf[2 * s + 1] = (png_byte)c;
        } else {
            buf[s] = (png_byte)c;
        }
    }
    png_bytep *rows = malloc((size_t)h * sizeof *rows);
    for (int y = 0; y < h; y++)
        rows[y] = buf + (size_t)y * (size_t)w * (size_t)channels * (size_t)bytes;
    png_write_image(png, rows); /* writes all seven passes when interlaced */
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(rows);
    free(buf);
    return fclose(f) == 0;
}

static void check_case(wisp_context *ctx, int w, int h, int type, int bits)
{
    CHECK(write_png("interlace_plain.png", w, h, type, bits, PNG_INTERLACE_NONE));
    CHECK(write_png("interlace_adam7.png", w, h, type, bits, PNG_INTERLACE_ADAM7));
    wisp_image *plain = NULL, *adam7 = NULL;
    CHECK_OK(ctx, wisp_image_read_png(ctx, "interlace_plain.png", false, &plain));
    CHECK_OK(ctx, wisp_image_read_png(ctx, "interlace_adam7.png", false, &adam7));
    if (plain && adam7) {
        CHECK(wisp_image_width(adam7) == (size_t)w && wisp_image_height(adam7) == (size_t)h);
        const float *p = wisp_image_pixels_const(plain), *q = wisp_image_pixels_const(adam7);
        int channels = type == PNG_COLOR_TYPE_RGB ? 3 : 1;
        float max = bits == 16 ? 65535.0f : 255.0f;
        size_t wrong = 0, differ = 0;
        for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
            for (int c = 0; c < 3; c++) {
                size_t s = i * (size_t)channels + (size_t)(channels == 3 ? c : 0);
                float want = (float)code_of(s, bits) * (1.0f / max);
                wrong += p[3 * i + c] != want;
                differ += memcmp(&p[3 * i + c], &q[3 * i + c], sizeof(float)) != 0;
            }
        if (wrong || differ)
            fprintf(stderr, "%dx%d type %d, %d bits: %zu plain values wrong, %zu interlaced values differ\n",
                    w, h, type, bits, wrong, differ);
        CHECK(wrong == 0);
        CHECK(differ == 0);
    }
    wisp_image_destroy(plain);
    wisp_image_destroy(adam7);
    remove("interlace_plain.png");
    remove("interlace_adam7.png");
}

int main(void)
{
    wisp_context *ctx = NULL;
    CHECK(wisp_context_create(&ctx) == WISP_STATUS_OK);
    static const int sizes[][2] = {{1, 1}, {2, 3}, {9, 7}};
    for (int k = 0; k < 3; k++) {
        check_case(ctx, sizes[k][0], sizes[k][1], PNG_COLOR_TYPE_RGB, 8);
        check_case(ctx, sizes[k][0], sizes[k][1], PNG_COLOR_TYPE_RGB, 16);
        check_case(ctx, sizes[k][0], sizes[k][1], PNG_COLOR_TYPE_GRAY, 8);
    }
    wisp_context_destroy(ctx);
    return check_summary();
}
