/* scene_site.c: the two ways a shared scene check names what is wrong
 * (scene_site.h): the builder call and the field, or the scene file and
 * the JSON path. */
#include "scene_site.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "context.h"

static wisp_status site_vfail(const scene_site *site, const char *field, const char *fmt, va_list ap)
    __attribute__((format(printf, 3, 0)));

static wisp_status site_vfail(const scene_site *site, const char *field, const char *fmt, va_list ap)
{
    char msg[WISP_ERROR_MAX];
    vsnprintf(msg, sizeof msg, fmt, ap);
    int named = field && *field;
    if (site->r) {
        char p[JR_PATH_MAX];
        if (named)
            jr_path_key(p, site->where, field);
        else
            snprintf(p, sizeof p, "%s", site->where);
        return jr_fail(site->r, WISP_STATUS_INVALID_ARGUMENT, p, "%s", msg);
    }
    return wisp_fail(site->ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: %s%s%s", site->where,
                     named ? field : "", named ? ": " : "", msg);
}

wisp_status site_fail(const scene_site *site, const char *field, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    wisp_status st = site_vfail(site, field, fmt, ap);
    va_end(ap);
    return st;
}

wisp_status site_range(const scene_site *site, const char *field, double v, jr_range rg)
{
    char why[256];
    if (!isfinite(v))
        return site_fail(site, field, "is not a finite number");
    if (jr_range_why(v, rg, why, sizeof why))
        return site_fail(site, field, "%s", why);
    return WISP_STATUS_OK;
}

wisp_status site_int(const scene_site *site, const char *field, double v, double lo, double hi)
{
    char a[32];
    if (isfinite(v) && v != floor(v))
        return site_fail(site, field, "%s is not a whole number", jr_fmt_num(v, a));
    return site_range(site, field, v, (jr_range){lo, hi, 0, 0, NULL});
}

wisp_status site_vec(const scene_site *site, const char *field, const double v[3])
{
    for (int a = 0; a < 3; a++)
        if (!isfinite(v[a]) || fabs(v[a]) > JR_NUM_MAX) {
            char f[JR_PATH_MAX];
            snprintf(f, sizeof f, "%s[%d]", field, a);
            if (!isfinite(v[a]))
                return site_fail(site, f, "is not a finite number");
            return site_fail(site, f, "%g is too large (the limit is 1e30)", v[a]);
        }
    return WISP_STATUS_OK;
}

wisp_status site_color(const scene_site *site, const char *field, const double c[3])
{
    wisp_status st = site_vec(site, field, c);
    for (int a = 0; !st && a < 3; a++)
        if (c[a] < 0) {
            char f[JR_PATH_MAX], n[32];
            snprintf(f, sizeof f, "%s[%d]", field, a);
            st = site_fail(site, f, "%s is negative; colours must be >= 0", jr_fmt_num(c[a], n));
        }
    return st;
}
