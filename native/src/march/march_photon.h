/* march_photon.h: light tracing, paths from the lights into the volumes.
 *
 * The adjoint of the path integrator (march_path.h), for the multiple-
 * scattering light grid (march_msgrid.h): a photon leaves a light (a
 * directional light from a uniform point of the scattering volumes' box
 * as the light sees it, its direction drawn over the sun's cone when it
 * has an angular diameter; a point light towards the volumes' bounding
 * sphere; or, with sky_light, the background from a uniformly drawn
 * direction), flies by delta tracking, scatters by each volume's phase
 * with spectral tracking's weights, and ends at a solid, by Russian
 * roulette (its own rule, march_photon.c), or at its max_bounces + 1-th
 * real collision.
 * Every tentative collision after its first scattering is handed to a
 * callback (march_photon_track_fn), from which the grid estimates the
 * fluence of the light that has scattered at least once, (4 pi) J of
 * march_msgrid.h, which a camera path from each grid node estimated
 * before.  One photon's track crosses many nodes: in a thick cloud a
 * photon scatters hundreds of times, and each collision informs the nodes
 * around it, where a node's own path informed one node.
 *
 * Units are the path integrator's: a light of colour I is an irradiance
 * 4 pi I (the phase functions carry no 1 / (4 pi)), a background of
 * radiance B is B.  Photons are drawn among the lights in proportion to
 * an estimate of the power each sends towards the volumes, and weighted
 * by its inverse, so any estimate is unbiased.
 *
 * The volumes' own sources (emission, the thesis's ambient) and light
 * reflected by solids are not photons: the grid gathers them by camera
 * paths (march_path with PATH_NO_LIGHTS).  Light tracing needs every
 * volume to shadow every scattering the way a camera path's free flight
 * collides with every volume; march_photon_usable says when it does. */
#ifndef WISP_MARCH_PHOTON_H
#define WISP_MARCH_PHOTON_H

#include "march.h"
#include "rng.h"

/* The emitters of a render's photons and the sphere they aim at. */
typedef struct march_photon_lights {
    float *cdf;       /* light_count + 1 (the sky last): cumulative probability */
    aabb box;         /* the scattering volumes' world bounds */
    vec3 centre;      /* and their bounding sphere */
    float radius;
    int count;        /* light_count + 1 */
    float power;      /* the sum of the estimates (> 0 when any light reaches) */
} march_photon_lights;

/* A tentative collision of a photon that has scattered, at p in volume
 * `volume` of density rho there, flying along d: w is its power over the
 * collision's majorant, so that the sum of f(p) w over a region estimates
 * the integral of f times the fluence there (the collision estimator:
 * tentative collisions fall at the majorant's rate). */
typedef void (*march_photon_track_fn)(void *user, int volume, vec3 p, vec3 d, float rho, vec3 w);

/* Whether light tracing gives the path integrator's light for mc: shadows
 * on, and every volume that scatters shadowed by every volume (its own
 * self_shadow and every other's shadow not "none"). */
int march_photon_usable(const march_ctx *mc);

/* Sets up the emitters; returns 0 on allocation failure.  power is 0 when
 * no light reaches the volumes (then no photon need be traced). */
int march_photon_lights_init(march_photon_lights *pl, const march_ctx *mc);
void march_photon_lights_release(march_photon_lights *pl);

/* Traces one photon of n with random numbers from r, calling track for
 * every stretch after its first scattering.  Needs the majorant grids
 * (march_path_prepare). */
void march_photon_trace(const march_ctx *mc, march_scratch *sc, const march_photon_lights *pl, long n,
                        rng_stream *r, march_photon_track_fn track, void *user);

#endif
