/* pov_msgrid.c: solving and staging the multiple-scattering light grid
 * that export-pov writes as emitting media (pov_msgrid.h). */
#define _POSIX_C_SOURCE 200809L
#include "pov_msgrid.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "context.h"
#include "df3.h"
#include "grid.h"
#include "march_msgrid.h"
#include "march_path.h"

wisp_status pov_msgrid_build(const wisp_scene *scene, double time, march_ctx *mc,
                             wisp_progress_fn progress, void *user)
{
    wisp_context *ctx = scene->ctx;
    wisp_status st = march_ctx_init(mc, scene, WISP_INTEGRATOR_POV37, (float)time);
    if (st != WISP_STATUS_OK)
        return st;
    int nthreads = wisp_thread_count(ctx);
    march_scratch *scr = calloc((size_t)nthreads, sizeof *scr);
    int ok = scr != NULL;
    for (int t = 0; ok && t < nthreads; t++)
        ok = march_scratch_init(&scr[t], mc);
    if (!ok)
        st = wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "export: out of memory");
    /* the same steps as a pov37 render's (render.c), so the same grid */
    if (st == WISP_STATUS_OK)
        st = march_ctx_cache(mc, progress, user);
    if (st == WISP_STATUS_OK)
        st = march_path_prepare(mc);
    if (st == WISP_STATUS_OK)
        st = march_msgrid_build(mc, scr, nthreads, march_msgrid_res(scene), scene->march.ms_paths, progress,
                                user);
    if (scr)
        for (int t = 0; t < nthreads; t++)
            march_scratch_release(&scr[t]);
    free(scr);
    if (st == WISP_STATUS_CANCELLED)
        wisp_fail(ctx, st, "export cancelled");
    return st;
}

static char *name_of(const char *a, const char *b, const char *c)
{
    size_t n = strlen(a) + strlen(b) + strlen(c) + 1;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, "%s%s%s", a, b, c);
    return s;
}

/* Whether J's three channels agree at every node. */
static int grid_grey(const march_msgrid *g, size_t count)
{
    for (size_t q = 0; q < count; q++)
        if (g->node[q].x != g->node[q].y || g->node[q].x != g->node[q].z)
            return 0;
    return 1;
}

wisp_status pov_msgrid_stage(wisp_context *ctx, const march_msgrid *g, const char *dir, const char *stem,
                             const char *name, const char *suffix, int bits, pov_ms_out *out)
{
    memset(out, 0, sizeof *out);
    if (!g->node)
        return WISP_STATUS_OK;
    size_t count = (size_t)g->n[0] * (size_t)g->n[1] * (size_t)g->n[2];
    out->channels = grid_grey(g, count) ? 1 : 3;
    for (int a = 0; a < 3; a++)
        out->n[a] = g->n[a];
    static const char *const tags[] = {"_r", "_g", "_b"};
    char part[64];
    snprintf(part, sizeof part, ".part%ld", (long)getpid());
    for (int c = 0; c < out->channels; c++) {
        char tail[128];
        snprintf(tail, sizeof tail, "_ms%s%s.df3", out->channels == 3 ? tags[c] : "", suffix);
        out->file[c] = name_of(stem, "_", name);
        char *f = out->file[c] ? name_of(out->file[c], tail, "") : NULL;
        free(out->file[c]);
        out->file[c] = f;
        out->path[c] = f ? name_of(dir, f, "") : NULL;
        out->part[c] = out->path[c] ? name_of(out->path[c], part, "") : NULL;
        if (!out->part[c])
            return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "export: out of memory");
        wisp_grid *grid = NULL;
        wisp_status st = grid_alloc(ctx, (size_t)g->n[0], (size_t)g->n[1], (size_t)g->n[2], "export", &grid);
        if (st)
            return st;
        float *d = grid ? grid->data : NULL, mx = 0.0f;
        for (size_t q = 0; q < count; q++) {
            float v = c == 0 ? g->node[q].x : c == 1 ? g->node[q].y : g->node[q].z;
            d[q] = v > 0.0f ? v : 0.0f;
            mx = d[q] > mx ? d[q] : mx;
        }
        out->scale[c] = mx > 0.0f ? (double)mx : 1.0;
        wisp_df3_options o;
        df3_options_default(&o);
        o.bits = bits;
        o.scale = out->scale[c];
        st = df3_write(grid, out->part[c], &o);
        grid_destroy(grid);
        if (st)
            return st;
        out->staged[c] = 1;
    }
    return WISP_STATUS_OK;
}

wisp_status pov_msgrid_commit(wisp_context *ctx, pov_ms_out *out)
{
    for (int c = 0; c < out->channels; c++) {
        if (!out->staged[c])
            continue;
        if (rename(out->part[c], out->path[c]) != 0)
            return wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot rename the staged df3 into place", out->path[c]);
        out->staged[c] = 0;
    }
    return WISP_STATUS_OK;
}

void pov_msgrid_release(pov_ms_out *out)
{
    for (int c = 0; c < 3; c++) {
        if (out->staged[c] && out->part[c])
            unlink(out->part[c]);
        free(out->file[c]);
        free(out->path[c]);
        free(out->part[c]);
        out->file[c] = out->path[c] = out->part[c] = NULL;
        out->staged[c] = 0;
    }
}
