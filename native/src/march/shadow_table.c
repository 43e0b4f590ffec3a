/* shadow_table.c: building and reading the light-transmittance grids.  A
 * node's value is exactly what a shadow ray from the node would give (the
 * same march_shadow_depth functions), so the table's only error is the
 * trilinear interpolation between nodes. */
#include "shadow_table.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "context.h"

/* Light transmittance of light l at node p for the scattering of volume v. */
static void node_value(const march_ctx *mc, march_scratch *sc, size_t l, size_t v, vec3 p, float out[3])
{
    vec3 to_light, I0;
    float dist;
    march_light_geometry(&mc->lights[l], p, &to_light, &dist, &I0);
    sc->count.shadow_rays++;
    int any = 0;
    for (size_t w = 0; w < mc->volume_count; w++) {
        sc->need[w] = march_volume_shadows(mc, w, v);
        any |= sc->need[w];
    }
    vec3 od = v3(0, 0, 0);
    if (any) {
        if (mc->integrator == WISP_INTEGRATOR_POV37)
            march_shadow_depth_pov37(mc, sc, p, to_light, dist, sc->need);
        else
            march_shadow_depth(mc, sc, p, to_light, dist, sc->need);
        for (size_t w = 0; w < mc->volume_count; w++)
            if (sc->need[w])
                od = v3_add(od, sc->od[w]);
    }
    out[0] = expf(-od.x);
    out[1] = expf(-od.y);
    out[2] = expf(-od.z);
}

/* Directional light, a lone self-shadowing volume, exact integrator: the
 * table is swept slice by slice away from the light along the axis the
 * light moves along most (semi-Lagrangian, as in Wrenninge's Production
 * Volume Rendering, 2012).  A node p on slice s looks one slice back towards
 * the light, to q = p + to_light * h_a / |to_light_a| on slice s - 1, and
 *   T(p) = T(q) exp(-sigma_t(midpoint) |p - q|),
 * T(q) bilinear in slice s - 1, and 1 outside the box (a ray that has left a
 * box never re-enters it).  One density evaluation per node instead of a
 * shadow ray's worth. */
static int sweepable(const march_ctx *mc, size_t l)
{
    return mc->integrator == WISP_INTEGRATOR_EXACT && mc->lights[l].type == LIGHT_DIRECTIONAL &&
           mc->volume_count == 1 && mc->volumes[0].self_shadow;
}

static void sweep(const march_ctx *mc, march_scratch *sc, size_t l, shadow_table *t, int threads)
{
    const march_volume *mv = &mc->volumes[0];
    vec3 L = mc->lights[l].to_light;
    int a = 0;
    for (int k = 1; k < 3; k++)
        if (fabsf(v3_get(L, k)) > fabsf(v3_get(L, a)))
            a = k;
    int b = (a + 1) % 3, c = (a + 2) % 3; /* the slice's two axes */
    size_t n[3] = {t->n[0], t->n[1], t->n[2]};
    size_t stride[3] = {3, 3 * n[0], 3 * n[0] * n[1]};
    float h[3] = {1.0f / t->inv_h.x, 1.0f / t->inv_h.y, 1.0f / t->inv_h.z};
    float la = v3_get(L, a);
    /* slices in order away from the light: the light comes from +a if la > 0 */
    long first = la > 0 ? (long)n[a] - 1 : 0, dir = la > 0 ? -1 : 1;
    float step = h[a] / fabsf(la);        /* |p - q| */
    vec3 back = v3_scale(L, step);        /* q - p */
    float db = v3_get(back, b) / h[b], dc = v3_get(back, c) / h[c]; /* in node units */
    long rows = (long)(n[b] * n[c]);
    long chunks = (rows + MARCH_CHUNK - 1) / MARCH_CHUNK;
    /* One parallel region for the whole sweep (a slice needs the previous
     * one: the implicit barrier of each `omp for` orders them), and the
     * slice's midpoints go to the model MARCH_CHUNK at a time, so the batch
     * (vectorised) density path is used; the batch gives the same values as
     * single points (density.h), so the table is unchanged by the batching. */
#pragma omp parallel num_threads(threads)
    {
        march_scratch *scr = &sc[omp_get_thread_num()];
        for (long s = 0; s < (long)n[a]; s++) {
            long ia = first + dir * s;
            float *slice = t->T + (size_t)ia * stride[a];
            if (s == 0) {
#pragma omp for schedule(static)
                for (long r = 0; r < rows; r++) {
                    float *o = slice + ((size_t)r % n[b]) * stride[b] + ((size_t)r / n[b]) * stride[c];
                    o[0] = o[1] = o[2] = 1.0f;
                }
                continue;
            }
            const float *prev = t->T + (size_t)(ia - dir) * stride[a];
#pragma omp for schedule(static)
            for (long ch0 = 0; ch0 < chunks; ch0++) {
                long r0 = ch0 * MARCH_CHUNK, m = rows - r0 < MARCH_CHUNK ? rows - r0 : MARCH_CHUNK;
                float dens[MARCH_CHUNK];
                for (long i = 0; i < m; i++) {
                    size_t ib = (size_t)(r0 + i) % n[b], ic = (size_t)(r0 + i) / n[b];
                    float idx[3];
                    idx[a] = (float)ia;
                    idx[b] = (float)ib;
                    idx[c] = (float)ic;
                    vec3 p = v3(t->min.x + h[0] * idx[0], t->min.y + h[1] * idx[1],
                                t->min.z + h[2] * idx[2]);
                    vec3 mid = v3_madd(p, back, 0.5f);
                    scr->sx[i] = mid.x;
                    scr->sy[i] = mid.y;
                    scr->sz[i] = mid.z;
                }
                march_density(mc, scr, mv, (size_t)m, scr->sx, scr->sy, scr->sz, dens);
                scr->count.shadow_rays += (uint64_t)m;
                for (long i = 0; i < m; i++) {
                    size_t ib = (size_t)(r0 + i) % n[b], ic = (size_t)(r0 + i) / n[b];
                    float ub = (float)ib + db, uc = (float)ic + dc, Tq[3] = {1, 1, 1};
                    if (ub >= 0.0f && ub <= (float)(n[b] - 1) && uc >= 0.0f && uc <= (float)(n[c] - 1)) {
                        size_t jb = (size_t)ub, jc = (size_t)uc;
                        if (jb > n[b] - 2) jb = n[b] - 2;
                        if (jc > n[c] - 2) jc = n[c] - 2;
                        float fb = ub - (float)jb, fc = uc - (float)jc;
                        const float *q = prev + jb * stride[b] + jc * stride[c];
                        for (int k = 0; k < 3; k++) {
                            float v0 = q[k] + (q[stride[b] + k] - q[k]) * fb;
                            float v1 = q[stride[c] + k] + (q[stride[c] + stride[b] + k] - q[stride[c] + k]) * fb;
                            Tq[k] = v0 + (v1 - v0) * fc;
                        }
                    }
                    float *o = slice + ib * stride[b] + ic * stride[c];
                    o[0] = Tq[0] * expf(-mv->extinction.x * dens[i] * step);
                    o[1] = Tq[1] * expf(-mv->extinction.y * dens[i] * step);
                    o[2] = Tq[2] * expf(-mv->extinction.z * dens[i] * step);
                }
            }
        }
    }
}

wisp_status shadow_tables_build(shadow_tables *st, const march_ctx *mc, int res, int threads,
                                march_scratch *scr, wisp_context *ctx)
{
    memset(st, 0, sizeof *st);
    size_t nl = mc->light_count, nv = mc->volume_count, count;
    if (res < 1)
        res = 1;
    if (!nl || !nv)
        return WISP_STATUS_OK;
    if (!wisp_mul3_size(nl, nv, 1, &count) || !(st->t = calloc(count, sizeof *st->t)))
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "march.table_res: out of memory");
    st->light_count = nl;
    st->volume_count = nv;
    size_t total = 0;
    for (size_t k = 0; k < count; k++) {
        const march_volume *mv = &mc->volumes[k % nv];
        vec3 size = v3_sub(mv->box.max, mv->box.min);
        float longest = fmaxf(size.x, fmaxf(size.y, size.z));
        shadow_table *t = &st->t[k];
        for (int a = 0; a < 3; a++) {
            /* a side of inf (bounds near FLT_MAX, scaled) gives inf / inf:
             * NaN, which no integer holds; such an axis gets one cell */
            float f = (float)res * v3_get(size, a) / longest;
            size_t cells = f >= 0.0f && f <= (float)res ? (size_t)ceilf(f) : 1;
            t->n[a] = (cells < 1 ? 1 : cells) + 1;
        }
        t->min = mv->box.min;
        t->inv_h = v3((float)(t->n[0] - 1) / size.x, (float)(t->n[1] - 1) / size.y,
                      (float)(t->n[2] - 1) / size.z);
        size_t nodes, bytes;
        if (!wisp_mul3_size(t->n[0], t->n[1], t->n[2], &nodes) ||
            __builtin_mul_overflow(nodes, 3 * sizeof(float), &bytes) ||
            __builtin_add_overflow(total, bytes, &total) || total > wisp_alloc_limit() / 2 ||
            !(t->T = malloc(bytes))) {
            shadow_tables_release(st);
            return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY,
                             "march.table_res: %d gives shadow tables larger than the memory limit "
                             "(%zu bytes); use a smaller table_res", res, wisp_alloc_limit() / 2);
        }
    }
    for (size_t k = 0; k < count; k++) {
        shadow_table *t = &st->t[k];
        size_t l = k / nv, v = k % nv;
        if (sweepable(mc, l)) {
            /* A slice of a cached volume is a few thousand cache reads
             * (tens of microseconds): a barrier per slice would cost more
             * than it saves, and far more when the machine is busy and a
             * thread waits for its time slice at every barrier. */
            sweep(mc, scr, l, t, mc->volumes[0].cache.node ? 1 : threads);
            continue;
        }
        long rows = (long)(t->n[1] * t->n[2]);
        vec3 h = v3(1.0f / t->inv_h.x, 1.0f / t->inv_h.y, 1.0f / t->inv_h.z);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
        for (long r = 0; r < rows; r++) {
            march_scratch *sc = &scr[omp_get_thread_num()];
            size_t j = (size_t)r % t->n[1], kz = (size_t)r / t->n[1];
            for (size_t i = 0; i < t->n[0]; i++) {
                vec3 p = v3(t->min.x + h.x * (float)i, t->min.y + h.y * (float)j, t->min.z + h.z * (float)kz);
                node_value(mc, sc, l, v, p, t->T + 3 * ((size_t)r * t->n[0] + i));
            }
        }
    }
    return WISP_STATUS_OK;
}

void shadow_tables_release(shadow_tables *st)
{
    if (st->t)
        for (size_t k = 0; k < st->light_count * st->volume_count; k++)
            free(st->t[k].T);
    free(st->t);
    memset(st, 0, sizeof *st);
}

int shadow_table_lookup(const void *user, size_t light, size_t volume, vec3 p, vec3 *transmittance)
{
    const shadow_tables *st = user;
    if (light >= st->light_count || volume >= st->volume_count)
        return 0;
    const shadow_table *t = &st->t[light * st->volume_count + volume];
    float u[3] = {(p.x - t->min.x) * t->inv_h.x, (p.y - t->min.y) * t->inv_h.y,
                  (p.z - t->min.z) * t->inv_h.z};
    size_t i0[3];
    float f[3];
    for (int a = 0; a < 3; a++) {
        float lim = (float)(t->n[a] - 1);
        float x = u[a] > 0.0f ? (u[a] < lim ? u[a] : lim) : 0.0f; /* NaN -> 0 */
        size_t i = (size_t)x;
        if (i > t->n[a] - 2)
            i = t->n[a] - 2;
        i0[a] = i;
        f[a] = x - (float)i;
    }
    size_t sx = 3, sy = 3 * t->n[0], sz = 3 * t->n[0] * t->n[1];
    const float *b = t->T + i0[0] * sx + i0[1] * sy + i0[2] * sz;
    float out[3];
    for (int c = 0; c < 3; c++) {
        float c00 = b[c] + (b[sx + c] - b[c]) * f[0];
        float c10 = b[sy + c] + (b[sy + sx + c] - b[sy + c]) * f[0];
        float c01 = b[sz + c] + (b[sz + sx + c] - b[sz + c]) * f[0];
        float c11 = b[sz + sy + c] + (b[sz + sy + sx + c] - b[sz + sy + c]) * f[0];
        float c0 = c00 + (c10 - c00) * f[1], c1 = c01 + (c11 - c01) * f[1];
        out[c] = c0 + (c1 - c0) * f[2];
    }
    *transmittance = v3(out[0], out[1], out[2]);
    return 1;
}
