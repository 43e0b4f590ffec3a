/* cloud_types.c: the cloud-shape generator.  Each type lays out axis-aligned
 * ellipsoids and spheres in the envelope size = (w, d, h) from a PCG32
 * stream keyed by the type and the seed, so a seed changes the layout (how
 * many towers, where, how tall; where the rolls break; which cells are
 * missing), not only its scale.
 *
 * Layouts (W = w/2, D = d/2 half widths, H = h; the base plane is z = 0):
 * - cumulus (humilis, mediocris, congestus): a base slab (an ellipsoid
 *   centred on the base plane, 0.3-0.6 H high) under 3-6 towers at
 *   random points of the inner disc; each tower is a stack of puffs from
 *   the base to its own top (the first tower reaches H, the others a random
 *   fraction), narrowing upwards; small bubbles on the towers' upper sides
 *   give the cauliflower outline.  The types differ in envelope, tower
 *   width and how tall the secondary towers grow.
 * - cumulonimbus: a tower of towers about 0.4 of the width across up to
 *   0.84 H, and an anvil of 5-8 flat ellipsoids between 0.8 H and H spread
 *   downwind (+x) to the full width.
 * - stratocumulus: parallel rolls along a random horizontal direction,
 *   2.6 H apart, each a chain of puffs of radius 0.8 H every 0.8 H, 1 in 5 missing
 *   (the gaps), clipped to the footprint ellipse.
 * - altocumulus: a jittered grid of small cells 2.5 H apart, 1 in 7
 *   missing, each an ellipsoid 0.35-0.5 of the spacing across.
 * Every type's lowest primitives reach below z = 0, where the cloud model's
 * base cut makes the bottom flat. */
#include <string.h>

#include "cloud_types.h"
#include "rng.h"

enum { CT_HUMILIS, CT_MEDIOCRIS, CT_CONGESTUS, CT_STRATOCUMULUS, CT_ALTOCUMULUS, CT_CUMULONIMBUS, CT_COUNT };

static const cloud_type_desc types[CT_COUNT] = {
    [CT_HUMILIS] = {"cumulus_humilis", "fair-weather cumulus: flat and wide, a few low towers",
                    {1200.0, 1200.0, 400.0}, 0.6},
    [CT_MEDIOCRIS] = {"cumulus_mediocris", "cumulus about as tall as it is wide",
                      {1200.0, 1200.0, 900.0}, 0.35},
    [CT_CONGESTUS] = {"cumulus_congestus", "towering cumulus, taller than wide",
                      {2500.0, 2500.0, 3500.0}, 0.15},
    [CT_STRATOCUMULUS] = {"stratocumulus", "a low sheet of parallel rolls with gaps between them",
                          {6000.0, 6000.0, 400.0}, 0.5},
    [CT_ALTOCUMULUS] = {"altocumulus", "a field of small cells in a thin layer",
                        {3000.0, 3000.0, 250.0}, 0.5},
    [CT_CUMULONIMBUS] = {"cumulonimbus", "a thunderstorm tower with a flat anvil spreading downwind",
                         {12000.0, 12000.0, 10000.0}, 0.1},
};

size_t cloud_type_count(void) { return CT_COUNT; }

const cloud_type_desc *cloud_type_at(size_t i) { return i < CT_COUNT ? &types[i] : NULL; }

int cloud_type_find(const char *name)
{
    if (!name)
        return -1;
    for (size_t i = 0; i < CT_COUNT; i++)
        if (strcmp(types[i].name, name) == 0)
            return (int)i;
    return -1;
}

/* Lattice sites a generator visits at most.  The layered types walk a
 * lattice over the cloud's extent in float steps; a size far beyond a
 * cloud's (1e30 m across, 0.5 m tall: about 10^60 sites, and steps that no
 * longer move the float) would never finish.  A cloud of sensible size
 * visits a few hundred sites (the primitives are capped at
 * CLOUD_TYPE_PRIMS_MAX anyway), so this bound changes no real shape. */
#define CLOUD_TYPE_SITES_MAX 65536

typedef struct gen {
    rng_stream r;
    wisp_primitive *out;
    size_t cap, n;
    size_t sites; /* lattice sites visited (CLOUD_TYPE_SITES_MAX) */
    double c[3];
} gen;

/* Whether a layered generator may visit one more lattice site. */
static int gen_site(gen *g) { return g->sites++ < CLOUD_TYPE_SITES_MAX; }

static double u01(gen *g) { return (double)rng_01(&g->r); }
static double urange(gen *g, double lo, double hi) { return lo + (hi - lo) * u01(g); }

static void add_ellipsoid(gen *g, double x, double y, double z, double rx, double ry, double rz)
{
    if (g->n >= CLOUD_TYPE_PRIMS_MAX)
        return;
    if (g->n < g->cap) {
        wisp_primitive *p = &g->out[g->n];
        memset(p, 0, sizeof *p);
        p->size = sizeof *p;
        p->type = WISP_PRIM_ELLIPSOID;
        p->center[0] = g->c[0] + x;
        p->center[1] = g->c[1] + y;
        p->center[2] = g->c[2] + z;
        p->radii[0] = rx;
        p->radii[1] = ry;
        p->radii[2] = rz;
        p->radius = rx;
        p->strength = 1.0;
    }
    g->n++;
}

/* A uniform point of the unit disc (rejection: no trigonometry). */
static void disc(gen *g, double *x, double *y)
{
    do {
        *x = 2.0 * u01(g) - 1.0;
        *y = 2.0 * u01(g) - 1.0;
    } while (*x * *x + *y * *y > 1.0);
}

/* Tower shapes of the cumulus types. */
typedef struct cumulus_kind {
    int towers_min, towers_max;
    double spread;    /* tower feet within this fraction of the half widths */
    double radius;    /* tower radius at the base, fraction of min(W, D) */
    double top_min;   /* secondary towers reach [top_min, 1) of H */
    double taper;     /* the radius shrinks by this fraction from base to top */
    double slab;      /* base slab half widths, fraction of (W, D) */
    double slab_z;    /* base slab half height, fraction of H */
} cumulus_kind;

static void gen_cumulus(gen *g, const cumulus_kind *k, double W, double D, double H)
{
    const double R = W < D ? W : D;
    /* The slab straddles the base so that noise displacing the lookup by
     * up to ~0.6 billow does not reach its underside. */
    const double sx = urange(g, -0.08, 0.08) * W, sy = urange(g, -0.08, 0.08) * D;
    add_ellipsoid(g, sx, sy, 0.0, k->slab * W * urange(g, 0.8, 1.0), k->slab * D * urange(g, 0.8, 1.0),
                  k->slab_z * H * urange(g, 0.85, 1.1));
    int nt = k->towers_min + (int)(u01(g) * (double)(k->towers_max - k->towers_min + 1));
    if (nt > k->towers_max)
        nt = k->towers_max;
    for (int t = 0; t < nt; t++) {
        double fx, fy;
        disc(g, &fx, &fy);
        if (t == 0) { /* the main tower stands near the middle */
            fx *= 0.6;
            fy *= 0.6;
        }
        const double tx = fx * k->spread * W, ty = fy * k->spread * D;
        const double top = t == 0 ? H : H * urange(g, k->top_min, 1.0);
        const double r0 = k->radius * R * urange(g, 0.8, 1.15);
        /* Puffs from the base up: vertical radius at most the horizontal
         * one and at most 0.45 of the tower (flat clouds get flat puffs). */
        double z = 0.0;
        for (int j = 0; j < 24 && z < top; j++) {
            double f = z / H;
            double r = r0 * (1.0 - k->taper * f);
            double rz = r < 0.45 * top ? r : 0.45 * top;
            double cz = j == 0 ? 0.0 : z + 0.6 * rz; /* the lowest puff straddles the base */
            const int last = cz + rz >= top; /* this puff reaches the tower's top */
            if (last)
                cz = top - rz;
            double jx = urange(g, -0.12, 0.12) * r, jy = urange(g, -0.12, 0.12) * r;
            add_ellipsoid(g, tx + jx, ty + jy, cz, r, r * urange(g, 0.85, 1.1), rz);
            /* bubbles on the upper side */
            int nb = 1 + (int)(u01(g) * 2.0);
            for (int b = 0; b < nb; b++) {
                double bx, by;
                disc(g, &bx, &by);
                double br = r * urange(g, 0.3, 0.5);
                double bz = cz + rz * urange(g, 0.1, 0.6);
                if (bz + br > top)
                    bz = top - br;
                add_ellipsoid(g, tx + jx + bx * 0.75 * r, ty + jy + by * 0.75 * r, bz, br, br, br);
            }
            if (last)
                break;
            z = cz + 0.7 * rz;
        }
    }
}

static void gen_cumulonimbus(gen *g, double W, double D, double H)
{
    static const cumulus_kind tower = {2, 5, 0.25, 0.3, 0.8, 0.1, 0.5, 0.3};
    gen_cumulus(g, &tower, W, D, 0.84 * H);
    /* where the anvil's mass sits downwind and across, for the whole anvil */
    const double ax = W * urange(g, 0.0, 0.3), ay = D * urange(g, -0.2, 0.2);
    int na = 5 + (int)(u01(g) * 4.0);
    if (na > 8)
        na = 8;
    for (int i = 0; i < na; i++) {
        double rz = H * urange(g, 0.05, 0.08);
        double cz = H * urange(g, 0.86, 0.93);
        if (cz + rz > H)
            cz = H - rz;
        double cx = ax + W * urange(g, -0.15, 0.2), cy = ay + D * urange(g, -0.25, 0.25);
        double rx = W * urange(g, 0.6, 0.95), ry = D * urange(g, 0.35, 0.7);
        if (cx + rx > 1.2 * W) /* the anvil may overhang the envelope a little downwind */
            rx = 1.2 * W - cx;
        add_ellipsoid(g, cx, cy, cz, rx, ry, rz);
    }
    /* the anvil's root: where the tower spreads into it */
    add_ellipsoid(g, 0.1 * W, 0.0, 0.8 * H, 0.35 * W, 0.3 * D, 0.08 * H);
}

static double sqrt_newton(double x)
{
    /* sqrt without libm: Newton's iteration from a bracketing start. */
    if (!(x > 0.0))
        return 0.0;
    double s = x > 1.0 ? x : 1.0;
    for (int i = 0; i < 80; i++) {
        double n = 0.5 * (s + x / s);
        if (n >= s)
            break;
        s = n;
    }
    return s;
}

static void gen_stratocumulus(gen *g, double W, double D, double H)
{
    double ax, ay, len;
    do {
        disc(g, &ax, &ay);
        len = sqrt_newton(ax * ax + ay * ay);
    } while (len < 0.2);
    ax /= len;
    ay /= len;
    const double nx = -ay, ny = ax; /* across the rolls */
    const double spacing = 2.6 * H, step = 0.8 * H;
    const double L = W > D ? W : D;
    const double phase = u01(g) * spacing;
    for (double o = -L - phase; o <= L && gen_site(g); o += spacing * urange(g, 0.9, 1.1)) {
        double wobble = urange(g, -0.2, 0.2) * H;
        for (double s = -L; s <= L && gen_site(g); s += step) {
            double x = o * nx + s * ax, y = o * ny + s * ay;
            x += wobble * nx;
            y += wobble * ny;
            double ex = x / W, ey = y / D;
            double keep = u01(g);
            if (ex * ex + ey * ey > 0.85 || keep < 0.2)
                continue;
            double r = 0.8 * H * urange(g, 0.8, 1.15);
            double rz = 0.75 * H * urange(g, 0.9, 1.1);
            double cz = 0.15 * H;
            if (cz + rz > H)
                cz = H - rz;
            add_ellipsoid(g, x, y, cz, r, r, rz);
        }
    }
}

static void gen_altocumulus(gen *g, double W, double D, double H)
{
    const double s = 2.5 * H;
    const double ox = u01(g) * s, oy = u01(g) * s;
    for (double y = -D - oy; y <= D && gen_site(g); y += s)
        for (double x = -W - ox; x <= W && gen_site(g); x += s) {
            double cx = x + urange(g, -0.3, 0.3) * s, cy = y + urange(g, -0.3, 0.3) * s;
            double ex = cx / W, ey = cy / D;
            double keep = u01(g);
            if (ex * ex + ey * ey > 0.85 || keep < 0.15)
                continue;
            double rx = s * urange(g, 0.35, 0.5), ry = s * urange(g, 0.35, 0.5);
            double rz = 0.75 * H * urange(g, 0.9, 1.1);
            double cz = 0.15 * H;
            if (cz + rz > H)
                cz = H - rz;
            add_ellipsoid(g, cx, cy, cz, rx, ry, rz);
        }
}

void cloud_type_generate(size_t type, uint32_t seed, const double size[3], const double center[3],
                         wisp_primitive *out, size_t cap, size_t *count)
{
    static const cumulus_kind humilis = {3, 6, 0.55, 0.4, 0.5, 0.2, 0.95, 0.45};
    static const cumulus_kind mediocris = {2, 6, 0.5, 0.38, 0.45, 0.3, 0.95, 0.4};
    static const cumulus_kind congestus = {4, 6, 0.4, 0.5, 0.45, 0.3, 0.95, 0.3};
    gen g;
    g.r = rng_stream_at((uint32_t)type, 0x636c6f75u, 0u, 0x7479706bu, seed);
    g.out = out;
    g.cap = out ? cap : 0;
    g.n = 0;
    g.sites = 0;
    for (int a = 0; a < 3; a++)
        g.c[a] = center ? center[a] : 0.0;
    const double W = 0.5 * size[0], D = 0.5 * size[1], H = size[2];
    switch (type) {
    case CT_HUMILIS: gen_cumulus(&g, &humilis, W, D, H); break;
    case CT_MEDIOCRIS: gen_cumulus(&g, &mediocris, W, D, H); break;
    case CT_CONGESTUS: gen_cumulus(&g, &congestus, W, D, H); break;
    case CT_STRATOCUMULUS: gen_stratocumulus(&g, W, D, H); break;
    case CT_ALTOCUMULUS: gen_altocumulus(&g, W, D, H); break;
    case CT_CUMULONIMBUS: gen_cumulonimbus(&g, W, D, H); break;
    default: break;
    }
    *count = g.n > CLOUD_TYPE_PRIMS_MAX ? CLOUD_TYPE_PRIMS_MAX : g.n;
}

/* The noise scaled to the cloud (docs/models.md): about the default
 * cloud's billows at the billow size b = billow h, and an optical depth
 * near 30 per billow whatever the cloud's size. */
void cloud_type_params(size_t type, const double size[3], cloud_type_look *out)
{
    const double b = types[type].billow * size[2];
    out->billow_size = b;
    out->frequency = 2.0 / b;
    out->displacement = 0.3 * b;
    out->density = 30.0 / b;
}

double cloud_type_base(double base_z, double min_z, double max_z)
{
    double f = (base_z - min_z) / (max_z - min_z);
    return f > 0.0 && f < 1.0 ? f : 0.0;
}
