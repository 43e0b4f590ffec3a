/* struct_size.h: the `size` field that opens every public options and
 * stats struct (wisp.h, "Conventions"): how the library reads a caller's
 * struct of possibly another version. */
#ifndef WISP_STRUCT_SIZE_H
#define WISP_STRUCT_SIZE_H

#include <stddef.h>
#include <string.h>

#include "context.h"

/* Reads a caller's struct src (whose first field is its size_t size) into
 * dst, which the caller has filled with this version's defaults (dst_size
 * bytes).  src->size must lie in [first_size, dst_size]: first_size is the
 * struct's size in the first version that had the field (so older callers
 * keep working), dst_size this library's; the bytes beyond src->size keep
 * their defaults.  dst's size field ends up dst_size.  On a bad size the
 * message names `what` and how to fill it. */
static inline wisp_status struct_size_read(wisp_context *ctx, const char *what, void *dst,
                                           size_t dst_size, const void *src, size_t first_size)
{
    size_t n;
    memcpy(&n, src, sizeof n);
    if (n < first_size || n > dst_size)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: size %zu is not a known size of the struct (%zu..%zu bytes): set it "
                         "to sizeof(%s)%s",
                         what, n, first_size, dst_size, what,
                         n == 0 ? ", or fill the struct with its _default() function" : "");
    memcpy((char *)dst + sizeof n, (const char *)src + sizeof n, n - sizeof n);
    memcpy(dst, &dst_size, sizeof dst_size);
    return WISP_STATUS_OK;
}

/* Writes this library's struct src (src_size bytes) into a
 * caller's dst whose size field says how many bytes it has: only those are
 * written (dst->size is kept).  The same size rule as struct_size_read. */
static inline wisp_status struct_size_write(wisp_context *ctx, const char *what, void *dst,
                                            const void *src, size_t src_size, size_t first_size)
{
    size_t n;
    memcpy(&n, dst, sizeof n);
    if (n < first_size || n > src_size)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "%s: size %zu is not a known size of the struct (%zu..%zu bytes): set it "
                         "to sizeof(%s)",
                         what, n, first_size, src_size, what);
    memcpy((char *)dst + sizeof n, (const char *)src + sizeof n, n - sizeof n);
    return WISP_STATUS_OK;
}

#endif
