/* scene_site.h: where a scene check's message goes.  The builder calls and
 * the scene file reader share their checks (scene_build*.c); a failed check
 * names its field one of two ways: a builder call as
 *   wisp_scene_set_march: table_res: 1 is below the minimum 2
 * and a scene file by its JSON path, through jr_fail (json_read.h), as
 *   scene.json:12: march.table_res: 1 is below the minimum 2 */
#ifndef WISP_SCENE_SITE_H
#define WISP_SCENE_SITE_H

#include "json_read.h"

typedef struct scene_site {
    wisp_context *ctx;
    const json_reader *r; /* the scene file being read; NULL for a builder call */
    const char *where;    /* the call ("wisp_scene_set_march") or the JSON path of the
                           * object the fields belong to ("march", "solids[2]") */
} scene_site;

/* The builder call `call` on ctx. */
static inline scene_site scene_site_call(wisp_context *ctx, const char *call)
{
    return (scene_site){ctx, NULL, call};
}

/* Fails with WISP_STATUS_INVALID_ARGUMENT, naming field (a key or a dotted
 * path below `where`, "pov37.samples"; NULL or "" names `where` itself). */
wisp_status site_fail(const scene_site *site, const char *field, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* site_fail with jr_range_why's words when v lies outside rg. */
wisp_status site_range(const scene_site *site, const char *field, double v, jr_range rg);
/* A whole number in [lo, hi] (an int field always is whole). */
wisp_status site_int(const scene_site *site, const char *field, double v, double lo, double hi);
/* A colour: each channel finite, within the scene's number limit and >= 0. */
wisp_status site_color(const scene_site *site, const char *field, const double c[3]);
/* A point or vector: each component finite and within the number limit. */
wisp_status site_vec(const scene_site *site, const char *field, const double v[3]);

#endif
