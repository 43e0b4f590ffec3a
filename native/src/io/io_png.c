/* io_png.c: PNG images through libpng.  Writing: 8 or 16 bits per channel,
 * through a view transform (view.h: sRGB with an sRGB chunk, filmic with an
 * sRGB chunk, or linear with gAMA 1.0) after an exposure scale, quantised as
 * POV-Ray does, floor(clip(x) * (2^b - 1) + 0.5) (POVRAY.md 5), always through
 * atomic_file.h.  Reading: 8/16-bit grey, grey+alpha, RGB, RGBA or palette;
 * alpha is dropped; values are code / (2^b - 1), sRGB-decoded on request. */
#include <png.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "context.h"
#include "image.h"
#include "view.h"

typedef struct png_job {
    const wisp_image *image;
    int bits;
    wisp_view view;
    float scale; /* the exposure's 2^EV */
    unsigned char *row;
} png_job;

/* Writing: libpng's errors (a failed fwrite) become our status; its own
 * stderr output is suppressed, as a library must not print. */
static void png_write_on_error(png_structp png, png_const_charp msg)
{
    (void)msg;
    png_longjmp(png, 1);
}

static void png_write_on_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

/* libpng reports errors by longjmp; this function holds no automatic
 * variables that change after setjmp, so nothing is clobbered. */
static int png_encode(FILE *fp, png_job *job)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, png_write_on_error,
                                              png_write_on_warning);
    if (!png)
        return 0;
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        return 0;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return 0;
    }
    const wisp_image *im = job->image;
    png_init_io(png, fp);
    png_set_IHDR(png, info, (png_uint_32)im->width, (png_uint_32)im->height, job->bits,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    if (job->view == WISP_VIEW_LINEAR)
        png_set_gAMA(png, info, 1.0);
    else
        png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    uint32_t max = job->bits == 16 ? 65535u : 255u;
    for (int y = 0; y < im->height; y++) {
        const float *src = im->pixels + (size_t)y * (size_t)im->width * 3;
        unsigned char *dst = job->row;
        for (size_t i = 0; i < (size_t)im->width * 3; i++) {
            uint32_t q = image_quantise(view_encode(job->view, job->scale, src[i]), max);
            if (job->bits == 16) {
                *dst++ = (unsigned char)(q >> 8); /* PNG is big-endian */
                *dst++ = (unsigned char)(q & 0xff);
            } else {
                *dst++ = (unsigned char)q;
            }
        }
        png_write_row(png, job->row);
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return 1;
}

wisp_status image_write_png_view(const wisp_image *image, const char *path, int bits,
                                 double exposure, wisp_view view)
{
    wisp_context *ctx = image->ctx;
    if (bits != 8 && bits != 16)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: PNG bits must be 8 or 16, not %d",
                         path, bits);
    png_job job = {image, bits, view, view_scale(exposure), NULL};
    job.row = malloc((size_t)image->width * 3 * (size_t)(bits / 8));
    if (!job.row)
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory", path);
    atomic_file f;
    wisp_status s = atomic_file_open(ctx, &f, path);
    if (s != WISP_STATUS_OK) {
        free(job.row);
        return s;
    }
    int ok = png_encode(f.fp, &job);
    free(job.row);
    if (!ok) {
        atomic_file_abort(&f);
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: PNG encoding failed", path);
    }
    return atomic_file_commit(ctx, &f);
}

wisp_status image_write_png(const wisp_image *image, const char *path, int bits, bool linear)
{
    if (!image || !path)
        return wisp_fail(image ? image->ctx : NULL, WISP_STATUS_INVALID_ARGUMENT,
                         "wisp_image_write_png: image and path must not be NULL");
    return image_write_png_view(image, path, bits, 0.0,
                                linear ? WISP_VIEW_LINEAR : WISP_VIEW_STANDARD);
}

typedef struct png_read_job {
    wisp_context *ctx;
    const char *path;
    bool srgb;
    wisp_image *image;
    unsigned char *row;
    wisp_status status;
    char libpng_error[160]; /* libpng's own words, kept for our one-line message */
} png_read_job;

/* libpng prints its errors and warnings to stderr by default; a library must
 * not, so errors are kept for the message and warnings dropped. */
static void png_on_error(png_structp png, png_const_charp msg)
{
    png_read_job *job = png_get_error_ptr(png);
    snprintf(job->libpng_error, sizeof job->libpng_error, "%s", msg ? msg : "");
    png_longjmp(png, 1);
}

static void png_on_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

static int png_decode(FILE *fp, png_read_job *job)
{
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, job, png_on_error, png_on_warning);
    if (!png)
        return 0;
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_read_struct(&png, NULL, NULL);
        return 0;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        return 0;
    }
    png_init_io(png, fp);
    png_read_info(png, info);
    png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    int depth = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
    if (type == PNG_COLOR_TYPE_PALETTE)
        png_set_palette_to_rgb(png);
    if ((type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_GRAY_ALPHA) && depth < 8)
        png_set_expand_gray_1_2_4_to_8(png);
    if (type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_GRAY_ALPHA)
        png_set_gray_to_rgb(png);
    png_set_strip_alpha(png);
    /* Adam7: libpng puts each pass's pixels in place only when asked, and
     * only into rows kept from pass to pass (so then all rows are kept). */
    int passes = png_set_interlace_handling(png);
    png_read_update_info(png, info);
    depth = png_get_bit_depth(png, info);
    if (w == 0 || h == 0 || w > 1u << 24 || h > 1u << 24 ||
        png_get_channels(png, info) != 3 || (depth != 8 && depth != 16)) {
        job->status = wisp_fail(job->ctx, WISP_STATUS_PARSE, "%s: unsupported PNG layout", job->path);
        png_destroy_read_struct(&png, &info, NULL);
        return 0;
    }
    job->status = image_alloc(job->ctx, (int)w, (int)h, &job->image);
    if (job->status != WISP_STATUS_OK) {
        png_destroy_read_struct(&png, &info, NULL);
        return 0;
    }
    /* At most 6 bytes a pixel (RGB, 16 bits), half the float image that
     * image_alloc already admitted, so the product cannot overflow. */
    size_t rowbytes = png_get_rowbytes(png, info), stride = passes > 1 ? rowbytes : 0;
    job->row = malloc(passes > 1 ? rowbytes * h : rowbytes);
    if (!job->row) {
        job->status = wisp_fail(job->ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory", job->path);
        png_destroy_read_struct(&png, &info, NULL);
        return 0;
    }
    float scale = depth == 16 ? 1.0f / 65535.0f : 1.0f / 255.0f;
    for (int p = 0; p < passes - 1; p++)
        for (png_uint_32 y = 0; y < h; y++)
            png_read_row(png, job->row + y * stride, NULL);
    for (png_uint_32 y = 0; y < h; y++) {
        unsigned char *row = job->row + y * stride;
        png_read_row(png, row, NULL);
        float *dst = job->image->pixels + (size_t)y * w * 3;
        for (size_t i = 0; i < (size_t)w * 3; i++) {
            unsigned v = depth == 16 ? ((unsigned)row[2 * i] << 8) | row[2 * i + 1]
                                     : row[i];
            float x = (float)v * scale;
            dst[i] = job->srgb ? image_srgb_decode(x) : x;
        }
    }
    png_read_end(png, NULL);
    png_destroy_read_struct(&png, &info, NULL);
    return 1;
}

wisp_status image_read_png(wisp_context *ctx, const char *path, bool srgb, wisp_image **out)
{
    if (!path || !out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "wisp_image_read_png: path and out must not be NULL");
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot open for reading", path);
    unsigned char sig[8];
    if (fread(sig, 1, 8, fp) != 8 || png_sig_cmp(sig, 0, 8)) {
        fclose(fp);
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: not a PNG file", path);
    }
    rewind(fp);
    png_read_job job = {ctx, path, srgb, NULL, NULL, WISP_STATUS_OK, ""};
    int ok = png_decode(fp, &job);
    fclose(fp);
    free(job.row);
    if (!ok) {
        image_destroy(job.image);
        if (job.status != WISP_STATUS_OK)
            return job.status;
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: corrupt or truncated PNG%s%s", path,
                         job.libpng_error[0] ? ": " : "", job.libpng_error);
    }
    *out = job.image;
    return WISP_STATUS_OK;
}
