/* solid.c: ray intersection for plane, sphere, box, capped cylinder and disc,
 * and the POV-Ray finish. */
#include "solid.h"

#include <math.h>

#include "texture2d.h"

static int hit_plane(vec3 n, float offset, vec3 o, vec3 d, float tmin, float tmax, float *t)
{
    float dn = v3_dot(n, d);
    if (dn == 0.0f)
        return 0;
    float tt = (offset - v3_dot(n, o)) / dn;
    if (!(tt > tmin && tt < tmax))
        return 0;
    *t = tt;
    return 1;
}

static int hit_sphere(vec3 c, float r, vec3 o, vec3 d, float tmin, float tmax, float *t, vec3 *n)
{
    vec3 oc = v3_sub(o, c);
    float b = v3_dot(oc, d), cc = v3_dot(oc, oc) - r * r;
    float disc = b * b - cc;
    if (disc < 0.0f)
        return 0;
    float sq = sqrtf(disc);
    float t0 = -b - sq, t1 = -b + sq;
    float tt = t0 > tmin ? t0 : t1;
    if (!(tt > tmin && tt < tmax))
        return 0;
    *t = tt;
    *n = v3_scale(v3_add(oc, v3_scale(d, tt)), 1.0f / r);
    return 1;
}

static int hit_box(vec3 lo, vec3 hi, vec3 o, vec3 d, float tmin, float tmax, float *t, vec3 *n)
{
    float tnear = -INFINITY, tfar = INFINITY;
    int anear = 0, afar = 0;
    for (int a = 0; a < 3; a++) {
        float oa = v3_get(o, a), da = v3_get(d, a);
        float l = v3_get(lo, a), h = v3_get(hi, a);
        if (da == 0.0f) {
            if (oa < l || oa > h)
                return 0;
            continue;
        }
        float t0 = (l - oa) / da, t1 = (h - oa) / da;
        if (t0 > t1) { float s = t0; t0 = t1; t1 = s; }
        if (t0 > tnear) { tnear = t0; anear = a; }
        if (t1 < tfar) { tfar = t1; afar = a; }
    }
    if (tnear > tfar)
        return 0;
    float tt;
    int axis;
    if (tnear > tmin) { tt = tnear; axis = anear; }
    else { tt = tfar; axis = afar; }
    if (!(tt > tmin && tt < tmax))
        return 0;
    float comp[3] = {0, 0, 0};
    comp[axis] = v3_get(d, axis) > 0.0f ? -1.0f : 1.0f;
    if (tt == tfar && tnear <= tmin)
        comp[axis] = -comp[axis]; /* from inside: the exit face */
    *t = tt;
    *n = v3(comp[0], comp[1], comp[2]);
    return 1;
}

static int hit_cylinder(const scene_solid *s, vec3 o, vec3 d, float tmin, float tmax, float *t, vec3 *n)
{
    vec3 axis = v3_sub(s->cap, s->base);
    float h = v3_len(axis);
    if (!(h > 0.0f))
        return 0;
    vec3 a = v3_scale(axis, 1.0f / h);
    float r = s->radius, best = tmax;
    int found = 0;
    /* side: |(o + t d - base) x a| = r, 0 <= (p - base).a <= h */
    vec3 oc = v3_sub(o, s->base);
    vec3 dp = v3_sub(d, v3_scale(a, v3_dot(d, a))), op = v3_sub(oc, v3_scale(a, v3_dot(oc, a)));
    float qa = v3_dot(dp, dp), qb = v3_dot(op, dp), qc = v3_dot(op, op) - r * r;
    if (qa > 0.0f) {
        float disc = qb * qb - qa * qc;
        if (disc >= 0.0f) {
            float sq = sqrtf(disc);
            float roots[2] = {(-qb - sq) / qa, (-qb + sq) / qa};
            for (int k = 0; k < 2; k++) {
                float tt = roots[k];
                if (!(tt > tmin && tt < best))
                    continue;
                float z = v3_dot(v3_madd(oc, d, tt), a);
                if (z < 0.0f || z > h)
                    continue;
                best = tt;
                found = 1;
                vec3 q = v3_madd(op, dp, tt);
                *n = v3_scale(q, 1.0f / r);
            }
        }
    }
    /* caps: discs at base (normal -a) and cap (normal +a) */
    for (int k = 0; k < 2; k++) {
        vec3 c = k ? s->cap : s->base;
        vec3 cn = k ? a : v3_scale(a, -1.0f);
        float tt;
        if (hit_plane(cn, v3_dot(cn, c), o, d, tmin, best, &tt)) {
            vec3 q = v3_sub(v3_madd(o, d, tt), c);
            if (v3_dot(q, q) <= r * r) {
                best = tt;
                found = 1;
                *n = cn;
            }
        }
    }
    if (found)
        *t = best;
    return found;
}

int solid_intersect(const scene_solid *s, vec3 o, vec3 d, float tmin, float tmax, float *t,
                    vec3 *normal)
{
    vec3 n = v3(0, 0, 1);
    int hit = 0;
    switch (s->type) {
    case SOLID_PLANE:
        hit = hit_plane(s->normal, s->offset, o, d, tmin, tmax, t);
        n = s->normal;
        break;
    case SOLID_SPHERE:
        hit = hit_sphere(s->center, s->radius, o, d, tmin, tmax, t, &n);
        break;
    case SOLID_BOX:
        hit = hit_box(s->min, s->max, o, d, tmin, tmax, t, &n);
        break;
    case SOLID_CYLINDER:
        hit = hit_cylinder(s, o, d, tmin, tmax, t, &n);
        break;
    case SOLID_DISC:
        if (hit_plane(s->normal, v3_dot(s->normal, s->center), o, d, tmin, tmax, t)) {
            vec3 q = v3_sub(v3_madd(o, d, *t), s->center);
            hit = v3_dot(q, q) <= s->radius * s->radius;
        }
        n = s->normal;
        break;
    }
    if (hit) {
        /* Shade the side the ray sees, as POV-Ray does. */
        if (v3_dot(n, d) > 0.0f)
            n = v3_scale(n, -1.0f);
        *normal = n;
    }
    return hit;
}

int solids_first_hit(const scene_solid *solids, size_t n, vec3 o, vec3 d, float tmin, float tmax,
                     solid_hit *hit)
{
    int found = 0;
    for (size_t i = 0; i < n; i++) {
        float t;
        vec3 nn;
        if (solid_intersect(&solids[i], o, d, tmin, tmax, &t, &nn)) {
            tmax = t;
            hit->t = t;
            hit->normal = nn;
            hit->index = i;
            found = 1;
        }
    }
    return found;
}

int solids_occlude(const scene_solid *solids, size_t n, vec3 o, vec3 d, float tmin, float tmax)
{
    for (size_t i = 0; i < n; i++) {
        float t;
        vec3 nn;
        if (solid_intersect(&solids[i], o, d, tmin, tmax, &t, &nn))
            return 1;
    }
    return 0;
}

vec3 solid_pigment(const scene_solid *s, vec3 p, vec3 n)
{
    const scene_material *m = &s->material;
    if (m->pigment != PIGMENT_CHECKER)
        return m->color;
    float size = m->checker_size > 0.0f ? m->checker_size : 1.0f;
    if (s->type == SOLID_PLANE || s->type == SOLID_DISC) {
        vec3 sn = s->normal;
        float u, v;
        if (fabsf(sn.z) > 0.9f) {
            u = p.x;
            v = p.y;
        } else {
            vec3 t1 = v3_norm(v3_cross(v3(0, 0, 1), sn)), t2 = v3_cross(sn, t1);
            u = v3_dot(p, t1);
            v = v3_dot(p, t2);
        }
        return texture_checker(u / size, v / size, 1.0f, m->color1, m->color2);
    }
    /* POV-Ray's 3D checker, sampled a hair inside the surface so that faces
     * lying on tile boundaries do not flicker. */
    vec3 q = v3_madd(p, n, -1e-4f * size);
    vec3 c = texture_checker(q.x / size, q.y / size, 1.0f, m->color1, m->color2);
    /* the layer's parity in double, as texture2d_checker takes its own: the
     * same answer as an integer cast wherever one is defined, and even (no
     * swap) for an infinite or NaN hit point, which the cast is not */
    double layer = floor((double)(q.z / size));
    if (isfinite(layer) && floor(layer * 0.5) != layer * 0.5)
        c = texture_checker(q.x / size + 1.0f, q.y / size, 1.0f, m->color1, m->color2);
    return c;
}

vec3 solid_shade(const scene_solid *s, vec3 p, vec3 n, vec3 view, vec3 ambient_light,
                 const vec3 *to_light, const vec3 *light, size_t light_count)
{
    const scene_material *m = &s->material;
    vec3 pig = solid_pigment(s, p, n);
    vec3 c = v3_scale(v3_mul(pig, ambient_light), m->ambient);
    vec3 r = v3_madd(view, n, -2.0f * v3_dot(view, n)); /* reflected view ray */
    for (size_t l = 0; l < light_count; l++) {
        float ndl = v3_dot(n, to_light[l]);
        if (ndl <= 0.0f)
            continue;
        c = v3_add(c, v3_scale(v3_mul(pig, light[l]), m->diffuse * ndl));
        if (m->phong > 0.0f) {
            float rl = v3_dot(r, to_light[l]);
            if (rl > 0.0f)
                c = v3_add(c, v3_scale(light[l], m->phong * powf(rl, m->phong_size)));
        }
    }
    return c;
}
