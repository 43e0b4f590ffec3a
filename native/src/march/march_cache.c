/* march_cache.c: building the density caches of march_cache.h. */
#include "march_cache.h"

#include <immintrin.h>
#include <stdlib.h>
#include <string.h>

#include "context.h"
#include "density.h"
#include "grid.h"
#include "volume.h"


int march_cache_wanted(const wisp_volume *v)
{
    return density_model_has(v->model, DENSITY_CACHEABLE) &&
           (!v->model->cacheable || v->model->cacheable(v));
}

/* Node count of an (a+p) x (b+p) x (c+p) grid, or 0 when above the cap. */
static size_t node_count(const size_t n[3], size_t extra)
{
    size_t total = 1;
    for (int a = 0; a < 3; a++) {
        size_t k = n[a] + extra;
        if (k > MARCH_CACHE_MAX_NODES || total > MARCH_CACHE_MAX_NODES / k)
            return 0;
        total *= k;
    }
    return total <= MARCH_CACHE_MAX_NODES && total * sizeof(float) <= wisp_alloc_limit() ? total : 0;
}

static void set_frame(march_cache *c, vec3 origin, aabb b, const size_t cells[3])
{
    c->origin = origin;
    vec3 ext = v3_sub(b.max, b.min);
    c->inv_h = v3(ext.x > 0.0f ? (float)cells[0] / ext.x : 0.0f,
                  ext.y > 0.0f ? (float)cells[1] / ext.y : 0.0f,
                  ext.z > 0.0f ? (float)cells[2] / ext.z : 0.0f);
}

/* A grid read as OpenVDB reads it (GRID_SAMPLE_VDB_BOX): voxel (i, j, k) is
 * node (i+1, j+1, k+1) of a grid with a border of background nodes, node m
 * at min + (m - 1/2) h, read trilinearly: BoxSampler's values on the same
 * lattice, which reaches the background one voxel beyond the outer centres
 * (the points are clamped into the bounds, half a voxel beyond). */
static wisp_status build_vdb_grid(march_cache *c, const wisp_volume *v)
{
    const density_grid_data *gd = density_volume_grid(v);
    const size_t *N = gd->dims;
    size_t total = node_count(N, 2);
    if (!total)
        return WISP_STATUS_OK;
    double mult = 1.0;
    volume_get_param(v, "density", &mult);
    float *node = malloc(total * sizeof *node);
    if (!node)
        return WISP_STATUS_OK; /* too big for this machine: the model reads the grid itself */
    const size_t nx = N[0] + 2, ny = N[1] + 2, nz = N[2] + 2;
    const float bg = (float)((double)gd->background * mult);
    for (size_t k = 0; k < nz; k++)
        for (size_t j = 0; j < ny; j++)
            for (size_t i = 0; i < nx; i++) {
                int inside = i > 0 && j > 0 && k > 0 && i <= N[0] && j <= N[1] && k <= N[2];
                float g = inside ? gd->values[(i - 1) + N[0] * ((j - 1) + N[1] * (k - 1))] : 0.0f;
                if (!(g >= 0.0f) || !isfinite(g)) {
                    free(node);
                    return WISP_STATUS_OK;
                }
                node[i + nx * (j + ny * k)] = inside ? (float)((double)g * mult) : bg;
            }
    c->node = node;
    c->n[0] = (int)nx;
    c->n[1] = (int)ny;
    c->n[2] = (int)nz;
    c->half_open = 0;
    vec3 h = v3_sub(v->bounds.max, v->bounds.min);
    h = v3(h.x / (float)N[0], h.y / (float)N[1], h.z / (float)N[2]);
    set_frame(c, v3_sub(v->bounds.min, v3_scale(h, 0.5f)), v->bounds, N);
    return WISP_STATUS_OK;
}

static wisp_status build_grid(march_cache *c, const wisp_volume *v)
{
    const density_grid_data *gd = density_volume_grid(v);
    const size_t *N = gd->dims;
    if (gd->sampling == GRID_SAMPLE_VDB_BOX)
        return build_vdb_grid(c, v);
    size_t total = node_count(N, 1);
    if (!total)
        return WISP_STATUS_OK;
    double mult = 1.0;
    volume_get_param(v, "density", &mult);
    float *node = malloc(total * sizeof *node);
    if (!node)
        return WISP_STATUS_OK; /* too big for this machine: the model reads the grid itself */
    const size_t nx = N[0] + 1, ny = N[1] + 1, nz = N[2] + 1;
    for (size_t k = 0; k < nz; k++)
        for (size_t j = 0; j < ny; j++)
            for (size_t i = 0; i < nx; i++) {
                float g = gd->values[i % N[0] + N[0] * (j % N[1] + N[1] * (k % N[2]))];
                /* a value the model's sanitising would treat specially
                 * after blending: leave this grid to the model */
                if (!(g >= 0.0f) || !isfinite(g)) {
                    free(node);
                    return WISP_STATUS_OK;
                }
                node[i + nx * (j + ny * k)] = (float)((double)g * mult);
            }
    c->node = node;
    c->n[0] = (int)nx;
    c->n[1] = (int)ny;
    c->n[2] = (int)nz;
    c->half_open = 1;
    set_frame(c, v->bounds.min, v->bounds, N);
    return WISP_STATUS_OK;
}

/* The render's progress callback, asked only whether to go on. */
typedef struct poll_only {
    wisp_progress_fn fn;
    void *user;
} poll_only;

static bool poll_fn(void *user, double done)
{
    (void)done;
    const poll_only *p = user;
    return p->fn ? p->fn(p->user, 0.0) : true;
}

static wisp_status build_procedural(march_cache *c, const wisp_volume *v, int res, float t,
                                    wisp_progress_fn progress, void *user)
{
    /* the export's rule, so a cache at res R and `wisp export-pov --res R`
     * bake the same voxels */
    size_t n[3];
    const double lo[3] = {v->bounds.min.x, v->bounds.min.y, v->bounds.min.z};
    const double hi[3] = {v->bounds.max.x, v->bounds.max.y, v->bounds.max.z};
    grid_dims_for_res(lo, hi, res, n);
    size_t total = node_count(n, 2);
    if (!total)
        return WISP_STATUS_OK;
    size_t voxels = n[0] * n[1] * n[2];
    float *baked = malloc(voxels * sizeof *baked);
    float *node = calloc(total, sizeof *node);
    if (!baked || !node) {
        free(baked);
        free(node);
        return WISP_STATUS_OK; /* the model is used instead */
    }
    poll_only p = {progress, user};
    wisp_status s = volume_bake_into(v, n[0], n[1], n[2], t, poll_fn, &p, baked);
    if (s != WISP_STATUS_OK) {
        free(baked);
        free(node);
        return s;
    }
    const size_t nx = n[0] + 2, ny = n[1] + 2;
    for (size_t k = 0; k < n[2]; k++)
        for (size_t j = 0; j < n[1]; j++)
            memcpy(node + 1 + nx * ((j + 1) + ny * (k + 1)), baked + n[0] * (j + n[1] * k),
                   n[0] * sizeof *node);
    free(baked);
    c->node = node;
    c->n[0] = (int)nx;
    c->n[1] = (int)ny;
    c->n[2] = (int)(n[2] + 2);
    c->half_open = 0;
    /* node m sits at min + (m - 1/2) h */
    vec3 h = v3_sub(v->bounds.max, v->bounds.min);
    h = v3(h.x / (float)n[0], h.y / (float)n[1], h.z / (float)n[2]);
    set_frame(c, v3_sub(v->bounds.min, v3_scale(h, 0.5f)), v->bounds, n);
    return WISP_STATUS_OK;
}

/* The AVX2 path is used when the CPU has it, unless WISP_NOISE_SIMD=0 asks
 * for the portable kernels everywhere (as it does for the noise). */
static int want_avx2(void)
{
    const char *env = getenv("WISP_NOISE_SIMD");
    return __builtin_cpu_supports("avx2") && !(env && env[0] == '0');
}

wisp_status march_cache_build(march_cache *c, const wisp_volume *v, int res, float t,
                              wisp_progress_fn progress, void *user)
{
    memset(c, 0, sizeof *c);
    if (!march_cache_wanted(v))
        return WISP_STATUS_OK;
    wisp_status s = density_model_has(v->model, DENSITY_TAKES_GRID) && density_volume_grid(v)
                        ? build_grid(c, v)
                        : res < 1 ? WISP_STATUS_OK : build_procedural(c, v, res, t, progress, user);
    if (c->node && c->n[0] * c->n[1] * c->n[2] < 0x7fffffff) /* 32-bit gather offsets */
        c->avx2 = want_avx2();
    return s;
}


/* x > lo ? (x < hi ? x : hi) : lo, lane by lane (NaN fails both compares) */
__attribute__((target("avx2"))) static inline __m256 clamp8(__m256 x, __m256 lo, __m256 hi)
{
    __m256 inner = _mm256_blendv_ps(hi, x, _mm256_cmp_ps(x, hi, _CMP_LT_OQ));
    return _mm256_blendv_ps(lo, inner, _mm256_cmp_ps(x, lo, _CMP_GT_OQ));
}

/* One axis: the node index and the fraction, with march_cache_sample's
 * clamps (i < 0: 0 and fraction 0; i > n - 2: n - 2 and fraction 1). */
__attribute__((target("avx2"))) static inline __m256i axis8(__m256 u, int n, __m256 *frac)
{
    __m256 fu = _mm256_floor_ps(u);
    __m256i i = _mm256_cvttps_epi32(fu);
    __m256 a = _mm256_sub_ps(u, fu);
    __m256i zero = _mm256_setzero_si256(), top = _mm256_set1_epi32(n - 2);
    __m256i below = _mm256_cmpgt_epi32(zero, i);
    i = _mm256_blendv_epi8(i, zero, below);
    a = _mm256_blendv_ps(a, _mm256_setzero_ps(), _mm256_castsi256_ps(below));
    __m256i above = _mm256_cmpgt_epi32(i, top);
    i = _mm256_blendv_epi8(i, top, above);
    a = _mm256_blendv_ps(a, _mm256_set1_ps(1.0f), _mm256_castsi256_ps(above));
    *frac = a;
    return i;
}

__attribute__((target("avx2"))) static inline __m256 lerp8(__m256 a, __m256 p0, __m256 p1)
{
    return _mm256_add_ps(p0, _mm256_mul_ps(a, _mm256_sub_ps(p1, p0)));
}

__attribute__((target("avx2"))) static size_t sample_avx2(const march_cache *c, aabb b, size_t n,
                                                          const float *x, const float *y,
                                                          const float *z, float *out)
{
    const __m256 lox = _mm256_set1_ps(b.min.x), hix = _mm256_set1_ps(b.max.x);
    const __m256 loy = _mm256_set1_ps(b.min.y), hiy = _mm256_set1_ps(b.max.y);
    const __m256 loz = _mm256_set1_ps(b.min.z), hiz = _mm256_set1_ps(b.max.z);
    const __m256 ox = _mm256_set1_ps(c->origin.x), oy = _mm256_set1_ps(c->origin.y),
                 oz = _mm256_set1_ps(c->origin.z);
    const __m256 ix = _mm256_set1_ps(c->inv_h.x), iy = _mm256_set1_ps(c->inv_h.y),
                 iz = _mm256_set1_ps(c->inv_h.z);
    const __m256 ux_top = _mm256_set1_ps((float)(c->n[0] - 1)),
                 uy_top = _mm256_set1_ps((float)(c->n[1] - 1)),
                 uz_top = _mm256_set1_ps((float)(c->n[2] - 1));
    const int sy = c->n[0], sz = c->n[0] * c->n[1];
    const __m256i vsy = _mm256_set1_epi32(sy), vsz = _mm256_set1_epi32(sz);
    size_t i0 = 0;
    for (; i0 + 8 <= n; i0 += 8) {
        __m256 u = _mm256_mul_ps(_mm256_sub_ps(clamp8(_mm256_loadu_ps(x + i0), lox, hix), ox), ix);
        __m256 v = _mm256_mul_ps(_mm256_sub_ps(clamp8(_mm256_loadu_ps(y + i0), loy, hiy), oy), iy);
        __m256 w = _mm256_mul_ps(_mm256_sub_ps(clamp8(_mm256_loadu_ps(z + i0), loz, hiz), oz), iz);
        __m256 inside = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
        if (c->half_open) {
            const __m256 zero = _mm256_setzero_ps();
            inside = _mm256_and_ps(_mm256_cmp_ps(u, zero, _CMP_GE_OQ), _mm256_cmp_ps(v, zero, _CMP_GE_OQ));
            inside = _mm256_and_ps(inside, _mm256_cmp_ps(w, zero, _CMP_GE_OQ));
            inside = _mm256_and_ps(inside, _mm256_cmp_ps(u, ux_top, _CMP_LT_OQ));
            inside = _mm256_and_ps(inside, _mm256_cmp_ps(v, uy_top, _CMP_LT_OQ));
            inside = _mm256_and_ps(inside, _mm256_cmp_ps(w, uz_top, _CMP_LT_OQ));
        }
        __m256 a, bb, g;
        __m256i i = axis8(u, c->n[0], &a), j = axis8(v, c->n[1], &bb), k = axis8(w, c->n[2], &g);
        /* outside lanes read node 0 (any valid node) and are zeroed below */
        __m256i base = _mm256_add_epi32(i, _mm256_add_epi32(_mm256_mullo_epi32(j, vsy),
                                                            _mm256_mullo_epi32(k, vsz)));
        base = _mm256_and_si256(base, _mm256_castps_si256(inside));
        const __m256i one = _mm256_set1_epi32(1);
        __m256i b_y = _mm256_add_epi32(base, vsy), b_z = _mm256_add_epi32(base, vsz);
        __m256i b_yz = _mm256_add_epi32(b_z, vsy);
        const float *nd = c->node;
        __m256 p000 = _mm256_i32gather_ps(nd, base, 4);
        __m256 p100 = _mm256_i32gather_ps(nd, _mm256_add_epi32(base, one), 4);
        __m256 p010 = _mm256_i32gather_ps(nd, b_y, 4);
        __m256 p110 = _mm256_i32gather_ps(nd, _mm256_add_epi32(b_y, one), 4);
        __m256 p001 = _mm256_i32gather_ps(nd, b_z, 4);
        __m256 p101 = _mm256_i32gather_ps(nd, _mm256_add_epi32(b_z, one), 4);
        __m256 p011 = _mm256_i32gather_ps(nd, b_yz, 4);
        __m256 p111 = _mm256_i32gather_ps(nd, _mm256_add_epi32(b_yz, one), 4);
        __m256 c00 = lerp8(a, p000, p100), c10 = lerp8(a, p010, p110);
        __m256 c01 = lerp8(a, p001, p101), c11 = lerp8(a, p011, p111);
        __m256 c0 = lerp8(bb, c00, c10), c1 = lerp8(bb, c01, c11);
        _mm256_storeu_ps(out + i0, _mm256_and_ps(lerp8(g, c0, c1), inside));
    }
    return i0;
}

void march_cache_sample_batch(const march_cache *c, aabb b, size_t n, const float *x,
                              const float *y, const float *z, float *out)
{
    size_t i = c->avx2 ? sample_avx2(c, b, n, x, y, z, out) : 0;
    for (; i < n; i++)
        out[i] = march_cache_sample(c, clampf(x[i], b.min.x, b.max.x),
                                    clampf(y[i], b.min.y, b.max.y),
                                    clampf(z[i], b.min.z, b.max.z));
}

void march_cache_release(march_cache *c)
{
    free(c->node);
    memset(c, 0, sizeof *c);
}
