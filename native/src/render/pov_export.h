/* pov_export.h: layer 7, the POV-Ray 3.7 scene writer (a .pov plus one df3
 * per volume).  api_export.c checks the arguments and calls pov_export_write;
 * this layer assumes valid input.  The mapping it implements is documented
 * in docs/povray.md and follows shared/design/POVRAY.md. */
#ifndef WISP_POV_EXPORT_H
#define WISP_POV_EXPORT_H

#include "scene.h"
#include "wisp/wisp.h"

/* Zero voxels written around every baked grid, on every side: POV-Ray's
 * interpolate 1 wraps the last cell to V[0] (POVRAY.md 2), two zeros keep
 * the wrap and the trilinear fall-off off the volume. */
#define POV_EXPORT_PAD 2

/* How one volume's df3 is placed (exposed for the unit tests). */
typedef struct pov_volume_plan {
    size_t n[3];       /* grid samples per axis without padding */
    int pad;           /* zero (background) voxels on every side (0 for df3 grid volumes) */
    int resample_grid; /* 1: a grid volume read as a df3 (GRID_SAMPLE_POV_DF3), written on
                          its own samples (no offset) */
    int vdb_grid;      /* 1: a grid volume read as OpenVDB reads it (GRID_SAMPLE_VDB_BOX):
                          its own samples plus pad background voxels on every side,
                          shifted half a voxel as a bake is */
    int constant;      /* 1: the bake is constant, written without padding or offset */
    double bmin[3], bmax[3]; /* wisp bounds (the container box) */
} pov_volume_plan;

/* Writes the scene; see wisp_export_pov in wisp.h. */
wisp_status pov_export_write(const wisp_scene *scene, const char *path,
                             const wisp_pov_options *opt, wisp_progress_fn progress,
                             void *user);

#endif
