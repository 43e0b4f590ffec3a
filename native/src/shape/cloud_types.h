/* cloud_types.h: layer 1, the cloud-shape generator: a cloud type, a seed
 * and a size give a deterministic list of macro-shape primitives for the
 * cloud model (docs/models.md, "Generated cloud types").
 *
 * Coordinates: the cloud stands on its base plane z = center_z, centred on
 * (center_x, center_y); size = (w, d, h) in metres is the envelope it fills
 * (w along x, d along y, h from the base to the top).  Primitives reach
 * below the base on purpose: the cloud model cuts the density at the base
 * plane (its "base" parameter), which makes the bottom flat, rather than
 * letting a round primitive's underside show. */
#ifndef WISP_CLOUD_TYPES_H
#define WISP_CLOUD_TYPES_H

#include <stddef.h>
#include <stdint.h>
#include "wisp/wisp.h"

/* The most primitives any type generates. */
#define CLOUD_TYPE_PRIMS_MAX 256

typedef struct cloud_type_desc {
    const char *name;       /* "cumulus_humilis", the scene file's value */
    const char *help;       /* one line */
    double default_size[3]; /* metres (w, d, h) */
    /* Billow size as a fraction of h: the noise scale the generated cloud
     * is rendered with (frequency 2 / billow, displacement 0.3 billow,
     * the default cloud's look at 1 m). */
    double billow;
} cloud_type_desc;

size_t cloud_type_count(void);
/* NULL when i is out of range. */
const cloud_type_desc *cloud_type_at(size_t i);
/* The index of a type by name, or -1. */
int cloud_type_find(const char *name);

/* Generates type's primitives for seed and size (every component > 0 and
 * finite, checked by the caller) into out[0 .. min(cap, n)), n returned in
 * *count (at most CLOUD_TYPE_PRIMS_MAX; out may be NULL when cap is 0).
 * The same arguments give the same primitives, bit for bit, on every
 * machine (PCG32 streams keyed by type and seed, no libm calls that differ
 * between libraries: only sqrt, floor and arithmetic). */
void cloud_type_generate(size_t type, uint32_t seed, const double size[3], const double center[3],
                         wisp_primitive *out, size_t cap, size_t *count);

/* The cloud model's parameters a generated shape is rendered with, where
 * the scene does not name them (docs/models.md): from the billow size
 * b = billow h (h = size[2] > 0, checked by the caller), the noise
 * frequency 2 / b, the displacement 0.3 b and the density 30 / b. */
typedef struct cloud_type_look {
    double billow_size;  /* b, metres */
    double frequency;    /* 2 / b, 1/m */
    double displacement; /* 0.3 b, metres */
    double density;      /* 30 / b, 1/m */
} cloud_type_look;
void cloud_type_params(size_t type, const double size[3], cloud_type_look *out);

/* The cloud model's "base" for a base plane at base_z in bounds spanning
 * [min_z, max_z]: the plane's fraction (base_z - min_z) / (max_z - min_z)
 * of their height when it lies strictly inside, else 0 (no cut). */
double cloud_type_base(double base_z, double min_z, double max_z);

#endif
