/* scene_build_solid.c: a solid and its finish from one descriptor
 * (wisp.h's wisp_solid_desc, docs/scene-format.md's "solids"), checked
 * with the ranges the scene file reader checks (scene_keys.h), for
 * wisp_scene_add_solid and for each of the reader's solids alike. */
#include "scene_build.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scene_keys.h"
#include "struct_size.h"

static void put3(double d[3], vec3 v)
{
    d[0] = v.x;
    d[1] = v.y;
    d[2] = v.z;
}

void scene_build_solid_default(wisp_solid_desc *d)
{
    scene_material m;
    scene_material_default(&m);
    memset(d, 0, sizeof *d);
    d->size = sizeof *d;
    d->type = WISP_SOLID_PLANE;
    put3(d->normal, v3(0, 0, 1));
    d->radius = 1;
    put3(d->min, v3(-1, -1, -1));
    put3(d->max, v3(1, 1, 1));
    put3(d->cap, v3(0, 0, 1));
    d->checker = m.pigment == PIGMENT_CHECKER;
    put3(d->color, m.color);
    put3(d->color1, m.color1);
    put3(d->color2, m.color2);
    d->checker_size = m.checker_size;
    d->ambient = m.ambient;
    d->diffuse = m.diffuse;
    d->phong = m.phong;
    d->phong_size = m.phong_size;
}

/* A direction: not the zero vector, normalised in double and then rounded,
 * as the reader always has. */
static wisp_status unit(const scene_site *site, const char *field, const double d[3], vec3 *out)
{
    wisp_status st = site_vec(site, field, d);
    if (st)
        return st;
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(len > 1e-12))
        return site_fail(site, field, "is the zero vector; a direction needs a length");
    *out = v3((float)(d[0] / len), (float)(d[1] / len), (float)(d[2] / len));
    return WISP_STATUS_OK;
}

static wisp_status point(const scene_site *site, const char *field, const double d[3], vec3 *out)
{
    wisp_status st = site_vec(site, field, d);
    if (!st)
        *out = v3_from_d(d);
    return st;
}

static wisp_status material(const scene_site *site, const wisp_solid_desc *d, scene_material *m)
{
    wisp_status st;
    scene_material_default(m);
    if (d->checker != 0 && d->checker != 1)
        return site_fail(site, "checker", "%d is not 0 (a colour) or 1 (a checker)", d->checker);
    if ((st = site_color(site, "color", d->color)) || (st = site_color(site, "color1", d->color1)) ||
        (st = site_color(site, "color2", d->color2)) ||
        (st = site_range(site, "checker_size", d->checker_size, scene_key_checker_size)) ||
        (st = site_range(site, "ambient", d->ambient, scene_key_finish)) ||
        (st = site_range(site, "diffuse", d->diffuse, scene_key_finish)) ||
        (st = site_range(site, "phong", d->phong, scene_key_finish)) ||
        (st = site_range(site, "phong_size", d->phong_size, scene_key_phong_size)))
        return st;
    m->pigment = d->checker ? PIGMENT_CHECKER : PIGMENT_COLOR;
    m->color = v3_from_d(d->color);
    m->color1 = v3_from_d(d->color1);
    m->color2 = v3_from_d(d->color2);
    m->checker_size = (float)d->checker_size;
    m->ambient = (float)d->ambient;
    m->diffuse = (float)d->diffuse;
    m->phong = (float)d->phong;
    m->phong_size = (float)d->phong_size;
    return WISP_STATUS_OK;
}

wisp_status scene_add_solid(const scene_site *site, wisp_scene *s, const wisp_solid_desc *d)
{
    if (d->type < WISP_SOLID_PLANE || d->type > WISP_SOLID_DISC)
        return site_fail(site, "type", "%d is not plane (0), sphere (1), box (2), cylinder (3) or "
                                       "disc (4)", d->type);
    scene_solid o;
    memset(&o, 0, sizeof o);
    o.type = (solid_type)d->type;
    o.normal = v3(0, 0, 1);
    o.radius = 1.0f;
    o.min = v3(-1, -1, -1);
    o.max = v3(1, 1, 1);
    o.cap = v3(0, 0, 1);
    wisp_status st = WISP_STATUS_OK;
    switch (o.type) {
    case SOLID_PLANE:
        if (!(st = unit(site, "normal", d->normal, &o.normal)) &&
            !(st = site_range(site, "offset", d->offset, scene_key_solid_offset)))
            o.offset = (float)d->offset;
        break;
    case SOLID_SPHERE:
        if (!(st = point(site, "center", d->center, &o.center)) &&
            !(st = site_range(site, "radius", d->radius, scene_key_solid_radius)))
            o.radius = (float)d->radius;
        break;
    case SOLID_BOX:
        if ((st = point(site, "min", d->min, &o.min)) || (st = point(site, "max", d->max, &o.max)))
            break;
        /* compared as the renderer holds them, in float */
        for (int a = 0; a < 3; a++)
            if (!(v3_get(o.min, a) < v3_get(o.max, a)))
                return site_fail(site, "max", "[%g, %g, %g] is not above min [%g, %g, %g] on %c",
                                 o.max.x, o.max.y, o.max.z, o.min.x, o.min.y, o.min.z, "xyz"[a]);
        break;
    case SOLID_CYLINDER:
        if ((st = point(site, "base", d->base, &o.base)) || (st = point(site, "cap", d->cap, &o.cap)) ||
            (st = site_range(site, "radius", d->radius, scene_key_solid_radius)))
            break;
        o.radius = (float)d->radius;
        if (!(v3_len(v3_sub(o.cap, o.base)) > 0))
            return site_fail(site, "cap", "is the same point as base; a cylinder needs a length");
        break;
    case SOLID_DISC:
        if (!(st = point(site, "center", d->center, &o.center)) &&
            !(st = unit(site, "normal", d->normal, &o.normal)) &&
            !(st = site_range(site, "radius", d->radius, scene_key_solid_radius)))
            o.radius = (float)d->radius;
        break;
    }
    if (st || (st = material(site, d, &o.material)))
        return st;
    scene_solid *ss = realloc(s->solids, (s->solid_count + 1) * sizeof *ss);
    if (!ss)
        return wisp_fail(s->ctx, WISP_STATUS_OUT_OF_MEMORY, "%s: out of memory", site->where);
    s->solids = ss;
    ss[s->solid_count++] = o;
    return WISP_STATUS_OK;
}

wisp_status scene_build_add_solid(wisp_scene *s, const wisp_solid_desc *solid)
{
    static const char *call = "wisp_scene_add_solid";
    wisp_status st = scene_build_check(s, call);
    if (st)
        return st;
    if (!solid)
        return wisp_fail(s->ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: solid is NULL", call);
    wisp_solid_desc d;
    scene_build_solid_default(&d);
    if ((st = struct_size_read(s->ctx, "wisp_solid_desc", &d, sizeof d, solid, sizeof d)))
        return st;
    scene_site site = scene_site_call(s->ctx, call);
    return scene_add_solid(&site, s, &d);
}
