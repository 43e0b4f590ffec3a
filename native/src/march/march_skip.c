/* march_skip.c: the empty-cell grid of march_skip.h.
 *
 * Building costs one max_density call per cell (32^3 at most, each a few
 * box tests in the current models: microseconds), so it runs serially in
 * march_ctx_init, once per render. */
#include "march_skip.h"

#include "march_cache.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Cell counts over box: MARCH_SKIP_RES along the longest side.  Returns 0
 * for a degenerate box (no skipping). */
static int skip_dims(march_skip *sk, aabb box)
{
    vec3 size = v3_sub(box.max, box.min);
    float longest = fmaxf(size.x, fmaxf(size.y, size.z));
    if (!(longest > 0.0f) || !isfinite(longest))
        return 0;
    float sz[3] = {size.x, size.y, size.z};
    for (int a = 0; a < 3; a++) {
        int n = (int)ceilf(MARCH_SKIP_RES * sz[a] / longest);
        sk->n[a] = n < 1 ? 1 : n > MARCH_SKIP_RES ? MARCH_SKIP_RES : n;
    }
    return 1;
}

/* Cell (i, j, k) of box, grown by 1% of a cell: a sample is assigned to a
 * cell by a float floor that can disagree with the cell's float bounds by a
 * rounding error, and the margin keeps the cell's bound covering every
 * point mapped to it. */
static aabb skip_cell(const march_skip *sk, aabb box, int i, int j, int k)
{
    vec3 size = v3_sub(box.max, box.min);
    vec3 cell = v3(size.x / (float)sk->n[0], size.y / (float)sk->n[1], size.z / (float)sk->n[2]);
    vec3 margin = v3_scale(cell, 0.01f);
    aabb c;
    c.min = v3(box.min.x + cell.x * (float)i, box.min.y + cell.y * (float)j,
               box.min.z + cell.z * (float)k);
    c.max = v3_add(c.min, cell);
    c.min = v3_sub(c.min, margin);
    c.max = v3_add(c.max, margin);
    return c;
}

/* Keeps the flags e (NULL when no cell is empty) with their mapping. */
static void skip_finish(march_skip *sk, unsigned char *e, aabb box)
{
    vec3 size = v3_sub(box.max, box.min);
    if (sk->empty_cells == 0) {
        free(e);
        return;
    }
    sk->empty = e;
    sk->origin = box.min;
    sk->inv_cell = v3((float)sk->n[0] / size.x, (float)sk->n[1] / size.y, (float)sk->n[2] / size.z);
    if (!(size.x > 0.0f)) sk->inv_cell.x = 0.0f;
    if (!(size.y > 0.0f)) sk->inv_cell.y = 0.0f;
    if (!(size.z > 0.0f)) sk->inv_cell.z = 0.0f;
}

#define SKIP_AT(sk, i, j, k) \
    (((size_t)(k) * (size_t)(sk)->n[1] + (size_t)(j)) * (size_t)(sk)->n[0] + (size_t)(i))

int march_skip_build(march_skip *sk, const wisp_volume *v, aabb box, float t)
{
    memset(sk, 0, sizeof *sk);
    if (!v->model->max_density || !skip_dims(sk, box))
        return 1;
    size_t cells = (size_t)sk->n[0] * (size_t)sk->n[1] * (size_t)sk->n[2];
    unsigned char *e = calloc(cells, 1);
    if (!e)
        return 0;
    for (int k = 0; k < sk->n[2]; k++)
        for (int j = 0; j < sk->n[1]; j++)
            for (int i = 0; i < sk->n[0]; i++) {
                float m = v->model->max_density(v, skip_cell(sk, box, i, j, k), t);
                /* NaN is not provably empty */
                if (m <= 0.0f) {
                    e[SKIP_AT(sk, i, j, k)] = 1;
                    sk->empty_cells++;
                }
            }
    skip_finish(sk, e, box);
    return 1;
}

/* Node range [lo, hi] on one axis that trilinear reads at coordinates in
 * [a, b] touch. */
static void node_range(float a, float b, float origin, float inv_h, int n, int *lo, int *hi)
{
    float ua = (a - origin) * inv_h, ub = (b - origin) * inv_h;
    *lo = cell_index(ua, n);
    int i1 = cell_index(ub, n) + 1; /* floor(ub) + 1, ub < 0 (or NaN) giving 0 */
    *hi = !(ub >= 0.0f) ? 0 : i1 > n - 1 ? n - 1 : i1;
}

int march_skip_from_cache(march_skip *sk, const march_cache *c, aabb box)
{
    march_skip_release(sk);
    if (!c->node || !skip_dims(sk, box))
        return 1;
    size_t cells = (size_t)sk->n[0] * (size_t)sk->n[1] * (size_t)sk->n[2];
    unsigned char *e = calloc(cells, 1);
    if (!e)
        return 0;
    const size_t sy = (size_t)c->n[0], sz = sy * (size_t)c->n[1];
    for (int k = 0; k < sk->n[2]; k++)
        for (int j = 0; j < sk->n[1]; j++)
            for (int i = 0; i < sk->n[0]; i++) {
                aabb cb = skip_cell(sk, box, i, j, k);
                int x0, x1, y0, y1, z0, z1;
                node_range(cb.min.x, cb.max.x, c->origin.x, c->inv_h.x, c->n[0], &x0, &x1);
                node_range(cb.min.y, cb.max.y, c->origin.y, c->inv_h.y, c->n[1], &y0, &y1);
                node_range(cb.min.z, cb.max.z, c->origin.z, c->inv_h.z, c->n[2], &z0, &z1);
                int empty = 1;
                for (int z = z0; z <= z1 && empty; z++)
                    for (int y = y0; y <= y1 && empty; y++)
                        for (int x = x0; x <= x1 && empty; x++)
                            empty = c->node[(size_t)x + sy * (size_t)y + sz * (size_t)z] == 0.0f;
                if (empty) {
                    e[SKIP_AT(sk, i, j, k)] = 1;
                    sk->empty_cells++;
                }
            }
    skip_finish(sk, e, box);
    return 1;
}

void march_skip_release(march_skip *sk)
{
    free(sk->empty);
    memset(sk, 0, sizeof *sk);
}

int march_skip_live_runs(const march_skip *sk, vec3 o, vec3 d, float a, float b, float *r0,
                         float *r1, int max)
{
    const float O[3] = {sk->origin.x, sk->origin.y, sk->origin.z};
    const float I[3] = {sk->inv_cell.x, sk->inv_cell.y, sk->inv_cell.z};
    const float D[3] = {d.x, d.y, d.z};
    vec3 p = v3_madd(o, d, a);
    const float P[3] = {p.x, p.y, p.z};
    int idx[3], step[3];
    float tnext[3], tdelta[3], cmin = INFINITY;
    for (int ax = 0; ax < 3; ax++) {
        if (!(I[ax] > 0.0f))
            return -1; /* a flat box: no cells to walk */
        float c = 1.0f / I[ax];
        cmin = fminf(cmin, c);
        int i = cell_index((P[ax] - O[ax]) * I[ax], sk->n[ax]);
        idx[ax] = i;
        if (D[ax] > 0.0f) {
            step[ax] = 1;
            tnext[ax] = a + (O[ax] + (float)(i + 1) * c - P[ax]) / D[ax];
            tdelta[ax] = c / D[ax];
        } else if (D[ax] < 0.0f) {
            step[ax] = -1;
            tnext[ax] = a + (O[ax] + (float)i * c - P[ax]) / D[ax];
            tdelta[ax] = -c / D[ax];
        } else {
            step[ax] = 0;
            tnext[ax] = INFINITY;
            tdelta[ax] = INFINITY;
        }
    }
    /* half a percent of a cell in the ray's parameter: a d longer or
     * shorter than 1 (a ray taken into a volume's own frame) crosses a
     * cell in less or more of it */
    float dl = v3_len(d);
    const float margin = fabsf(dl - 1.0f) > 1e-3f && dl > 0.0f ? 0.005f * cmin / dl : 0.005f * cmin;
    int count = 0, open = 0;
    float t = a;
    while (t < b) {
        int ax = tnext[0] < tnext[1] ? (tnext[0] < tnext[2] ? 0 : 2) : (tnext[1] < tnext[2] ? 1 : 2);
        float texit = tnext[ax] < b ? tnext[ax] : b;
        int empty = sk->empty[SKIP_AT(sk, idx[0], idx[1], idx[2])];
        if (!empty) {
            if (!open) {
                if (count == max)
                    return -1;
                r0[count] = t - margin;
                open = 1;
                count++;
            }
            r1[count - 1] = texit + margin;
        } else {
            open = 0;
        }
        t = texit > t ? texit : t; /* never backwards, whatever the rounding */
        idx[ax] += step[ax];
        tnext[ax] += tdelta[ax];
        if (idx[ax] < 0 || idx[ax] >= sk->n[ax]) {
            /* left the grid before b: only by rounding, as the grid covers
             * the box; the rest is live */
            if (t < b) {
                if (!open) {
                    if (count == max)
                        return -1;
                    r0[count++] = t - margin;
                }
                r1[count - 1] = b + margin;
            }
            break;
        }
    }
    return count;
}
