/* density_cloud_cull.c: building the cloud model's conservative culling
 * (density_cloud_cull.h): the per-primitive reaches, shrunk by each kind's
 * core (shape.h), and the coarse grid of cell classes. */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "density_cloud_cull.h"

/* The x in [0, 1] with smooth01(x) = 3x^2 - 2x^3 = e, rounded down (by
 * bisection, then less 1e-6): a field below e lies below it. */
static float cloud_smooth01_inverse(float e)
{
    if (!(e > 0.0f))
        return 0.0f;
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 40; i++) {
        double m = 0.5 * (lo + hi);
        if (m * m * (3.0 - 2.0 * m) < (double)e)
            lo = m;
        else
            hi = m;
    }
    return (float)fmax(0.0, lo - 1e-6);
}

/* One reach per primitive with support (a negative blob only carves), into
 * s->reaches.  Returns 0 on allocation failure.
 *
 * The supports are shrunk to where a primitive's term can matter.  The
 * union is f = 1 - (1 - B) prod_j (1 - f_j) over the N = (non-blob count) +
 * (1 if any blob) terms, B the clamped blob sum, and the density is 0 where
 * f <= th_lo.  If every f_j <= e and B <= e with (1 - e)^N = 1 - th', th'
 * a little below th_lo, then f <= th' < th_lo; B <= e holds where every
 * positive blob's term is <= e / (positive blob count).  So a primitive's
 * support need only be where its term exceeds that share (x_e:
 * smooth01(x_e) = e; an additive term's share is b = e / (positive blob
 * count)), which each kind's core answers (shape.h; the formulas are in
 * shape_<kind>.c):
 *   sphere, ellipsoid: r < 1 - SHAPE_SOFT_WIDTH x_e;
 *   box: the box shrunk by SHAPE_SOFT_WIDTH h x_e (a rounded box's field is
 *        at most the sharp box's);
 *   blob: r^2 < 1 - (b / strength)^(1/3) (none at all when b >= strength:
 *        its term never exceeds its share);
 *   a kind without a core: its whole box.
 * th_lo = 0 leaves the supports whole. */
int cloud_build_reaches(cloud_state *s, aabb bounds, float grow)
{
    s->reaches = NULL;
    s->reach_count = 0;
    if (s->prim_count == 0)
        return 1;
    s->reaches = malloc(s->prim_count * sizeof *s->reaches);
    if (!s->reaches)
        return 0;
    /* Largest coordinate magnitude a displaced point can have: the ulps of
     * the margin are counted at it. */
    aabb u = shape_union_bounds(s->prims, s->prim_count);
    float mag = fmaxf(fmaxf(fmaxf(fabsf(u.min.x), fabsf(u.max.x)),
                            fmaxf(fabsf(u.min.y), fabsf(u.max.y))),
                      fmaxf(fmaxf(fabsf(u.min.z), fabsf(u.max.z)),
                            fmaxf(fmaxf(fabsf(bounds.min.x), fabsf(bounds.max.x)),
                                  fmaxf(fmaxf(fabsf(bounds.min.y), fabsf(bounds.max.y)),
                                        fmaxf(fabsf(bounds.min.z), fabsf(bounds.max.z))))));
    float g = grow * (1.0f + CLOUD_REACH_REL) + CLOUD_REACH_ULPS * FLT_EPSILON * (mag + grow);
    /* The per-term budget e (see above), th' = 0.99 th_lo - 1e-6 for the
     * rounding of the fields. */
    size_t others = 0, blobs = 0;
    for (size_t i = 0; i < s->prim_count; i++) {
        if (!s->prims[i].kind->term)
            others++;
        else if (s->prims[i].strength > 0.0f)
            blobs++;
    }
    const double terms = (double)others + (blobs > 0 ? 1.0 : 0.0);
    const double thp = 0.99 * (double)s->th_lo - 1e-6;
    const double e = thp > 0.0 && terms > 0.0 ? 1.0 - pow(1.0 - thp, 1.0 / terms) : 0.0;
    const float x_e = cloud_smooth01_inverse((float)e);
    const float k = 1.0f + CLOUD_REACH_SLACK;
    for (size_t i = 0; i < s->prim_count; i++) {
        const shape_prim *p = &s->prims[i];
        if (!shape_prim_supports(p))
            continue;
        /* The kind's core: where its term can exceed the budget. */
        shape_core core = {p->min, p->max, 1.0f};
        int form = p->kind->core ? p->kind->core(p, x_e, blobs ? e / (double)blobs : e,
                                                 CLOUD_REACH_SLACK, &core)
                                 : SHAPE_CORE_BOX;
        if (form == SHAPE_CORE_NONE)
            continue; /* never above its share */
        vec3 lo = core.lo, hi = core.hi; /* the support's box */
        cloud_reach *c = &s->reaches[s->reach_count++];
        c->center = p->center;
        c->g = g;
        if (form == SHAPE_CORE_BOX) {
            c->inv_r = v3(0.0f, 0.0f, 0.0f);
        } else {
            /* radii rho r, grown by the slack: the box around them too */
            vec3 r = v3_scale(p->radii, core.rho * k);
            r = v3_min(r, v3_scale(p->radii, k));
            lo = v3_sub(p->center, r);
            hi = v3_add(p->center, r);
            c->inv_r = v3(1.0f / r.x, 1.0f / r.y, 1.0f / r.z);
        }
        c->box.min = v3_sub(lo, v3(g, g, g));
        c->box.max = v3_add(hi, v3(g, g, g));
    }
    return 1;
}

static int cloud_reach_holds(const cloud_reach *c, vec3 lo, vec3 hi)
{
    if (lo.x < c->box.min.x || lo.y < c->box.min.y || lo.z < c->box.min.z ||
        hi.x > c->box.max.x || hi.y > c->box.max.y || hi.z > c->box.max.z)
        return 0;
    if (c->inv_r.x == 0.0f)
        return 1;
    for (int i = 0; i < 8; i++) {
        vec3 q = v3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
        if (!cloud_reach_meets(c, q, q))
            return 0;
    }
    return 1;
}

void cloud_build_cells(cloud_state *s, aabb b)
{
    s->cells = NULL;
    vec3 size = v3_sub(b.max, b.min);
    float longest = fmaxf(size.x, fmaxf(size.y, size.z));
    if (!(size.x > 0.0f && size.y > 0.0f && size.z > 0.0f) || !isfinite(longest))
        return;
    const float sz[3] = {size.x, size.y, size.z};
    for (int a = 0; a < 3; a++) {
        int n = (int)ceilf(CLOUD_CELLS * sz[a] / longest);
        s->cn[a] = n < 1 ? 1 : n > CLOUD_CELLS ? CLOUD_CELLS : n;
    }
    s->cells = malloc((size_t)s->cn[0] * (size_t)s->cn[1] * (size_t)s->cn[2]);
    if (!s->cells)
        return; /* not an error: every point asks the reaches */
    vec3 cell = v3(size.x / (float)s->cn[0], size.y / (float)s->cn[1], size.z / (float)s->cn[2]);
    vec3 margin = v3_scale(cell, 0.01f);
    s->corigin = b.min;
    s->cinv = v3((float)s->cn[0] / size.x, (float)s->cn[1] / size.y, (float)s->cn[2] / size.z);
    unsigned char *e = s->cells;
    for (int k = 0; k < s->cn[2]; k++)
        for (int j = 0; j < s->cn[1]; j++)
            for (int i = 0; i < s->cn[0]; i++) {
                vec3 lo = v3_sub(v3(b.min.x + cell.x * (float)i, b.min.y + cell.y * (float)j,
                                    b.min.z + cell.z * (float)k),
                                 margin);
                vec3 hi = v3_add(v3_add(lo, cell), v3_scale(margin, 2.0f));
                unsigned char c = CLOUD_CELL_CLEAR;
                for (size_t r = 0; r < s->reach_count && c != CLOUD_CELL_COVERED; r++) {
                    if (cloud_reach_holds(&s->reaches[r], lo, hi))
                        c = CLOUD_CELL_COVERED;
                    else if (cloud_reach_meets(&s->reaches[r], lo, hi))
                        c = CLOUD_CELL_MIXED;
                }
                *e++ = c;
            }
}
