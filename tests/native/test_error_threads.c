/* test_error_threads.c: two threads whose calls on one context fail at the
 * same moment each read their own message (wisp_context_last_error is per
 * calling thread).
 *
 * One committed scene is shared, as wisp.h allows ("the scene may be
 * rendered by several threads at once").  Thread A renders it with a
 * negative width, thread B with 70000 samples per pixel; both start
 * together at a barrier and repeat ROUNDS times, reading the message right
 * after each failure.  Then, so that the overlap does not depend on luck,
 * LOCKSTEP rounds in which A fails, B fails, and only then both read (three
 * barriers a round): with one buffer per context A would read B's text.
 * Each thread must read exactly its own text every round (0 mismatches).
 * Last: a thread that never failed on the context reads "". */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <string.h>

#include "check.h"
#include <wisp/wisp.h>

#define ROUNDS 2000
#define LOCKSTEP 200

static const char *scene_text =
    "{\"camera\": {\"position\": [0, -4, 0], \"look_at\": [0, 0, 0]},"
    " \"image\": {\"width\": 8, \"height\": 8},"
    " \"volumes\": [{\"model\": \"uniform\"}]}";

typedef struct worker {
    const wisp_scene *scene;
    wisp_context *ctx;
    pthread_barrier_t *barrier;
    size_t width;
    int spp;
    const char *expect; /* the message this thread's failure gives */
    int mismatches;
    int statuses_ok;
    char last[256];
} worker;

static void *run(void *arg)
{
    worker *w = arg;
    wisp_render_options opt;
    wisp_render_options_default(&opt);
    opt.width = w->width;
    opt.spp = w->spp;
    pthread_barrier_wait(w->barrier);
    for (int i = 0; i < ROUNDS; i++) {
        wisp_image *im = NULL;
        wisp_status s = wisp_render(w->scene, &opt, NULL, NULL, &im);
        w->statuses_ok += s == WISP_STATUS_INVALID_ARGUMENT && im == NULL;
        const char *msg = wisp_context_last_error(w->ctx);
        if (strcmp(msg, w->expect)) {
            w->mismatches++;
            snprintf(w->last, sizeof w->last, "%s", msg);
        }
    }
    for (int i = 0; i < LOCKSTEP; i++) {
        wisp_image *im = NULL;
        pthread_barrier_wait(w->barrier);
        if (w->spp == 0) /* A fails first */
            w->statuses_ok += wisp_render(w->scene, &opt, NULL, NULL, &im) != WISP_STATUS_OK;
        pthread_barrier_wait(w->barrier);
        if (w->spp != 0) /* then B */
            w->statuses_ok += wisp_render(w->scene, &opt, NULL, NULL, &im) != WISP_STATUS_OK;
        pthread_barrier_wait(w->barrier);
        const char *msg = wisp_context_last_error(w->ctx);
        if (strcmp(msg, w->expect)) {
            w->mismatches++;
            snprintf(w->last, sizeof w->last, "%s", msg);
        }
    }
    return NULL;
}

static void *read_only(void *arg)
{
    worker *w = arg;
    snprintf(w->last, sizeof w->last, "%s", wisp_context_last_error(w->ctx));
    return NULL;
}

int main(void)
{
    wisp_context *ctx = NULL;
    wisp_scene *scene = NULL;
    CHECK(wisp_context_create(&ctx) == WISP_STATUS_OK);
    CHECK_OK(ctx, wisp_scene_parse(ctx, scene_text, NULL, "threads.json", &scene));
    if (!scene)
        return check_summary();
    pthread_barrier_t barrier;
    pthread_barrier_init(&barrier, NULL, 2);
    worker a = {scene, ctx, &barrier, 70000, 0,
                "render: width and height must be 0..65536 (0 keeps the scene's), got 70000 x 0",
                0, 0, ""};
    worker b = {scene, ctx, &barrier, 0, 70000, "render: spp 70000 is outside 1..65536", 0, 0, ""};
    pthread_t ta, tb;
    pthread_create(&ta, NULL, run, &a);
    pthread_create(&tb, NULL, run, &b);
    pthread_join(ta, NULL);
    pthread_join(tb, NULL);
    pthread_barrier_destroy(&barrier);
    CHECK(a.statuses_ok == ROUNDS + LOCKSTEP);
    CHECK(b.statuses_ok == ROUNDS + LOCKSTEP);
    CHECK(a.mismatches == 0);
    CHECK(b.mismatches == 0);
    if (a.mismatches || b.mismatches)
        fprintf(stderr, "A read \"%s\" (%d times wrong), B read \"%s\" (%d times wrong)\n", a.last,
                a.mismatches, b.last, b.mismatches);
    /* This thread never failed on ctx: its message is still empty, and a
     * fresh thread's too. */
    CHECK(strcmp(wisp_context_last_error(ctx), "") == 0);
    worker c = {scene, ctx, NULL, 0, 0, "", 0, 0, "unset"};
    pthread_t tc;
    pthread_create(&tc, NULL, read_only, &c);
    pthread_join(tc, NULL);
    CHECK(strcmp(c.last, "") == 0);
    /* And this thread's own failure is its own to read. */
    wisp_render_options opt;
    wisp_render_options_default(&opt);
    opt.height = 70000;
    wisp_image *im = NULL;
    CHECK(wisp_render(scene, &opt, NULL, NULL, &im) == WISP_STATUS_INVALID_ARGUMENT);
    CHECK(strcmp(wisp_context_last_error(ctx),
                 "render: width and height must be 0..65536 (0 keeps the scene's), got 0 x 70000") == 0);
    wisp_scene_destroy(scene);
    wisp_context_destroy(ctx);
    return check_summary();
}
