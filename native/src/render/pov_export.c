/* pov_export.c: the export transaction of the POV-Ray export: plans each
 * volume's df3 (its size, padding and placement), bakes or samples it into
 * a staging file, renders the sky's image map, has pov_text.c write the
 * .pov, and commits all of it or none.
 *
 * df3 sampling with interpolate 1 puts sample i at i/N of the unit cube and
 * wraps the last cell (shared/design/POVRAY.md 2): a baked volume's grid
 * (voxel centres at min + (i + 0.5) h) is padded with POV_EXPORT_PAD zeros
 * (pov_text.c shifts its cube half a voxel so that POV-Ray's samples land
 * on the centres); a grid volume read as a df3 already samples like
 * interpolate 1 on its bounds, so it is written on its own samples with no
 * shift and the match is exact; a grid read from a .vdb samples at its
 * voxel centres with its background beyond (OpenVDB's BoxSampler), so its
 * own samples are padded with one background voxel and shifted as a bake
 * is: POV-Ray's trilinear blend on that lattice is BoxSampler's, and the
 * wrapped last cell joins two background voxels.
 *
 * Nothing partial: all grids are baked first (the only slow, cancellable
 * part) and written to staging files; the .pov is written to an atomic
 * temporary; only then are the staging files renamed onto their names and
 * the .pov committed.  A cancel or failure removes every staging file. */
#define _POSIX_C_SOURCE 200809L
#include "pov_export.h"
#include "pov_msgrid.h"
#include "pov_text.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "atomic_file.h"
#include "context.h"
#include "density.h"
#include "df3.h"
#include "grid.h"
#include "image.h"
#include "safe_name.h"
#include "shape.h"
#include "sky.h"
#include "volume.h"

/* ---- names ------------------------------------------------------------- */

static char *str_dup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

static char *str_cat3(const char *a, const char *b, const char *c)
{
    size_t na = strlen(a), nb = strlen(b), nc = strlen(c);
    char *d = malloc(na + nb + nc + 1);
    if (d) {
        memcpy(d, a, na);
        memcpy(d + na, b, nb);
        memcpy(d + na + nb, c, nc + 1);
    }
    return d;
}

/* A volume name as it may appear in a file name and a POV-Ray string
 * (safe_name.h), "volume<index>" when nothing is left of it. */
static void safe_name(const char *name, size_t index, char *buf, size_t len)
{
    if (!safe_name_clean(name, buf, len))
        snprintf(buf, len, "volume%zu", index);
}

/* ---- staging the df3s ------------------------------------------------- */

/* Progress of one volume mapped into its share of the whole export. */
typedef struct sub_progress {
    wisp_progress_fn fn;
    void *user;
    double base, span;
} sub_progress;

static bool sub_progress_fn(void *user, double done)
{
    sub_progress *s = user;
    return s->fn ? s->fn(s->user, s->base + s->span * done) : true;
}

/* A grid volume is written on its own samples: sample k of N sits at k/N
 * of the bounds in both wisp's grid model and POV-Ray's df3 pattern (in
 * interpolate 0 and 1 alike), so the values are copied, times the model's
 * density multiplier, and the two renderers read the same numbers.  A
 * sphere bounding shape (which POV-Ray's box cannot cut) zeroes the samples
 * outside it. */
static wisp_status sample_grid_volume(const wisp_volume *v, pov_vol_out *vo, sub_progress *sp,
                                      wisp_grid **out_grid)
{
    wisp_context *ctx = v->ctx;
    const density_grid_data *gd = density_volume_grid(v);
    const size_t *n = vo->plan.n;
    wisp_grid *g = NULL;
    wisp_status s = grid_alloc(ctx, n[0], n[1], n[2], "wisp_grid_create", &g);
    if (s)
        return s;
    float *data = g->data;
    double mult = 1.0;
    if (volume_get_param(v, "density", &mult) != WISP_STATUS_OK)
        mult = 1.0;
    const double *lo = vo->plan.bmin, *hi = vo->plan.bmax;
    for (size_t k = 0; k < n[2]; k++) {
        if (!sub_progress_fn(sp, (double)k / (double)n[2])) {
            grid_destroy(g);
            return wisp_fail(ctx, WISP_STATUS_CANCELLED, "export cancelled");
        }
        for (size_t j = 0; j < n[1]; j++)
            for (size_t i = 0; i < n[0]; i++) {
                size_t at = i + n[0] * (j + n[1] * k);
                float d = (float)(gd->values[at] * mult);
                if (v->bounds_shape == WISP_BOUNDS_SPHERE) {
                    vec3 p = v3((float)(lo[0] + (hi[0] - lo[0]) * (double)i / (double)n[0]),
                                (float)(lo[1] + (hi[1] - lo[1]) * (double)j / (double)n[1]),
                                (float)(lo[2] + (hi[2] - lo[2]) * (double)k / (double)n[2]));
                    if (!shape_bounds_inside(v->bounds_shape, v->bounds, p))
                        d = 0.0f;
                }
                data[at] = d > 0.0f ? d : 0.0f;
            }
    }
    *out_grid = g;
    return WISP_STATUS_OK;
}

/* A grid read as OpenVDB reads it: its own samples times the density
 * multiplier, with pad voxels of the background on every side (the
 * background, not 0, is what BoxSampler blends to beyond the block).  A
 * sphere bounding shape zeroes the samples outside it, as the bake does. */
static wisp_status sample_vdb_grid(const wisp_volume *v, pov_vol_out *vo, sub_progress *sp,
                                   wisp_grid **out_grid)
{
    wisp_context *ctx = v->ctx;
    const size_t *n = vo->plan.n;
    const size_t p = (size_t)vo->plan.pad;
    const size_t N[3] = {n[0] + 2 * p, n[1] + 2 * p, n[2] + 2 * p};
    wisp_grid *g = NULL;
    wisp_status s = grid_alloc(ctx, N[0], N[1], N[2], "wisp_grid_create", &g);
    if (s)
        return s;
    float *data = g->data;
    double mult = 1.0;
    if (volume_get_param(v, "density", &mult) != WISP_STATUS_OK)
        mult = 1.0;
    const density_grid_data *gd = density_volume_grid(v);
    const float bg = (float)(gd->background * mult);
    const double *lo = vo->plan.bmin, *hi = vo->plan.bmax;
    for (size_t k = 0; k < N[2]; k++) {
        if (!sub_progress_fn(sp, (double)k / (double)N[2])) {
            grid_destroy(g);
            return wisp_fail(ctx, WISP_STATUS_CANCELLED, "export cancelled");
        }
        for (size_t j = 0; j < N[1]; j++)
            for (size_t i = 0; i < N[0]; i++) {
                float d = bg;
                if (i >= p && j >= p && k >= p && i < n[0] + p && j < n[1] + p && k < n[2] + p) {
                    size_t at = (i - p) + n[0] * ((j - p) + n[1] * (k - p));
                    d = (float)(gd->values[at] * mult);
                }
                if (v->bounds_shape == WISP_BOUNDS_SPHERE) {
                    /* voxel centres: min + (index + 1/2) h, index = i - p */
                    double e[3] = {((double)i - (double)p + 0.5) / (double)n[0],
                                   ((double)j - (double)p + 0.5) / (double)n[1],
                                   ((double)k - (double)p + 0.5) / (double)n[2]};
                    vec3 q = v3((float)(lo[0] + (hi[0] - lo[0]) * e[0]),
                                (float)(lo[1] + (hi[1] - lo[1]) * e[1]),
                                (float)(lo[2] + (hi[2] - lo[2]) * e[2]));
                    if (!shape_bounds_inside(v->bounds_shape, v->bounds, q))
                        d = 0.0f;
                }
                data[i + N[0] * (j + N[1] * k)] = d > 0.0f ? d : 0.0f;
            }
    }
    *out_grid = g;
    return WISP_STATUS_OK;
}

/* The grid data of a volume whose density is its grid, NULL for any other
 * (a cloud layer's weather map is not its density). */
static const density_grid_data *grid_model_data(const wisp_volume *v)
{
    return density_model_has(v->model, DENSITY_TAKES_GRID) ? density_volume_grid(v) : NULL;
}

/* Bakes (or samples) one volume, finds its scale and writes the staging df3. */
static wisp_status stage_volume(const wisp_scene *scene, const scene_volume *sv, pov_vol_out *vo,
                                const wisp_pov_options *opt, sub_progress *sp)
{
    wisp_context *ctx = scene->ctx;
    const wisp_volume *v = sv->volume;
    wisp_grid *g = NULL;
    wisp_status s;
    if (vo->plan.resample_grid) {
        s = sample_grid_volume(v, vo, sp, &g);
    } else if (vo->plan.vdb_grid) {
        s = sample_vdb_grid(v, vo, sp, &g);
    } else {
        s = volume_bake(v, vo->plan.n[0], vo->plan.n[1], vo->plan.n[2], opt->time,
                      sub_progress_fn, sp, &g);
        if (s == WISP_STATUS_CANCELLED)
            wisp_fail(ctx, s, "export cancelled");
    }
    if (s)
        return s;
    const float *d = g->data;
    const size_t *gd = g->dims;
    size_t count = gd[0] * gd[1] * gd[2];
    float mx = 0.0f;
    for (size_t i = 0; i < count; i++)
        if (d[i] > mx)
            mx = d[i];
    vo->max_density = mx;
    /* A constant grid (a uniform volume in a box) is exact without padding
     * or shift: interpolate 1 reads the same value everywhere in the cube,
     * the wrapped last cell included, so the box edges stay sharp. */
    if (!vo->plan.resample_grid && !vo->plan.vdb_grid && v->bounds_shape == WISP_BOUNDS_BOX &&
        count > 0) {
        int constant = 1;
        for (size_t i = 1; i < count && constant; i++)
            constant = d[i] == d[0];
        if (constant) {
            vo->plan.constant = 1;
            vo->plan.pad = 0;
        }
    }
    /* An absolute scale: the df3's largest integer stands for the grid's
     * maximum density and the .pov multiplies every coefficient by it, so a
     * volume twice as dense gives the same integers and twice the scale
     * (not render_povray's per-frame max-normalised picture). */
    vo->scale = mx > 0.0f ? (double)mx : 1.0;
    wisp_df3_options o;
    df3_options_default(&o);
    o.bits = opt->bits;
    o.scale = vo->scale;
    o.pad = vo->plan.vdb_grid ? 0 : vo->plan.pad; /* a .vdb grid's padding is in g */
    s = df3_write(g, vo->part_path, &o);
    grid_destroy(g);
    if (s)
        return s;
    vo->staged = 1;
    for (int a = 0; a < 3; a++)
        vo->dims[a] = vo->plan.n[a] + 2 * (size_t)vo->plan.pad;
    return WISP_STATUS_OK;
}

/* ---- the sky ------------------------------------------------------------ */

/* wisp's sky is a function of direction (sky.c); POV-Ray's sky_sphere with a
 * spherical image_map (map_type 1) looks a direction up in a latitude-
 * longitude image.  Measured with POV-Ray 3.7.0.10: column u = 0 is +x, u
 * grows towards +z (u = atan2(z, x) / 2 pi), the top row is +y, and the
 * lookup is nearest-pixel; so pixel (c, r) holds wisp's sky at longitude
 * 2 pi (c + 1/2) / W and latitude pi (1/2 - (r + 1/2) / H), in POV-Ray axes,
 * which are wisp's (x, z, y). */
#define POV_PI 3.14159265358979323846

static wisp_status stage_sky(const wisp_scene *scene, pov_sky_out *so)
{
    wisp_context *ctx = scene->ctx;
    wisp_image *img = NULL;
    wisp_status s = image_alloc(ctx, POV_SKY_W, POV_SKY_H, &img);
    if (s)
        return s;
    float *px = img->pixels;
    for (int r = 0; r < POV_SKY_H; r++) {
        double lat = POV_PI * (0.5 - (r + 0.5) / POV_SKY_H);
        for (int c = 0; c < POV_SKY_W; c++) {
            double lon = 2.0 * POV_PI * (c + 0.5) / POV_SKY_W;
            /* POV-Ray direction (X, Y, Z) = (cos lon cos lat, sin lat,
             * sin lon cos lat); wisp's is (X, Z, Y). */
            vec3 d = v3((float)(cos(lon) * cos(lat)), (float)(sin(lon) * cos(lat)),
                        (float)sin(lat));
            vec3 L = sky_radiance(&scene->background, d);
            float *p = px + 3 * ((size_t)r * POV_SKY_W + (size_t)c);
            p[0] = L.x;
            p[1] = L.y;
            p[2] = L.z;
        }
    }
    s = image_write_png(img, so->part_path, 16, true);
    image_destroy(img);
    if (!s)
        so->staged = 1;
    return s;
}

/* ---- the whole export -------------------------------------------------- */

static void free_vols(pov_vol_out *vols, size_t n)
{
    for (size_t i = 0; vols && i < n; i++) {
        if (vols[i].staged && vols[i].part_path)
            unlink(vols[i].part_path);
        free(vols[i].df3_file);
        free(vols[i].df3_path);
        free(vols[i].part_path);
        pov_msgrid_release(&vols[i].ms);
    }
    free(vols);
}

wisp_status pov_export_write(const wisp_scene *scene, const char *path,
                             const wisp_pov_options *opt, wisp_progress_fn progress, void *user)
{
    wisp_context *ctx = scene->ctx;
    /* opt's sizes are 0..65536 (api_export.c) */
    int w = opt->width > 0 ? (int)opt->width : scene->width;
    int h = opt->height > 0 ? (int)opt->height : scene->height;
    if (opt->width > 0 && opt->height == 0 && scene->width > 0)
        h = (int)((double)scene->height * (double)opt->width / scene->width + 0.5);
    if (opt->height > 0 && opt->width == 0 && scene->height > 0)
        w = (int)((double)scene->width * (double)opt->height / scene->height + 0.5);
    if (w <= 0 || h <= 0)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: image size %dx%d is not positive",
                         path, w, h);

    /* Folder and stem of the .pov. */
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    size_t dir_len = slash ? (size_t)(slash - path) + 1 : 0;
    char *dir = malloc(dir_len + 1);
    char *stem = str_dup(base);
    if (!dir || !stem) {
        free(dir), free(stem);
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory", path);
    }
    memcpy(dir, path, dir_len);
    dir[dir_len] = 0;
    char *dot = strrchr(stem, '.');
    if (dot && dot != stem)
        *dot = 0;

    if (access(dir_len ? dir : ".", W_OK) != 0) {
        wisp_status e = wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot write in the folder %s: %s",
                                  path, dir_len ? dir : ".", strerror(errno));
        free(dir), free(stem);
        return e;
    }
    wisp_status s = WISP_STATUS_OK;
    /* What is written: the scene's volumes, then each one's emission grid
     * as an emitting volume of its own (a view, owning nothing). */
    size_t nv = scene->volume_count;
    for (size_t i = 0; i < scene->volume_count; i++)
        nv += scene->volumes[i].emission != NULL;
    pov_vol_out *vols = calloc(nv ? nv : 1, sizeof *vols);
    scene_volume *xv = calloc(nv ? nv : 1, sizeof *xv);
    if (!vols || !xv) {
        free(vols), free(xv), free(dir), free(stem);
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory", path);
    }
    for (size_t i = 0, e = scene->volume_count; i < scene->volume_count; i++) {
        xv[i] = scene->volumes[i];
        xv[i].emission = NULL;
        xv[i].emitter.kind = EMITTER_NONE;
        if (!scene->volumes[i].emission)
            continue;
        scene_volume *x = &xv[e++];
        *x = scene->volumes[i];
        snprintf(x->name, sizeof x->name, "%.*s_emission", SCENE_NAME_MAX - 10,
                 scene->volumes[i].name);
        x->volume = scene->volumes[i].emission;
        x->emission = NULL;
        scene_optics_default(&x->optics);
        x->optics.absorption = x->optics.scattering = v3(0.0f, 0.0f, 0.0f);
        x->self_shadow = 0;
        x->shadow = SHADOW_NONE;
    }
    char suffix[32] = "";
    if (opt->frame >= 0)
        snprintf(suffix, sizeof suffix, "_%04d", opt->frame);
    for (size_t i = 0; i < nv && !s; i++) {
        pov_vol_out *vo = &vols[i];
        const scene_volume *sv = &xv[i];
        safe_name(sv->name, i, vo->name, sizeof vo->name);
        for (size_t j = 0; j < i; j++)
            if (!strcmp(vols[j].name, vo->name)) {
                size_t l = strlen(vo->name);
                snprintf(vo->name + (l < SCENE_NAME_MAX ? l : SCENE_NAME_MAX),
                         sizeof vo->name - (l < SCENE_NAME_MAX ? l : SCENE_NAME_MAX), "_%zu", i);
                break;
            }
        char tail[SCENE_NAME_MAX + 64];
        snprintf(tail, sizeof tail, "_%s%s.df3", vo->name, suffix);
        vo->df3_file = str_cat3(stem, tail, "");
        char part[64];
        snprintf(part, sizeof part, ".part%ld", (long)getpid());
        vo->df3_path = vo->df3_file ? str_cat3(dir, vo->df3_file, "") : NULL;
        vo->part_path = vo->df3_path ? str_cat3(vo->df3_path, part, "") : NULL;
        if (!vo->part_path) {
            s = wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory", path);
            break;
        }
        if (!strcmp(vo->df3_path, path)) {
            s = wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                          "%s: the .pov path would be overwritten by volume %s's df3", path,
                          sv->name);
            break;
        }
        pov_volume_plan *pl = &vo->plan;
        volume_get_bounds(sv->volume, pl->bmin, pl->bmax);
        const density_grid_data *gd = grid_model_data(sv->volume);
        int grid_data = gd && gd->dims[0] > 0;
        pl->vdb_grid = grid_data && gd->sampling == GRID_SAMPLE_VDB_BOX;
        pl->resample_grid = grid_data && !pl->vdb_grid;
        if (pl->vdb_grid) {
            for (int a = 0; a < 3; a++)
                pl->n[a] = gd->dims[a];
            pl->pad = 1;
            double mode = 1.0;
            if (volume_get_param(sv->volume, "interpolate", &mode) == WISP_STATUS_OK)
                vo->interpolate = mode < 0.5 ? 0 : 1;
            else
                vo->interpolate = 1;
        } else if (pl->resample_grid) {
            for (int a = 0; a < 3; a++)
                pl->n[a] = gd->dims[a];
            pl->pad = 0;
            double mode = 1.0;
            if (volume_get_param(sv->volume, "interpolate", &mode) == WISP_STATUS_OK)
                vo->interpolate = mode < 0.5 ? 0 : 1;
            else
                vo->interpolate = 1;
        } else {
            vo->interpolate = 1;
            grid_dims_for_res(pl->bmin, pl->bmax, opt->res, pl->n);
            pl->pad = POV_EXPORT_PAD;
        }
        /* Too big for this machine is bad input (like a too-large --res to
         * wisp bake), found before any baking starts. */
        size_t bytes = 0;
        if (!s && grid_check_size(ctx, pl->n[0], pl->n[1], pl->n[2], "export", &bytes) != WISP_STATUS_OK) {
            char why[WISP_ERROR_MAX];
            snprintf(why, sizeof why, "%s", context_error(ctx));
            s = wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                          "%s: volume %s: res %d gives a %zux%zux%zu grid: %s", path, sv->name,
                          opt->res, pl->n[0], pl->n[1], pl->n[2], why);
        }
        for (int a = 0; a < 3 && !s; a++)
            if (pl->n[a] + 2 * (size_t)pl->pad > 65535)
                s = wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                              "%s: volume %s: %zu voxels along an axis exceed the df3 limit 65535",
                              path, sv->name, pl->n[a] + 2 * (size_t)pl->pad);
    }

    pov_sky_out sky = {0};
    if (!s && scene->background.type == BACKGROUND_SKY) {
        char tail[64], part[64];
        snprintf(tail, sizeof tail, "_sky%s.png", suffix);
        snprintf(part, sizeof part, ".part%ld", (long)getpid());
        sky.png_file = str_cat3(stem, tail, "");
        sky.png_path = sky.png_file ? str_cat3(dir, sky.png_file, "") : NULL;
        sky.part_path = sky.png_path ? str_cat3(sky.png_path, part, "") : NULL;
        s = sky.part_path ? stage_sky(scene, &sky)
                          : wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory", path);
    }

    /* Slow part: bake and stage every df3 (cancellable). */
    for (size_t i = 0; i < nv && !s; i++) {
        sub_progress sp = {progress, user, (double)i / (double)nv, 1.0 / (double)nv};
        s = stage_volume(scene, &xv[i], &vols[i], opt, &sp);
    }
    /* the multiple-scattering grid as emission (pov_msgrid.h) */
    /* The light grid is solved on world-aligned nodes over each volume's
     * world box, but POV-Ray would read its df3 in the container's own,
     * transformed frame: refused rather than misplaced. */
    for (size_t i = 0; i < nv && !s && scene->march.pov37.multiple_scattering; i++)
        if (scene->volumes[i].volume->xf.active)
            s = wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                          "%s: march.pov37.multiple_scattering: volume %s has a transform, and the "
                          "exported light grid cannot follow it yet; export it without the grid",
                          path, vols[i].name);
    if (!s && scene->march.pov37.multiple_scattering) {
        march_ctx mc;
        s = pov_msgrid_build(scene, opt->time, &mc, progress, user);
        for (size_t i = 0; i < nv && !s; i++) {
            s = pov_msgrid_stage(ctx, &mc.volumes[i].ms, dir, stem, vols[i].name, suffix, opt->bits, &vols[i].ms);
            for (int c = 0; !s && c < vols[i].ms.channels; c++)
                for (size_t j = 0; j < nv && !s; j++)
                    if (!strcmp(vols[i].ms.path[c], vols[j].df3_path) || !strcmp(vols[i].ms.path[c], path))
                        s = wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                                      "%s: volume %s's multiple-scattering df3 %s would overwrite another "
                                      "file of the export; rename the volume",
                                      path, scene->volumes[i].name, vols[i].ms.file[c]);
        }
        march_ctx_release(&mc);
    }
    if (!s && progress && !progress(user, 1.0))
        s = wisp_fail(ctx, WISP_STATUS_CANCELLED, "export cancelled");

    /* The .pov itself. */
    atomic_file af;
    int af_open = 0;
    if (!s) {
        s = atomic_file_open(ctx, &af, path);
        af_open = !s;
    }
    if (!s && pov_text_write(af.fp, scene, base, opt, w, h, xv, vols, nv, &sky) != 0)
        s = wisp_fail(ctx, WISP_STATUS_IO, "%s: write failed", path);
    /* Commit: the df3s first, then the .pov that names them. */
    for (size_t i = 0; i < nv && !s; i++) {
        if (rename(vols[i].part_path, vols[i].df3_path) != 0)
            s = wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot rename the staged df3 into place",
                          vols[i].df3_path);
        else
            vols[i].staged = 0;
        if (!s)
            s = pov_msgrid_commit(ctx, &vols[i].ms);
    }
    if (!s && sky.staged) {
        if (rename(sky.part_path, sky.png_path) != 0)
            s = wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot rename the staged sky image into place",
                          sky.png_path);
        else
            sky.staged = 0;
    }
    if (af_open) {
        if (s)
            atomic_file_abort(&af);
        else
            s = atomic_file_commit(ctx, &af);
    }
    if (!s && ctx->log) {
        char msg[1024];
        for (size_t i = 0; i < nv; i++) {
            snprintf(msg, sizeof msg, "wrote %s (%zux%zux%zu, %d-bit, value 1 = density %g)",
                     vols[i].df3_path, vols[i].dims[0], vols[i].dims[1], vols[i].dims[2],
                     opt->bits, vols[i].scale);
            ctx->log(ctx->log_user, 0, msg);
            for (int c = 0; c < vols[i].ms.channels; c++) {
                snprintf(msg, sizeof msg, "wrote %s (%dx%dx%d multiple-scattering grid, value 1 = J %g)",
                         vols[i].ms.path[c], vols[i].ms.n[0], vols[i].ms.n[1], vols[i].ms.n[2],
                         vols[i].ms.scale[c]);
                ctx->log(ctx->log_user, 0, msg);
            }
        }
        if (sky.png_path) {
            snprintf(msg, sizeof msg, "wrote %s (%dx%d sky image map)", sky.png_path, POV_SKY_W,
                     POV_SKY_H);
            ctx->log(ctx->log_user, 0, msg);
        }
        snprintf(msg, sizeof msg, "wrote %s", path);
        ctx->log(ctx->log_user, 0, msg);
    }
    if (sky.staged)
        unlink(sky.part_path);
    free(sky.png_file);
    free(sky.png_path);
    free(sky.part_path);
    free_vols(vols, nv);
    free(xv);
    free(dir);
    free(stem);
    return s;
}
