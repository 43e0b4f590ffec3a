/* context.c: the root context's identity and per-thread error messages, the
 * status texts, thread count and limits. */
#include "context.h"

#include <omp.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Each thread keeps the last message of the few contexts it failed on
 * most recently: a slot per (thread, context), so two threads failing on
 * one context at once never share a buffer.  A thread that reports errors
 * on more contexts than ERROR_SLOTS reuses the oldest slot. */
#define ERROR_SLOTS 4

typedef struct error_slot {
    uint64_t id; /* the context's identity; 0 = free */
    char text[WISP_ERROR_MAX];
} error_slot;

static _Thread_local error_slot error_slots[ERROR_SLOTS];
static _Thread_local unsigned error_next;
static _Atomic uint64_t context_ids;

void context_init(wisp_context *ctx) { ctx->id = ++context_ids; }

static error_slot *slot_of(const wisp_context *ctx)
{
    for (int i = 0; i < ERROR_SLOTS; i++)
        if (error_slots[i].id == ctx->id)
            return &error_slots[i];
    return NULL;
}

wisp_status wisp_fail(wisp_context *ctx, wisp_status status, const char *fmt, ...)
{
    if (ctx) {
        error_slot *e = slot_of(ctx);
        if (!e) {
            e = &error_slots[error_next++ % ERROR_SLOTS];
            e->id = ctx->id;
        }
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->text, sizeof e->text, fmt, ap);
        va_end(ap);
        if (ctx->log)
            ctx->log(ctx->log_user, 2, e->text);
    }
    return status;
}

const char *status_text(wisp_status status)
{
    switch (status) {
    case WISP_STATUS_OK: return "ok";
    case WISP_STATUS_INVALID_ARGUMENT: return "invalid argument";
    case WISP_STATUS_OUT_OF_MEMORY: return "out of memory";
    case WISP_STATUS_IO: return "input/output error";
    case WISP_STATUS_PARSE: return "malformed input";
    case WISP_STATUS_CANCELLED: return "cancelled";
    case WISP_STATUS_UNSUPPORTED: return "not supported by this build";
    case WISP_STATUS_INTERNAL: return "internal error";
    }
    return "unknown status";
}

const char *context_error(const wisp_context *ctx)
{
    const error_slot *e = ctx ? slot_of(ctx) : NULL;
    return e ? e->text : "";
}

void wisp_clear_error(wisp_context *ctx)
{
    error_slot *e = ctx ? slot_of(ctx) : NULL;
    if (e)
        e->text[0] = '\0';
}

int wisp_thread_count(const wisp_context *ctx)
{
    int n = ctx ? ctx->threads : 0;
    if (n <= 0)
        n = omp_get_num_procs();
    return n > 0 ? n : 1;
}

int wisp_mul3_size(size_t a, size_t b, size_t c, size_t *out)
{
    size_t ab;
    if (__builtin_mul_overflow(a, b, &ab) || __builtin_mul_overflow(ab, c, &ab))
        return 0;
    *out = ab;
    return 1;
}

size_t wisp_alloc_limit(void)
{
    /* Physical memory is the ceiling: asking the allocator for more only
     * defers the failure to the OOM killer, which loses the user's work. */
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    uint64_t phys = (pages > 0 && page > 0) ? (uint64_t)pages * (uint64_t)page : (uint64_t)1 << 32;
    uint64_t limit = phys / 4 * 3;
    const char *env = getenv("WISP_MAX_ALLOC");
    if (env && *env) {
        char *end;
        unsigned long long v = strtoull(env, &end, 10);
        if (*end == '\0' && v > 0 && v < limit)
            limit = v;
    }
    return limit > SIZE_MAX ? SIZE_MAX : (size_t)limit;
}
