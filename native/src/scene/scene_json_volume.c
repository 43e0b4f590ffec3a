/* scene_json_volume.c: the "volumes" of a scene file (docs/scene-format.md,
 * "volumes"): for each, its name, its model and the model's parameters
 * (from the model's table), a cloud's macro shape (primitives, or a
 * generated shape, scene_generate.c), a grid's file (.df3 or one grid of a
 * .vdb, a frame of a sequence), a cloud layer's weather map
 * (scene_layer.c), the bounds and their defaults, the transform
 * (scene_transform.c), the optics and phase function, the shadows, and a
 * fire's emission grid.  Each value is checked as scene_json.c checks the
 * rest of the file, with the JSON path in every message. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "context.h"
#include "density.h"
#include "grid.h"
#include "model_lookup.h"
#include "scene_build.h"
#include "scene_generate.h"
#include "scene_keys.h"
#include "scene_json_volume.h"
#include "scene_layer.h"
#include "scene_transform.h"
#include "shape.h"
#include "vdb_module.h"
#include "volume.h"

#define VOLUMES_MAX 1024 /* each volume is marched by every ray */
#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* The context's last message, copied out before a new one overwrites it. */
static void take_error(const json_reader *r, char *buf, size_t n)
{
    snprintf(buf, n, "%s", context_error(r->ctx));
}

static wisp_status lib_fail(const json_reader *r, wisp_status st, const char *path)
{
    char msg[WISP_ERROR_MAX];
    take_error(r, msg, sizeof msg);
    if (st == WISP_STATUS_IO)
        st = WISP_STATUS_INVALID_ARGUMENT; /* a file the scene names: the scene is wrong */
    return jr_fail(r, st, path, "%s", *msg ? msg : status_text(st));
}

static wisp_status read_params(const json_reader *r, const cJSON *jp, const char *path, wisp_volume *v,
                               const char *model)
{
    if (!cJSON_IsObject(jp))
        return jr_type_error(r, path, "an object of parameters {\"name\": value}", jp);
    size_t count = 0;
    model_lookup_param_count(model, &count);
    const char *names[DENSITY_MAX_PARAMS];
    wisp_param_info info[DENSITY_MAX_PARAMS];
    if (count > DENSITY_MAX_PARAMS)
        count = DENSITY_MAX_PARAMS;
    for (size_t i = 0; i < count; i++) {
        model_lookup_param_info(model, i, &info[i]);
        names[i] = info[i].name;
    }
    for (const cJSON *c = jp->child; c; c = c->next) {
        char p[JR_PATH_MAX];
        jr_path_key(p, path, c->string);
        for (const cJSON *d = jp->child; d != c; d = d->next)
            if (!strcmp(d->string, c->string))
                return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "the parameter appears twice");
        if (!strcmp(c->string, "comment") && cJSON_IsString(c))
            continue;
        size_t k = 0;
        while (k < count && strcmp(names[k], c->string))
            k++;
        if (k == count) {
            char sug[160], list[768];
            jr_suggest(c->string, names, count, sug, sizeof sug);
            /* A parameter of another model: say whose it is. */
            for (size_t mi = 0; !*sug && mi < density_model_count(); mi++) {
                const char *other = model_lookup_name(mi);
                size_t oc = 0;
                if (!strcmp(other, model) || model_lookup_param_count(other, &oc) != WISP_STATUS_OK)
                    continue;
                for (size_t i = 0; i < oc; i++) {
                    wisp_param_info oi;
                    if (model_lookup_param_info(other, i, &oi) == WISP_STATUS_OK && !strcmp(oi.name, c->string)) {
                        snprintf(sug, sizeof sug, " it belongs to the %s model;", other);
                        break;
                    }
                }
            }
            jr_join(names, count, list, sizeof list);
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                         "the %s model has no parameter \"%s\";%s its parameters: %s (see `wisp params %s`)",
                         model, c->string, sug, count ? list : "none", model);
        }
        const wisp_param_info *pi = &info[k];
        double val;
        wisp_status st;
        if (pi->type == WISP_PARAM_BOOL) {
            if (cJSON_IsBool(c))
                val = cJSON_IsTrue(c) ? 1 : 0;
            else if (cJSON_IsNumber(c) && (c->valuedouble == 0 || c->valuedouble == 1))
                val = c->valuedouble;
            else
                return jr_type_error(r, p, "true or false", c);
        } else if (pi->type == WISP_PARAM_ENUM && cJSON_IsString(c)) {
            /* a name of the row's choices (the integers stay accepted) */
            const char *choices[16];
            size_t nc = 0;
            while (nc < 16 && (choices[nc] = model_lookup_param_choice(model, k, nc)))
                nc++;
            int e = 0;
            if ((st = jr_enum_value(r, c, p, choices, nc, &e)))
                return st;
            val = e;
        } else {
            if (pi->type == WISP_PARAM_INT || pi->type == WISP_PARAM_ENUM) {
                if ((st = jr_number(r, c, p, &val)))
                    return st;
                if (val != floor(val)) {
                    char a[32];
                    return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "%s is not a whole number (%s is an integer)",
                                 jr_fmt_num(val, a), pi->name);
                }
            } else if ((st = jr_number(r, c, p, &val)))
                return st;
            char tail[96] = "";
            if (pi->unit && *pi->unit)
                snprintf(tail, sizeof tail, "%s", pi->unit);
            if ((st = jr_check_range(r, p, val, (jr_range){pi->min_value, pi->max_value, 0, 0, *tail ? tail : NULL})))
                return st;
        }
        if ((st = volume_set_param(v, pi->name, val)))
            return lib_fail(r, st, p);
    }
    return WISP_STATUS_OK;
}

/* Reads one primitive of a cloud's macro shape, its keys as its kind's row
 * names them (shape.h), and grows *extent by where its field reaches. */
static wisp_status read_primitive(const json_reader *r, const cJSON *jp, const char *path, wisp_primitive *pr,
                                  aabb *extent)
{
    const char *types[16], *keys[SHAPE_MAX_KEYS + 1] = {"type"};
    size_t ntypes = shape_kind_count < 16 ? shape_kind_count : 16;
    for (size_t i = 0; i < ntypes; i++)
        types[i] = shape_kinds[i]->name;
    char p[JR_PATH_MAX];
    if (!cJSON_IsObject(jp))
        return jr_type_error(r, path, "a primitive object {\"type\": ...}", jp);
    const cJSON *jt = jr_get(jp, "type");
    if (!jt) {
        char list[256];
        jr_join(types, ntypes, list, sizeof list);
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "a primitive needs a \"type\": one of %s", list);
    }
    int type;
    jr_path_key(p, path, "type");
    wisp_status st = jr_enum_value(r, jt, p, types, ntypes, &type);
    if (st)
        return st;
    const shape_kind *kind = shape_kinds[type];
    for (int i = 0; i < kind->nkeys; i++)
        keys[i + 1] = kind->keys[i].name;
    if ((st = jr_check_object(r, jp, path, keys, (size_t)kind->nkeys + 1)))
        return st;
    memset(pr, 0, sizeof *pr);
    pr->type = (wisp_primitive_type)type;
    for (int i = 0; !st && i < kind->nkeys; i++) {
        const shape_key *k = &kind->keys[i];
        double *dst = (double *)(void *)((char *)pr + k->offset);
        for (int a = 0; a < k->components; a++)
            dst[a] = k->def;
        jr_range rg = {k->min, k->max < JR_NUM_MAX ? k->max : JR_NUM_MAX, k->min_open, 0,
                       *k->unit ? k->unit : NULL};
        if (k->min == -INFINITY && k->max == INFINITY)
            rg = JR_ANY;
        if (k->components == 1) {
            st = jr_double(r, jp, path, k->name, dst, rg);
            continue;
        }
        int given = 0;
        st = jr_vecd(r, jp, path, k->name, dst, &given);
        jr_path_key(p, path, k->name);
        for (int a = 0; !st && given && a < 3 && !(k->min == -INFINITY && k->max == INFINITY); a++) {
            char q[JR_PATH_MAX];
            jr_path_index(q, p, (size_t)a);
            st = jr_check_range(r, q, dst[a], rg);
        }
    }
    if (st)
        return st;
    shape_prim sp = {.kind = kind, .strength = 1.0f};
    char why[256] = "";
    const char *key = NULL;
    if (!kind->prepare(pr, &sp, why, sizeof why, &key)) {
        if (key)
            jr_path_key(p, path, key);
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, key ? p : path, "%s", why);
    }
    double lo[3], hi[3];
    kind->extent(pr, lo, hi);
    aabb b = {v3_from_d(lo), v3_from_d(hi)};
    extent->min = v3_min(extent->min, b.min);
    extent->max = v3_max(extent->max, b.max);
    return WISP_STATUS_OK;
}

static int has_suffix(const char *s, const char *suf)
{
    size_t ls = strlen(s), lf = strlen(suf);
    if (ls < lf)
        return 0;
    for (size_t i = 0; i < lf; i++)
        if (tolower((unsigned char)s[ls - lf + i]) != suf[i])
            return 0;
    return 1;
}

/* Loads a grid volume's file; *gb gets a .vdb's own world bounds. */
/* Whether path's float grid named grid_name ("density" when NULL) is
 * there, alone of its name, not a level set, and has no active voxels;
 * then [gmin, gmax] is one voxel at the origin.  Anything else (a missing,
 * doubled or wrong-typed grid, an unreadable file) is left to
 * vdb_grid_read, which says what is wrong. */
static int vdb_grid_is_empty(wisp_context *ctx, const char *path, const char *grid_name,
                             double gmin[3], double gmax[3])
{
    wisp_vdb_grid_info info[64];
    size_t n = 0, named = 0, found = 0;
    if (vdb_grid_list(ctx, path, info, 64, &n) != WISP_STATUS_OK) {
        wisp_clear_error(ctx);
        return 0;
    }
    const char *want = grid_name ? grid_name : "density";
    for (size_t i = 0; i < n && i < 64; i++)
        if (!strcmp(info[i].name, want))
            named++, found = i;
    if (named != 1 || !info[found].empty || strcmp(info[found].value_type, "float") ||
        !strcmp(info[found].grid_class, "level set"))
        return 0;
    for (int a = 0; a < 3; a++) {
        double h = info[found].voxel_size[a] > 0.0 ? info[found].voxel_size[a] : 1.0;
        gmin[a] = -0.5 * h;
        gmax[a] = 0.5 * h;
    }
    return 1;
}

static wisp_status read_grid_file(const json_reader *r, const cJSON *jf, const char *path,
                                  const char *grid_name, int level_set_to_fog, wisp_volume *v,
                                  int *have_grid_bounds, double gmin[3], double gmax[3])
{
    if (!cJSON_IsString(jf) || !*jf->valuestring)
        return jr_type_error(r, path, "a file name (a .df3 or .vdb, relative to the scene's folder)", jf);
    const char *f = jf->valuestring;
    int df3 = has_suffix(f, ".df3"), vdb = has_suffix(f, ".vdb");
    if (!df3 && !vdb)
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path,
                     "\"%.200s\": the grid model reads .df3 or .vdb files", f);
    /* A sequence: the first run of '#' in the file's name is the frame
     * number, zero-padded to the run's width (cloud_####.vdb), when the
     * scene is loaded for a frame (wisp_scene_load_frame). */
    char framed[1024];
    const char *slash = strrchr(f, '/');
    const char *hash = r->frame >= 0 ? strchr(slash ? slash : f, '#') : NULL;
    if (hash) {
        size_t run = strspn(hash, "#");
        int n = snprintf(framed, sizeof framed, "%.*s%0*ld%s", (int)(hash - f), f, (int)run, r->frame, hash + run);
        if (n < 0 || (size_t)n >= sizeof framed)
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "\"%.200s\": the file name is too long", f);
        f = framed;
    }
    size_t need = strlen(r->base_dir) + strlen(f) + 2;
    char *full = malloc(need);
    if (!full)
        return jr_fail(r, WISP_STATUS_OUT_OF_MEMORY, path, "out of memory");
    if (f[0] == '/' || !strcmp(r->base_dir, "."))
        snprintf(full, need, "%s", f);
    else
        snprintf(full, need, "%s/%s", r->base_dir, f);
    wisp_status st = WISP_STATUS_OK;
    struct stat sb;
    if (stat(full, &sb) != 0) {
        int e = errno;
        st = jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "cannot open \"%.200s\" (%.300s): %s", f, full,
                   strerror(e));
    } else if (S_ISDIR(sb.st_mode)) {
        st = jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path, "\"%.300s\" is a folder, not a grid file", full);
    } else if (df3) {
        if ((st = volume_load_df3(v, full)))
            st = lib_fail(r, st, path);
    } else if (vdb_grid_is_empty(r->ctx, full, grid_name, gmin, gmax)) {
        /* A frame before anything was simulated (Mantaflow's first frames
         * hold empty grids): an empty volume, one zero voxel on the grid's
         * own voxel at the origin, so a sequence renders its background
         * there instead of refusing the frame. */
        const float zero = 0.0f;
        if ((st = volume_set_grid(v, 1, 1, 1, &zero)))
            st = lib_fail(r, st, path);
        *have_grid_bounds = 1;
    } else {
        wisp_grid *g = NULL;
        wisp_vdb_read_options o = {sizeof o, grid_name, level_set_to_fog};
        st = vdb_grid_read(r->ctx, full, &o, &g);
        if (!st) {
            st = volume_set_grid_from(v, g);
            double gm[16];
            memcpy(gm, g->xform, sizeof gm);
            if (!st && g->has_xform) /* a rotated .vdb: its bounds are in its own frame */
                st = volume_set_transform(v, gm);
            memcpy(gmin, g->min, sizeof g->min);
            memcpy(gmax, g->max, sizeof g->max);
            *have_grid_bounds = 1;
        }
        if (st)
            st = lib_fail(r, st, path);
        grid_destroy(g);
    }
    free(full);
    return st;
}

static int valid_name_char(char c)
{
    return isalnum((unsigned char)c) || c == '_' || c == '-' || c == '.';
}

static wisp_status read_name(const json_reader *r, const cJSON *jv, const char *path, const wisp_scene *s,
                             size_t index, char name[SCENE_NAME_MAX])
{
    const cJSON *jn = jr_get(jv, "name");
    char p[JR_PATH_MAX];
    jr_path_key(p, path, "name");
    if (!jn) {
        snprintf(name, SCENE_NAME_MAX, "volume%zu", index);
    } else {
        if (!cJSON_IsString(jn))
            return jr_type_error(r, p, "a string", jn);
        const char *n = jn->valuestring;
        size_t len = strlen(n);
        if (len == 0 || len >= SCENE_NAME_MAX)
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "a name needs 1 to %d characters (got %zu)",
                         SCENE_NAME_MAX - 1, len);
        for (size_t i = 0; i < len; i++)
            if (!valid_name_char(n[i]) || (i == 0 && n[i] == '.'))
                return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                             "\"%s\": names may use letters, digits, '_', '-' and '.' (not first), as they "
                             "become parts of file names",
                             n);
        memcpy(name, n, len + 1);
    }
    for (size_t i = 0; i < index; i++)
        if (!strcmp(s->volumes[i].name, name))
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, jn ? p : path,
                         "the name \"%s\" is already used by volumes[%zu]; volume names must be unique", name, i);
    return WISP_STATUS_OK;
}

/* "phase": a kind's name, or {"type": name, <the kind's parameters>}, all
 * from the phase table (phase.h). */
static wisp_status read_phase(const json_reader *r, const cJSON *jp, const char *p, phase_fn *out)
{
    const char *names[16];
    size_t nk = phase_kind_count < 16 ? phase_kind_count : 16;
    for (size_t i = 0; i < nk; i++)
        names[i] = phase_kinds[i]->name;
    int type = 0;
    wisp_status st;
    if (cJSON_IsString(jp)) {
        st = jr_enum_value(r, jp, p, names, nk, &type);
        if (st)
            return st;
        phase_init(out, phase_kinds[type]);
        phase_prepare(out);
        return WISP_STATUS_OK;
    }
    if (!cJSON_IsObject(jp))
        return jr_type_error(r, p, "a phase object {\"type\": ..., ...} or a phase name", jp);
    st = jr_enum(r, jp, p, "type", names, nk, &type);
    if (st)
        return st;
    const phase_kind *k = phase_kinds[type];
    for (const cJSON *it = jp->child; it; it = it->next) {
        if (!it->string || !strcmp(it->string, "type"))
            continue;
        int known = 0;
        for (int i = 0; i < k->nparams && !known; i++)
            known = !strcmp(it->string, k->params[i].name);
        if (known)
            continue;
        char q[JR_PATH_MAX], list[256] = "";
        jr_path_key(q, p, it->string);
        for (int i = 0; i < k->nparams; i++)
            snprintf(list + strlen(list), sizeof list - strlen(list), "%s\"%s\"", i ? ", " : "",
                     k->params[i].name);
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, q, "the \"%s\" phase (%s) has %s%s", k->name,
                       k->title, k->nparams ? "the parameters " : "no parameters", list);
    }
    phase_init(out, k);
    for (int i = 0; i < k->nparams && !st; i++) {
        const phase_param *pr = &k->params[i];
        st = jr_float(r, jp, p, pr->name, &out->p[i],
                      (jr_range){pr->min, pr->max, pr->min_open, pr->max_open, pr->help});
    }
    if (!st)
        phase_prepare(out);
    return st;
}

static wisp_status read_optics(const json_reader *r, const cJSON *jo, const char *path, scene_optics *o)
{
    static const char *const keys[] = {"absorption", "scattering", "emission", "extinction", "phase"};
    wisp_status st = jr_check_object(r, jo, path, keys, COUNT(keys));
    if (!st)
        st = jr_color(r, jo, path, "absorption", &o->absorption);
    if (!st)
        st = jr_color(r, jo, path, "scattering", &o->scattering);
    if (!st)
        st = jr_color(r, jo, path, "emission", &o->emission);
    if (!st)
        st = jr_float(r, jo, path, "extinction", &o->extinction, scene_key_extinction);
    if (st)
        return st;
    const cJSON *jp = jr_get(jo, "phase");
    if (!jp)
        return WISP_STATUS_OK;
    char p[JR_PATH_MAX];
    jr_path_key(p, path, "phase");
    return read_phase(r, jp, p, &o->phase);
}

/* The emission grid's volume ev: grid grid_name of the volume's file jf,
 * sampled as the volume is, its OpenVDB bounds mapped as the volume's
 * grid's are (gmin..gmax to mn..mx), placed and committed. */
static wisp_status read_emission_volume(const json_reader *r, const cJSON *jf, const char *path,
                                        const char *grid_name, const scene_volume *sv,
                                        wisp_volume *ev, const double gmin[3],
                                        const double gmax[3], const double mn[3],
                                        const double mx[3])
{
    wisp_status st;
    char p[JR_PATH_MAX];
    double imode = 1.0;
    if (volume_get_param(sv->volume, "interpolate", &imode) == WISP_STATUS_OK &&
        (st = volume_set_param(ev, "interpolate", imode)))
        return lib_fail(r, st, path);
    int have = 0;
    double emin[3], emax[3];
    jr_path_key(p, path, "grid");
    if ((st = read_grid_file(r, jf, p, grid_name, 0, ev, &have, emin, emax)))
        return st;
    for (int a = 0; a < 3; a++) {
        /* the affine map that took the volume's own grid bounds to its bounds */
        double k = (mx[a] - mn[a]) / (gmax[a] - gmin[a]);
        emin[a] = mn[a] + (emin[a] - gmin[a]) * k;
        emax[a] = mn[a] + (emax[a] - gmin[a]) * k;
    }
    /* the flame sits in the volume's own frame, placed as the volume is */
    double pm[16];
    volume_get_transform(sv->volume, pm);
    if ((st = volume_set_bounds(ev, emin, emax, WISP_BOUNDS_BOX)) ||
        (st = volume_set_transform(ev, pm)) || (st = volume_commit(ev)))
        return lib_fail(r, st, path);
    return WISP_STATUS_OK;
}

/* "emission_grid": fire, a second grid of the volume's .vdb that emits
 * (emitter.h): {"grid": name, "mode": "blackbody" | "color", then
 * "temperature", "intensity", "tint" (blackbody) or "color", "strength"
 * (color)}.  The grid is read as the volume's is, and placed as the
 * volume's grid is placed: its own OpenVDB bounds, moved and stretched as
 * the volume's explicit "bounds" move and stretch the volume's grid. */
static wisp_status read_emission_grid(const json_reader *r, const cJSON *je, const char *path,
                                      const cJSON *jf, const char *model, wisp_scene *s,
                                      size_t index, const double gmin[3], const double gmax[3],
                                      const double mn[3], const double mx[3])
{
    scene_volume *sv = &s->volumes[index];
    static const char *const keys[] = {"grid", "mode", "temperature", "intensity",
                                       "tint", "color", "strength"};
    static const char *const modes[] = {"blackbody", "color"};
    char p[JR_PATH_MAX];
    if (strcmp(model, "grid") || !cJSON_IsString(jf) || !has_suffix(jf->valuestring, ".vdb"))
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path,
                       "only a grid volume reading a .vdb has a second grid to emit by "
                       "(this volume's model is %s%s)",
                       model, strcmp(model, "grid") ? "" : " reading a df3");
    if (!cJSON_IsObject(je))
        return jr_type_error(r, path,
                             "an object {\"grid\": \"flame\", \"mode\": \"blackbody\" or \"color\", ...}",
                             je);
    wisp_status st = jr_check_object(r, je, path, keys, COUNT(keys));
    if (st)
        return st;
    scene_emitter *e = &sv->emitter;
    emitter_default(e);
    const cJSON *jg = jr_get(je, "grid");
    jr_path_key(p, path, "grid");
    if (!jg)
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path,
                       "an emission grid needs \"grid\": the name of a float grid of %.200s "
                       "(Mantaflow writes \"flame\" and \"heat\")",
                       jf->valuestring);
    if (!cJSON_IsString(jg) || !*jg->valuestring || strlen(jg->valuestring) >= EMITTER_GRID_MAX)
        return jr_type_error(r, p, "the name of a float grid in the .vdb (\"flame\", \"heat\", ...)", jg);
    snprintf(e->grid, sizeof e->grid, "%s", jg->valuestring);
    int mode = 0;
    if ((st = jr_enum(r, je, path, "mode", modes, COUNT(modes), &mode)))
        return st;
    e->kind = mode ? EMITTER_COLOR : EMITTER_BLACKBODY;
    static const char *const bb_only[] = {"temperature", "intensity", "tint"};
    static const char *const color_only[] = {"color", "strength"};
    const char *const *other = mode ? bb_only : color_only;
    size_t nother = mode ? COUNT(bb_only) : COUNT(color_only);
    for (size_t i = 0; i < nother; i++)
        if (jr_get(je, other[i])) {
            jr_path_key(p, path, other[i]);
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                           "\"%s\" belongs to the %s mode; this emission grid's mode is \"%s\"",
                           other[i], mode ? "blackbody" : "color", modes[mode]);
        }
    if (mode) {
        st = jr_color(r, je, path, "color", &e->color);
        if (!st)
            st = jr_float(r, je, path, "strength", &e->strength,
                          scene_key_emission_strength);
    } else {
        st = jr_float(r, je, path, "temperature", &e->temperature,
                      scene_key_emission_temperature);
        if (!st)
            st = jr_float(r, je, path, "intensity", &e->intensity,
                          scene_key_emission_intensity);
        if (!st)
            st = jr_color(r, je, path, "tint", &e->tint);
    }
    if (st)
        return st;
    /* the emitter as the builder takes it, checked by its
     * scene_check_emission */
    wisp_emission_desc ed;
    scene_build_emission_default(&ed);
    ed.mode = mode ? WISP_EMISSION_COLOR : WISP_EMISSION_BLACKBODY;
    ed.grid = e->grid;
    ed.temperature = e->temperature;
    ed.intensity = e->intensity;
    ed.strength = e->strength;
    const vec3 *ev3[2] = {&e->tint, &e->color};
    double *ed3[2] = {ed.tint, ed.color};
    for (int k = 0; k < 2; k++)
        ed3[k][0] = ev3[k]->x, ed3[k][1] = ev3[k]->y, ed3[k][2] = ev3[k]->z;
    scene_site site = {r->ctx, r, path};
    if ((st = scene_check_emission(&site, &ed, e)))
        return st;

    wisp_volume *ev = NULL;
    if ((st = volume_create(r->ctx, "grid", &ev)))
        return lib_fail(r, st, path);
    st = read_emission_volume(r, jf, path, e->grid, sv, ev, gmin, gmax, mn, mx);
    if (!st)
        st = scene_set_volume_emission(&site, s, index, ev, e);
    if (st)
        volume_destroy(ev);
    return st;
}

static wisp_status read_volume(const json_reader *r, const cJSON *jv, const char *path, wisp_scene *s,
                               size_t index)
{
    static const char *const keys[] = {"name",  "model", "bounds",      "params", "shape",
                                       "file",  "grid",  "level_set_to_fog", "optics",
                                       "self_shadow", "shadow", "transform", "weather_map",
                                       "emission_grid"};
    static const char *const bkeys[] = {"min", "max", "shape"};
    static const char *const bshapes[] = {"box", "sphere"};
    static const char *const shadows[] = {"density", "bounds", "none"};
    scene_volume *sv = &s->volumes[index];
    char p[JR_PATH_MAX];
    /* A model parameter written beside "model" instead of inside "params"
     * is the likeliest slip; say so rather than only "unknown key". */
    const cJSON *jm0 = cJSON_IsObject(jv) ? jr_get(jv, "model") : NULL;
    const char *m0 = cJSON_IsString(jm0) ? jm0->valuestring : "cloud";
    size_t pc = 0;
    if (cJSON_IsObject(jv) && model_lookup_param_count(m0, &pc) == WISP_STATUS_OK)
        for (const cJSON *c = jv->child; c; c = c->next) {
            size_t k = 0;
            while (k < COUNT(keys) && strcmp(keys[k], c->string))
                k++;
            if (k < COUNT(keys) || !strcmp(c->string, "comment"))
                continue;
            size_t near_key = 99;
            for (size_t j = 0; j < COUNT(keys); j++)
                if (jr_edit_distance(c->string, keys[j]) < near_key)
                    near_key = jr_edit_distance(c->string, keys[j]);
            for (size_t i = 0; i < pc; i++) {
                wisp_param_info pi;
                size_t dp = 99;
                if (model_lookup_param_info(m0, i, &pi) == WISP_STATUS_OK)
                    dp = jr_edit_distance(c->string, pi.name);
                if (dp <= strlen(c->string) / 3 + 1 && dp < near_key) {
                    jr_path_key(p, path, c->string);
                    return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                                 "unknown key; model parameters go inside \"params\": did you mean "
                                 "\"params\": {\"%s\": ...}?",
                                 pi.name);
                }
            }
        }
    wisp_status st = jr_check_object(r, jv, path, keys, COUNT(keys));
    if (!st)
        st = read_name(r, jv, path, s, index, sv->name);
    if (st)
        return st;

    /* The model. */
    const char *model = "cloud";
    const cJSON *jm = jr_get(jv, "model");
    jr_path_key(p, path, "model");
    if (jm) {
        if (!cJSON_IsString(jm))
            return jr_type_error(r, p, "a model name (a string)", jm);
        model = jm->valuestring;
    }
    size_t nm = density_model_count();
    const char *models[16];
    int found = 0;
    size_t model_index = 0;
    for (size_t i = 0; i < nm && i < 16; i++) {
        models[i] = model_lookup_name(i);
        if (!found && !strcmp(models[i], model))
            model_index = i, found = 1;
    }
    if (!found) {
        char sug[96], list[256];
        jr_suggest(model, models, nm < 16 ? nm : 16, sug, sizeof sug);
        jr_join(models, nm < 16 ? nm : 16, list, sizeof list);
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p, "unknown model \"%.60s\";%s the models are %s", model,
                     sug, list);
    }
    if ((st = volume_create(s->ctx, model, &sv->volume)))
        return lib_fail(r, st, path);
    s->volume_count = index + 1; /* from here the scene owns the volume */
    const unsigned caps = density_model_at(model_index)->flags;
    int is_cloud = (caps & DENSITY_TAKES_PRIMITIVES) != 0, is_grid = (caps & DENSITY_TAKES_GRID) != 0;

    if (jr_get(jv, "params")) {
        jr_path_key(p, path, "params");
        if ((st = read_params(r, jr_get(jv, "params"), p, sv->volume, model)))
            return st;
    }

    /* The cloud's implicit macro shape. */
    const cJSON *jsh = jr_get(jv, "shape");
    aabb extent = {v3(INFINITY, INFINITY, INFINITY), v3(-INFINITY, -INFINITY, -INFINITY)};
    int have_extent = 0, generated = 0;
    double gen_base = 0;
    if (jsh) {
        jr_path_key(p, path, "shape");
        if (!is_cloud)
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                         "only the cloud model has a macro shape (this volume's model is %s)", model);
        if (cJSON_IsObject(jsh)) {
            if ((st = scene_read_generated_shape(r, jsh, p, sv->volume, jr_get(jv, "params"), &extent, &gen_base)))
                return st;
            have_extent = generated = 1;
        } else if ((st = jr_need_array(r, jsh, p, "primitives {\"type\": \"sphere\"|\"ellipsoid\"|\"box\"|\"blob\", ...}, or {\"generate\": TYPE, ...}")))
            return st;
        size_t i = 0;
        for (const cJSON *c = generated ? NULL : jsh->child; c; c = c->next, i++) {
            char q[JR_PATH_MAX];
            jr_path_index(q, p, i);
            wisp_primitive prim;
            if ((st = read_primitive(r, c, q, &prim, &extent)))
                return st;
            prim.size = sizeof prim;
            if ((st = volume_add_primitive(sv->volume, &prim)))
                return lib_fail(r, st, q);
            have_extent = 1;
        }
    }

    /* The grid's data. */
    const cJSON *jf = jr_get(jv, "file");
    int have_grid_bounds = 0;
    double gmin[3], gmax[3];
    jr_path_key(p, path, "file");
    if (jf && !is_grid)
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                     "only the grid model reads a file (this volume's model is %s)", model);
    if (is_grid && !jf)
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, path,
                     "a grid volume needs a \"file\" (a .df3 or .vdb, relative to the scene's folder)");
    /* Which grid of a .vdb: "density" unless named, and never another. */
    const cJSON *jg = jr_get(jv, "grid");
    const char *grid_name = "density";
    if (jg) {
        char q[JR_PATH_MAX];
        jr_path_key(q, path, "grid");
        if (!is_grid)
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, q,
                           "only the grid model reads a grid of a .vdb (this volume's model is %s)",
                           model);
        if (!cJSON_IsString(jg) || !*jg->valuestring)
            return jr_type_error(r, q, "the name of a float grid in the .vdb (default \"density\")", jg);
        if (cJSON_IsString(jf) && !has_suffix(jf->valuestring, ".vdb"))
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, q,
                           "a df3 holds one unnamed grid; \"grid\" names a grid of a .vdb file");
        grid_name = jg->valuestring;
    }
    const cJSON *jl = jr_get(jv, "level_set_to_fog");
    int level_set_to_fog = 0;
    if (jl) {
        char q[JR_PATH_MAX];
        jr_path_key(q, path, "level_set_to_fog");
        if (!cJSON_IsBool(jl))
            return jr_type_error(r, q, "true or false", jl);
        if (!is_grid || !cJSON_IsString(jf) || !has_suffix(jf->valuestring, ".vdb"))
            return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, q,
                           "only a grid volume reading a .vdb has a level set to convert");
        level_set_to_fog = cJSON_IsTrue(jl);
    }
    if (jf && (st = read_grid_file(r, jf, p, grid_name, level_set_to_fog, sv->volume,
                                   &have_grid_bounds, gmin, gmax)))
        return st;

    /* Bounds: given; else a .vdb's own; else the macro shape's extent grown
     * on every side by the cloud's displacement plus 5% of its size, room
     * for the noise to push the surface out; else the library's default
     * box [-1,1]^3. */
    double mn[3], mx[3];
    wisp_bounds_shape bshape = WISP_BOUNDS_BOX;
    volume_get_bounds(sv->volume, mn, mx);
    if (have_grid_bounds) {
        memcpy(mn, gmin, sizeof mn);
        memcpy(mx, gmax, sizeof mx);
    } else if (have_extent) {
        double disp = -1;
        if (volume_get_param(sv->volume, "displacement", &disp) != WISP_STATUS_OK)
            disp = -1;
        for (int a = 0; a < 3; a++) {
            double lo = v3_get(extent.min, a), hi = v3_get(extent.max, a);
            double m = disp >= 0 ? disp + 0.05 * (hi - lo) : 0.25 * (hi - lo);
            mn[a] = lo - m;
            mx[a] = hi + m;
        }
    }
    const cJSON *jb = jr_get(jv, "bounds");
    if (!strcmp(model, "cloud_layer")) {
        if ((st = scene_read_layer(r, jv, path, sv->volume, jb != NULL, mn, mx)))
            return st;
    } else if (jr_get(jv, "weather_map")) {
        jr_path_key(p, path, "weather_map");
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, p,
                       "only the cloud_layer model reads a weather map (this volume's model is %s)", model);
    }
    if (jb) {
        jr_path_key(p, path, "bounds");
        int sh = 0;
        st = jr_check_object(r, jb, p, bkeys, COUNT(bkeys));
        if (!st)
            st = jr_vecd(r, jb, p, "min", mn, NULL);
        if (!st)
            st = jr_vecd(r, jb, p, "max", mx, NULL);
        if (!st)
            st = jr_enum(r, jb, p, "shape", bshapes, COUNT(bshapes), &sh);
        if (st)
            return st;
        for (int a = 0; a < 3; a++)
            if (!(mn[a] < mx[a])) {
                char q[JR_PATH_MAX];
                jr_path_key(q, p, "max");
                return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, q,
                             "[%g, %g, %g] is not above min [%g, %g, %g] on %c; bounds need min < max on every axis",
                             mx[0], mx[1], mx[2], mn[0], mn[1], mn[2], "xyz"[a]);
            }
        bshape = sh ? WISP_BOUNDS_SPHERE : WISP_BOUNDS_BOX;
    }
    jr_path_key(p, path, "bounds");
    if ((st = volume_set_bounds(sv->volume, mn, mx, bshape)))
        return lib_fail(r, st, p);
    if (generated && (st = scene_generate_set_base(r, path, sv->volume, jr_get(jv, "params"), gen_base)))
        return st;
    if (jr_get(jv, "transform")) {
        double m[16];
        jr_path_key(p, path, "transform");
        if ((st = scene_read_transform(r, jr_get(jv, "transform"), p, m)))
            return st;
        double own[16]; /* a .vdb's own placement, if any, comes first */
        volume_get_transform(sv->volume, own);
        scene_transform_after(m, own);
        if ((st = volume_set_transform(sv->volume, m)))
            return lib_fail(r, st, p);
    }

    /* the optics as the builder takes them (wisp_optics_desc), checked by
     * its scene_set_optics */
    scene_optics o;
    scene_optics_default(&o);
    if (jr_get(jv, "optics")) {
        jr_path_key(p, path, "optics");
        if ((st = read_optics(r, jr_get(jv, "optics"), p, &o)))
            return st;
    }
    wisp_optics_desc od;
    scene_build_optics_default(&od);
    const vec3 *ov[3] = {&o.absorption, &o.scattering, &o.emission};
    double *dv[3] = {od.absorption, od.scattering, od.emission};
    for (int k = 0; k < 3; k++)
        dv[k][0] = ov[k]->x, dv[k][1] = ov[k]->y, dv[k][2] = ov[k]->z;
    od.extinction = o.extinction;
    od.phase = phase_kind_index(o.phase.kind);
    for (int i = 0; i < o.phase.kind->nparams; i++)
        od.phase_params[i] = o.phase.p[i];
    if ((st = jr_bool(r, jv, path, "self_shadow", &od.self_shadow)) ||
        (st = jr_enum(r, jv, path, "shadow", shadows, COUNT(shadows), &od.shadow)))
        return st;
    scene_site site = {r->ctx, r, path};
    if ((st = scene_set_optics(&site, &od, &sv->optics, &sv->self_shadow, &sv->shadow)))
        return st;

    if ((st = volume_commit(sv->volume)))
        return lib_fail(r, st, path);
    emitter_default(&sv->emitter);
    if (jr_get(jv, "emission_grid")) {
        jr_path_key(p, path, "emission_grid");
        double bmin[3], bmax[3];
        volume_get_bounds(sv->volume, bmin, bmax);
        if (!have_grid_bounds) {
            memcpy(gmin, bmin, sizeof gmin);
            memcpy(gmax, bmax, sizeof gmax);
        }
        if ((st = read_emission_grid(r, jr_get(jv, "emission_grid"), p, jf, model, s, index, gmin, gmax,
                                     bmin, bmax)))
            return st;
    }
    return WISP_STATUS_OK;
}

wisp_status scene_json_read_volumes(const json_reader *r, const cJSON *jvs, wisp_scene *s)
{
    if (!jvs)
        return WISP_STATUS_OK;
    wisp_status st = jr_need_array(r, jvs, "volumes", "volume objects");
    if (st)
        return st;
    size_t n = (size_t)cJSON_GetArraySize(jvs);
    if (n > VOLUMES_MAX)
        return jr_fail(r, WISP_STATUS_INVALID_ARGUMENT, "volumes",
                     "%zu volumes are more than the %d a scene may hold (every camera ray marches each)", n,
                     VOLUMES_MAX);
    if (n && !(s->volumes = calloc(n, sizeof *s->volumes)))
        return jr_fail(r, WISP_STATUS_OUT_OF_MEMORY, "volumes", "out of memory");
    size_t i = 0;
    for (const cJSON *c = jvs->child; c; c = c->next, i++) {
        char p[JR_PATH_MAX];
        jr_path_index(p, "volumes", i);
        if ((st = read_volume(r, c, p, s, i)))
            return st;
    }
    return WISP_STATUS_OK;
}
