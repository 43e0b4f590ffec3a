/* camera.h: layer 5, camera rays.  Screen coordinates follow POV-Ray
 * (POVRAY.md 5): pixel (i, j) of a W x H image has its centre at
 * x = (i + 0.5)/W - 0.5, y = 0.5 - (j + 0.5)/H; x runs along the right
 * vector, y along the up vector; directions are unit length so distances
 * along a ray are world units. */
#ifndef WISP_CAMERA_H
#define WISP_CAMERA_H

#include "scene.h"
#include "vec.h"

typedef struct camera_rig {
    camera_type type;
    vec3 position;
    vec3 forward, right, up; /* orthonormal, right-handed: right = forward x up */
    float sx, sy;            /* extent of the image plane: at distance 1 (perspective) or in metres */
} camera_rig;

/* Builds the rig for a width x height image.  Returns 0 when the camera is
 * degenerate (look_at == position, up parallel to the view, fov outside
 * (0, 180), width <= 0). */
int camera_setup(camera_rig *rig, const scene_camera *cam, int width, int height);

/* The ray through screen point (x, y) in [-0.5, 0.5]^2: origin and unit
 * direction. */
void camera_ray(const camera_rig *rig, float x, float y, vec3 *origin, vec3 *dir);

/* Screen point of sample s of n in pixel (i, j): the centre for n == 1 (as
 * POV-Ray without anti-aliasing); otherwise a jittered position in cell s of
 * a ceil(sqrt(n)) x ceil(n / ceil(sqrt(n))) stratification of the pixel,
 * jittered by a hash of (i, j, s), never by thread. */
void camera_sample(int i, int j, int s, int n, int width, int height, float *x, float *y);

/* Screen point of sample s of pixel (i, j) when samples come in rounds
 * (the noise target, render.c): s lies in the round of n samples starting
 * at s0, which is stratified on its own as camera_sample stratifies n
 * samples (cell s - s0), jittered by a hash of (i, j, s), so every round
 * covers the whole pixel and no two rounds repeat a position. */
void camera_sample_round(int i, int j, int s, int s0, int n, int width, int height, float *x, float *y);

/* A 32-bit hash of four integers (lowbias32 finaliser steps), for per-pixel
 * random numbers that depend only on pixel and sample index. */
uint32_t camera_hash(uint32_t a, uint32_t b, uint32_t c, uint32_t d);
/* The hash as a float in [0, 1). */
float camera_hash01(uint32_t a, uint32_t b, uint32_t c, uint32_t d);

#endif
