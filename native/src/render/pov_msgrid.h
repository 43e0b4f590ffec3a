/* pov_msgrid.h: the multiple-scattering light grid written for POV-Ray.
 *
 * POV-Ray 3.7's media scatter light once.  With the scene's
 * march.pov37.multiple_scattering on, export-pov solves the exact
 * integrator's light grid (march_msgrid.h) as the pov37 integrator does
 * (the same march context, the same node streams, so the same numbers)
 * and writes each scattering volume's J, the mean radiance of the light
 * that has scattered at least once, as a df3 on the grid's own nodes.  The
 * .pov then gives the volume's container a second media that emits
 * sigma_s J: its density is the volume's density df3 times the J df3 (POV-
 * Ray multiplies a media's density blocks) and its emission the
 * scattering colour times both scales.  POV-Ray's emission is isotropic,
 * so the grid's P1 term (the light's direction, march_msgrid_light) is
 * written for the scene's camera: each node's J is the light scattered
 * towards the camera from there (march_msgrid.h), what the pov37
 * integrator reads too.  Another camera would see it wrongly turned.
 *
 * J is written as one df3 when its three channels agree at every node,
 * else as three (one media per channel, emission along one channel). */
#ifndef WISP_POV_MSGRID_H
#define WISP_POV_MSGRID_H

#include "march.h"

/* One volume's J df3s, staged beside the .pov until the export commits. */
typedef struct pov_ms_out {
    int channels;       /* 0: none (the volume has no grid); 1: grey; 3: r, g, b */
    char *file[3];      /* base names, as written in the .pov */
    char *path[3];      /* final paths */
    char *part[3];      /* staging paths */
    int staged[3];
    double scale[3];    /* the J that df3 value 1 stands for, per file */
    int n[3];           /* nodes per axis */
} pov_ms_out;

/* Builds every scattering volume's grid for scene at time, as the pov37
 * integrator does (march_ctx_init with POV37, density caches, majorants,
 * march_msgrid_build on the context's threads) into mc, which the caller
 * releases with march_ctx_release (also after a failure).  Returns
 * CANCELLED or OUT_OF_MEMORY (message on the scene's context). */
wisp_status pov_msgrid_build(const wisp_scene *scene, double time, march_ctx *mc,
                             wisp_progress_fn progress, void *user);

/* Names the df3s of g (stem + "_" + name + "_ms[_r|_g|_b]" + suffix +
 * ".df3" in dir) and writes them to their staging paths with the given df3
 * bits.  A volume without a grid (g->node NULL) gets channels 0 and no
 * files.  Returns OUT_OF_MEMORY or the df3 writer's error. */
wisp_status pov_msgrid_stage(wisp_context *ctx, const march_msgrid *g, const char *dir, const char *stem,
                             const char *name, const char *suffix, int bits, pov_ms_out *out);

/* Renames the staged files onto their names (then nothing is staged). */
wisp_status pov_msgrid_commit(wisp_context *ctx, pov_ms_out *out);

/* Removes what is still staged and frees the names. */
void pov_msgrid_release(pov_ms_out *out);

#endif
