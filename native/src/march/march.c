/* march.c: what the integrators share: volume intervals along a ray,
 * batched density, the source term with its light (shadow rays or a
 * lookup), shadows on solids.  The exact integrator is march_exact.c,
 * POV-Ray's method 3 march_pov37.c, the path tracer march_path.c. */
#include "march.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "context.h"
#include "density.h"
#include "march_msgrid.h"
#include "sky.h"

/* Steps per bounds diagonal when march.step is 0 (auto): 1/128 of the
 * diagonal resolves the cloud model's finest noise octaves at the default
 * sizes while keeping a 640x360 render in seconds; shadow rays use twice
 * the view step (light varies more slowly than what the eye sees). */
#define MARCH_AUTO_STEPS 128.0f
#define MARCH_AUTO_SHADOW_FACTOR 2.0f
/* A shadow ray stops in a volume once exp(-od) < 1e-5 in every channel. */
#define MARCH_SHADOW_OPAQUE 11.5f


static float clamp_coef(float x) { return isfinite(x) && x > 0.0f ? x : 0.0f; }
static vec3 clamp_v(vec3 v) { return v3(clamp_coef(v.x), clamp_coef(v.y), clamp_coef(v.z)); }

/* The sides of volume mv's bounds as world lengths: the box's own without
 * a transform; with one, each local side times the length its axis has
 * in the world (the oriented box, not the world box around it).  diagonal:
 * the world vector of the box's diagonal instead (its length is the
 * diagonal's). */
static vec3 march_volume_extent(const march_volume *mv, int diagonal)
{
    vec3 e = v3_sub(mv->local.max, mv->local.min);
    if (!mv->xf)
        return diagonal ? e : v3_sub(mv->box.max, mv->box.min);
    const double *m = mv->vol->xf.m;
    if (diagonal)
        return v3((float)(m[0] * e.x + m[1] * e.y + m[2] * e.z),
                  (float)(m[4] * e.x + m[5] * e.y + m[6] * e.z),
                  (float)(m[8] * e.x + m[9] * e.y + m[10] * e.z));
    float c[3];
    for (int j = 0; j < 3; j++)
        c[j] = (float)sqrt(m[j] * m[j] + m[4 + j] * m[4 + j] + m[8 + j] * m[8 + j]);
    return v3(e.x * c[0], e.y * c[1], e.z * c[2]);
}

wisp_status march_ctx_init(march_ctx *mc, const wisp_scene *scene, wisp_integrator integrator,
                           float time)
{
    memset(mc, 0, sizeof *mc);
    mc->scene = scene;
    mc->integrator = integrator == WISP_INTEGRATOR_POV37  ? WISP_INTEGRATOR_POV37
                     : integrator == WISP_INTEGRATOR_PATH ? WISP_INTEGRATOR_PATH
                                                          : WISP_INTEGRATOR_EXACT;
    mc->time = isfinite(time) ? time : 0.0f;
    const march_settings *ms = &scene->march;
    mc->max_bounces = ms->max_bounces > 0 ? ms->max_bounces : 1;
    mc->msgrid = (mc->integrator == WISP_INTEGRATOR_EXACT && ms->ms_res > 0) ||
                 (mc->integrator == WISP_INTEGRATOR_POV37 && ms->pov37.multiple_scattering);
    mc->termination = isfinite(ms->termination) && ms->termination > 0.0f ? ms->termination : 0.0f;
    mc->jitter = ms->jitter != 0;
    mc->shadows = ms->shadows != SHADOWS_NONE;
    int samples = ms->pov37.samples > 0 ? ms->pov37.samples : 10;
    mc->pov_intervals = ms->pov37.intervals > 0 ? ms->pov37.intervals : 1;
    mc->pov_n = samples / 2 + 1 > 2 ? samples / 2 + 1 : 2;
    mc->pov_depth = ms->pov37.aa_level - 1; /* aa_level 0 or 1: no refinement */
    mc->pov_threshold = isfinite(ms->pov37.aa_threshold) ? ms->pov37.aa_threshold : 0.1;

    mc->seed = ms->seed;
    size_t ns = scene->volume_count, nl = scene->light_count, nv = ns;
    for (size_t v = 0; v < ns; v++)
        nv += scene->volumes[v].emission != NULL;
    /* the exact integrator takes the sky light as directional lights;
     * the path integrator meets the background itself */
    size_t nsky = scene->sky_light && mc->integrator == WISP_INTEGRATOR_EXACT ? MARCH_SKY_DIRECTIONS : 0;
    mc->volumes = calloc(nv ? nv : 1, sizeof *mc->volumes);
    mc->lights = calloc(nl + nsky ? nl + nsky : 1, sizeof *mc->lights);
    if (!mc->volumes || !mc->lights) {
        march_ctx_release(mc);
        return wisp_fail(scene->ctx, WISP_STATUS_OUT_OF_MEMORY, "render: out of memory");
    }
    mc->volume_count = nv;
    mc->light_count = nl + nsky;
    /* the scene's volumes, then their emission grids in the same order */
    for (size_t v = 0; v < nv; v++) {
        const scene_volume *sv = v < ns ? &scene->volumes[v] : NULL;
        march_volume *mv = &mc->volumes[v];
        if (!sv) {
            for (size_t k = 0, seen = ns; k < ns; k++)
                if (scene->volumes[k].emission && seen++ == v)
                    sv = &scene->volumes[k];
            mv->vol = sv->emission;
            mv->emitter = &sv->emitter;
        } else {
            mv->vol = sv->volume;
        }
        mv->local = mv->vol->bounds;
        mv->xf = mv->vol->xf.active;
        memcpy(mv->to_local, mv->vol->xf.fi, sizeof mv->to_local);
        mv->box = xform_world_box(&mv->vol->xf, mv->local);
        vec3 a = clamp_v(sv->optics.absorption), s = clamp_v(sv->optics.scattering);
        float x = clamp_coef(sv->optics.extinction);
        mv->extinction = v3_madd(a, s, x);
        mv->scattering = s;
        mv->emission = clamp_v(sv->optics.emission);
        if (mv->emitter) {
            mv->extinction = mv->scattering = mv->emission = v3(0.0f, 0.0f, 0.0f);
        }
        mv->scatters = !mv->emitter && (s.x > 0.0f || s.y > 0.0f || s.z > 0.0f);
        /* A volume that does not scatter still counts in the phase average
         * (POVRAY.md 3.2), as POV-Ray's default media type: isotropic (its
         * type is part of the scattering block, which such media lack). */
        if (!mv->scatters) {
            phase_init(&mv->phase, &phase_isotropic);
            phase_prepare(&mv->phase);
        } else if (mc->integrator == WISP_INTEGRATOR_POV37) {
            phase_pov_equivalent(&sv->optics.phase, &mv->phase);
        } else {
            mv->phase = sv->optics.phase;
        }
        mv->mean_cosine = phase_mean_cosine(&mv->phase);
        /* Each of the sky's directions stands for a cone of 1/16 of the
         * sphere (half-angle 29 degrees): the phase seen through such a
         * cone is Henyey-Greenstein of about its mean cosine times the
         * cone's (1 + cos 29) / 2 = 0.94 (the first Legendre term), and a
         * lobe can hold no more than the whole sky in one cone: k <= 16,
         * which Henyey-Greenstein reaches at g 0.65.  A sharper lobe (a
         * water droplet's spike) would draw single directions as spots. */
        mv->sky_g = fmaxf(-0.65f, fminf(0.65f, 0.94f * mv->mean_cosine));
        mv->self_shadow = !mv->emitter && sv->self_shadow != 0;
        mv->shadow = mv->emitter ? SHADOW_NONE : sv->shadow;
        float diag = v3_len(march_volume_extent(mv, 1));
        mv->step = isfinite(ms->step) && ms->step > 0.0f ? ms->step : diag / MARCH_AUTO_STEPS;
        mv->shadow_step = isfinite(ms->shadow_step) && ms->shadow_step > 0.0f
                              ? ms->shadow_step
                              : mv->step * MARCH_AUTO_SHADOW_FACTOR;
        if (!(mv->step > 0.0f))
            mv->step = mv->shadow_step = 1.0f;
        if (ms->skip && !march_skip_build(&mv->skip, mv->vol, mv->local, mc->time)) {
            march_ctx_release(mc);
            return wisp_fail(scene->ctx, WISP_STATUS_OUT_OF_MEMORY, "render: out of memory");
        }
    }
    for (size_t l = 0; l < nl; l++) {
        const scene_light *sl = &scene->lights[l];
        march_light *L = &mc->lights[l];
        L->type = sl->type;
        L->to_light = v3_scale(v3_norm(sl->direction), -1.0f);
        L->position = sl->position;
        L->color = clamp_v(sl->color);
        L->fade_distance = sl->fade_distance;
        L->fade_power = sl->fade_power;
        float half = isfinite(sl->angle) && sl->angle > 0.0f ? 0.5f * sl->angle : 0.0f;
        L->cos_half_angle = cosf(half * 3.14159265f / 180.0f);
    }
    for (size_t k = 0; k < nsky; k++) {
        /* a Fibonacci sphere: equal areas, z from 1 - 1/K to -1 + 1/K */
        march_light *L = &mc->lights[nl + k];
        float z = 1.0f - (2.0f * (float)k + 1.0f) / (float)nsky;
        float r = sqrtf(fmaxf(0.0f, 1.0f - z * z)), phi = 2.39996323f * (float)k; /* golden angle */
        L->type = LIGHT_DIRECTIONAL;
        L->to_light = v3(r * cosf(phi), r * sinf(phi), z);
        /* radiance B over a 4 pi / K share, in k's units (no 1 / (4 pi)):
         * sigma_s sum k B / K is sigma_s times the integral of k / (4 pi) B */
        L->color = v3_scale(clamp_v(sky_radiance(&scene->background, L->to_light)), 1.0f / (float)nsky);
        L->cos_half_angle = 1.0f;
        L->volumes_only = 1;
    }
    return WISP_STATUS_OK;
}

int march_cache_res(const march_ctx *mc, size_t v)
{
    const march_volume *mv = &mc->volumes[v];
    int setting = mc->scene->march.cache_res;
    if (setting < 0 || !march_cache_wanted(mv->vol))
        return 0;
    if (setting > 0)
        return setting;
    if (mc->integrator == WISP_INTEGRATOR_POV37)
        return MARCH_CACHE_POV37_RES;
    /* some models are cached only on request (density.h) */
    if (density_model_has(mv->vol->model, DENSITY_CACHE_ON_REQUEST))
        return 0;
    /* exact: a voxel per view step along the longest side */
    vec3 size = march_volume_extent(mv, 0);
    float longest = fmaxf(size.x, fmaxf(size.y, size.z));
    float r = ceilf(longest / mv->step);
    return isfinite(r) && r >= 1.0f && r <= (float)MARCH_CACHE_MAX_AUTO ? (int)r : 0;
}

wisp_status march_ctx_cache(march_ctx *mc, wisp_progress_fn progress, void *user)
{
    for (size_t v = 0; v < mc->volume_count; v++) {
        march_volume *mv = &mc->volumes[v];
        int res = march_cache_res(mc, v);
        if (!res)
            continue;
        wisp_status s = march_cache_build(&mv->cache, mv->vol, res, mc->time, progress, user);
        if (s != WISP_STATUS_OK)
            return s;
        if (mv->cache.node && mc->scene->march.skip &&
            !march_skip_from_cache(&mv->skip, &mv->cache, mv->local))
            return wisp_fail(mc->scene->ctx, WISP_STATUS_OUT_OF_MEMORY, "render: out of memory");
    }
    return WISP_STATUS_OK;
}

void march_ctx_release(march_ctx *mc)
{
    if (mc->volumes)
        for (size_t v = 0; v < mc->volume_count; v++) {
            march_skip_release(&mc->volumes[v].skip);
            march_cache_release(&mc->volumes[v].cache);
            march_majorant_release(&mc->volumes[v].maj);
            march_msgrid_release(&mc->volumes[v].ms);
        }
    free(mc->volumes);
    free(mc->lights);
    mc->volumes = NULL;
    mc->lights = NULL;
}

int march_scratch_init(march_scratch *sc, const march_ctx *mc)
{
    memset(sc, 0, sizeof *sc);
    size_t nv = mc->volume_count ? mc->volume_count : 1;
    size_t nl = mc->light_count ? mc->light_count : 1;
    size_t np = (size_t)mc->pov_n + 1;
    sc->x = malloc(6 * MARCH_CHUNK * sizeof(float));
    sc->dens = malloc(nv * MARCH_CHUNK * sizeof(float));
    sc->sdens = malloc(MARCH_CHUNK * sizeof(float));
    sc->dact = malloc(nv * sizeof(float));
    sc->t0 = malloc(nv * 2 * sizeof(float));
    sc->breaks = malloc((2 * nv + 2) * sizeof(float));
    sc->active = malloc(nv * sizeof(int));
    sc->st0 = malloc(nv * 2 * sizeof(float));
    sc->sbreaks = malloc((2 * nv + 2) * sizeof(float));
    sc->sactive = malloc(nv * sizeof(int));
    sc->need = malloc(nv * sizeof(int));
    sc->od = malloc(nv * sizeof(vec3));
    sc->light_in = malloc(nv * sizeof(vec3));
    sc->to_light = malloc(nl * 2 * sizeof(vec3));
    sc->pov_c = malloc(np * 6 * sizeof(double));
    sc->path_s = malloc(nv * 2 * sizeof(float));
    sc->path_walk = malloc(nv * sizeof(march_walk));
    if (!sc->x || !sc->dens || !sc->sdens || !sc->dact || !sc->t0 || !sc->breaks || !sc->active ||
        !sc->st0 || !sc->sbreaks || !sc->sactive || !sc->need || !sc->od || !sc->light_in ||
        !sc->to_light || !sc->pov_c || !sc->path_s || !sc->path_walk) {
        march_scratch_release(sc);
        return 0;
    }
    sc->y = sc->x + MARCH_CHUNK;
    sc->z = sc->y + MARCH_CHUNK;
    sc->sx = sc->z + MARCH_CHUNK;
    sc->sy = sc->sx + MARCH_CHUNK;
    sc->sz = sc->sy + MARCH_CHUNK;
    sc->t1 = sc->t0 + nv;
    sc->st1 = sc->st0 + nv;
    sc->light_at = sc->to_light + nl;
    sc->pov_o = sc->pov_c + np * 3;
    sc->path_mu = sc->path_s + nv;
    return 1;
}

void march_scratch_release(march_scratch *sc)
{
    free(sc->x);
    free(sc->dens);
    free(sc->sdens);
    free(sc->dact);
    free(sc->t0);
    free(sc->breaks);
    free(sc->active);
    free(sc->st0);
    free(sc->sbreaks);
    free(sc->sactive);
    free(sc->need);
    free(sc->od);
    free(sc->light_in);
    free(sc->to_light);
    free(sc->pov_c);
    free(sc->path_s);
    free(sc->path_walk);
    memset(sc, 0, sizeof *sc);
}

/* march_density for points in the volume's own frame. */
static void density_own_frame(const march_ctx *mc, march_scratch *sc, const march_volume *mv,
                              size_t n, const float *x, const float *y, const float *z, float *out)
{
    const wisp_volume *v = mv->vol;
    /* Samples are only ever taken on segments inside the volume's box, but a
     * sample on a face (POV-Ray's first sample of a segment sits exactly on
     * the container's entry face) can land a rounding error outside it and
     * read 0; clamping into the box makes such reads deterministic. */
    aabb b = mv->local;
    if (mv->cache.node) {
        /* A cache read costs about what the skip test would, so cached
         * volumes are read directly; the cache holds finite values >= 0,
         * and so do its trilinear blends: nothing to sanitise. */
        march_cache_sample_batch(&mv->cache, b, n, x, y, z, out);
        sc->count.density_samples += n;
        return;
    }
    float cx[MARCH_CHUNK], cy[MARCH_CHUNK], cz[MARCH_CHUNK], cd[MARCH_CHUNK];
    int idx[MARCH_CHUNK];
    const march_skip *sk = &mv->skip;
    for (size_t i0 = 0; i0 < n; i0 += MARCH_CHUNK) {
        size_t m = n - i0 < MARCH_CHUNK ? n - i0 : MARCH_CHUNK;
        /* Points in empty cells read 0 without a model call; the others
         * are packed into one batch (the batch path gives the same values
         * as single points, density.h, so packing changes nothing). */
        size_t k = 0;
        for (size_t i = 0; i < m; i++) {
            float px = clampf(x[i0 + i], b.min.x, b.max.x);
            float py = clampf(y[i0 + i], b.min.y, b.max.y);
            float pz = clampf(z[i0 + i], b.min.z, b.max.z);
            if (sk->empty && march_skip_empty(sk, px, py, pz)) {
                out[i0 + i] = 0.0f;
                continue;
            }
            cx[k] = px;
            cy[k] = py;
            cz[k] = pz;
            idx[k++] = (int)i;
        }
        sc->count.skipped_samples += m - k;
        if (k == 0)
            continue;
        if (v->model->density_batch) {
            v->model->density_batch(v, k, cx, cy, cz, mc->time, cd);
        } else {
            for (size_t i = 0; i < k; i++)
                cd[i] = v->model->density(v, v3(cx[i], cy[i], cz[i]), mc->time);
        }
        for (size_t i = 0; i < k; i++)
            out[i0 + (size_t)idx[i]] = cd[i];
    }
    for (size_t i = 0; i < n; i++) {
        float d = out[i];
        out[i] = d > 0.0f ? (d < 1e20f ? d : 1e20f) : 0.0f; /* NaN fails d > 0 */
    }
    sc->count.density_samples += n;
}

void march_density(const march_ctx *mc, march_scratch *sc, const march_volume *mv, size_t n,
                   const float *x, const float *y, const float *z, float *out)
{
    if (!mv->xf) {
        density_own_frame(mc, sc, mv, n, x, y, z, out);
        return;
    }
    /* in the volume's own frame, chunk by chunk; a point beyond the
     * oriented box by more than rounding (a shadow-table node in a corner
     * of the world box) reads 0, not its face's value */
    const aabb b = mv->local;
    const vec3 e = v3_scale(v3_sub(b.max, b.min), 1e-4f);
    float lx[MARCH_CHUNK], ly[MARCH_CHUNK], lz[MARCH_CHUNK], ld[MARCH_CHUNK];
    int idx[MARCH_CHUNK];
    for (size_t i0 = 0; i0 < n; i0 += MARCH_CHUNK) {
        size_t m = n - i0 < MARCH_CHUNK ? n - i0 : MARCH_CHUNK;
        size_t k = 0;
        for (size_t i = 0; i < m; i++) {
            vec3 q = xform_point(mv->to_local, v3(x[i0 + i], y[i0 + i], z[i0 + i]));
            if (!(q.x >= b.min.x - e.x && q.x <= b.max.x + e.x && q.y >= b.min.y - e.y &&
                  q.y <= b.max.y + e.y && q.z >= b.min.z - e.z && q.z <= b.max.z + e.z)) {
                out[i0 + i] = 0.0f;
                continue;
            }
            lx[k] = q.x;
            ly[k] = q.y;
            lz[k] = q.z;
            idx[k++] = (int)i;
        }
        if (k)
            density_own_frame(mc, sc, mv, k, lx, ly, lz, ld);
        sc->count.density_samples += m - k;
        for (size_t i = 0; i < k; i++)
            out[i0 + (size_t)idx[i]] = ld[i];
    }
}

size_t march_intervals(const march_ctx *mc, vec3 o, vec3 d, float tmin, float tmax,
                       const int *sel, float *t0, float *t1, float *breaks)
{
    size_t nb = 0;
    for (size_t v = 0; v < mc->volume_count; v++) {
        float a, b;
        if ((!sel || sel[v]) && march_volume_hit(&mc->volumes[v], o, d, tmin, tmax, &a, &b) &&
            b > a) {
            t0[v] = a;
            t1[v] = b;
            /* insertion sort: a handful of volumes */
            size_t k = nb++;
            while (k > 0 && breaks[k - 1] > a) { breaks[k] = breaks[k - 1]; k--; }
            breaks[k] = a;
            k = nb++;
            while (k > 0 && breaks[k - 1] > b) { breaks[k] = breaks[k - 1]; k--; }
            breaks[k] = b;
        } else {
            t0[v] = 1.0f;
            t1[v] = 0.0f;
        }
    }
    return nb;
}

int march_active_at(const march_ctx *mc, const float *t0, const float *t1, float t, int *active)
{
    int n = 0;
    for (size_t v = 0; v < mc->volume_count; v++)
        if (t0[v] <= t && t <= t1[v])
            active[n++] = (int)v;
    return n;
}

void march_light_geometry(const march_light *L, vec3 p, vec3 *to_light, float *dist, vec3 *intensity)
{
    if (L->type == LIGHT_POINT) {
        vec3 v = v3_sub(L->position, p);
        float r = v3_len(v);
        /* Beyond about 1.8e19 m the squared length overflows float and r
         * is inf: the direction is then taken from v scaled by its largest
         * component (v / inf would be the zero vector, a shadow ray that
         * marches in place). */
        float m = fmaxf(fabsf(v.x), fmaxf(fabsf(v.y), fabsf(v.z)));
        if (r > 0.0f && isfinite(r)) {
            *to_light = v3_scale(v, 1.0f / r);
        } else if (m > 0.0f && isfinite(m)) {
            vec3 u = v3_scale(v, 1.0f / m);
            *to_light = v3_scale(u, 1.0f / v3_len(u));
        } else {
            *to_light = v3(0, 0, 1);
        }
        *dist = r;
        float fade = 1.0f;
        /* POV-Ray point light: no inverse square unless fade is set
         * (POVRAY.md 3.3): 2 / (1 + (d / fd)^fp). */
        if (L->fade_distance > 0.0f && L->fade_power > 0.0f)
            fade = 2.0f / (1.0f + powf(r / L->fade_distance, L->fade_power));
        *intensity = v3_scale(L->color, fade);
    } else {
        *to_light = L->to_light;
        *dist = INFINITY;
        *intensity = L->color;
    }
}

/* Whether volume w's optical depth counts for the light of active volume a. */
static int shadows_volume(const march_volume *w, int w_index, int a_index)
{
    return w_index == a_index ? w->self_shadow : w->shadow != SHADOW_NONE;
}

int march_volume_shadows(const march_ctx *mc, size_t w, size_t a)
{
    return shadows_volume(&mc->volumes[w], (int)w, (int)a);
}

/* sc->light_in[a] for every active volume: light l arriving at p. */
static void light_in(const march_ctx *mc, march_scratch *sc, size_t l, vec3 p, const int *act,
                     int nact)
{
    vec3 to_light, I0;
    float dist;
    march_light_geometry(&mc->lights[l], p, &to_light, &dist, &I0);
    if (!mc->shadows) {
        for (int a = 0; a < nact; a++)
            sc->light_in[a] = I0;
        return;
    }
    const wisp_scene *s = mc->scene;
    sc->count.shadow_rays++;
    if (s->solid_count && solids_occlude(s->solids, s->solid_count, p, to_light, 0.0f, dist)) {
        for (int a = 0; a < nact; a++)
            sc->light_in[a] = v3(0, 0, 0);
        return;
    }
    if (mc->shadow_lookup) {
        int all = 1;
        for (int a = 0; a < nact; a++) {
            vec3 T;
            if (mc->shadow_lookup(mc->shadow_user, l, (size_t)act[a], p, &T))
                sc->light_in[a] = v3_mul(I0, T);
            else
                all = 0;
        }
        if (all)
            return;
    }
    int any = 0;
    for (size_t w = 0; w < mc->volume_count; w++) {
        int need = 0;
        for (int a = 0; a < nact && !need; a++)
            need = shadows_volume(&mc->volumes[w], (int)w, act[a]);
        sc->need[w] = need;
        any |= need;
    }
    if (any) {
        if (mc->integrator == WISP_INTEGRATOR_POV37)
            march_shadow_depth_pov37(mc, sc, p, to_light, dist, sc->need);
        else
            march_shadow_depth(mc, sc, p, to_light, dist, sc->need);
    }
    for (int a = 0; a < nact; a++) {
        vec3 od = v3(0, 0, 0);
        if (any)
            for (size_t w = 0; w < mc->volume_count; w++)
                if (sc->need[w] && shadows_volume(&mc->volumes[w], (int)w, act[a]))
                    od = v3_add(od, sc->od[w]);
        sc->light_in[a] = v3(I0.x * expf(-od.x), I0.y * expf(-od.y), I0.z * expf(-od.z));
    }
}

void march_source(const march_ctx *mc, march_scratch *sc, vec3 p, vec3 d, const int *act,
                  int nact, const float *dens, vec3 *sigma_t, vec3 *source)
{
    vec3 st = v3(0, 0, 0), S = v3(0, 0, 0), ss = v3(0, 0, 0);
    int scatter = 0;
    for (int a = 0; a < nact; a++) {
        const march_volume *mv = &mc->volumes[act[a]];
        float da = dens[a];
        st = v3_madd(st, mv->extinction, da);
        S = mv->emitter ? v3_add(S, emitter_radiance(mv->emitter, da)) : v3_madd(S, mv->emission, da);
        if (mv->scatters && da > 0.0f) {
            ss = v3_madd(ss, mv->scattering, da);
            scatter = 1;
        }
    }
    if (scatter) {
        /* the thesis's raised ambient inside the cloud: sigma_s * ambient */
        S = v3_add(S, v3_mul(ss, mc->scene->ambient));
        /* light scattered twice or more, from the grid (march_msgrid.h);
         * pov37 takes its J alone, the isotropic emission export-pov writes */
        if (mc->msgrid)
            for (int a = 0; a < nact; a++) {
                const march_volume *mv = &mc->volumes[act[a]];
                if (mv->ms.node && dens[a] > 0.0f)
                    S = v3_add(S, v3_mul(v3_scale(mv->scattering, dens[a]),
                                         mc->integrator == WISP_INTEGRATOR_POV37
                                             ? march_msgrid_lerp(&mv->ms, mv->ms.node, p)
                                             : march_msgrid_light(&mv->ms, p, d, mv->mean_cosine)));
            }
        for (size_t l = 0; l < mc->light_count; l++) {
            light_in(mc, sc, l, p, act, nact);
            vec3 to_light;
            float dist;
            vec3 I0;
            march_light_geometry(&mc->lights[l], p, &to_light, &dist, &I0);
            float alpha = v3_dot(to_light, d);
            /* POVRAY.md 3.2: the plain average of k over every medium here */
            float k = 0.0f;
            int nk = 0;
            for (int a = 0; a < nact; a++) {
                const march_volume *mv = &mc->volumes[act[a]];
                if (mv->emitter && mc->integrator != WISP_INTEGRATOR_POV37)
                    continue;
                k += mc->lights[l].volumes_only ? mv->phase.mean * phase_hg_eval(mv->sky_g, alpha)
                                                : phase_eval(&mv->phase, alpha);
                nk++;
            }
            k /= (float)nk;
            vec3 in = v3(0, 0, 0);
            for (int a = 0; a < nact; a++) {
                const march_volume *mv = &mc->volumes[act[a]];
                if (mv->scatters && dens[a] > 0.0f)
                    in = v3_add(in, v3_scale(v3_mul(mv->scattering, sc->light_in[a]), dens[a]));
            }
            S = v3_madd(S, in, k);
        }
    }
    *sigma_t = st;
    *source = S;
}

void march_shadow_depth(const march_ctx *mc, march_scratch *sc, vec3 p, vec3 to_light, float dist,
                        const int *need)
{
    for (size_t w = 0; w < mc->volume_count; w++) {
        sc->od[w] = v3(0, 0, 0);
        if (!need[w])
            continue;
        const march_volume *mv = &mc->volumes[w];
        float a, b;
        if (!march_volume_hit(mv, p, to_light, 0.0f, dist, &a, &b) || !(b > a))
            continue;
        float len = b - a;
        size_t n = march_step_count(len, mv->shadow_step);
        float ds = len / (float)n;
        float emin = fminf(mv->extinction.x, fminf(mv->extinction.y, mv->extinction.z));
        double sum = 0.0; /* integral of density, midpoint rule */
        for (size_t c0 = 0; c0 < n; c0 += MARCH_CHUNK) {
            size_t cn = n - c0 < MARCH_CHUNK ? n - c0 : MARCH_CHUNK;
            for (size_t i = 0; i < cn; i++) {
                float t = a + ((float)(c0 + i) + 0.5f) * ds;
                sc->sx[i] = p.x + to_light.x * t;
                sc->sy[i] = p.y + to_light.y * t;
                sc->sz[i] = p.z + to_light.z * t;
            }
            march_density(mc, sc, mv, cn, sc->sx, sc->sy, sc->sz, sc->sdens);
            for (size_t i = 0; i < cn; i++)
                sum += sc->sdens[i];
            if (emin > 0.0f && (float)sum * ds * emin > MARCH_SHADOW_OPAQUE)
                break;
        }
        sc->od[w] = v3_scale(mv->extinction, (float)sum * ds);
    }
}

vec3 march_shade_solid(const march_ctx *mc, march_scratch *sc, const solid_hit *hit, vec3 o, vec3 d)
{
    const wisp_scene *s = mc->scene;
    const scene_solid *sol = &s->solids[hit->index];
    vec3 p = v3_madd(o, d, hit->t);
    vec3 n = hit->normal;
    float scale = 1.0f + fmaxf(fabsf(p.x), fmaxf(fabsf(p.y), fabsf(p.z)));
    vec3 q = v3_madd(p, n, 1e-4f * scale); /* off the surface: no self-shadowing acne */
    for (size_t l = 0; l < mc->light_count; l++) {
        vec3 to_light, I;
        float dist;
        march_light_geometry(&mc->lights[l], q, &to_light, &dist, &I);
        sc->to_light[l] = to_light;
        if (mc->lights[l].volumes_only) {
            sc->light_at[l] = v3(0, 0, 0);
            continue;
        }
        if (mc->shadows && v3_dot(n, to_light) > 0.0f) {
            sc->count.shadow_rays++;
            if (s->solid_count && solids_occlude(s->solids, s->solid_count, q, to_light, 0.0f, dist)) {
                I = v3(0, 0, 0);
            } else {
                int any = 0;
                for (size_t w = 0; w < mc->volume_count; w++) {
                    const march_volume *mv = &mc->volumes[w];
                    sc->need[w] = mv->shadow == SHADOW_DENSITY;
                    any |= sc->need[w];
                    float a, b;
                    /* figure 3.4 left: the bounding box casts a hard shadow */
                    if (mv->shadow == SHADOW_BOUNDS &&
                        march_volume_hit(mv, q, to_light, 0.0f, dist, &a, &b) && b >= a)
                        I = v3(0, 0, 0);
                }
                if (any && (I.x > 0.0f || I.y > 0.0f || I.z > 0.0f)) {
                    if (mc->integrator == WISP_INTEGRATOR_POV37)
                        march_shadow_depth_pov37(mc, sc, q, to_light, dist, sc->need);
                    else
                        march_shadow_depth(mc, sc, q, to_light, dist, sc->need);
                    vec3 od = v3(0, 0, 0);
                    for (size_t w = 0; w < mc->volume_count; w++)
                        if (sc->need[w])
                            od = v3_add(od, sc->od[w]);
                    I = v3(I.x * expf(-od.x), I.y * expf(-od.y), I.z * expf(-od.z));
                }
            }
        }
        sc->light_at[l] = I;
    }
    return solid_shade(sol, p, n, d, s->ambient, sc->to_light, sc->light_at, mc->light_count);
}
