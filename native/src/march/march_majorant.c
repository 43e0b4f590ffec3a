/* march_majorant.c: building majorant grids and drawing tentative
 * collisions through them (march_majorant.h). */
#include "march_majorant.h"

#include <math.h>
#include <stdlib.h>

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
}

/* The cache nodes a trilinear read at u in [lo, hi] can touch, on one axis
 * of n nodes. */
static void node_range(float lo, float hi, int n, int *i0, int *i1)
{
    float a = floorf(lo), b = floorf(hi) + 1.0f;
    *i0 = a < 0.0f ? 0 : a > (float)(n - 1) ? n - 1 : (int)a;
    *i1 = b < 0.0f ? 0 : b > (float)(n - 1) ? n - 1 : (int)b;
}

int march_majorant_build(march_majorant *m, const wisp_volume *v, const march_cache *c, aabb box,
                         float scale, float t)
{
    majorant_dims(m, box);
    m->scale = scale;
    size_t cells = (size_t)m->n[0] * (size_t)m->n[1] * (size_t)m->n[2];
    m->cell = malloc(cells * sizeof *m->cell);
    if (!m->cell)
        return 0;
    vec3 size = v3_sub(box.max, box.min);
    vec3 h = v3(size.x / (float)m->n[0], size.y / (float)m->n[1], size.z / (float)m->n[2]);
    /* each cell grown by 1% of a cell: a point is assigned to a cell by a
     * float floor that may disagree with the cell's float bounds */
    vec3 margin = v3_scale(h, 0.01f);
    for (int k = 0; k < m->n[2]; k++)
        for (int j = 0; j < m->n[1]; j++)
            for (int i = 0; i < m->n[0]; i++) {
                aabb cb;
                cb.min = v3_sub(v3(box.min.x + h.x * (float)i, box.min.y + h.y * (float)j,
                                   box.min.z + h.z * (float)k), margin);
                cb.max = v3_add(v3_add(cb.min, h), v3_scale(margin, 2.0f));
                float bound;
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
                } else {
                    bound = v->model->max_density(v, cb, t);
                }
                /* march_density clamps what it reads to [0, 1e20] */
                bound = bound > 0.0f ? (bound < 1e20f ? bound : 1e20f) : 0.0f;
                m->cell[((size_t)k * (size_t)m->n[1] + (size_t)j) * (size_t)m->n[0] + (size_t)i] = bound;
            }
    return 1;
}

void march_majorant_release(march_majorant *m)
{
    free(m->cell);
    m->cell = NULL;
}

int march_majorant_next(const march_majorant *m, vec3 o, vec3 d, float s0, float s1, rng_stream *r,
                        float *s, float *mu)
{
    float a, b;
    if (!aabb_intersect(m->box, o, d, s0, s1, &a, &b) || !(b > a))
        return 0;
    float tau = -logf(1.0f - rng_01(r)); /* optical depth to the collision */
    /* the cell of the entry point (its middle with the next boundary would
     * do as well: any point strictly inside the first cell) */
    float pa[3] = {o.x + d.x * a, o.y + d.y * a, o.z + d.z * a};
    float dd[3] = {d.x, d.y, d.z}, lo[3] = {m->box.min.x, m->box.min.y, m->box.min.z};
    float inv[3] = {m->inv_cell.x, m->inv_cell.y, m->inv_cell.z};
    int idx[3], step[3];
    float next[3], delta[3];
    for (int ax = 0; ax < 3; ax++) {
        float u = (pa[ax] - lo[ax]) * inv[ax];
        int i = (int)floorf(u);
        i = i < 0 ? 0 : i >= m->n[ax] ? m->n[ax] - 1 : i;
        /* a ray entering on a face belongs to the cell it goes into */
        if (dd[ax] < 0.0f && u == (float)i && i > 0)
            i--;
        idx[ax] = i;
        if (dd[ax] > 0.0f && inv[ax] > 0.0f) {
            step[ax] = 1;
            next[ax] = a + (lo[ax] + (float)(i + 1) / inv[ax] - pa[ax]) / dd[ax];
            delta[ax] = 1.0f / (inv[ax] * dd[ax]);
        } else if (dd[ax] < 0.0f && inv[ax] > 0.0f) {
            step[ax] = -1;
            next[ax] = a + (lo[ax] + (float)i / inv[ax] - pa[ax]) / dd[ax];
            delta[ax] = -1.0f / (inv[ax] * dd[ax]);
        } else {
            step[ax] = 0;
            next[ax] = INFINITY;
            delta[ax] = INFINITY;
        }
    }
    float t = a;
    int guard = m->n[0] + m->n[1] + m->n[2] + 3;
    while (t < b && guard-- > 0) {
        int ax = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
        float t1 = fminf(next[ax], b);
        if (t1 < t)
            t1 = t;
        float m_c = m->scale *
                    m->cell[((size_t)idx[2] * (size_t)m->n[1] + (size_t)idx[1]) * (size_t)m->n[0] + (size_t)idx[0]];
        if (m_c > 0.0f) {
            float need = tau / m_c;
            if (t + need < t1) {
                *s = t + need;
                *mu = m_c;
                return 1;
            }
            tau -= m_c * (t1 - t);
        }
        t = t1;
        if (t >= b)
            break;
        idx[ax] += step[ax];
        if (idx[ax] < 0 || idx[ax] >= m->n[ax])
            break;
        next[ax] += delta[ax];
    }
    return 0;
}
