/* pov_text.h: the text half of the POV-Ray export (pov_text.c): what the
 * export transaction (pov_export.c) hands the .pov writer for each staged
 * volume and the sky, and the writer itself.  Private to render/. */
#ifndef WISP_POV_TEXT_H
#define WISP_POV_TEXT_H

#include <stdio.h>

#include "pov_export.h"
#include "pov_msgrid.h"
#include "scene.h"
#include "wisp/wisp.h"

/* The sky's latitude-longitude image map (pov_export.c renders it). */
#define POV_SKY_W 2048
#define POV_SKY_H 1024

/* One volume of the export: its files and how its df3 was made. */
typedef struct pov_vol_out {
    char name[SCENE_NAME_MAX + 16]; /* file-safe, unique */
    char *df3_file;                 /* base name, as written in the .pov */
    char *df3_path;                 /* final path */
    char *part_path;                /* staging path */
    pov_volume_plan plan;
    size_t dims[3];                 /* written df3 size, padding included */
    double scale;                   /* density that df3 value 1 stands for */
    double max_density;
    int staged;                     /* part_path exists */
    int interpolate;                /* POV-Ray's df3 mode: 1, or the grid model's */
    pov_ms_out ms;                  /* the multiple-scattering grid's df3s (pov_msgrid.h) */
} pov_vol_out;

/* The sky image of the export, when the background is a sky. */
typedef struct pov_sky_out {
    char *png_file, *png_path, *part_path;
    int staged;
} pov_sky_out;

/* Writes the whole .pov to fp (POV-Ray 3.7; wisp.h's wisp_export_pov
 * states the mapping, docs/povray.md documents it): the header comment and
 * global settings, the camera for a w x h picture, the lights, the
 * background (the sky's image map when sky has one), the solids, and the n
 * volumes vols[i] with their staged files outs[i].  pov_name is the .pov's
 * own file name, as the header's render command states it.  Returns 0, or
 * nonzero when a write failed. */
int pov_text_write(FILE *fp, const wisp_scene *sc, const char *pov_name,
                   const wisp_pov_options *opt, int w, int h, const scene_volume *vols,
                   const pov_vol_out *outs, size_t n, const pov_sky_out *sky);

#endif
