/* solid.h: layer 5, the opaque solids: ray intersection, normals, pigments
 * and POV-Ray's finish (ARCHITECTURE.md): ambient * colour * ambient_light +
 * diffuse * colour * sum_l I_l max(0, n.l) + phong * I_l max(0, r.l)^phong_size. */
#ifndef WISP_SOLID_H
#define WISP_SOLID_H

#include <stddef.h>
#include "scene.h"
#include "vec.h"

typedef struct solid_hit {
    float t;      /* ray parameter of the hit (unit direction: distance) */
    vec3 normal;  /* unit, facing against the ray */
    size_t index; /* which solid */
} solid_hit;

/* Nearest hit of one solid with t in (tmin, tmax); 1 if there is one. */
int solid_intersect(const scene_solid *s, vec3 o, vec3 d, float tmin, float tmax, float *t,
                    vec3 *normal);
/* Nearest hit over all solids with t in (tmin, tmax). */
int solids_first_hit(const scene_solid *solids, size_t n, vec3 o, vec3 d, float tmin, float tmax,
                     solid_hit *hit);
/* Whether any solid lies on the ray with t in (tmin, tmax) (shadow test). */
int solids_occlude(const scene_solid *solids, size_t n, vec3 o, vec3 d, float tmin, float tmax);

/* The pigment colour at surface point p with unit normal n: a colour, or a
 * checker (figure 2.1) of checker_size tiles; on planes and discs the
 * tiles lie in the surface (world x, y for horizontal ones), elsewhere they
 * are POV-Ray's 3D checker. */
vec3 solid_pigment(const scene_solid *s, vec3 p, vec3 n);

/* The finish at p: lights arrive from unit directions to_light[l] with
 * intensity light[l] (already faded, shadowed and attenuated); view is the
 * unit direction of the ray that hit. */
vec3 solid_shade(const scene_solid *s, vec3 p, vec3 n, vec3 view, vec3 ambient_light,
                 const vec3 *to_light, const vec3 *light, size_t light_count);

#endif
