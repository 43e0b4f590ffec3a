/* fuzz_png.c: wisp's PNG reader (wisp_image_read_png over libpng, used by
 * `wisp compare`) on arbitrary bytes.
 *
 * The bytes go to a file (the reader takes a path), read once as linear
 * codes and once sRGB-decoded.  Contracts checked:
 *   - a failure has a message, and both reads agree on success or failure
 *     and on the size;
 *   - success means the PNG signature, positive width and height, and every
 *     value finite and in [0, 1]; the sRGB read is the decode of the linear
 *     one (image_srgb_decode, the same function, so bit for bit);
 *   - an image read back is written as a 16-bit linear PNG and re-read:
 *     same size, and every value within half a 16-bit step of the first
 *     read (8-bit codes c become 257 c exactly; 16-bit codes are kept). */
#include "fuzz_common.h"

#include "image.h"

static char in_path[600], out_path[600];

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_limit_memory();
    snprintf(in_path, sizeof in_path, "%s/in.png", fuzz_tmpdir());
    snprintf(out_path, sizeof out_path, "%s/out.png", fuzz_tmpdir());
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
    wisp_image *lin = NULL, *srgb = NULL;
    wisp_status s = wisp_image_read_png(ctx, in_path, false, &lin);
    FUZZ_ASSERT_MESSAGE(ctx, s);
    fuzz_log(ctx, "wisp_image_read_png", s);
    FUZZ_ASSERT((s == WISP_STATUS_OK) == (lin != NULL));
    if (s == WISP_STATUS_OK) {
        static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
        FUZZ_ASSERT(size >= 8 && memcmp(data, sig, 8) == 0);
        size_t w = wisp_image_width(lin), h = wisp_image_height(lin);
        FUZZ_ASSERT(w > 0 && h > 0);
        size_t n = (size_t)w * (size_t)h * 3;
        const float *a = wisp_image_pixels_const(lin);
        for (size_t i = 0; i < n; i++)
            FUZZ_ASSERT(a[i] >= 0.0f && a[i] <= 1.0f);
        wisp_status s2 = wisp_image_read_png(ctx, in_path, true, &srgb);
        FUZZ_ASSERT(s2 == WISP_STATUS_OK);
        FUZZ_ASSERT(wisp_image_width(srgb) == w && wisp_image_height(srgb) == h);
        const float *b = wisp_image_pixels_const(srgb);
        for (size_t i = 0; i < n; i++) {
            float want = image_srgb_decode(a[i]);
            FUZZ_ASSERT(memcmp(&b[i], &want, sizeof want) == 0);
        }
        wisp_status ws = wisp_image_write_png(lin, out_path, 16, true);
        FUZZ_ASSERT_MESSAGE(ctx, ws);
        if (ws == WISP_STATUS_OK) {
            wisp_image *back = NULL;
            FUZZ_ASSERT(wisp_image_read_png(ctx, out_path, false, &back) == WISP_STATUS_OK);
            FUZZ_ASSERT(wisp_image_width(back) == w && wisp_image_height(back) == h);
            const float *c = wisp_image_pixels_const(back);
            for (size_t i = 0; i < n; i++)
                FUZZ_ASSERT(fabsf(c[i] - a[i]) <= 0.5f / 65535.0f);
            wisp_image_destroy(back);
        }
    } else {
        FUZZ_ASSERT(wisp_image_read_png(ctx, in_path, true, &srgb) != WISP_STATUS_OK);
        FUZZ_ASSERT(srgb == NULL);
    }
    wisp_image_destroy(srgb);
    wisp_image_destroy(lin);
    wisp_context_destroy(ctx);
    return 0;
}
