/* io_pfm.c: Portable Float Map, the linear float image format: header
 * "PF\n<w> <h>\n-1.0\n" (a negative scale means little-endian), then rows of
 * RGB floats from the BOTTOM row to the top, as the format requires. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "context.h"
#include "image.h"

static void put_le32(unsigned char *b, float v)
{
    uint32_t u;
    memcpy(&u, &v, 4);
    b[0] = (unsigned char)u;
    b[1] = (unsigned char)(u >> 8);
    b[2] = (unsigned char)(u >> 16);
    b[3] = (unsigned char)(u >> 24);
}

static float get32(const unsigned char *b, int little)
{
    uint32_t u = little ? (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24
                        : (uint32_t)b[3] | (uint32_t)b[2] << 8 | (uint32_t)b[1] << 16 | (uint32_t)b[0] << 24;
    float v;
    memcpy(&v, &u, 4);
    return v;
}

wisp_status image_write_pfm(const wisp_image *image, const char *path)
{
    if (!image || !path)
        return wisp_fail(image ? image->ctx : NULL, WISP_STATUS_INVALID_ARGUMENT,
                         "wisp_image_write_pfm: image and path must not be NULL");
    wisp_context *ctx = image->ctx;
    size_t rowbytes = (size_t)image->width * 12;
    unsigned char *row = malloc(rowbytes);
    if (!row)
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory", path);
    atomic_file f;
    wisp_status s = atomic_file_open(ctx, &f, path);
    if (s != WISP_STATUS_OK) {
        free(row);
        return s;
    }
    int ok = fprintf(f.fp, "PF\n%d %d\n-1.0\n", image->width, image->height) > 0;
    for (int y = image->height - 1; ok && y >= 0; y--) {
        const float *src = image->pixels + (size_t)y * (size_t)image->width * 3;
        for (size_t i = 0; i < (size_t)image->width * 3; i++)
            put_le32(row + 4 * i, src[i]);
        ok = fwrite(row, 1, rowbytes, f.fp) == rowbytes;
    }
    free(row);
    if (!ok) {
        atomic_file_abort(&f);
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: write failed", path);
    }
    return atomic_file_commit(ctx, &f);
}

/* Reads one whitespace-delimited header token. */
static int pfm_token(FILE *fp, char *buf, size_t n)
{
    int c;
    size_t k = 0;
    do
        c = fgetc(fp);
    while (c == ' ' || c == '\n' || c == '\r' || c == '\t');
    while (c != EOF && c != ' ' && c != '\n' && c != '\r' && c != '\t') {
        if (k + 1 >= n)
            return 0;
        buf[k++] = (char)c;
        c = fgetc(fp);
    }
    buf[k] = '\0';
    return k > 0; /* the single whitespace after the scale has been consumed */
}

wisp_status image_read_pfm(wisp_context *ctx, const char *path, wisp_image **out)
{
    if (!path || !out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "wisp_image_read_pfm: path and out must not be NULL");
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot open for reading", path);
    char tag[8], ws[32], hs[32], ss[64];
    char *e1, *e2, *e3;
    if (!pfm_token(fp, tag, sizeof tag) || !pfm_token(fp, ws, sizeof ws) ||
        !pfm_token(fp, hs, sizeof hs) || !pfm_token(fp, ss, sizeof ss)) {
        fclose(fp);
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: not a PFM file (bad header)", path);
    }
    long w = strtol(ws, &e1, 10), h = strtol(hs, &e2, 10);
    double scale = strtod(ss, &e3);
    int colour = strcmp(tag, "PF") == 0, grey = strcmp(tag, "Pf") == 0;
    if ((!colour && !grey) || *e1 || *e2 || *e3 || w <= 0 || h <= 0 || w > 1 << 24 ||
        h > 1 << 24 || scale == 0.0 || scale != scale) {
        fclose(fp);
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: not a PFM file (bad header)", path);
    }
    wisp_image *im;
    wisp_status s = image_alloc(ctx, (int)w, (int)h, &im);
    if (s != WISP_STATUS_OK) {
        fclose(fp);
        return s;
    }
    int ch = colour ? 3 : 1, little = scale < 0;
    size_t rowbytes = (size_t)w * (size_t)ch * 4;
    unsigned char *row = malloc(rowbytes);
    int ok = row != NULL;
    for (long y = h - 1; ok && y >= 0; y--) {
        ok = fread(row, 1, rowbytes, fp) == rowbytes;
        float *dst = im->pixels + (size_t)y * (size_t)w * 3;
        for (long x = 0; ok && x < w; x++)
            for (int c = 0; c < 3; c++)
                dst[3 * x + c] = get32(row + 4 * ((size_t)x * ch + (ch == 3 ? c : 0)), little);
    }
    free(row);
    fclose(fp);
    if (!ok) {
        image_destroy(im);
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: truncated PFM data", path);
    }
    *out = im;
    return WISP_STATUS_OK;
}
