/* xform.c: affine transforms (xform.h): validation, inverse, composition
 * from translate, rotate and scale, and the world box of a placed box. */
#include "xform.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void xform_identity_matrix(double m[16])
{
    memset(m, 0, 16 * sizeof *m);
    m[0] = m[5] = m[10] = m[15] = 1.0;
}

/* c = a b, both row-major 4x4 */
static void mul4(const double a[16], const double b[16], double c[16])
{
    double r[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++)
                s += a[4 * i + k] * b[4 * k + j];
            r[4 * i + j] = s;
        }
    memcpy(c, r, sizeof r);
}

void xform_compose(const double t[3], const double r_deg[3], const double s[3], double m[16])
{
    xform_identity_matrix(m);
    if (s) {
        m[0] = s[0];
        m[5] = s[1];
        m[10] = s[2];
    }
    if (r_deg) {
        /* R = Rz Ry Rx applied to S: x first */
        for (int axis = 0; axis < 3; axis++) {
            double a = r_deg[axis] * (3.14159265358979323846 / 180.0);
            double c = cos(a), sn = sin(a), rm[16];
            xform_identity_matrix(rm);
            int i = (axis + 1) % 3, j = (axis + 2) % 3; /* the plane turned: (y,z), (z,x), (x,y) */
            rm[4 * i + i] = c;
            rm[4 * i + j] = -sn;
            rm[4 * j + i] = sn;
            rm[4 * j + j] = c;
            mul4(rm, m, m);
        }
    }
    if (t) {
        m[3] += t[0];
        m[7] += t[1];
        m[11] += t[2];
    }
}

int xform_from_matrix(xform *x, const double m[16], char *err, size_t errlen)
{
    for (int i = 0; i < 16; i++)
        if (!isfinite(m[i]) || fabs(m[i]) > 1e30) {
            snprintf(err, errlen, "entry %d (row %d, column %d) is %g; entries must be finite", i,
                     i / 4, i % 4, m[i]);
            return 0;
        }
    if (m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0) {
        snprintf(err, errlen,
                 "the last row is [%g, %g, %g, %g], not [0, 0, 0, 1]: only affine transforms "
                 "are supported (not projective or frustum ones)",
                 m[12], m[13], m[14], m[15]);
        return 0;
    }
    /* the linear part's determinant and inverse by cofactors */
    const double a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9],
                 k = m[10];
    const double A = e * k - f * h, B = -(d * k - f * g), C = d * h - e * g;
    const double det = a * A + b * B + c * C;
    double cl[3];
    for (int j = 0; j < 3; j++)
        cl[j] = sqrt(m[j] * m[j] + m[4 + j] * m[4 + j] + m[8 + j] * m[8 + j]);
    if (!(fabs(det) > 1e-12 * cl[0] * cl[1] * cl[2]) || !(fabs(det) > 1e-300)) {
        snprintf(err, errlen,
                 "the matrix is singular (determinant %g): a scale of 0 or axes that coincide "
                 "flatten the volume",
                 det);
        return 0;
    }
    double inv[16];
    const double id = 1.0 / det;
    inv[0] = A * id;
    inv[1] = -(b * k - c * h) * id;
    inv[2] = (b * f - c * e) * id;
    inv[4] = B * id;
    inv[5] = (a * k - c * g) * id;
    inv[6] = -(a * f - c * d) * id;
    inv[8] = C * id;
    inv[9] = -(a * h - b * g) * id;
    inv[10] = (a * e - b * d) * id;
    for (int i = 0; i < 3; i++)
        inv[4 * i + 3] = -(inv[4 * i] * m[3] + inv[4 * i + 1] * m[7] + inv[4 * i + 2] * m[11]);
    inv[12] = inv[13] = inv[14] = 0.0;
    inv[15] = 1.0;
    double id4[16];
    xform_identity_matrix(id4);
    memset(x, 0, sizeof *x);
    x->active = memcmp(m, id4, sizeof id4) != 0;
    for (int i = 0; i < 16; i++) {
        x->m[i] = x->active ? m[i] : id4[i];
        x->inv[i] = x->active ? inv[i] : id4[i];
    }
    for (int i = 0; i < 12; i++) {
        x->f[i] = (float)x->m[i];
        x->fi[i] = (float)x->inv[i];
    }
    return 1;
}

aabb xform_world_box(const xform *x, aabb b)
{
    if (!x->active)
        return b;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int c = 0; c < 8; c++) {
        double p[3] = {c & 1 ? b.max.x : b.min.x, c & 2 ? b.max.y : b.min.y,
                       c & 4 ? b.max.z : b.min.z};
        for (int r = 0; r < 3; r++) {
            double w = x->m[4 * r] * p[0] + x->m[4 * r + 1] * p[1] + x->m[4 * r + 2] * p[2] +
                       x->m[4 * r + 3];
            lo[r] = fmin(lo[r], w);
            hi[r] = fmax(hi[r], w);
        }
    }
    aabb w;
    w.min = v3(nextafterf((float)lo[0], -INFINITY), nextafterf((float)lo[1], -INFINITY),
               nextafterf((float)lo[2], -INFINITY));
    w.max = v3(nextafterf((float)hi[0], INFINITY), nextafterf((float)hi[1], INFINITY),
               nextafterf((float)hi[2], INFINITY));
    return w;
}
