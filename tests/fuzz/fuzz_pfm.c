/* fuzz_pfm.c: the PFM reader (wisp_image_read_pfm, used by `wisp compare`)
 * on arbitrary bytes.
 *
 * The bytes go to a file (the reader takes a path).  Contracts checked:
 *   - a failure has a message;
 *   - success means a "PF" or "Pf" tag (after any white space), positive
 *     width and height and at least width x height x channels x 4 bytes of
 *     data after the header;
 *   - an image read back is written again (wisp_image_write_pfm, colour,
 *     little-endian) and re-read: same size and the same bits in every
 *     pixel (the format stores raw IEEE floats, so nothing may change, NaN
 *     payloads included). */
#include "fuzz_common.h"

static char in_path[600], out_path[600];

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_limit_memory();
    snprintf(in_path, sizeof in_path, "%s/in.pfm", fuzz_tmpdir());
    snprintf(out_path, sizeof out_path, "%s/out.pfm", fuzz_tmpdir());
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!in_path[0])
        LLVMFuzzerInitialize(NULL, NULL);
    fuzz_write_file(in_path, data, size);
    wisp_context *ctx = NULL;
    if (wisp_context_create(&ctx) != WISP_STATUS_OK)
        return 0;
    wisp_image *im = NULL;
    wisp_status s = wisp_image_read_pfm(ctx, in_path, &im);
    FUZZ_ASSERT_MESSAGE(ctx, s);
    fuzz_log(ctx, "wisp_image_read_pfm", s);
    FUZZ_ASSERT((s == WISP_STATUS_OK) == (im != NULL));
    if (s == WISP_STATUS_OK) {
        size_t w = wisp_image_width(im), h = wisp_image_height(im);
        FUZZ_ASSERT(w > 0 && h > 0);
        size_t k = 0; /* the header may start with white space */
        while (k < size && (data[k] == ' ' || data[k] == '\t' || data[k] == '\r' || data[k] == '\n'))
            k++;
        FUZZ_ASSERT(size >= k + 2 && data[k] == 'P' && (data[k + 1] == 'F' || data[k + 1] == 'f'));
        size_t ch = data[k + 1] == 'F' ? 3 : 1;
        FUZZ_ASSERT(size > (size_t)w * (size_t)h * ch * 4);
        wisp_status ws = wisp_image_write_pfm(im, out_path);
        FUZZ_ASSERT_MESSAGE(ctx, ws);
        if (ws == WISP_STATUS_OK) {
            wisp_image *back = NULL;
            FUZZ_ASSERT(wisp_image_read_pfm(ctx, out_path, &back) == WISP_STATUS_OK);
            FUZZ_ASSERT(wisp_image_width(back) == w && wisp_image_height(back) == h);
            FUZZ_ASSERT(memcmp(wisp_image_pixels_const(back), wisp_image_pixels_const(im),
                               (size_t)w * (size_t)h * 3 * sizeof(float)) == 0);
            wisp_image_destroy(back);
        }
    }
    wisp_image_destroy(im);
    wisp_context_destroy(ctx);
    return 0;
}
