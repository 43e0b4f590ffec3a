/* api_image.c: the API boundary of the image calls: the image object, PNG
 * and PFM files, and the HDR and view-transform calls:
 * OpenEXR writing and reading (io_exr.c), PNG through a view transform
 * (io_png.c, view.c) and the view curve itself.  Arguments are checked
 * here; the writers assume them valid. */
#include <limits.h>
#include <math.h>

#include "context.h"
#include "image.h"
#include "view.h"

wisp_status wisp_image_write_exr(const wisp_image *image, const char *path, int bits)
{
    if (!image || !path)
        return wisp_fail(image ? image->ctx : NULL, WISP_STATUS_INVALID_ARGUMENT,
                         "wisp_image_write_exr: image and path must not be NULL");
    return image_write_exr(image, path, bits);
}

wisp_status wisp_image_read_exr(wisp_context *ctx, const char *path, wisp_image **out)
{
    if (!path || !out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "wisp_image_read_exr: path and out must not be NULL");
    return image_read_exr(ctx, path, out);
}

float wisp_view_apply(wisp_view view, double exposure, float linear)
{
    if (!view_valid(view, exposure))
        return 0.0f;
    return view_encode(view, view_scale(exposure), linear);
}

wisp_status wisp_image_write_png_view(const wisp_image *image, const char *path, int bits,
                                      double exposure, wisp_view view)
{
    if (!image || !path)
        return wisp_fail(image ? image->ctx : NULL, WISP_STATUS_INVALID_ARGUMENT,
                         "wisp_image_write_png_view: image and path must not be NULL");
    if (view != WISP_VIEW_STANDARD && view != WISP_VIEW_FILMIC && view != WISP_VIEW_LINEAR)
        return wisp_fail(image->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: view %d is not standard (0), filmic (1) or linear (2)", path, (int)view);
    if (!view_valid(view, exposure))
        return wisp_fail(image->ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: exposure %g is not a finite number of EV in [-%g, %g]", path, exposure,
                         VIEW_EXPOSURE_MAX, VIEW_EXPOSURE_MAX);
    return image_write_png_view(image, path, bits, exposure, view);
}

/* ---- the image object (image.c) and its PNG and PFM files (io_png.c,
 * io_pfm.c) ------------------------------------------------------------- */

wisp_status wisp_image_create(wisp_context *ctx, size_t width, size_t height, wisp_image **out)
{
    if (!out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "wisp_image_create: out is NULL");
    if (width > INT_MAX || height > INT_MAX) {
        *out = NULL;
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "image size %zu x %zu: a side above %d pixels (a negative number "
                         "converted to size_t?)", width, height, INT_MAX);
    }
    return image_alloc(ctx, (int)width, (int)height, out);
}

void wisp_image_destroy(wisp_image *image) { image_destroy(image); }
size_t wisp_image_width(const wisp_image *image) { return image ? (size_t)image->width : 0; }
size_t wisp_image_height(const wisp_image *image) { return image ? (size_t)image->height : 0; }
float *wisp_image_pixels(wisp_image *image) { return image ? image->pixels : NULL; }
const float *wisp_image_pixels_const(const wisp_image *image) { return image ? image->pixels : NULL; }

wisp_status wisp_image_write_png(const wisp_image *image, const char *path, int bits, bool linear)
{
    return image_write_png(image, path, bits, linear);
}

wisp_status wisp_image_read_png(wisp_context *ctx, const char *path, bool srgb, wisp_image **out)
{
    return image_read_png(ctx, path, srgb, out);
}

wisp_status wisp_image_write_pfm(const wisp_image *image, const char *path)
{
    return image_write_pfm(image, path);
}

wisp_status wisp_image_read_pfm(wisp_context *ctx, const char *path, wisp_image **out)
{
    return image_read_pfm(ctx, path, out);
}
