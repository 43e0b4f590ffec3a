/* image.c: wisp_image: creation with size checks, release, and the sRGB and
 * quantisation rules every encoder uses. */
#include "image.h"

#include <math.h>
#include <stdlib.h>

#include "context.h"

wisp_status image_alloc(wisp_context *ctx, int width, int height, wisp_image **out)
{
    *out = NULL;
    if (width <= 0 || height <= 0)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "image size %d x %d: both sides must be at least 1", width, height);
    size_t floats, bytes;
    if (!wisp_mul3_size((size_t)width, (size_t)height, 3, &floats) ||
        __builtin_mul_overflow(floats, sizeof(float), &bytes) || bytes > wisp_alloc_limit())
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY,
                         "image size %d x %d needs more memory than the limit of %zu bytes", width,
                         height, wisp_alloc_limit());
    wisp_image *im = calloc(1, sizeof *im);
    float *px = im ? calloc(floats, sizeof(float)) : NULL;
    if (!px) {
        free(im);
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "image %d x %d: out of memory", width,
                         height);
    }
    im->ctx = ctx;
    im->width = width;
    im->height = height;
    im->pixels = px;
    *out = im;
    return WISP_STATUS_OK;
}

float image_srgb_encode(float x)
{
    if (!(x > 0.0f))
        return 0.0f;
    if (x >= 1.0f)
        return 1.0f;
    return x <= 0.0031308f ? 12.92f * x : 1.055f * powf(x, 1.0f / 2.4f) - 0.055f;
}

float image_srgb_decode(float x)
{
    if (!(x > 0.0f))
        return 0.0f;
    if (x >= 1.0f)
        return 1.0f;
    return x <= 0.04045f ? x / 12.92f : powf((x + 0.055f) / 1.055f, 2.4f);
}

uint32_t image_quantise(float x, uint32_t max)
{
    if (!(x > 0.0f))
        return 0;
    if (x >= 1.0f)
        return max;
    return (uint32_t)floor((double)x * (double)max + 0.5);
}

void image_destroy(wisp_image *image)
{
    if (image) {
        free(image->pixels);
        free(image);
    }
}
