/* api_core.c: the API boundary for status, version and the context.  The
 * boundary is the api_*.c family, one file per public-header section; each
 * checks handles and arguments and turns failures into a status plus a
 * message on the context, so inner files can assume valid input. */
#include <stdlib.h>

#include "context.h"

const char *wisp_status_string(wisp_status status) { return status_text(status); }

uint32_t wisp_version_number(void) { return WISP_VERSION_NUMBER; }
const char *wisp_version_string(void) { return WISP_VERSION_STRING; }

wisp_status wisp_context_create(wisp_context **out)
{
    if (!out)
        return WISP_STATUS_INVALID_ARGUMENT;
    *out = calloc(1, sizeof **out);
    if (!*out)
        return WISP_STATUS_OUT_OF_MEMORY;
    context_init(*out);
    return WISP_STATUS_OK;
}

void wisp_context_destroy(wisp_context *ctx) { free(ctx); }

wisp_status wisp_context_set_threads(wisp_context *ctx, int threads)
{
    if (!ctx)
        return WISP_STATUS_INVALID_ARGUMENT;
    if (threads < 0 || threads > 1024)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "threads: %d is outside 0..1024", threads);
    ctx->threads = threads;
    return WISP_STATUS_OK;
}

int wisp_context_threads(const wisp_context *ctx) { return ctx ? wisp_thread_count(ctx) : 1; }

void wisp_context_set_log(wisp_context *ctx, wisp_log_fn fn, void *user)
{
    if (ctx) {
        ctx->log = fn;
        ctx->log_user = user;
    }
}

const char *wisp_context_last_error(const wisp_context *ctx) { return context_error(ctx); }
