/* emitter.h: a volume's emission driven by a second grid (fire: a flame,
 * heat or temperature grid of the same .vdb), as Blender's Principled
 * Volume shader emits (docs/models.md, "Fire").
 *
 * A volume with an emission grid carries a second, emission-only grid
 * volume (scene_volume.emission): it neither absorbs nor scatters, and at
 * a point where that grid reads g >= 0 it adds the emission coefficient
 * emitter_radiance(e, g) (radiance per metre, per channel):
 *   EMITTER_COLOR:      color strength g
 *                       (Principled Volume's Emission Color, with an
 *                       Attribute node of the grid into Emission Strength)
 *   EMITTER_BLACKBODY:  tint sigma/pi 1e-6 mix(1, T^4, intensity) bb(T),
 *                       T = temperature g (kelvin)
 *                       (Principled Volume's Blackbody Intensity, Blackbody
 *                       Tint and Temperature with the grid as its
 *                       Temperature Attribute: the Stefan-Boltzmann law with
 *                       sigma = 5.670373e-8 W m^-2 K^-4, bb the colour of a
 *                       black body at T).
 * bb(T) is Cycles' (Blender 3.4) blackbody colour in linear Rec.709,
 * luminance 1: sampled from a Cycles render of its Blackbody node and read
 * here by linear interpolation between the samples (within 0.0025 of
 * Cycles' colour everywhere); below 800 K it is the 800 K colour, above
 * 12000 K the 12000 K colour, as in Cycles. */
#ifndef WISP_EMITTER_H
#define WISP_EMITTER_H

#include "vec.h"

typedef enum emitter_kind {
    EMITTER_NONE = 0,
    EMITTER_COLOR = 1,
    EMITTER_BLACKBODY = 2
} emitter_kind;

/* Longest grid name an emitter keeps (for messages and the export). */
#define EMITTER_GRID_MAX 64

typedef struct scene_emitter {
    emitter_kind kind;
    char grid[EMITTER_GRID_MAX]; /* the grid's name in the .vdb */
    vec3 color;                  /* COLOR: Emission Color (linear), >= 0 */
    float strength;              /* COLOR: Emission Strength per unit of the grid, >= 0 */
    vec3 tint;                   /* BLACKBODY: Blackbody Tint, >= 0 */
    float intensity;             /* BLACKBODY: Blackbody Intensity, 0..1 */
    float temperature;           /* BLACKBODY: kelvin per unit of the grid, > 0 */
} scene_emitter;

/* The defaults: no emitter; the colour and blackbody values are
 * Principled Volume's defaults (colour 1, strength 1, tint 1, intensity 1,
 * 1000 K) so that naming a mode alone gives Blender's look. */
void emitter_default(scene_emitter *e);

/* Cycles' blackbody colour at T kelvin (linear Rec.709, luminance 1,
 * every channel >= 0); T <= 800 or NaN gives the 800 K colour. */
vec3 emitter_blackbody(float kelvin);

/* The emission coefficient at grid value g (negative and NaN read 0). */
vec3 emitter_radiance(const scene_emitter *e, float g);

#endif
