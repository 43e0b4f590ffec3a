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
 * lights and the sky light, shadowed).  J at a node is the mean of paths
 * traced from the node by the path integrator (march_path.h) in `paths`
 * directions spread over the sphere, their unscattered part left out; so
 * the grid is the path integrator's light with three approximations: the
 * last scattering keeps only the phase's first two Legendre terms (the
 * grid also keeps F = (1 / 4 pi) integral of L_s w dw of the grey part);
 * J and F vary trilinearly between nodes; and the grid's paths scatter by
 * Henyey-Greenstein of the phase's mean cosine (phase_pov_equivalent),
 * since light scattered many times keeps little of a phase beyond its
 * first moment (the similarity relations), while a water droplet's
 * forward spike (k ~ 10^4) would fill the grid with fireflies.
 * Nodes where the density bound is 0 on every side get no paths. */
#ifndef WISP_MARCH_MSGRID_H
#define WISP_MARCH_MSGRID_H

#include "march.h"

/* Builds every scattering volume's grid (res nodes along its longest side,
 * paths per node), in parallel over nodes with the given scratch per
 * thread; node streams are keyed by volume and node, so the grid is the
 * same for any thread count.  Needs the majorant grids (march_path_prepare).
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

/* The trilinear blend of vals (a grid of g's shape) at p inside the bounds. */
static inline vec3 march_msgrid_lerp(const march_msgrid *g, const vec3 *vals, vec3 p)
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
    size_t sy = (size_t)nx, sz = (size_t)nx * (size_t)ny;
    const vec3 *q = vals + (size_t)i + sy * (size_t)j + sz * (size_t)k;
    vec3 c00 = v3_add(q[0], v3_scale(v3_sub(q[1], q[0]), a));
    vec3 c10 = v3_add(q[sy], v3_scale(v3_sub(q[sy + 1], q[sy]), a));
    vec3 c01 = v3_add(q[sz], v3_scale(v3_sub(q[sz + 1], q[sz]), a));
    vec3 c11 = v3_add(q[sz + sy], v3_scale(v3_sub(q[sz + sy + 1], q[sz + sy]), a));
    vec3 c0 = v3_add(c00, v3_scale(v3_sub(c10, c00), b)), c1 = v3_add(c01, v3_scale(v3_sub(c11, c01), b));
    return v3_add(c0, v3_scale(v3_sub(c1, c0), c));
}

/* The multiply scattered light scattered towards the eye at p, seen along
 * unit view direction d, per unit sigma_s, for a phase of mean cosine
 * mean_cos: the phase's first two Legendre terms, k ~ 1 + 3 <alpha> alpha,
 * over the grid's J and F (the P1 approximation):
 *   J + 3 <alpha> F . d,
 * F scaling the grey part of J and at most J / 3 long, so the factor lies
 * in [1 - <alpha>, 1 + <alpha>]. */
static inline vec3 march_msgrid_light(const march_msgrid *g, vec3 p, vec3 d, float mean_cos)
{
    vec3 J = march_msgrid_lerp(g, g->node, p);
    float grey = (J.x + J.y + J.z) * (1.0f / 3.0f);
    if (!(grey > 0.0f))
        return v3(0, 0, 0);
    vec3 F = march_msgrid_lerp(g, g->flux, p);
    /* a P1 radiance J + 3 F.w is nowhere negative only for |F| <= J / 3:
     * a larger F is the grid's noise, and is cut back to that */
    float fl = v3_len(F);
    if (fl > grey * (1.0f / 3.0f))
        F = v3_scale(F, grey / (3.0f * fl));
    float f = 1.0f + 3.0f * mean_cos * v3_dot(F, d) / grey;
    return v3_scale(J, f > 0.0f ? f : 0.0f);
}

#endif
