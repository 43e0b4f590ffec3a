/* march_msgrid.h: the multiple-scattering light grid of the exact
 * integrator.
 *
 * Light that has scattered twice or more is smooth in space and nearly the
 * same from every direction inside a cloud, so it is solved once per
 * render, view-independently, on a coarse grid of nodes over each volume's
 * bounds, and read trilinearly at every sample of the march:
 *   S += sigma_s J(p),   J(p) = (1 / 4 pi) integral of L_s(p, w) dw,
 * L_s the radiance arriving at p that has scattered at least once on the
 * way (the exact integrator already has what arrives unscattered: the
 * lights and the sky light, shadowed).  The lights' part of J comes from
 * photons (march_photon.h), nodes x paths / 8 of them: each collision of a
 * photon that has scattered scores the nodes of its cell, and a node holds
 * the fluence's mean over its trilinear tent, weighted by the square root
 * of the density (march_msgrid.c says why).  The sources photons do not
 * carry (emission, the thesis's ambient, light reflected by solids) come
 * from `paths` camera paths of the path integrator (march_path.h) traced
 * from every node that can be read, in directions spread over the sphere,
 * as does all of J where light tracing cannot stand for the path
 * integrator (march_photon_usable, or a volume flat on an axis).  So the
 * grid is the path integrator's light with three approximations: the last
 * scattering keeps only the phase's first two Legendre terms (the grid
 * also keeps F = (1 / 4 pi) integral of L_s w dw of the grey part); J and
 * F are tent means between nodes; and the grid's light scatters by
 * Henyey-Greenstein of the phase's mean cosine (phase_pov_equivalent),
 * since light scattered many times keeps little of a phase beyond its
 * first moment (the similarity relations), while a water droplet's
 * forward spike (k ~ 10^4) would fill the grid with fireflies.
 * For the pov37 integrator, which reads J alone as POV-Ray's isotropic
 * emission does, each node's J is turned towards the scene's camera: the
 * P1 factor of march_msgrid_light for the view direction to the node. */
#ifndef WISP_MARCH_MSGRID_H
#define WISP_MARCH_MSGRID_H

#include "march.h"

/* Builds every scattering volume's grid (res nodes along its longest side,
 * paths per node), in parallel with the given scratch per thread; photon
 * streams are keyed by photon, node streams by volume and node, and the
 * photons' sums are added as integers, so the grid is the same for any
 * thread count.  Needs the majorant grids (march_path_prepare).
 * progress is polled for a cancel.  Returns CANCELLED or OUT_OF_MEMORY. */
wisp_status march_msgrid_build(march_ctx *mc, march_scratch *scratch, int nthreads, int res, int paths,
                               wisp_progress_fn progress, void *user);
void march_msgrid_release(march_msgrid *g);
/* The grid's resolution for scene: march.multiple_scattering's res, or its
 * default when only march.pov37.multiple_scattering asks for the grid. */
static inline int march_msgrid_res(const wisp_scene *scene)
{
    return scene->march.ms_res > 0 ? scene->march.ms_res : MARCH_MS_DEFAULT_RES;
}

/* Where p falls among the grid's nodes: the first node's index and the
 * eight trilinear weights, x fastest (march_msgrid_blend). */
typedef struct msgrid_at {
    size_t base, sy, sz;
    float w[8];
} msgrid_at;

static inline msgrid_at march_msgrid_at(const march_msgrid *g, vec3 p)
{
    float u = (p.x - g->origin.x) * g->inv_h.x, v = (p.y - g->origin.y) * g->inv_h.y,
          w = (p.z - g->origin.z) * g->inv_h.z;
    int nx = g->n[0], ny = g->n[1], nz = g->n[2];
    u = clampf(u, 0.0f, (float)(nx - 1));
    v = clampf(v, 0.0f, (float)(ny - 1));
    w = clampf(w, 0.0f, (float)(nz - 1));
    int i = (int)u, j = (int)v, k = (int)w;
    i = i > nx - 2 ? nx - 2 : i;
    j = j > ny - 2 ? ny - 2 : j;
    k = k > nz - 2 ? nz - 2 : k;
    float a = u - (float)i, b = v - (float)j, c = w - (float)k;
    msgrid_at at;
    at.sy = (size_t)nx;
    at.sz = (size_t)nx * (size_t)ny;
    at.base = (size_t)i + at.sy * (size_t)j + at.sz * (size_t)k;
    float a0 = 1.0f - a, b0 = 1.0f - b, c0 = 1.0f - c;
    at.w[0] = a0 * b0 * c0, at.w[1] = a * b0 * c0, at.w[2] = a0 * b * c0, at.w[3] = a * b * c0;
    at.w[4] = a0 * b0 * c, at.w[5] = a * b0 * c, at.w[6] = a0 * b * c, at.w[7] = a * b * c;
    return at;
}

/* The trilinear blend of vals (a grid of g's shape) at a point. */
static inline vec3 march_msgrid_blend(const msgrid_at *at, const vec3 *vals)
{
    const vec3 *q = vals + at->base;
    const vec3 *c[8] = {q, q + 1, q + at->sy, q + at->sy + 1, q + at->sz, q + at->sz + 1, q + at->sz + at->sy,
                        q + at->sz + at->sy + 1};
    vec3 r = v3(0, 0, 0);
    for (int n = 0; n < 8; n++)
        r = v3_madd(r, *c[n], at->w[n]);
    return r;
}

/* The trilinear blend of vals (a grid of g's shape) at p inside the bounds. */
static inline vec3 march_msgrid_lerp(const march_msgrid *g, const vec3 *vals, vec3 p)
{
    msgrid_at at = march_msgrid_at(g, p);
    return march_msgrid_blend(&at, vals);
}

/* The multiply scattered light scattered towards the eye at p, seen along
 * unit view direction d, per unit sigma_s, for a phase of mean cosine
 * mean_cos: the phase's first two Legendre terms, k ~ 1 + 3 <alpha> alpha,
 * over the grid's J and F (the P1 approximation):
 *   J + 3 <alpha> F . d,
 * F scaling the grey part of J and at most J / 3 long, so the factor lies
 * in [1 - <alpha>, 1 + <alpha>]; an isotropic phase reads J alone. */
static inline vec3 march_msgrid_light(const march_msgrid *g, vec3 p, vec3 d, float mean_cos)
{
    msgrid_at at = march_msgrid_at(g, p);
    vec3 J = march_msgrid_blend(&at, g->node);
    float grey = (J.x + J.y + J.z) * (1.0f / 3.0f);
    if (!(grey > 0.0f))
        return v3(0, 0, 0);
    if (mean_cos == 0.0f)
        return J;
    vec3 F = march_msgrid_blend(&at, g->flux);
    /* a P1 radiance J + 3 F.w is nowhere negative only for |F| <= J / 3:
     * a larger F is the grid's noise, and is cut back to that */
    float fl = v3_len(F);
    if (fl > grey * (1.0f / 3.0f))
        F = v3_scale(F, grey / (3.0f * fl));
    float f = 1.0f + 3.0f * mean_cos * v3_dot(F, d) / grey;
    return v3_scale(J, f > 0.0f ? f : 0.0f);
}

#endif
