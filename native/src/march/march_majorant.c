/* march_majorant.c: building majorant grids and drawing tentative
 * collisions through them (march_majorant.h). */
#include "march_majorant.h"

#include <math.h>
#include <stdlib.h>

#include "march.h" /* MARCH_MAX_STEPS */

/* The floor's margin below the smallest density (march_majorant_build). */
#define MAJORANT_FLOOR_SHRINK 0.9999f

static void majorant_dims(march_majorant *m, aabb box)
{
    vec3 size = v3_sub(box.max, box.min);
    float longest = fmaxf(size.x, fmaxf(size.y, size.z));
    float sz[3] = {size.x, size.y, size.z};
    for (int a = 0; a < 3; a++) {
        int n = longest > 0.0f ? (int)ceilf(MARCH_MAJORANT_RES * sz[a] / longest) : 1;
        m->n[a] = n < 1 ? 1 : n > MARCH_MAJORANT_RES ? MARCH_MAJORANT_RES : n;
    }
    m->box = box;
    m->inv_cell = v3(size.x > 0.0f ? (float)m->n[0] / size.x : 0.0f,
                     size.y > 0.0f ? (float)m->n[1] / size.y : 0.0f,
                     size.z > 0.0f ? (float)m->n[2] / size.z : 0.0f);
    m->cell_size = v3(size.x / (float)m->n[0], size.y / (float)m->n[1], size.z / (float)m->n[2]);
}

/* The cache nodes a trilinear read at u in [lo, hi] can touch, on one axis
 * of n nodes. */
static void node_range(float lo, float hi, int n, int *i0, int *i1)
{
    float a = floorf(lo), b = floorf(hi) + 1.0f;
    *i0 = a < 0.0f ? 0 : a > (float)(n - 1) ? n - 1 : (int)a;
    *i1 = b < 0.0f ? 0 : b > (float)(n - 1) ? n - 1 : (int)b;
}

/* The smallest value a trilinear cache read at a point of box can give:
 * the smallest node it can touch, or 0 where a half-open grid reads 0 (at
 * or beyond its last node). */
static float cache_floor(const march_cache *c, aabb box)
{
    float lo[3] = {(box.min.x - c->origin.x) * c->inv_h.x, (box.min.y - c->origin.y) * c->inv_h.y,
                   (box.min.z - c->origin.z) * c->inv_h.z};
    float hi[3] = {(box.max.x - c->origin.x) * c->inv_h.x, (box.max.y - c->origin.y) * c->inv_h.y,
                   (box.max.z - c->origin.z) * c->inv_h.z};
    int r0[3], r1[3];
    for (int a = 0; a < 3; a++) {
        if (c->half_open && !(lo[a] >= 0.0f && hi[a] < (float)(c->n[a] - 1)))
            return 0.0f;
        node_range(lo[a], hi[a], c->n[a], &r0[a], &r1[a]);
    }
    float low = INFINITY;
    for (int z = r0[2]; z <= r1[2]; z++)
        for (int y = r0[1]; y <= r1[1]; y++) {
            const float *row = c->node + ((size_t)z * (size_t)c->n[1] + (size_t)y) * (size_t)c->n[0];
            for (int x = r0[0]; x <= r1[0]; x++)
                low = row[x] < low ? row[x] : low;
        }
    return low;
}

int march_majorant_build(march_majorant *m, const wisp_volume *v, const march_cache *c, aabb box,
                         float scale, float t)
{
    m->scale = scale;
    if (!(c && c->node) && v->model->min_density) {
        /* the model's bounds over the whole box already meet (a uniform
         * box): the one cell the grid below would collapse to, without
         * asking for every cell's bounds */
        vec3 size = v3_sub(box.max, box.min);
        float bound = v->model->max_density(v, box, t), low = v->model->min_density(v, box, t);
        bound = bound > 0.0f ? (bound < 1e20f ? bound : 1e20f) : 0.0f;
        if (bound > 0.0f && low == bound) {
            m->n[0] = m->n[1] = m->n[2] = 1;
            m->box = box;
            m->inv_cell = v3(size.x > 0.0f ? 1.0f / size.x : 0.0f, size.y > 0.0f ? 1.0f / size.y : 0.0f,
                             size.z > 0.0f ? 1.0f / size.z : 0.0f);
            m->cell_size = size;
            m->cell = malloc(sizeof *m->cell);
            m->floor = malloc(sizeof *m->floor);
            if (!m->cell || !m->floor)
                return 0;
            m->cell[0] = bound;
            m->floor[0] = bound * MAJORANT_FLOOR_SHRINK < bound ? bound * MAJORANT_FLOOR_SHRINK : bound;
            m->exact = bound;
            return 1;
        }
    }
    majorant_dims(m, box);
    size_t cells = (size_t)m->n[0] * (size_t)m->n[1] * (size_t)m->n[2];
    m->cell = malloc(cells * sizeof *m->cell);
    m->floor = malloc(cells * sizeof *m->floor);
    if (!m->cell || !m->floor)
        return 0;
    vec3 size = v3_sub(box.max, box.min);
    vec3 h = v3(size.x / (float)m->n[0], size.y / (float)m->n[1], size.z / (float)m->n[2]);
    /* each cell grown by 1% of a cell: a point is assigned to a cell by a
     * float floor that may disagree with the cell's float bounds */
    vec3 margin = v3_scale(h, 0.01f);
    int meet = 1; /* every cell's bounds are one and the same density */
    for (int k = 0; k < m->n[2]; k++)
        for (int j = 0; j < m->n[1]; j++)
            for (int i = 0; i < m->n[0]; i++) {
                aabb cb;
                cb.min = v3_sub(v3(box.min.x + h.x * (float)i, box.min.y + h.y * (float)j,
                                   box.min.z + h.z * (float)k), margin);
                cb.max = v3_add(v3_add(cb.min, h), v3_scale(margin, 2.0f));
                /* reads are clamped into the box (march_density), so the
                 * lower bound is over the cell's part of the box */
                aabb in = {v3(fmaxf(cb.min.x, box.min.x), fmaxf(cb.min.y, box.min.y), fmaxf(cb.min.z, box.min.z)),
                           v3(fminf(cb.max.x, box.max.x), fminf(cb.max.y, box.max.y), fminf(cb.max.z, box.max.z))};
                float bound, low = 0.0f;
                if (c && c->node) {
                    int x0, x1, y0, y1, z0, z1;
                    node_range((cb.min.x - c->origin.x) * c->inv_h.x, (cb.max.x - c->origin.x) * c->inv_h.x,
                               c->n[0], &x0, &x1);
                    node_range((cb.min.y - c->origin.y) * c->inv_h.y, (cb.max.y - c->origin.y) * c->inv_h.y,
                               c->n[1], &y0, &y1);
                    node_range((cb.min.z - c->origin.z) * c->inv_h.z, (cb.max.z - c->origin.z) * c->inv_h.z,
                               c->n[2], &z0, &z1);
                    bound = 0.0f;
                    for (int z = z0; z <= z1; z++)
                        for (int y = y0; y <= y1; y++) {
                            const float *row = c->node + ((size_t)z * (size_t)c->n[1] + (size_t)y) * (size_t)c->n[0];
                            for (int x = x0; x <= x1; x++)
                                bound = row[x] > bound ? row[x] : bound;
                        }
                    low = cache_floor(c, in);
                } else {
                    bound = v->model->max_density(v, cb, t);
                    if (v->model->min_density)
                        low = v->model->min_density(v, in, t);
                }
                /* march_density clamps what it reads to [0, 1e20] */
                bound = bound > 0.0f ? (bound < 1e20f ? bound : 1e20f) : 0.0f;
                meet = meet && low == bound;
                /* a hair under the bound, so that the residual's rate
                 * stays above 0 where rounding in a trilinear read could
                 * dip below the smallest node */
                low = low > 0.0f && low < 1e20f ? low * MAJORANT_FLOOR_SHRINK : 0.0f;
                low = low < bound ? low : bound;
                size_t at = ((size_t)k * (size_t)m->n[1] + (size_t)j) * (size_t)m->n[0] + (size_t)i;
                m->cell[at] = bound;
                m->floor[at] = low;
            }
    /* a grid of equal cells (a uniform volume) is walked as one cell */
    int same = 1;
    for (size_t q = 1; q < cells && same; q++)
        same = m->cell[q] == m->cell[0] && m->floor[q] == m->floor[0];
    if (same && cells > 1) {
        m->n[0] = m->n[1] = m->n[2] = 1;
        m->inv_cell = v3(size.x > 0.0f ? 1.0f / size.x : 0.0f, size.y > 0.0f ? 1.0f / size.y : 0.0f,
                         size.z > 0.0f ? 1.0f / size.z : 0.0f);
        m->cell_size = size;
    }
    /* the model's own bounds meet in every cell: its density is known
     * wherever a read, clamped into the box, can fall */
    m->exact = same && meet && !(c && c->node) ? m->cell[0] : 0.0f;
    return 1;
}

void march_majorant_release(march_majorant *m)
{
    free(m->cell);
    free(m->floor);
    m->cell = m->floor = NULL;
}

/* One axis of the slab test (aabb_intersect's arithmetic, in its order),
 * keeping 1 / d for the walk: 0 when the ray misses. */
static inline int slab(float o, float d, float lo, float hi, float *a, float *b, float *id)
{
    if (d == 0.0f) {
        *id = 0.0f;
        return !(o < lo || o > hi);
    }
    float inv = 1.0f / d;
    *id = inv;
    float ta = (lo - o) * inv, tb = (hi - o) * inv;
    if (ta > tb) {
        float t = ta;
        ta = tb;
        tb = t;
    }
    if (ta > *a)
        *a = ta;
    if (tb < *b)
        *b = tb;
    return !(*a > *b);
}

/* One axis of a walk's start: the cell of entry point coordinate pa and
 * the distance to its next boundary. */
static inline void axis_start(march_walk *w, int ax, float pa, float d, float lo, float inv, float h, int n,
                              float a, float id)
{
    float u = (pa - lo) * inv;
    int i = cell_index(u, n); /* u >= 0 but for rounding, which the clamp takes */
    /* a ray entering on a face belongs to the cell it goes into */
    if (d < 0.0f && u == (float)i && i > 0)
        i--;
    w->idx[ax] = i;
    if (d != 0.0f && inv > 0.0f) {
        w->step[ax] = d > 0.0f ? 1 : -1;
        w->next[ax] = a + (lo + (float)(d > 0.0f ? i + 1 : i) * h - pa) * id;
        w->delta[ax] = h * fabsf(id);
    } else {
        w->step[ax] = 0;
        w->next[ax] = INFINITY;
        w->delta[ax] = INFINITY;
    }
}

/* Starts the walk of o + s d over (s0, s1) clipped to the box; 0 when the
 * ray misses it.  Written per axis on scalars: this runs at every free
 * flight and shadow ray of the path integrator. */
static int walk_start(const march_majorant *m, vec3 o, vec3 d, float s0, float s1, march_walk *w)
{
    float a = s0, b = s1, ix, iy, iz;
    if (!slab(o.x, d.x, m->box.min.x, m->box.max.x, &a, &b, &ix) ||
        !slab(o.y, d.y, m->box.min.y, m->box.max.y, &a, &b, &iy) ||
        !slab(o.z, d.z, m->box.min.z, m->box.max.z, &a, &b, &iz) || !(b > a))
        return 0;
    /* the cell of the entry point (its middle with the next boundary would
     * do as well: any point strictly inside the first cell) */
    axis_start(w, 0, o.x + d.x * a, d.x, m->box.min.x, m->inv_cell.x, m->cell_size.x, m->n[0], a, ix);
    axis_start(w, 1, o.y + d.y * a, d.y, m->box.min.y, m->inv_cell.y, m->cell_size.y, m->n[1], a, iy);
    axis_start(w, 2, o.z + d.z * a, d.z, m->box.min.z, m->inv_cell.z, m->cell_size.z, m->n[2], a, iz);
    w->t = a;
    w->b = b;
    w->guard = m->n[0] + m->n[1] + m->n[2] + 3;
    w->pending = 0;
    return 1;
}

/* The next cell's span (t0, t1) and index; 0 when the walk is over. */
static int walk_cell(const march_majorant *m, march_walk *w, float *t0, float *t1, size_t *cell)
{
    if (!(w->t < w->b) || w->guard-- <= 0)
        return 0;
    int ax = w->next[0] < w->next[1] ? (w->next[0] < w->next[2] ? 0 : 2) : (w->next[1] < w->next[2] ? 1 : 2);
    float e = w->next[ax] < w->b ? w->next[ax] : w->b;
    if (e < w->t)
        e = w->t;
    *t0 = w->t;
    *t1 = e;
    *cell = ((size_t)w->idx[2] * (size_t)m->n[1] + (size_t)w->idx[1]) * (size_t)m->n[0] + (size_t)w->idx[0];
    w->t = e;
    if (w->t >= w->b)
        return 1; /* this cell is the last */
    w->idx[ax] += w->step[ax];
    if (w->idx[ax] < 0 || w->idx[ax] >= m->n[ax])
        w->b = w->t; /* left the grid: this cell is the last */
    w->next[ax] += w->delta[ax];
    return 1;
}

int march_majorant_walk(const march_majorant *m, vec3 o, vec3 d, float s0, float s1, march_walk *w)
{
    return walk_start(m, o, d, s0, s1, w);
}

int march_majorant_step(const march_majorant *m, march_walk *w, float tau, float *s, float *mu)
{
    if (w->pending) {
        /* the rest of the cell of the last collision */
        w->pending = 0;
        float need = tau / w->cell_mu;
        if (w->pos + need < w->cell_end) {
            *s = w->pos = w->pos + need;
            *mu = w->cell_mu;
            w->pending = 1;
            return 1;
        }
        tau -= w->cell_mu * (w->cell_end - w->pos);
    }
    float t0, t1;
    size_t c;
    while (walk_cell(m, w, &t0, &t1, &c)) {
        float m_c = m->scale * m->cell[c];
        if (m_c > 0.0f) {
            float need = tau / m_c;
            if (t0 + need < t1) {
                *s = w->pos = t0 + need;
                *mu = w->cell_mu = m_c;
                w->cell_end = t1;
                w->pending = 1;
                return 1;
            }
            tau -= m_c * (t1 - t0);
        }
    }
    return 0;
}

/* P exp(-sigma D), one exponential for a grey sigma. */
static vec3 attenuate(vec3 P, vec3 sigma, float D)
{
    if (sigma.x == sigma.y && sigma.y == sigma.z) {
        float e = expf(-sigma.x * D);
        return v3(P.x * e, P.y * e, P.z * e);
    }
    return v3(P.x * expf(-sigma.x * D), P.y * expf(-sigma.y * D), P.z * expf(-sigma.z * D));
}

/* Russian roulette on the transmittance exp(-sigma D) P once its largest
 * channel is below MARCH_RR_TRANSMITTANCE: 0 when it ends the estimate,
 * else 1 with P divided by the survival probability. */
static int roulette(vec3 *P, vec3 sigma, float D, rng_stream *r)
{
    /* exp(-x) >= 1 - x: where that bound is clearly above the threshold
     * (the margin covers rounding), so is the transmittance, and no
     * exponential is needed to say so */
    float lb = v3_max_coord(v3(P->x * (1.0f - sigma.x * D), P->y * (1.0f - sigma.y * D), P->z * (1.0f - sigma.z * D)));
    if (lb > MARCH_RR_TRANSMITTANCE * 1.001f)
        return 1;
    vec3 T = attenuate(*P, sigma, D);
    if (!(v3_max_coord(T) < MARCH_RR_TRANSMITTANCE))
        return 1;
    if (rng_01(r) < MARCH_RR_KILL)
        return 0;
    *P = v3_scale(*P, 1.0f / (1.0f - MARCH_RR_KILL));
    return 1;
}

/* The floor depth beyond which exp(-sigma D) P may have fallen below the
 * roulette's threshold: its largest channel is at least
 * exp(-max sigma D) max P. */
static float roulette_depth(vec3 P, float smax)
{
    float p = v3_max_coord(P);
    return p > MARCH_RR_TRANSMITTANCE && smax > 0.0f ? logf(p / MARCH_RR_TRANSMITTANCE) / smax : 0.0f;
}

int march_majorant_transmittance(const march_majorant *m, vec3 o, vec3 d, float s0, float s1, vec3 sigma,
                                 rng_stream *r, march_density_at density, void *user, vec3 *T)
{
    march_walk w;
    if (!walk_start(m, o, d, s0, s1, &w))
        return 1;
    if (m->exact > 0.0f) {
        /* the density is known everywhere (a uniform box): the exact
         * transmittance, nothing to track */
        *T = attenuate(*T, sigma, m->exact * (w.b - w.t));
        return v3_max_coord(*T) > 0.0f;
    }
    vec3 P = *T;
    float D = 0.0f, smax = v3_max_coord(sigma), trig = roulette_depth(P, smax);
    float tau = -logf(1.0f - rng_01(r)), t0, t1;
    size_t c, left = MARCH_MAX_STEPS;
    int moved = 0; /* whether a collision has changed P since trig */
    const int grey = sigma.x == sigma.y && sigma.y == sigma.z;
    while (walk_cell(m, &w, &t0, &t1, &c)) {
        float fl = m->floor[c], mr = m->scale * (m->cell[c] - fl);
        if (mr > 0.0f) {
            float t = t0;
            while (t + tau / mr < t1) {
                /* at most MARCH_MAX_STEPS collisions: a majorant far above
                 * the density it bounds (1e6 over a mostly empty box) would
                 * draw billions, nearly all null; at the cap the estimate
                 * ends where it is (biased, but the render ends) */
                if (left-- == 0) {
                    *T = attenuate(P, sigma, D);
                    return 1;
                }
                t += tau / mr;
                float st = density(user, t) - fl;
                if (grey) {
                    float f = maxf(0.0f, 1.0f - sigma.x * st / mr);
                    P = v3(P.x * f, P.y * f, P.z * f);
                } else
                    P = v3(P.x * maxf(0.0f, 1.0f - sigma.x * st / mr), P.y * maxf(0.0f, 1.0f - sigma.y * st / mr),
                           P.z * maxf(0.0f, 1.0f - sigma.z * st / mr));
                if (!(v3_max_coord(P) > 0.0f) || !roulette(&P, sigma, D + fl * (t - t0), r)) {
                    *T = v3(0, 0, 0);
                    return 0;
                }
                moved = 1;
                tau = -logf(1.0f - rng_01(r));
            }
            tau -= mr * (t1 - t);
        }
        D += fl * (t1 - t0);
        if (moved) /* the threshold's depth for P as the cell's collisions left it */
            trig = roulette_depth(P, smax);
        moved = 0;
        if (D >= trig) {
            if (!roulette(&P, sigma, D, r)) {
                *T = v3(0, 0, 0);
                return 0;
            }
            trig = roulette_depth(P, smax);
            if (trig <= D)
                trig = D; /* a chromatic estimate near the threshold: looked at again at each cell */
        }
    }
    *T = attenuate(P, sigma, D);
    return 1;
}
