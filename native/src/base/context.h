/* context.h: the root context (threads, log, last error) and error helpers. */
#ifndef WISP_CONTEXT_H
#define WISP_CONTEXT_H

#include <stdint.h>

#include "wisp/wisp.h"

#define WISP_ERROR_MAX 1024

/* The last error is kept per calling thread (context.c), so threads that
 * fail on one context at once each read their own message; the context
 * holds only an identity that outlives the reuse of its address. */
struct wisp_context {
    int threads;             /* 0 = all cores */
    wisp_log_fn log;
    void *log_user;
    uint64_t id;             /* unique in the process, set by context_init */
};

/* Gives a freshly zeroed context its identity. */
void context_init(wisp_context *ctx);

/* Records a printf-style message on ctx (if not NULL) and returns status, so
 * that callers can write: return wisp_fail(ctx, WISP_STATUS_IO, "%s: ...", path); */
wisp_status wisp_fail(wisp_context *ctx, wisp_status status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* The message of the last failed call on ctx ("" if none or ctx is NULL). */
const char *context_error(const wisp_context *ctx);
/* Static English text for a status (wisp_status_string). */
const char *status_text(wisp_status status);
/* Clears the last error. */
void wisp_clear_error(wisp_context *ctx);
/* Number of threads to use for ctx (resolves 0 to the core count). */
int wisp_thread_count(const wisp_context *ctx);

/* Overflow-checked product a*b*c; returns 0 (and *out untouched) on overflow. */
int wisp_mul3_size(size_t a, size_t b, size_t c, size_t *out);
/* Largest allocation the library attempts in one piece (bytes): the smaller of
 * physical memory * 3/4 and WISP_MAX_ALLOC if the environment sets it. */
size_t wisp_alloc_limit(void);

#endif
