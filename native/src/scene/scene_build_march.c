/* scene_build_march.c: a scene's march settings as one descriptor
 * (wisp.h's wisp_march_desc, docs/scene-format.md's "march"), checked key
 * by key with the ranges the scene file reader checks (scene_keys.h), for
 * wisp_scene_set_march and for the reader's "march" section alike. */
#include "scene_build.h"

#include <string.h>

#include "scene_keys.h"
#include "struct_size.h"

void scene_march_desc_of(const march_settings *m, wisp_march_desc *d)
{
    memset(d, 0, sizeof *d);
    d->size = sizeof *d;
    d->integrator = m->integrator;
    d->max_bounces = m->max_bounces;
    d->seed = m->seed;
    d->multiple_scattering_res = m->ms_res;
    d->multiple_scattering_paths = m->ms_paths;
    d->noise_target = m->noise_target;
    d->step = m->step;
    d->shadow_step = m->shadow_step;
    d->shadows = (int)m->shadows;
    d->table_res = m->table_res;
    d->termination = m->termination;
    d->jitter = m->jitter;
    d->skip = m->skip;
    d->cache = m->cache_res;
    d->pov37.intervals = m->pov37.intervals;
    d->pov37.samples = m->pov37.samples;
    d->pov37.aa_level = m->pov37.aa_level;
    d->pov37.aa_threshold = m->pov37.aa_threshold;
    d->pov37.multiple_scattering = m->pov37.multiple_scattering;
}

void scene_build_march_default(wisp_march_desc *d)
{
    wisp_scene s;
    memset(&s, 0, sizeof s);
    scene_init_defaults(&s);
    scene_march_desc_of(&s.march, d);
}

static wisp_status check_bool(const scene_site *site, const char *field, int v)
{
    if (v != 0 && v != 1)
        return site_fail(site, field, "%d is not 0 (false) or 1 (true)", v);
    return WISP_STATUS_OK;
}

/* "auto" (0) or a range row's value */
static wisp_status check_auto(const scene_site *site, const char *field, double v, jr_range rg)
{
    return v == 0 ? WISP_STATUS_OK : site_range(site, field, v, rg);
}

wisp_status scene_set_march(const scene_site *site, wisp_scene *s, const wisp_march_desc *d)
{
    wisp_status st = WISP_STATUS_OK;
    if (d->integrator != WISP_INTEGRATOR_EXACT && d->integrator != WISP_INTEGRATOR_POV37 &&
        d->integrator != WISP_INTEGRATOR_PATH)
        return site_fail(site, "integrator", "%d is not exact (0), pov37 (1) or path (2)",
                         (int)d->integrator);
    if (d->shadows < 0 || d->shadows > 2)
        return site_fail(site, "shadows", "%d is not rays (0), none (1) or table (2)", d->shadows);
    if (d->multiple_scattering_res < -1)
        return site_fail(site, "multiple_scattering.res",
                         "%d is not off (0), the default (-1) or a resolution",
                         d->multiple_scattering_res);
    if (d->cache < -1)
        return site_fail(site, "cache", "%d is not auto (0), off (-1) or a resolution", d->cache);
    const jr_range *ms = &scene_key_ms_res;
    if ((st = site_int(site, "max_bounces", d->max_bounces, scene_key_max_bounces.lo,
                       scene_key_max_bounces.hi)) ||
        (d->multiple_scattering_res > 0 &&
         (st = site_int(site, "multiple_scattering.res", d->multiple_scattering_res, ms->lo, ms->hi))) ||
        (st = site_int(site, "multiple_scattering.paths", d->multiple_scattering_paths,
                       scene_key_ms_paths.lo, scene_key_ms_paths.hi)) ||
        (st = site_range(site, "noise_target", d->noise_target, scene_key_noise_target)) ||
        (st = check_auto(site, "step", d->step, scene_key_step)) ||
        (st = check_auto(site, "shadow_step", d->shadow_step, scene_key_step)) ||
        (st = site_int(site, "table_res", d->table_res, scene_key_table_res.lo,
                       scene_key_table_res.hi)) ||
        (st = site_range(site, "termination", d->termination, scene_key_termination)) ||
        (st = check_bool(site, "jitter", d->jitter)) || (st = check_bool(site, "skip", d->skip)) ||
        (d->cache > 0 &&
         (st = site_int(site, "cache", d->cache, scene_key_cache.lo, scene_key_cache.hi))) ||
        (st = site_int(site, "pov37.intervals", d->pov37.intervals, scene_key_pov37_intervals.lo,
                       scene_key_pov37_intervals.hi)) ||
        (st = site_int(site, "pov37.samples", d->pov37.samples, scene_key_pov37_samples.lo,
                       scene_key_pov37_samples.hi)) ||
        (st = site_int(site, "pov37.aa_level", d->pov37.aa_level, scene_key_pov37_aa_level.lo,
                       scene_key_pov37_aa_level.hi)) ||
        (st = site_range(site, "pov37.aa_threshold", d->pov37.aa_threshold,
                         scene_key_pov37_aa_threshold)) ||
        (st = check_bool(site, "pov37.multiple_scattering", d->pov37.multiple_scattering)))
        return st;
    march_settings *m = &s->march;
    m->integrator = d->integrator;
    m->max_bounces = d->max_bounces;
    m->seed = d->seed;
    m->ms_res = d->multiple_scattering_res < 0 ? MARCH_MS_DEFAULT_RES : d->multiple_scattering_res;
    m->ms_paths = d->multiple_scattering_paths;
    m->noise_target = (float)d->noise_target;
    m->step = (float)d->step;
    m->shadow_step = (float)d->shadow_step;
    m->shadows = (march_shadows)d->shadows;
    m->table_res = d->table_res;
    m->termination = (float)d->termination;
    m->jitter = d->jitter;
    m->skip = d->skip;
    m->cache_res = d->cache;
    m->pov37.intervals = d->pov37.intervals;
    m->pov37.samples = d->pov37.samples;
    m->pov37.aa_level = d->pov37.aa_level;
    m->pov37.aa_threshold = (float)d->pov37.aa_threshold;
    m->pov37.multiple_scattering = d->pov37.multiple_scattering;
    return WISP_STATUS_OK;
}

wisp_status scene_build_march(wisp_scene *s, const wisp_march_desc *march)
{
    static const char *call = "wisp_scene_set_march";
    wisp_status st = scene_build_check(s, call);
    if (st)
        return st;
    wisp_march_desc d;
    scene_build_march_default(&d);
    if (march && (st = struct_size_read(s->ctx, "wisp_march_desc", &d, sizeof d, march, sizeof d)))
        return st;
    scene_site site = scene_site_call(s->ctx, call);
    return scene_set_march(&site, s, &d);
}
