/* pov_text.c: the text half of the POV-Ray export: writes a wisp scene as
 * the .pov a careful POV-Ray user could have written by hand, given the
 * df3s and the sky image the export transaction (pov_export.c) has staged.
 * Numbers are printed as the shortest text that reads back as the same
 * float.
 *
 * The facts it relies on are in shared/design/POVRAY.md (cited as "P n"):
 * - coordinates: wisp is right-handed Z-up, POV-Ray left-handed Y-up.  Every
 *   point and direction (x, y, z) is written <x, z, y>.  Swapping two axes is
 *   a reflection, and POV-Ray's left-handed camera is the mirror of a
 *   right-handed one, so the two cancel: with `right x*aspect` and the sky
 *   vector set to wisp's up, POV-Ray's look_at gives right = sky x direction,
 *   which is the swap of wisp's right = forward x up, and the picture is not
 *   mirrored (tests/povray checks it with asymmetric scenes);
 * - df3 placement (P 2): a baked volume's padded grid has its cube shifted
 *   half a voxel so that interpolate 1's samples land on the voxel centres;
 *   a grid volume read as a df3 is placed on its bounds unshifted; a .vdb
 *   grid is shifted as a bake is (pov_export.c says why);
 * - coefficients (P 3.1, ARCHITECTURE.md optical model): POV-Ray's density
 *   is the df3 value v in [0, 1]; wisp's density is v * scale, so every
 *   coefficient is wisp's times scale, and wisp's sigma_s * ambient term,
 *   which POV-Ray media do not have, is written as emission;
 * - transforms after interior{} move the density with the box (P 4); the
 *   container is hollow (P 6.1) with a transparent pigment;
 * - media sampling (method 3, intervals, samples, aa_level, aa_threshold,
 *   jitter 0) comes from the scene's march.pov37 settings (P 3.4). */
#define _POSIX_C_SOURCE 200809L
#include "pov_text.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "emitter.h"
#include "phase.h"
#include "volume.h"

/* Entries of a blackbody emission grid's colour map: POV-Ray's most
 * (MAX_BLEND_MAP_ENTRIES); the map's linear blend between them is within
 * 1e-4 of the curve, relative, for a 1000-2000 K flame. */
#define POV_EMITTER_MAP 256

/* ---- number formatting ------------------------------------------------- */

/* The shortest %g text that reads back as the same float: 0.1f prints as
 * "0.1", not "0.100000001", and nothing is lost. */
static void fmt_float(char *buf, size_t len, double value)
{
    float f = (float)value;
    if (f == 0.0f || !isfinite(f)) {
        snprintf(buf, len, "0");
        return;
    }
    for (int prec = 6; prec <= 9; prec++) {
        snprintf(buf, len, "%.*g", prec, (double)f);
        if (strtof(buf, NULL) == f)
            return;
    }
}

/* A double (a derived length or ratio), to 10 significant digits. */
static void fmt_double(char *buf, size_t len, double value)
{
    if (value == 0.0 || !isfinite(value)) {
        snprintf(buf, len, "0");
        return;
    }
    snprintf(buf, len, "%.10g", value);
}

/* A small printf wrapper that remembers the first write error. */
typedef struct pov_out {
    FILE *fp;
    int err;
} pov_out;

static void put(pov_out *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(pov_out *o, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (vfprintf(o->fp, fmt, ap) < 0)
        o->err = 1;
    va_end(ap);
}

/* Rotating buffers so that several formatted values fit in one put(). */
typedef struct fmtbuf {
    char b[16][128];
    int i;
} fmtbuf;

static const char *num(fmtbuf *f, double v)
{
    char *b = f->b[f->i++ & 15];
    fmt_float(b, sizeof f->b[0], v);
    return b;
}

/* A wisp point or direction as POV-Ray <x, z, y>. */
static const char *pvec(fmtbuf *f, vec3 v)
{
    char *b = f->b[f->i++ & 15];
    char x[32], y[32], z[32];
    fmt_float(x, sizeof x, v.x);
    fmt_float(y, sizeof y, v.y);
    fmt_float(z, sizeof z, v.z);
    snprintf(b, sizeof f->b[0], "<%s, %s, %s>", x, z, y);
    return b;
}

static const char *pvec_d(fmtbuf *f, const double v[3])
{
    char *b = f->b[f->i++ & 15];
    char x[32], y[32], z[32];
    fmt_double(x, sizeof x, v[0]);
    fmt_double(y, sizeof y, v[1]);
    fmt_double(z, sizeof z, v[2]);
    snprintf(b, sizeof f->b[0], "<%s, %s, %s>", x, z, y);
    return b;
}

/* A float as the decimal the scene file most likely said ("1.6", not
 * 1.60000002), read back as a double, so that differences of such values
 * print as a person would write them (1.6 - -0.2 = "1.8"). */
static double decimal_of(float v)
{
    char b[32];
    fmt_float(b, sizeof b, v);
    return strtod(b, NULL);
}

/* A colour: "rgb 1" when grey, "rgb <r, g, b>" otherwise. */
static const char *pcol(fmtbuf *f, vec3 c)
{
    char *b = f->b[f->i++ & 15];
    char r[32], g[32], bl[32];
    fmt_float(r, sizeof r, c.x);
    fmt_float(g, sizeof g, c.y);
    fmt_float(bl, sizeof bl, c.z);
    if (!strcmp(r, g) && !strcmp(r, bl))
        snprintf(b, sizeof f->b[0], "rgb %s", r);
    else
        snprintf(b, sizeof f->b[0], "rgb <%s, %s, %s>", r, g, bl);
    return b;
}

static int v3_is_zero(vec3 v) { return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f; }

/* ---- the .pov text ----------------------------------------------------- */

static void write_header(pov_out *o, fmtbuf *f, const wisp_scene *sc, const char *pov_name,
                         const wisp_pov_options *opt, int w, int h)
{
    time_t now = time(NULL);
    struct tm tmv;
    char stamp[64] = "";
    if (gmtime_r(&now, &tmv))
        strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M UTC", &tmv);
    char stem[512];
    snprintf(stem, sizeof stem, "%s", pov_name);
    char *dot = strrchr(stem, '.');
    if (dot)
        *dot = 0;
    put(o, "// %s: a POV-Ray 3.7 scene exported by wisp %s on %s\n", pov_name,
        WISP_VERSION_STRING, stamp);
    if (sc->source_path)
        put(o, "// from %s", sc->source_path);
    else
        put(o, "// from a scene built in memory");
    put(o, ", wisp time %s s", num(f, opt->time));
    if (opt->frame >= 0)
        put(o, ", frame %04d", opt->frame);
    put(o, ".\n//\n");
    put(o, "// Render from this folder (POV-Ray reads the .df3 files beside this one and\n"
           "// only opens files under the current folder); media needs +Q9:\n"
           "//   povray +I%s +O%s.png +W%d +H%d +Q9 -A\n"
           "// For linear 16-bit pixels, as `wisp render --linear --bits 16` writes them,\n"
           "// add +FN16 File_Gamma=1.0 (the cross-check in wisp's povray/ folder does).\n//\n",
        pov_name, stem, w, h);
    put(o, "// Axes: wisp is right-handed with Z up, POV-Ray left-handed with Y up.  Every\n"
           "// wisp point (x, y, z) is written here as <x, z, y>; swapping two axes and\n"
           "// POV-Ray's handedness cancel out, so the picture is the same, not mirrored.\n"
           "// Units are wisp's metres; colours are linear (assumed_gamma 1.0).\n//\n");
    /* POV-Ray 3.7's media scatter light once (POVRAY.md 3): say what of
     * wisp's light the scene cannot carry */
    if (sc->march.pov37.multiple_scattering)
        put(o, "// Light: POV-Ray 3.7's media have single scattering only.  The light scattered\n"
               "// twice or more is here as each volume's second media, emitting sigma_s J from\n"
               "// wisp's multiple-scattering grid (march.pov37.multiple_scattering), isotropic:\n"
               "// the grid's directional (P1) term is lost%s.\n\n",
            sc->sky_light ? ", and so is the sky light's single scattering (the background\n"
                            "// lighting the media directly; what it scatters further is in J)" : "");
    else
        put(o, "// Light: POV-Ray 3.7's media have single scattering only, as wisp's exact and\n"
               "// pov37 integrators without multiple scattering; light scattered twice or more\n"
               "// (wisp's \"path\" integrator, march.multiple_scattering) is not in this scene%s.\n\n",
            sc->sky_light ? ", and neither is the sky light (the background lighting the media)" : "");
    put(o, "#version 3.7;\n\n");
    int trace = 10 + 4 * (int)sc->volume_count;
    if (trace > 256)
        trace = 256;
    put(o, "global_settings {\n"
           "  assumed_gamma 1.0\n"
           "  // each transparent media container a ray passes counts as a level\n"
           "  max_trace_level %d\n"
           "  // wisp's scene ambient: lights the solids' finish ambient term; for media\n"
           "  // it is folded into each volume's emission (POV-Ray media ignore it)\n"
           "  ambient_light %s\n"
           "}\n\n",
        trace, pcol(f, sc->ambient));
}

static void write_camera(pov_out *o, fmtbuf *f, const scene_camera *c, int w, int h)
{
    double aspect = (double)w / (double)h;
    vec3 up = v3_is_zero(c->up) ? v3(0, 0, 1) : c->up;
    if (c->type == CAMERA_ORTHOGRAPHIC) {
        put(o, "// Orthographic camera, %s m wide (right and up span the picture).\n",
            num(f, c->width));
        put(o, "camera {\n  orthographic\n  location %s\n  sky %s\n"
               "  right x*%s\n  up y*%s\n  look_at %s\n}\n\n",
            pvec(f, c->position), pvec(f, up), num(f, c->width), num(f, c->width / aspect),
            pvec(f, c->look_at));
    } else {
        put(o, "// Perspective camera: `angle` is the horizontal field of view; right has the\n"
               "// image aspect %dx%d and +x (not -x) keeps the picture un-mirrored.  sky is\n"
               "// wisp's up; right and angle come before look_at, which keeps their lengths.\n",
            w, h);
        put(o, "camera {\n  perspective\n  location %s\n  sky %s\n"
               "  right x*%s\n  up y\n  angle %s\n  look_at %s\n}\n\n",
            pvec(f, c->position), pvec(f, up), num(f, aspect), num(f, c->fov),
            pvec(f, c->look_at));
    }
}

/* A radius that holds every finite thing in the scene, for placing the
 * directional lights' sources outside all of it. */
static double scene_radius(const wisp_scene *sc)
{
    double r = v3_len(sc->camera.position);
    for (size_t i = 0; i < sc->volume_count; i++) {
        double lo[3], hi[3];
        volume_get_world_bounds(sc->volumes[i].volume, lo, hi);
        for (int a = 0; a < 3; a++) {
            if (fabs(lo[a]) * 1.7320508 > r)
                r = fabs(lo[a]) * 1.7320508;
            if (fabs(hi[a]) * 1.7320508 > r)
                r = fabs(hi[a]) * 1.7320508;
        }
    }
    for (size_t i = 0; i < sc->solid_count; i++) {
        const scene_solid *s = &sc->solids[i];
        double e = v3_len(s->center) + s->radius;
        e = fmax(e, fmax(v3_len(s->min), v3_len(s->max)));
        e = fmax(e, fmax(v3_len(s->base), v3_len(s->cap)) + s->radius);
        if (e > r)
            r = e;
    }
    return r + 1.0;
}

/* A wisp point as "(x, y, z)" in wisp's own axes, for comments. */
static const char *wvec(fmtbuf *f, vec3 v)
{
    char *b = f->b[f->i++ & 15];
    snprintf(b, sizeof f->b[0], "(%.4g, %.4g, %.4g)", (double)v.x, (double)v.y, (double)v.z);
    return b;
}

static void write_lights(pov_out *o, fmtbuf *f, const wisp_scene *sc)
{
    /* A round distance, at least 1000 times the scene's radius. */
    double far = pow(10.0, ceil(log10(1000.0 * scene_radius(sc))));
    for (size_t i = 0; i < sc->light_count; i++) {
        const scene_light *l = &sc->lights[i];
        if (l->type == LIGHT_DIRECTIONAL) {
            vec3 d = v3_norm(l->direction);
            put(o, "// Light %zu: directional, travelling along wisp %s: a parallel light\n"
                   "// %g m away against its direction, outside everything; no fade.\n",
                i, wvec(f, d), far);
            put(o, "light_source {\n  -%.0f * %s\n  color %s\n  parallel\n  point_at <0, 0, 0>\n}\n\n",
                far, pvec(f, d), pcol(f, l->color));
        } else {
            put(o, "// Light %zu: point light", i);
            if (l->fade_distance > 0.0f)
                put(o, ", intensity 2 / (1 + (d / fade_distance)^fade_power)");
            else
                put(o, ", no fall-off (POV-Ray's default, as wisp's)");
            put(o, ".\nlight_source {\n  %s\n  color %s\n", pvec(f, l->position),
                pcol(f, l->color));
            if (l->fade_distance > 0.0f)
                put(o, "  fade_distance %s\n  fade_power %s\n", num(f, l->fade_distance),
                    num(f, l->fade_power));
            put(o, "}\n\n");
        }
    }
}

static void write_background(pov_out *o, fmtbuf *f, const wisp_scene *sc, const pov_sky_out *so)
{
    const scene_background *b = &sc->background;
    if (b->type == BACKGROUND_SKY && so && so->png_file) {
        put(o, "// wisp's sky: Gardner's sine-sum clouds on a dome, fading into the horizon\n"
               "// colour, rendered by wisp into a %dx%d latitude-longitude image (linear,\n"
               "// 16-bit).  POV-Ray's spherical map puts column 0 at +x turning towards +z\n"
               "// and the top row at +y; the lookup is per pixel (%.2f degrees).\n",
            POV_SKY_W, POV_SKY_H, 360.0 / POV_SKY_W);
        put(o, "sky_sphere {\n  pigment { image_map { png \"%s\" gamma 1.0 map_type 1 } }\n}\n\n",
            so->png_file);
    } else {
        put(o, "background { %s }\n\n", pcol(f, b->color));
    }
}

/* Inverse of a 3x3 matrix (rows); returns 0 when singular. */
static int inverse3(const double m[3][3], double inv[3][3])
{
    double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if (fabs(det) < 1e-12)
        return 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            int a = (j + 1) % 3, b = (j + 2) % 3, c = (i + 1) % 3, d = (i + 2) % 3;
            inv[i][j] = (m[a][c] * m[b][d] - m[a][d] * m[b][c]) / det;
        }
    return 1;
}

static void write_texture(pov_out *o, fmtbuf *f, const scene_solid *s)
{
    const scene_material *m = &s->material;
    put(o, "  texture {\n");
    if (m->pigment == PIGMENT_CHECKER) {
        float size = m->checker_size > 0.0f ? m->checker_size : 1.0f;
        put(o, "    pigment {\n      checker color %s, color %s\n", pcol(f, m->color1),
            pcol(f, m->color2));
        if (s->type == SOLID_PLANE || s->type == SOLID_DISC) {
            /* wisp tiles a plane in its own (u, v) coordinates (solid.c):
             * u = x, v = y when the normal is within 25 degrees of Z, else
             * the frame t1 = Z x n, t2 = n x t1; colour1 where floor(u/size)
             * + floor(v/size) is even.  POV-Ray's checker is 3-D: the matrix
             * maps pattern space (u, v, n.p) to the world and the translate
             * puts the plane in the middle of one layer of cubes, where the
             * third floor() is 0, so the phase is the same. */
            vec3 n = s->normal, t1, t2;
            if (fabsf(n.z) > 0.9f) {
                t1 = v3(1, 0, 0);
                t2 = v3(0, 1, 0);
            } else {
                t1 = v3_norm(v3_cross(v3(0, 0, 1), n));
                t2 = v3_cross(n, t1);
            }
            float h = s->type == SOLID_PLANE ? s->offset : v3_dot(n, s->center);
            /* Rows of A take a POV-Ray point to (u, v, w); POV-Ray's matrix
             * is the row-vector form of A's inverse. */
            vec3 rows[3] = {t1, t2, n};
            double A[3][3], inv[3][3];
            for (int r = 0; r < 3; r++) {
                A[r][0] = rows[r].x;
                A[r][1] = rows[r].z;
                A[r][2] = rows[r].y;
            }
            if (inverse3(A, inv)) {
                put(o, "      // wisp's tiles: pattern (u, v, n.p) as solid.c defines them\n");
                put(o, "      translate <0, 0, %s>\n      scale %s\n", num(f, h / size - 0.5),
                    num(f, size));
                put(o, "      matrix <%s, %s, %s,  %s, %s, %s,  %s, %s, %s,  0, 0, 0>\n",
                    num(f, inv[0][0]), num(f, inv[1][0]), num(f, inv[2][0]), num(f, inv[0][1]),
                    num(f, inv[1][1]), num(f, inv[2][1]), num(f, inv[0][2]), num(f, inv[1][2]),
                    num(f, inv[2][2]));
            } else {
                put(o, "      scale %s\n", num(f, size));
            }
        } else {
            /* Solids: wisp uses the same 3-D checker as POV-Ray. */
            put(o, "      scale %s\n", num(f, size));
        }
        put(o, "    }\n");
    } else {
        put(o, "    pigment { color %s }\n", pcol(f, m->color));
    }
    put(o, "    finish { ambient %s diffuse %s", num(f, m->ambient), num(f, m->diffuse));
    if (m->phong > 0.0f)
        put(o, " phong %s phong_size %s", num(f, m->phong), num(f, m->phong_size));
    put(o, " }\n  }\n");
}

/* POV-Ray blocks media behind the camera's position inside a non-hollow
 * object (P 4), so a solid that contains the camera is made hollow. */
static int camera_inside(const scene_solid *s, vec3 cam)
{
    switch (s->type) {
    case SOLID_PLANE: return v3_dot(s->normal, cam) < s->offset;
    case SOLID_SPHERE: return v3_len(v3_sub(cam, s->center)) < s->radius;
    case SOLID_BOX:
        return cam.x > s->min.x && cam.x < s->max.x && cam.y > s->min.y && cam.y < s->max.y &&
               cam.z > s->min.z && cam.z < s->max.z;
    default: return 0;
    }
}

static void write_solids(pov_out *o, fmtbuf *f, const wisp_scene *sc)
{
    for (size_t i = 0; i < sc->solid_count; i++) {
        const scene_solid *s = &sc->solids[i];
        switch (s->type) {
        case SOLID_PLANE:
            put(o, "// Solid %zu: plane, wisp normal . p = %s\nplane { %s, %s\n", i,
                num(f, s->offset), pvec(f, s->normal), num(f, s->offset));
            break;
        case SOLID_SPHERE:
            put(o, "// Solid %zu: sphere\nsphere { %s, %s\n", i, pvec(f, s->center),
                num(f, s->radius));
            break;
        case SOLID_BOX:
            put(o, "// Solid %zu: box\nbox { %s, %s\n", i, pvec(f, s->min), pvec(f, s->max));
            break;
        case SOLID_CYLINDER:
            put(o, "// Solid %zu: capped cylinder\ncylinder { %s, %s, %s\n", i, pvec(f, s->base),
                pvec(f, s->cap), num(f, s->radius));
            break;
        case SOLID_DISC:
            put(o, "// Solid %zu: disc\ndisc { %s, %s, %s\n", i, pvec(f, s->center),
                pvec(f, s->normal), num(f, s->radius));
            break;
        }
        write_texture(o, f, s);
        if (camera_inside(s, sc->camera.position))
            put(o, "  hollow // the camera is inside it; a solid one would block media\n");
        put(o, "}\n\n");
    }
}

/* A volume's transform (world = M local, xform.h) as POV-Ray's matrix, in
 * POV-Ray's axes: with P the swap of y and z (its own inverse) the map is
 * P M P, and POV-Ray's matrix <...> multiplies row vectors, so its k-th
 * triple is column k of P L P and the last is P t.  Nothing for none. */
static void put_transform(pov_out *o, const wisp_volume *v)
{
    double m[16];
    volume_get_transform(v, m);
    double id[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    if (!memcmp(m, id, sizeof m))
        return;
    static const int p[3] = {0, 2, 1};
    char t[12][32];
    for (int k = 0; k < 3; k++)
        for (int r = 0; r < 3; r++)
            fmt_double(t[3 * k + r], sizeof t[0], m[4 * p[r] + p[k]]);
    for (int r = 0; r < 3; r++)
        fmt_double(t[9 + r], sizeof t[0], m[4 * p[r] + 3]);
    put(o, "  // wisp's transform of the volume, in POV-Ray's axes\n"
           "  matrix <%s, %s, %s,  %s, %s, %s,  %s, %s, %s,  %s, %s, %s>\n",
        t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7], t[8], t[9], t[10], t[11]);
}

/* The density {} block of a volume's media: its df3, placed on the box;
 * for a blackbody emission grid (em, else NULL) through the colour map of
 * POV_EMITTER_MAP entries, the emission coefficient at each df3 value. */
static void write_density(pov_out *o, fmtbuf *f, const pov_vol_out *vo, const scene_emitter *em)
{
    const pov_volume_plan *pl = &vo->plan;
    put(o, "      density {\n        density_file df3 \"%s\" interpolate %d\n", vo->df3_file,
        vo->interpolate);
    if (em && em->kind == EMITTER_BLACKBODY) {
        put(o, "        color_map {\n");
        for (int j = 0; j < POV_EMITTER_MAP; j++) {
            double x = (double)j / (POV_EMITTER_MAP - 1);
            put(o, "          [%s %s]\n", num(f, x),
                pcol(f, emitter_radiance(em, (float)(x * vo->scale))));
        }
        put(o, "        }\n");
    }
    /* The df3 keeps wisp's axis order (x fastest, then wisp y, then z), so
     * that it reads back into wisp unchanged; POV-Ray reads its second axis
     * as its own y, which is wisp's z: the matrix swaps them back. */
    put(o, "        // the df3 is in wisp's axis order (x, y, z): swap its y and z into POV-Ray's\n"
           "        matrix <1, 0, 0,  0, 0, 1,  0, 1, 0,  0, 0, 0>\n");
    if (pl->constant) {
        /* POV-Ray's df3 cube is half-open: a ray entering through a box
         * face at the cube's far side (x, y or z = 1) takes its first sample
         * there and reads 0 (POVRAY.md 6.8).  A constant grid reads the
         * same anywhere, so its cube is made twice the box and centred on it. */
        put(o, "        scale 2 translate -0.5 // a constant: the cube overhangs the box\n");
    } else if (pl->resample_grid) {
        /* The first sample of a ray entering through a face sits on the
         * face, where E is 0 or 1 give or take rounding: the half-open cube
         * makes that a coin toss between V[0] (or the wrapped V[0]) and 0.
         * Moving the cube a millionth of the box towards -xyz settles it as
         * the half-open rule means it: near faces read V[0], far faces 0
         * (measured: POV-Ray's own render of spiral.df3 otherwise changes
         * under a 1e-6 shift).  Samples move by 1e-6 of the box. */
        put(o, "        translate -1e-6 // entering samples: near faces inside, far faces out\n");
    } else {
        /* In the box's unit cube a voxel is 1/n; the padded cube is N/n long
         * and starts (pad - 1/2) voxels below 0, putting its sample pad + i
         * at (i + 1/2)/n: voxel i's centre. */
        /* interpolate 0 reads voxel i over [i/N, (i+1)/N): a .vdb grid read
         * nearest (OpenVDB's PointSampler: the nearest centre) wants that
         * cell centred on the voxel centre, so its cube starts pad voxels
         * below 0, not (pad - 1/2). */
        double shift = pl->vdb_grid && vo->interpolate == 0 ? 0.0 : 0.5;
        double sc3[3], tr[3];
        for (int a = 0; a < 3; a++) {
            double n = (double)pl->n[a];
            sc3[a] = (double)vo->dims[a] / n;
            tr[a] = -((double)pl->pad - shift) / n;
        }
        put(o, "        scale %s\n        translate %s\n", pvec_d(f, sc3), pvec_d(f, tr));
    }
    put(o, "      }\n");
}

/* The second media of a volume with a multiple-scattering grid
 * (pov_msgrid.h): emission sigma_s J as the volume's density df3 times
 * J's df3, one media per df3. */
static void write_ms_media(pov_out *o, fmtbuf *f, const wisp_scene *sc, const scene_volume *sv,
                           const pov_vol_out *vo)
{
    const pov_ms_out *ms = &vo->ms;
    const march_pov37 *m = &sc->march.pov37;
    vec3 scattering = v3_scale(sv->optics.scattering, (float)vo->scale);
    phase_fn pov;
    phase_pov_equivalent(&sv->optics.phase, &pov);
    for (int c = 0; c < ms->channels; c++) {
        vec3 e = v3_scale(scattering, (float)ms->scale[c]);
        if (ms->channels == 3)
            e = v3(c == 0 ? e.x : 0.0f, c == 1 ? e.y : 0.0f, c == 2 ? e.z : 0.0f);
        put(o, "    // light scattered twice or more: wisp's multiple-scattering grid J (the mean\n"
               "    // radiance of the light that has scattered at least once, from the path\n"
               "    // integrator) emitted as sigma_s J, isotropic (the grid's P1 term is lost);\n"
               "    // %s value 1 stands for J = %s%s\n",
            ms->file[c], num(f, ms->scale[c]),
            ms->channels == 3 ? (c == 0 ? " (red)" : c == 1 ? " (green)" : " (blue)") : "");
        put(o, "    media {\n");
        put(o, "      method 3 intervals %d samples %d, %d aa_level %d aa_threshold %s jitter 0\n",
            m->intervals, m->samples, m->samples, m->aa_level, num(f, m->aa_threshold));
        put(o, "      emission %s\n", pcol(f, e));
        /* POV-Ray averages the phase over every media on the ray, scattering
         * or not (POVRAY.md 3.2): the same phase keeps that average */
        if (pov.kind->pov_type != 1) {
            put(o, "      scattering { %d, 0", pov.kind->pov_type);
            if (pov.kind == &phase_hg)
                put(o, " eccentricity %s", num(f, pov.p[0]));
            put(o, " } // no scattering; the volume's phase, so POV-Ray's phase average is unchanged\n");
        }
        write_density(o, f, vo, NULL);
        double sc3[3];
        for (int a = 0; a < 3; a++)
            sc3[a] = (double)ms->n[a] / (double)(ms->n[a] - 1);
        put(o, "      density { // times J: node i of N at i/(N - 1) of the box\n"
               "        density_file df3 \"%s\" interpolate 1\n"
               "        matrix <1, 0, 0,  0, 0, 1,  0, 1, 0,  0, 0, 0>\n"
               "        scale %s\n"
               "        translate -1e-6 // entering samples on a near face read node 0\n"
               "      }\n    }\n",
            ms->file[c], pvec_d(f, sc3));
    }
}

static void write_volume(pov_out *o, fmtbuf *f, const wisp_scene *sc, const scene_volume *sv,
                         const pov_vol_out *vo, const wisp_pov_options *opt)
{
    const scene_optics *op = &sv->optics;
    const pov_volume_plan *pl = &vo->plan;
    const scene_emitter *em = &sv->emitter;
    float k = (float)vo->scale;
    vec3 absorption = v3_scale(op->absorption, k);
    vec3 scattering = v3_scale(op->scattering, k);
    /* wisp's sigma_s * ambient in-scattering becomes emission. */
    vec3 emission = v3_add(v3_scale(op->emission, k), v3_mul(scattering, sc->ambient));
    /* An emission grid: colour mode emits colour x strength x value, which
     * is linear in the df3; a blackbody is not, and goes through a colour
     * map of POV_EMITTER_MAP entries (emitter_radiance at each). */
    if (em->kind == EMITTER_COLOR)
        emission = v3_scale(em->color, em->strength * k);
    else if (em->kind == EMITTER_BLACKBODY)
        emission = v3(1.0f, 1.0f, 1.0f);
    const march_pov37 *m = &sc->march.pov37;
    double ext[3];
    double lo[3];
    for (int a = 0; a < 3; a++) {
        lo[a] = decimal_of((float)pl->bmin[a]);
        ext[a] = decimal_of((float)pl->bmax[a]) - lo[a];
    }

    put(o, "// Volume \"%s\": wisp model %s, wisp bounds %s to %s.\n", sv->name,
        volume_model(sv->volume), wvec(f, v3_from_d(pl->bmin)), wvec(f, v3_from_d(pl->bmax)));
    if (pl->resample_grid)
        put(o, "// %s holds the grid's own %zux%zux%zu samples (%d-bit), read by interpolate %d\n"
               "// with sample i at i/N of the box, exactly as wisp's grid model reads them.\n",
            vo->df3_file, vo->dims[0], vo->dims[1], vo->dims[2], opt->bits, vo->interpolate);
    else if (pl->constant)
        put(o, "// %s: the volume's constant density (%zux%zux%zu, %d-bit); a constant grid\n"
               "// reads the same everywhere in the box, so it needs no padding or shift.\n",
            vo->df3_file, vo->dims[0], vo->dims[1], vo->dims[2], opt->bits);
    else if (pl->vdb_grid)
        put(o, "// %s: the .vdb grid's own %zux%zux%zu voxels plus %d background voxel on each\n"
               "// side (%zux%zux%zu, %d-bit).  Its cube is scaled and shifted half a voxel so\n"
               "// that interpolate 1's samples (i/N) land on OpenVDB's voxel centres, where\n"
               "// its trilinear blend is OpenVDB's BoxSampler's.\n",
            vo->df3_file, pl->n[0], pl->n[1], pl->n[2], pl->pad, vo->dims[0], vo->dims[1],
            vo->dims[2], opt->bits);
    else
        put(o, "// %s: the density baked at %zux%zux%zu voxel centres plus %d zero voxels on\n"
               "// each side (%zux%zux%zu, %d-bit).  Its cube is scaled and shifted half a voxel\n"
               "// so that interpolate 1's samples (i/N) land on the voxel centres.\n",
            vo->df3_file, pl->n[0], pl->n[1], pl->n[2], pl->pad, vo->dims[0], vo->dims[1],
            vo->dims[2], opt->bits);
    if (em->kind != EMITTER_NONE)
        put(o, "// The emission grid \"%s\" (fire): it emits only, %s.\n", em->grid,
            em->kind == EMITTER_COLOR
                ? "colour x strength x the grid's value"
                : "Principled Volume's blackbody of the value read as a temperature, through\n"
                  "// the colour map (the emission coefficient at each df3 value)");
    put(o, "// df3 value 1 stands for density %s (max density %s), so each coefficient\n"
           "// below is wisp's optics times %s; wisp's ambient in-scattering\n"
           "// (scattering x ambient_light) is added to the emission.\n",
        num(f, vo->scale), num(f, vo->max_density), num(f, vo->scale));
    int no_shadow = !sv->self_shadow || sv->shadow == SHADOW_NONE ||
                    sc->march.shadows == SHADOWS_NONE;
    if (!sv->self_shadow && sv->shadow != SHADOW_NONE)
        put(o, "// wisp: no self-shadowing but casts shadows; POV-Ray's no_shadow does neither.\n");
    if (sv->shadow == SHADOW_BOUNDS && !no_shadow)
        put(o, "// wisp shadows solids by the bounds here; POV-Ray shadows by the density.\n");
    put(o, "box { 0, 1\n  pigment { rgbt 1 }\n  hollow\n  interior {\n    media {\n");
    put(o, "      method 3 intervals %d samples %d, %d aa_level %d aa_threshold %s jitter 0\n",
        m->intervals, m->samples, m->samples, m->aa_level, num(f, m->aa_threshold));
    if (!v3_is_zero(absorption))
        put(o, "      absorption %s\n", pcol(f, absorption));
    if (!v3_is_zero(emission))
        put(o, "      emission %s\n", pcol(f, emission));
    if (!v3_is_zero(scattering)) {
        /* POV-Ray's own kinds go as they are; the others as POV-Ray's
         * Henyey-Greenstein with the same mean cosine (phase.h), which is
         * also what wisp's pov37 integrator renders. */
        phase_fn pov;
        phase_pov_equivalent(&op->phase, &pov);
        if (pov.kind != op->phase.kind)
            put(o, "      // wisp's \"%s\" phase (%s) has no POV-Ray equivalent: Henyey-Greenstein\n"
                   "      // with its mean cosine stands in for it\n",
                op->phase.kind->name, op->phase.kind->title);
        put(o, "      scattering { %d, %s", pov.kind->pov_type, pcol(f, scattering));
        if (pov.kind == &phase_hg)
            put(o, " eccentricity %s", num(f, pov.p[0]));
        if (op->extinction != 1.0f)
            put(o, " extinction %s", num(f, op->extinction));
        put(o, " } // %s\n", pov.kind->title);
    }
    write_density(o, f, vo, em);
    put(o, "    }\n");
    if (vo->ms.channels)
        write_ms_media(o, f, sc, sv, vo);
    put(o, "  }\n");
    if (no_shadow)
        put(o, "  no_shadow // wisp: self_shadow off or shadows off\n");
    put(o, "  // after interior{}, so the density moves with the box (POV-Ray 3.7)\n");
    put(o, "  scale %s\n  translate %s\n", pvec_d(f, ext), pvec_d(f, lo));
    put_transform(o, sv->volume);
    put(o, "}\n\n");
}

int pov_text_write(FILE *fp, const wisp_scene *sc, const char *pov_name,
                   const wisp_pov_options *opt, int w, int h, const scene_volume *vols,
                   const pov_vol_out *outs, size_t n, const pov_sky_out *sky)
{
    pov_out o = {fp, 0};
    fmtbuf f = {.i = 0};
    write_header(&o, &f, sc, pov_name, opt, w, h);
    write_camera(&o, &f, &sc->camera, w, h);
    write_lights(&o, &f, sc);
    write_background(&o, &f, sc, sky);
    write_solids(&o, &f, sc);
    for (size_t i = 0; i < n; i++)
        write_volume(&o, &f, sc, &vols[i], &outs[i], opt);
    return o.err;
}
