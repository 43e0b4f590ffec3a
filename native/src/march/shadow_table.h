/* shadow_table.h: layer 5, precomputed light transmittance (Kajiya and Von
 * Herzen 1984; Ebert et al. 2003, the thesis's suggested speed-up, 4.2).
 *
 * For each light l and volume v: a grid of nodes over v's bounding box
 * holding the transmittance of light l at the node for the scattering of v
 * (exp(-optical depth) through every volume that shadows v, computed with the
 * integrator's own shadow-ray scheme).  Samples look it up trilinearly
 * instead of tracing a shadow ray.  Solids are not in the table: the marcher
 * still tests them exactly per sample, so solid shadows stay sharp.
 * Directional lights on a lone self-shadowing volume (exact integrator) are
 * swept slice by slice (one density sample per node); everything else takes
 * one shadow ray per node. */
#ifndef WISP_SHADOW_TABLE_H
#define WISP_SHADOW_TABLE_H

#include <stddef.h>

#include "march.h"

typedef struct shadow_table {
    size_t n[3];  /* nodes per axis, >= 2 */
    vec3 min;     /* node (0,0,0) */
    vec3 inv_h;   /* 1 / node spacing per axis */
    float *T;     /* 3 floats per node, x fastest */
} shadow_table;

typedef struct shadow_tables {
    size_t light_count, volume_count;
    shadow_table *t; /* [light * volume_count + volume] */
} shadow_tables;

/* Builds every table with res voxels along the longest side of each volume's
 * box, in parallel with one scratch per thread (scr[0..threads)).  The
 * values do not depend on the thread count.  WISP_STATUS_OUT_OF_MEMORY (with
 * a message on ctx) if the tables exceed the allocation limit. */
wisp_status shadow_tables_build(shadow_tables *st, const march_ctx *mc, int res, int threads,
                                march_scratch *scr, wisp_context *ctx);
void shadow_tables_release(shadow_tables *st);

/* march_shadow_lookup_fn over a shadow_tables (user). */
int shadow_table_lookup(const void *user, size_t light, size_t volume, vec3 p, vec3 *transmittance);

#endif
