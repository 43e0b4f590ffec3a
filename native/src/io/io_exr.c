/* io_exr.c: OpenEXR images through the OpenEXR library's C core
 * (OpenEXRCore, Debian's libopenexr-dev).  Writing: one scanline part with
 * channels R, G, B as half or float, ZIP compressed, Rec. 709
 * chromaticities, through atomic_file.h (the library writes through our
 * write callback into the temporary; it never opens the path itself).
 * Reading: R, G, B (or Y) of the first part of a scanline file, converted to
 * float by the library, into a wisp_image the size of the data window.  The
 * library's messages are kept for ours instead of going to stderr. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <openexr.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "atomic_file.h"
#include "context.h"
#include "image.h"

#define EXR_SIDE_MAX (1 << 24) /* as the PNG and PFM readers */

/* The stream behind a context: our FILE, and the library's first message. */
typedef struct exr_stream {
    FILE *fp;
    char msg[200];
} exr_stream;

static void exr_keep_message(exr_const_context_t c, exr_result_t code, const char *msg)
{
    void *ud = NULL;
    if (exr_get_user_data(c, &ud) != EXR_ERR_SUCCESS || !ud)
        return;
    exr_stream *s = ud;
    if (!s->msg[0])
        snprintf(s->msg, sizeof s->msg, "%s", msg && *msg ? msg : exr_get_default_error_message(code));
}

/* What went wrong, for a message: the library's words, else its code's. */
static const char *exr_why(const exr_stream *s, exr_result_t rv)
{
    return s->msg[0] ? s->msg : exr_get_default_error_message(rv);
}

/* ------------------------------------------------------------------------ */
/* Writing                                                                   */
/* ------------------------------------------------------------------------ */

/* pwrite semantics on the temporary's FILE: the library writes the header,
 * the chunks and, last, the chunk offset table back near the start. */
static int64_t exr_write_fn(exr_const_context_t c, void *ud, const void *buf, uint64_t sz,
                            uint64_t offset, exr_stream_error_func_ptr_t error_cb)
{
    exr_stream *s = ud;
    if (offset > (uint64_t)INT64_MAX || sz > (uint64_t)INT64_MAX) {
        error_cb(c, EXR_ERR_WRITE_IO, "write offset out of range");
        return -1;
    }
    if (ftello(s->fp) != (off_t)offset && fseeko(s->fp, (off_t)offset, SEEK_SET) != 0) {
        error_cb(c, EXR_ERR_WRITE_IO, "cannot seek: %s", strerror(errno));
        return -1;
    }
    if (fwrite(buf, 1, (size_t)sz, s->fp) != (size_t)sz) {
        error_cb(c, EXR_ERR_WRITE_IO, "write failed: %s", strerror(errno));
        return -1;
    }
    return (int64_t)sz;
}

static int channel_index(const char *name)
{
    return !strcmp(name, "R") ? 0 : !strcmp(name, "G") ? 1 : !strcmp(name, "B") ? 2 : -1;
}

/* Defines the part and writes every chunk; returns the library's status. */
static exr_result_t exr_encode_image(exr_context_t ex, const wisp_image *im, exr_pixel_type_t type)
{
    static const char *const names[3] = {"R", "G", "B"};
    /* ITU-R BT.709 primaries and D65 white: wisp's linear RGB, and what a
     * reader assumes when the attribute is absent, written to be explicit. */
    static const exr_attr_chromaticities_t rec709 = {0.64f, 0.33f, 0.30f, 0.60f,
                                                     0.15f, 0.06f, 0.3127f, 0.3290f};
    int part = 0;
    exr_result_t rv = exr_add_part(ex, NULL, EXR_STORAGE_SCANLINE, &part);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_initialize_required_attr_simple(ex, part, im->width, im->height,
                                                 EXR_COMPRESSION_ZIP);
    for (int c = 0; c < 3 && rv == EXR_ERR_SUCCESS; c++)
        rv = exr_add_channel(ex, part, names[c], type, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_attr_set_chromaticities(ex, part, "chromaticities", &rec709);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_write_header(ex);
    int lines = 0;
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_get_scanlines_per_chunk(ex, part, &lines);
    if (rv == EXR_ERR_SUCCESS && lines < 1)
        rv = EXR_ERR_INVALID_ATTR;
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    int started = 0;
    const size_t row = (size_t)im->width * 3;
    for (int y = 0; y < im->height && rv == EXR_ERR_SUCCESS; y += lines) {
        exr_chunk_info_t ci;
        rv = exr_write_scanline_chunk_info(ex, part, y, &ci);
        if (rv != EXR_ERR_SUCCESS)
            break;
        rv = started ? exr_encoding_update(ex, part, &ci, &enc)
                     : exr_encoding_initialize(ex, part, &ci, &enc);
        if (rv != EXR_ERR_SUCCESS)
            break;
        started = 1;
        for (int k = 0; k < enc.channel_count; k++) {
            exr_coding_channel_info_t *ch = &enc.channels[k];
            int c = channel_index(ch->channel_name);
            if (c < 0) {
                rv = EXR_ERR_INVALID_ARGUMENT;
                break;
            }
            ch->user_data_type = EXR_PIXEL_FLOAT; /* the library converts to half */
            ch->user_bytes_per_element = 4;
            ch->user_pixel_stride = 3 * (int32_t)sizeof(float);
            ch->user_line_stride = (int32_t)(row * sizeof(float));
            ch->encode_from_ptr = (const uint8_t *)(im->pixels + (size_t)y * row + (size_t)c);
        }
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_encoding_choose_default_routines(ex, part, &enc);
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_encoding_run(ex, part, &enc);
    }
    if (started)
        exr_encoding_destroy(ex, &enc);
    return rv;
}

wisp_status image_write_exr(const wisp_image *image, const char *path, int bits)
{
    wisp_context *ctx = image->ctx;
    if (bits != 16 && bits != 32)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: EXR bits must be 16 (half) or 32 (float), not %d", path, bits);
    if ((size_t)image->width * 3 * sizeof(float) > (size_t)INT32_MAX)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: image too wide for OpenEXR", path);
    atomic_file f;
    wisp_status s = atomic_file_open(ctx, &f, path);
    if (s != WISP_STATUS_OK)
        return s;
    exr_stream st = {f.fp, ""};
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = exr_keep_message;
    init.user_data = &st;
    init.write_fn = exr_write_fn;
    exr_context_t ex = NULL;
    exr_result_t rv = exr_start_write(&ex, path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_encode_image(ex, image, bits == 16 ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT);
    if (ex) {
        /* exr_finish writes the chunk offset table: its status counts too */
        exr_result_t fin = exr_finish(&ex);
        if (rv == EXR_ERR_SUCCESS)
            rv = fin;
    }
    if (rv != EXR_ERR_SUCCESS) {
        atomic_file_abort(&f);
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: OpenEXR write failed: %s", path, exr_why(&st, rv));
    }
    return atomic_file_commit(ctx, &f);
}

/* ------------------------------------------------------------------------ */
/* Reading                                                                   */
/* ------------------------------------------------------------------------ */

static int64_t exr_read_fn(exr_const_context_t c, void *ud, void *buf, uint64_t sz, uint64_t offset,
                           exr_stream_error_func_ptr_t error_cb)
{
    exr_stream *s = ud;
    if (offset > (uint64_t)INT64_MAX || sz > (uint64_t)SSIZE_MAX) {
        error_cb(c, EXR_ERR_READ_IO, "read offset out of range");
        return -1;
    }
    uint64_t done = 0;
    while (done < sz) {
        ssize_t n = pread(fileno(s->fp), (char *)buf + done, (size_t)(sz - done),
                          (off_t)(offset + done));
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0) {
            error_cb(c, EXR_ERR_READ_IO, "read failed: %s", strerror(errno));
            return -1;
        }
        if (n == 0)
            break; /* end of file: the library reports a short read */
        done += (uint64_t)n;
    }
    return (int64_t)done;
}

static int64_t exr_size_fn(exr_const_context_t c, void *ud)
{
    (void)c;
    exr_stream *s = ud;
    struct stat sb;
    return fstat(fileno(s->fp), &sb) == 0 ? (int64_t)sb.st_size : -1;
}

typedef struct exr_layout {
    int32_t x0, y0, width, height;
    int source[3]; /* the file's channel index for R, G, B; -1 none */
    int grey;      /* only Y: it fills all three */
} exr_layout;

/* Checks the first part is something we read and finds its channels. */
static wisp_status exr_plan(wisp_context *ctx, const char *path, exr_const_context_t ex,
                            exr_layout *lay)
{
    exr_storage_t storage;
    exr_attr_box2i_t dw;
    const exr_attr_chlist_t *chl = NULL;
    if (exr_get_storage(ex, 0, &storage) != EXR_ERR_SUCCESS ||
        exr_get_data_window(ex, 0, &dw) != EXR_ERR_SUCCESS ||
        exr_get_channels(ex, 0, &chl) != EXR_ERR_SUCCESS || !chl)
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: OpenEXR header lacks a data window or channels",
                         path);
    if (storage != EXR_STORAGE_SCANLINE)
        return wisp_fail(ctx, WISP_STATUS_PARSE,
                         "%s: only scanline OpenEXR images are read (this one is %s)", path,
                         storage == EXR_STORAGE_TILED ? "tiled" : "deep");
    int64_t w = (int64_t)dw.max.x - dw.min.x + 1, h = (int64_t)dw.max.y - dw.min.y + 1;
    if (w < 1 || h < 1 || w > EXR_SIDE_MAX || h > EXR_SIDE_MAX)
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: OpenEXR data window %lld x %lld is not readable",
                         path, (long long)w, (long long)h);
    lay->x0 = dw.min.x;
    lay->y0 = dw.min.y;
    lay->width = (int32_t)w;
    lay->height = (int32_t)h;
    lay->source[0] = lay->source[1] = lay->source[2] = -1;
    int y = -1;
    for (int i = 0; i < chl->num_channels; i++) {
        const exr_attr_chlist_entry_t *e = &chl->entries[i];
        int c = channel_index(e->name.str);
        int is_y = !strcmp(e->name.str, "Y");
        if ((c >= 0 || is_y) && (e->x_sampling != 1 || e->y_sampling != 1))
            return wisp_fail(ctx, WISP_STATUS_PARSE,
                             "%s: OpenEXR channel %s is subsampled, which wisp does not read", path,
                             e->name.str);
        if (c >= 0)
            lay->source[c] = i;
        else if (is_y)
            y = i;
    }
    lay->grey = lay->source[0] < 0 && lay->source[1] < 0 && lay->source[2] < 0 && y >= 0;
    if (lay->grey)
        lay->source[0] = y;
    if (lay->source[0] < 0 && lay->source[1] < 0 && lay->source[2] < 0)
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: OpenEXR image has no R, G, B or Y channel",
                         path);
    return WISP_STATUS_OK;
}

/* Decodes every chunk into im; returns the library's status. */
static exr_result_t exr_decode_image(exr_const_context_t ex, const exr_layout *lay, wisp_image *im)
{
    int lines = 0;
    exr_result_t rv = exr_get_scanlines_per_chunk(ex, 0, &lines);
    if (rv == EXR_ERR_SUCCESS && lines < 1)
        rv = EXR_ERR_INVALID_ATTR;
    exr_decode_pipeline_t dec = EXR_DECODE_PIPELINE_INITIALIZER;
    int started = 0;
    const size_t row = (size_t)lay->width * 3;
    for (int64_t y = lay->y0; y < (int64_t)lay->y0 + lay->height && rv == EXR_ERR_SUCCESS;
         y += lines) {
        exr_chunk_info_t ci;
        rv = exr_read_scanline_chunk_info(ex, 0, (int)y, &ci);
        if (rv != EXR_ERR_SUCCESS)
            break;
        rv = started ? exr_decoding_update(ex, 0, &ci, &dec) : exr_decoding_initialize(ex, 0, &ci, &dec);
        if (rv != EXR_ERR_SUCCESS)
            break;
        started = 1;
        /* the chunk's first line in the image (a chunk may start above the
         * data window only if the file is malformed: then it is refused) */
        int64_t first = (int64_t)ci.start_y - lay->y0;
        if (first < 0 || first + ci.height > lay->height || ci.width != lay->width) {
            rv = EXR_ERR_BAD_CHUNK_LEADER;
            break;
        }
        for (int k = 0; k < dec.channel_count; k++) {
            exr_coding_channel_info_t *ch = &dec.channels[k];
            ch->decode_to_ptr = NULL; /* not wanted: the library skips it */
            for (int c = 0; c < 3; c++) {
                if (lay->source[c] != k)
                    continue;
                ch->user_data_type = EXR_PIXEL_FLOAT;
                ch->user_bytes_per_element = 4;
                ch->user_pixel_stride = 3 * (int32_t)sizeof(float);
                ch->user_line_stride = (int32_t)(row * sizeof(float));
                ch->decode_to_ptr = (uint8_t *)(im->pixels + (size_t)first * row + (size_t)c);
            }
        }
        rv = exr_decoding_choose_default_routines(ex, 0, &dec);
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_decoding_run(ex, 0, &dec);
    }
    if (started)
        exr_decoding_destroy(ex, &dec);
    if (rv == EXR_ERR_SUCCESS && lay->grey) {
        float *p = im->pixels;
        for (size_t i = 0; i < (size_t)lay->width * (size_t)lay->height; i++)
            p[3 * i + 1] = p[3 * i + 2] = p[3 * i];
    }
    return rv;
}

wisp_status image_read_exr(wisp_context *ctx, const char *path, wisp_image **out)
{
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot open for reading: %s", path, strerror(errno));
    struct stat sb;
    if (fstat(fileno(fp), &sb) != 0 || !S_ISREG(sb.st_mode)) {
        fclose(fp);
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: not a regular file", path);
    }
    exr_stream st = {fp, ""};
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = exr_keep_message;
    init.user_data = &st;
    init.read_fn = exr_read_fn;
    init.size_fn = exr_size_fn;
    /* a damaged file is an error, not a picture with holes */
    init.flags = EXR_CONTEXT_FLAG_DISABLE_CHUNK_RECONSTRUCTION;
    exr_context_t ex = NULL;
    exr_result_t rv = exr_start_read(&ex, path, &init);
    wisp_status s = WISP_STATUS_OK;
    wisp_image *im = NULL;
    exr_layout lay = {0, 0, 0, 0, {-1, -1, -1}, 0};
    if (rv != EXR_ERR_SUCCESS)
        s = wisp_fail(ctx, WISP_STATUS_PARSE, "%s: not a readable OpenEXR file: %s", path,
                      exr_why(&st, rv));
    if (s == WISP_STATUS_OK)
        s = exr_plan(ctx, path, ex, &lay);
    if (s == WISP_STATUS_OK) {
        s = image_alloc(ctx, lay.width, lay.height, &im);
        if (s != WISP_STATUS_OK) {
            /* the size came from the file: name it */
            char why[256];
            snprintf(why, sizeof why, "%s", context_error(ctx));
            s = wisp_fail(ctx, s, "%s: %s", path, why);
        }
    }
    if (s == WISP_STATUS_OK) {
        rv = exr_decode_image(ex, &lay, im);
        if (rv != EXR_ERR_SUCCESS)
            s = wisp_fail(ctx, WISP_STATUS_PARSE, "%s: corrupt or truncated OpenEXR: %s", path,
                          exr_why(&st, rv));
    }
    if (ex)
        exr_finish(&ex);
    fclose(fp);
    if (s != WISP_STATUS_OK) {
        image_destroy(im);
        return s;
    }
    *out = im;
    return WISP_STATUS_OK;
}
