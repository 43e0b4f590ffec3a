/* df3.c: POV-Ray density files (POVRAY.md section 1, from POV-Ray 3.7's
 * source): a 6-byte header of three unsigned 16-bit big-endian sizes
 * Sx, Sy, Sz, then Sx*Sy*Sz unsigned big-endian integers of 1, 2 or 4 bytes,
 * x fastest, then y, then z.  The width is known only from the file size;
 * POV-Ray reads a value as integer / (2^bits - 1).
 *
 * Writing: value = round(clamp(v / scale, 0, 1) (2^bits - 1)), so the
 * integer maximum stands for `scale` (absolute density survives if the
 * reader multiplies by the same scale); slabs of whole slices (about 4 MB)
 * are encoded (SSE2 for 8 and 16 bits, 8 values at a time) and written
 * through atomic_file.h, so a failure never leaves a partial file. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "atomic_file.h"
#include "context.h"
#include "df3.h"
#include "grid.h"
#include "struct_size.h"

#define DF3_MAX_DIM 65535u

void df3_options_default(wisp_df3_options *opt)
{
    if (!opt)
        return;
    opt->size = sizeof *opt;
    opt->bits = 16;
    opt->scale = 0.0;
    opt->pad = 0;
}

/* The largest value above 0 (0 if none; NaN compares false: ignored), in
 * eight independent lanes so the loop runs at load speed rather than at the
 * latency of one compare chain.  The lanes' maxima combine to the same
 * value as one running maximum: each is 0 or a value of the grid. */
static float grid_max_value(const float *d, size_t n)
{
    float m[8] = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    size_t i = 0;
    for (; i + 8 <= n; i += 8)
        for (int l = 0; l < 8; l++)
            m[l] = d[i + l] > m[l] ? d[i + l] : m[l];
    for (; i < n; i++)
        m[0] = d[i] > m[0] ? d[i] : m[0];
    float r = 0.0f;
    for (int l = 0; l < 8; l++)
        r = m[l] > r ? m[l] : r;
    return r;
}

static inline void put_be(unsigned char *p, uint32_t v, int bytes)
{
    for (int b = bytes - 1; b >= 0; b--) {
        p[b] = (unsigned char)(v & 0xffu);
        v >>= 8;
    }
}

/* clamp(v/scale, 0, 1) (2^bits - 1), rounded half up, as u = v k clamped to
 * [0, maxint] then truncated after + 0.5: NaN and u <= 0 give 0 (the first
 * comparison is false for NaN), u >= maxint gives maxint (maxint + 0.5
 * truncates to maxint), and in between (uint32_t)(u + 0.5) is the rounding:
 * the same integers as the obvious branchy form (test_df3 compares them on
 * awkward values). */
static inline double df3_level(float v, double k, double maxint)
{
    double u = (double)v * k;
    u = u > 0.0 ? u : 0.0;
    return u < maxint ? u : maxint;
}

#if defined(__SSE2__)
/* df3_level for 8 values at once, truncated to int32 after + 0.5, in two
 * vectors of 4.  MAXPD/MINPD are exactly a > b ? a : b and a < b ? a : b
 * (the second operand when either is NaN), so NaN goes to 0 as above;
 * CVTTPD2DQ truncates like the cast.  (GCC does not if-convert the scalar
 * comparisons itself: they may trap.) */
static inline void df3_levels8(const float *src, __m128d k, __m128d maxint, __m128i *lo,
                               __m128i *hi)
{
    const __m128d zero = _mm_setzero_pd(), half = _mm_set1_pd(0.5);
    __m128 a = _mm_loadu_ps(src), b = _mm_loadu_ps(src + 4);
    __m128d d[4] = {_mm_cvtps_pd(a), _mm_cvtps_pd(_mm_movehl_ps(a, a)), _mm_cvtps_pd(b),
                    _mm_cvtps_pd(_mm_movehl_ps(b, b))};
    __m128i q[4];
    for (int i = 0; i < 4; i++) {
        __m128d u = _mm_min_pd(_mm_max_pd(_mm_mul_pd(d[i], k), zero), maxint);
        q[i] = _mm_cvttpd_epi32(_mm_add_pd(u, half)); /* two int32 in the low half */
    }
    *lo = _mm_unpacklo_epi64(q[0], q[1]);
    *hi = _mm_unpacklo_epi64(q[2], q[3]);
}
#endif

/* One row of n values, big-endian, for each width. */
static void encode_row8(const float *src, size_t n, double k, unsigned char *dst)
{
    size_t x = 0;
#if defined(__SSE2__)
    const __m128d kv = _mm_set1_pd(k), mv = _mm_set1_pd(255.0);
    for (; x + 8 <= n; x += 8) {
        __m128i lo, hi;
        df3_levels8(src + x, kv, mv, &lo, &hi);
        __m128i w = _mm_packs_epi32(lo, hi); /* <= 255: no saturation */
        _mm_storel_epi64((__m128i *)(void *)(dst + x), _mm_packus_epi16(w, w));
    }
#endif
    for (; x < n; x++)
        dst[x] = (unsigned char)(uint32_t)(df3_level(src[x], k, 255.0) + 0.5);
}

static void encode_row16(const float *src, size_t n, double k, unsigned char *dst)
{
    size_t x = 0;
#if defined(__SSE2__)
    const __m128d kv = _mm_set1_pd(k), mv = _mm_set1_pd(65535.0);
    const __m128i bias32 = _mm_set1_epi32(32768), bias16 = _mm_set1_epi16((short)0x8000);
    for (; x + 8 <= n; x += 8) {
        __m128i lo, hi;
        df3_levels8(src + x, kv, mv, &lo, &hi);
        /* 0..65535 into uint16 lanes: PACKSSDW saturates signed, so shift
         * by 32768 into the int16 range and back. */
        __m128i w = _mm_xor_si128(
            _mm_packs_epi32(_mm_sub_epi32(lo, bias32), _mm_sub_epi32(hi, bias32)), bias16);
        w = _mm_or_si128(_mm_slli_epi16(w, 8), _mm_srli_epi16(w, 8)); /* big-endian */
        _mm_storeu_si128((__m128i *)(void *)(dst + 2 * x), w);
    }
#endif
    for (; x < n; x++) {
        uint32_t q = (uint32_t)(df3_level(src[x], k, 65535.0) + 0.5);
        dst[2 * x] = (unsigned char)(q >> 8);
        dst[2 * x + 1] = (unsigned char)q;
    }
}

static void encode_row32(const float *src, size_t n, double k, unsigned char *dst)
{
    for (size_t x = 0; x < n; x++) {
        uint32_t q = (uint32_t)(df3_level(src[x], k, 4294967295.0) + 0.5);
        dst[4 * x] = (unsigned char)(q >> 24);
        dst[4 * x + 1] = (unsigned char)(q >> 16);
        dst[4 * x + 2] = (unsigned char)(q >> 8);
        dst[4 * x + 3] = (unsigned char)q;
    }
}

/* Bytes per write call: whole slices gathered up to about 4 MB, so a 256^3
 * 16-bit grid takes 9 writes rather than 257.  (Starting write-back early
 * with sync_file_range was tried and measured no faster than leaving it all
 * to atomic_file's fsync.) */
#define DF3_WRITE_BYTES ((size_t)4 << 20)

wisp_status df3_write(const wisp_grid *grid, const char *path, const wisp_df3_options *opt)
{
    if (!grid)
        return WISP_STATUS_INVALID_ARGUMENT;
    wisp_context *ctx = grid->ctx;
    if (!path || !*path)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "write df3: the path is empty");
    wisp_df3_options o;
    df3_options_default(&o);
    wisp_status st;
    if (opt && (st = struct_size_read(ctx, "wisp_df3_options", &o, sizeof o, opt, sizeof o)))
        return st;
    if (o.bits != 8 && o.bits != 16 && o.bits != 32)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: df3 bits %d must be 8, 16 or 32",
                         path, o.bits);
    if (!isfinite(o.scale) || o.scale < 0.0)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: df3 scale %g must be finite and >= 0 (0: the grid's maximum)", path,
                         o.scale);
    if (o.pad < 0 || o.pad > (int)DF3_MAX_DIM)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: df3 pad %d must be in 0..%u",
                         path, o.pad, DF3_MAX_DIM);
    const size_t pad = (size_t)o.pad;
    size_t S[3];
    static const char axis[3] = {'x', 'y', 'z'};
    for (int a = 0; a < 3; a++) {
        S[a] = grid->dims[a] + 2 * pad;
        if (grid->dims[a] > DF3_MAX_DIM || S[a] > DF3_MAX_DIM)
            return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                             "%s: df3 sizes are 16-bit: %c size %zu (%zu voxels + 2 x %zu padding) "
                             "is above %u",
                             path, axis[a], S[a], grid->dims[a], pad, DF3_MAX_DIM);
    }
    const size_t nx = grid->dims[0], ny = grid->dims[1], nz = grid->dims[2];
    const int bytes = o.bits / 8;
    double scale = o.scale;
    if (scale == 0.0) {
        float m = grid_max_value(grid->data, nx * ny * nz);
        scale = m > 0.0f ? (double)m : 1.0;
    }
    const double maxint = o.bits == 32 ? 4294967295.0 : (double)((1u << o.bits) - 1u);
    const double k = maxint / scale;
    /* A slab of whole slices of about DF3_WRITE_BYTES (at least one). */
    const size_t slice = S[0] * S[1] * (size_t)bytes;
    size_t slab_slices = slice ? DF3_WRITE_BYTES / slice : 1;
    if (slab_slices < 1)
        slab_slices = 1;
    if (slab_slices > S[2])
        slab_slices = S[2] ? S[2] : 1;
    const size_t slab = slice * slab_slices;
    unsigned char *buf = malloc(slab ? slab : 1);
    if (!buf)
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: cannot allocate a %zu-byte slab",
                         path, slab);

    atomic_file f;
    wisp_status s = atomic_file_open(ctx, &f, path);
    if (s != WISP_STATUS_OK) {
        free(buf);
        return s;
    }
    unsigned char header[6];
    put_be(header + 0, (uint32_t)S[0], 2);
    put_be(header + 2, (uint32_t)S[1], 2);
    put_be(header + 4, (uint32_t)S[2], 2);
    int ok = fwrite(header, 1, 6, f.fp) == 6;
    for (size_t z0 = 0; ok && z0 < S[2]; z0 += slab_slices) {
        const size_t zn = S[2] - z0 < slab_slices ? S[2] - z0 : slab_slices;
        /* Padding is zeros: cleared only when there is any. */
        if (pad > 0)
            memset(buf, 0, slice * zn);
        for (size_t dz = 0; dz < zn; dz++) {
            const size_t z = z0 + dz;
            if (z < pad || z >= pad + nz)
                continue;
            unsigned char *sl = buf + dz * slice;
            for (size_t y = 0; y < ny; y++) {
                const float *src = grid->data + nx * (y + ny * (z - pad));
                unsigned char *dst = sl + (size_t)bytes * (pad + S[0] * (y + pad));
                if (bytes == 1)
                    encode_row8(src, nx, k, dst);
                else if (bytes == 2)
                    encode_row16(src, nx, k, dst);
                else
                    encode_row32(src, nx, k, dst);
            }
        }
        ok = fwrite(buf, 1, slice * zn, f.fp) == slice * zn;
    }
    free(buf);
    if (!ok) {
        int e = errno;
        atomic_file_abort(&f);
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: write failed: %s", path,
                         e ? strerror(e) : "short write");
    }
    return atomic_file_commit(ctx, &f);
}

wisp_status df3_read(wisp_context *ctx, const char *path, wisp_grid **out)
{
    if (!out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "read df3: out is NULL");
    *out = NULL;
    if (!path || !*path)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "read df3: the path is empty");
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot open df3 file: %s", path,
                         strerror(errno));
    struct stat st;
    if (fstat(fileno(fp), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(fp);
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: not a regular file", path);
    }
    const uint64_t size = (uint64_t)st.st_size;
    unsigned char header[6];
    if (size < 6 || fread(header, 1, 6, fp) != 6) {
        fclose(fp);
        return wisp_fail(ctx, WISP_STATUS_PARSE,
                         "%s: truncated df3 header: the file has %llu bytes, the header needs 6",
                         path, (unsigned long long)size);
    }
    const size_t S[3] = {(size_t)header[0] << 8 | header[1], (size_t)header[2] << 8 | header[3],
                         (size_t)header[4] << 8 | header[5]};
    const uint64_t n = (uint64_t)S[0] * S[1] * S[2], L = size - 6;
    int bytes = 0;
    if (n == 0 && L == 0)
        bytes = 1; /* POV-Ray: a zero size gives density 0; no data to read */
    else if (n > 0 && L == n)
        bytes = 1;
    else if (n > 0 && L == 2 * n)
        bytes = 2;
    else if (n > 0 && L == 4 * n)
        bytes = 4;
    if (!bytes) {
        fclose(fp);
        return wisp_fail(ctx, WISP_STATUS_PARSE,
                         "%s: invalid density file size: %llu bytes after the 6-byte header for "
                         "%zu x %zu x %zu = %llu voxels; a df3 needs exactly %llu (8-bit), %llu "
                         "(16-bit) or %llu (32-bit)",
                         path, (unsigned long long)L, S[0], S[1], S[2], (unsigned long long)n,
                         (unsigned long long)n, (unsigned long long)(2 * n),
                         (unsigned long long)(4 * n));
    }
    wisp_grid *g;
    wisp_status s = grid_alloc(ctx, S[0], S[1], S[2], path, &g);
    if (s != WISP_STATUS_OK) {
        fclose(fp);
        return s;
    }
    if (n == 0) {
        /* No voxels, so no data and no slice buffer: a 65280 x 63231 x 0
         * header must not ask for a 4 GB slice (a fuzz finding). */
        fclose(fp);
        *out = g;
        return WISP_STATUS_OK;
    }
    const double inv = 1.0 / (bytes == 1 ? 255.0 : bytes == 2 ? 65535.0 : 4294967295.0);
    const size_t per_slice = S[0] * S[1], slice_bytes = per_slice * (size_t)bytes;
    unsigned char *buf = malloc(slice_bytes ? slice_bytes : 1);
    if (!buf) {
        fclose(fp);
        grid_destroy(g);
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: cannot allocate a %zu-byte slice",
                         path, slice_bytes);
    }
    for (size_t z = 0; n > 0 && z < S[2]; z++) {
        if (fread(buf, 1, slice_bytes, fp) != slice_bytes) {
            int e = ferror(fp) ? errno : 0;
            free(buf);
            fclose(fp);
            grid_destroy(g);
            return wisp_fail(ctx, e ? WISP_STATUS_IO : WISP_STATUS_PARSE,
                             "%s: df3 data ends early in slice z = %zu%s%s", path, z,
                             e ? ": " : "", e ? strerror(e) : "");
        }
        float *dst = g->data + z * per_slice;
        for (size_t i = 0; i < per_slice; i++) {
            const unsigned char *p = buf + i * (size_t)bytes;
            uint32_t q = 0;
            for (int b = 0; b < bytes; b++)
                q = q << 8 | p[b];
            dst[i] = (float)((double)q * inv);
        }
    }
    free(buf);
    fclose(fp);
    *out = g;
    return WISP_STATUS_OK;
}
