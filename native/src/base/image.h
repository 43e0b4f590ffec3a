/* image.h: the linear RGB float image behind wisp_image, the encodings its
 * writers share (sRGB transfer, POV-Ray's quantisation) and the writers and
 * readers the API boundary (api_image.c) wraps. */
#ifndef WISP_IMAGE_H
#define WISP_IMAGE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "wisp/wisp.h"

struct wisp_image {
    wisp_context *ctx;
    int width, height;
    float *pixels; /* 3 floats per pixel, rows top to bottom */
};

/* Allocates a zeroed width x height image; checks the size product against
 * overflow and wisp_alloc_limit().  Records a message on ctx on failure. */
wisp_status image_alloc(wisp_context *ctx, int width, int height, wisp_image **out);
/* Frees an image and its pixels; NULL is a no-op. */
void image_destroy(wisp_image *image);

/* IEC 61966-2-1 sRGB transfer function and its inverse, on [0, 1]. */
float image_srgb_encode(float linear);
float image_srgb_decode(float encoded);

/* POV-Ray's quantisation (POVRAY.md 5): floor(clip(x, 0, 1) * max + 0.5);
 * NaN maps to 0. */
uint32_t image_quantise(float x, uint32_t max);

/* The writers and readers behind the API (arguments checked by the caller:
 * image and path not NULL; view and exposure valid, view.h).  Each records
 * a message naming path on failure; wisp.h's wisp_image_* of the same name
 * give the file formats. */
wisp_status image_write_png_view(const wisp_image *image, const char *path, int bits,
                                 double exposure, wisp_view view);
/* io_exr.c: bits 16 (half) or 32 (float); INVALID_ARGUMENT otherwise. */
wisp_status image_write_exr(const wisp_image *image, const char *path, int bits);
wisp_status image_read_exr(wisp_context *ctx, const char *path, wisp_image **out);
/* io_png.c: bits 8 or 16; sRGB-encoded unless linear. */
wisp_status image_write_png(const wisp_image *image, const char *path, int bits, bool linear);
wisp_status image_read_png(wisp_context *ctx, const char *path, bool srgb, wisp_image **out);
/* io_pfm.c */
wisp_status image_write_pfm(const wisp_image *image, const char *path);
wisp_status image_read_pfm(wisp_context *ctx, const char *path, wisp_image **out);

#endif
