/* brick.c: wisp brick files, one slab of a bake's grid, and their merge
 * into the whole grid (docs/scale-out.md).  A bake split K of N writes
 * brick K: the voxels of z layers [z0, z1) = [floor((K-1) nz / N),
 * floor(K nz / N)), which are exactly the values the whole bake computes
 * there (bake.c computes every voxel from its indices alone), so the merge
 * gives the grid of a single bake bit for bit.
 *
 * Layout, every number little-endian:
 *   0   8  magic "WISPBRK1"
 *   8   8  source: the caller's fingerprint of what was baked
 *  16   4  index K (1..N)         20   4  count N (1..nz)
 *  24  24  dims nx, ny, nz (u64)  48  16  z0, z1 (u64)
 *  64   8  time (f64)             72  48  bounds min[3], max[3] (f64)
 * 120  64  volume name (NUL-padded)   184  32  model name (NUL-padded)
 * 216   8  FNV-1a 64 of the data bytes
 * 224      nx ny (z1 - z0) floats (IEEE 754 binary32), x fastest.
 * A reader accepts a file only when every field is in range, the z range
 * is the one K of N gives, the size is exactly header + data and the data
 * hash matches: a truncated or damaged brick never merges. */
#define _POSIX_C_SOURCE 200809L
#include "brick.h"
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "atomic_file.h"
#include "context.h"
#include "grid.h"

#define BRICK_HEADER 224u
static const char brick_magic[8] = {'W', 'I', 'S', 'P', 'B', 'R', 'K', '1'};

wisp_status brick_range(wisp_context *ctx, size_t nz, int index, int count, size_t *z0,
                        size_t *z1)
{
    if (!z0 || !z1)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "brick range: z0 or z1 is NULL");
    if (count < 1 || (size_t)count > nz)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "brick %d/%d: a grid of %zu z layers splits into 1 to %zu bricks", index,
                         count, nz, nz);
    if (index < 1 || index > count)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                         "brick %d/%d: the brick number must be 1 to %d", index, count, count);
    *z0 = (size_t)(index - 1) * nz / (size_t)count;
    *z1 = (size_t)index * nz / (size_t)count;
    return WISP_STATUS_OK;
}

static uint64_t fnv1a(uint64_t h, const unsigned char *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}
#define FNV_OFFSET 0xcbf29ce484222325ull

static void put_u64(unsigned char *p, uint64_t v)
{
    for (int i = 0; i < 8; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}
static void put_u32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}
static void put_f64(unsigned char *p, double d)
{
    uint64_t v;
    memcpy(&v, &d, 8);
    put_u64(p, v);
}
static uint64_t get_u64(const unsigned char *p)
{
    uint64_t v = 0;
    for (int i = 7; i >= 0; i--)
        v = v << 8 | p[i];
    return v;
}
static uint32_t get_u32(const unsigned char *p)
{
    uint32_t v = 0;
    for (int i = 3; i >= 0; i--)
        v = v << 8 | p[i];
    return v;
}
static double get_f64(const unsigned char *p)
{
    uint64_t v = get_u64(p);
    double d;
    memcpy(&d, &v, 8);
    return d;
}

/* The data as little-endian bytes (a copy only on a big-endian host). */
static void floats_to_le(const float *src, unsigned char *dst, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint32_t v;
        memcpy(&v, &src[i], 4);
        put_u32(dst + 4 * i, v);
    }
}

/* Checks the fields of an info that any brick must satisfy; `what` names
 * the file in the message. */
static wisp_status check_info(wisp_context *ctx, const char *what, const wisp_brick_info *b)
{
    if (b->dims[0] == 0 || b->dims[1] == 0 || b->dims[2] == 0)
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: brick of a %zu x %zu x %zu grid: every axis needs a voxel",
                         what, b->dims[0], b->dims[1], b->dims[2]);
    size_t z0, z1;
    if (b->count < 1 || (size_t)b->count > b->dims[2] || b->index < 1 || b->index > b->count)
        return wisp_fail(ctx, WISP_STATUS_PARSE,
                         "%s: brick %d of %d is not a brick of a grid with %zu z layers", what,
                         b->index, b->count, b->dims[2]);
    brick_range(ctx, b->dims[2], b->index, b->count, &z0, &z1);
    if (b->z0 != z0 || b->z1 != z1)
        return wisp_fail(ctx, WISP_STATUS_PARSE,
                         "%s: brick %d of %d holds z layers %zu..%zu, but that brick is layers "
                         "%zu..%zu",
                         what, b->index, b->count, b->z0, b->z1, z0, z1);
    if (!isfinite(b->time))
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: the brick's time is not finite", what);
    for (int a = 0; a < 3; a++)
        if (!isfinite(b->min[a]) || !isfinite(b->max[a]) || !(b->max[a] > b->min[a]))
            return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: the brick's bounds along %c are not a box",
                             what, "xyz"[a]);
    if (!memchr(b->volume, 0, sizeof b->volume) || !memchr(b->model, 0, sizeof b->model))
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: the brick's volume or model name is not terminated",
                         what);
    return WISP_STATUS_OK;
}

static size_t slab_voxels(const wisp_brick_info *b)
{
    size_t n;
    if (__builtin_mul_overflow(b->dims[0], b->dims[1], &n) ||
        __builtin_mul_overflow(n, b->z1 - b->z0, &n) || n > SIZE_MAX / 4)
        return 0;
    return n;
}

wisp_status brick_write(wisp_context *ctx, const char *path, const wisp_brick_info *info,
                        const float *data)
{
    if (!path || !*path || !info || !data)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "write brick: path, info or data is missing");
    wisp_status s = check_info(ctx, path, info);
    if (s != WISP_STATUS_OK)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "write brick: %s", context_error(ctx));
    size_t n = slab_voxels(info);
    if (n == 0)
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "write brick %s: the slab is too large", path);
    unsigned char h[BRICK_HEADER];
    memset(h, 0, sizeof h);
    memcpy(h, brick_magic, 8);
    put_u64(h + 8, info->source);
    put_u32(h + 16, (uint32_t)info->index);
    put_u32(h + 20, (uint32_t)info->count);
    for (int a = 0; a < 3; a++)
        put_u64(h + 24 + 8 * a, info->dims[a]);
    put_u64(h + 48, info->z0);
    put_u64(h + 56, info->z1);
    put_f64(h + 64, info->time);
    for (int a = 0; a < 3; a++) {
        put_f64(h + 72 + 8 * a, info->min[a]);
        put_f64(h + 96 + 8 * a, info->max[a]);
    }
    memcpy(h + 120, info->volume, strnlen(info->volume, 63));
    memcpy(h + 184, info->model, strnlen(info->model, 31));

    /* Encode a chunk of layers at a time: the hash runs over the bytes as
     * written. */
    const size_t chunk = 1u << 18;
    unsigned char *buf = malloc(4 * chunk);
    if (!buf)
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "write brick %s: out of memory", path);
    uint64_t hash = FNV_OFFSET;
    for (size_t i = 0; i < n; i += chunk) {
        size_t m = n - i < chunk ? n - i : chunk;
        floats_to_le(data + i, buf, m);
        hash = fnv1a(hash, buf, 4 * m);
    }
    put_u64(h + 216, hash);

    atomic_file f;
    s = atomic_file_open(ctx, &f, path);
    if (s != WISP_STATUS_OK) {
        free(buf);
        return s;
    }
    int ok = fwrite(h, 1, sizeof h, f.fp) == sizeof h;
    for (size_t i = 0; ok && i < n; i += chunk) {
        size_t m = n - i < chunk ? n - i : chunk;
        floats_to_le(data + i, buf, m);
        ok = fwrite(buf, 4, m, f.fp) == m;
    }
    free(buf);
    if (!ok) {
        int e = errno;
        atomic_file_abort(&f);
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot write the brick: %s", path, strerror(e ? e : EIO));
    }
    return atomic_file_commit(ctx, &f);
}

wisp_status brick_read(wisp_context *ctx, const char *path, wisp_brick_info *info,
                       wisp_grid **slab)
{
    if (!info)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "read brick: info is NULL");
    if (slab)
        *slab = NULL;
    memset(info, 0, sizeof *info);
    if (!path || !*path)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "read brick: the path is empty");
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot open the brick: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(fp), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(fp);
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: not a regular file", path);
    }
    const uint64_t size = (uint64_t)st.st_size;
    unsigned char h[BRICK_HEADER];
    if (size < BRICK_HEADER || fread(h, 1, BRICK_HEADER, fp) != BRICK_HEADER) {
        fclose(fp);
        return wisp_fail(ctx, WISP_STATUS_PARSE,
                         "%s: truncated brick: %llu bytes, the header alone needs %u", path,
                         (unsigned long long)size, BRICK_HEADER);
    }
    if (memcmp(h, brick_magic, 8) != 0) {
        fclose(fp);
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: not a wisp brick (no WISPBRK1 magic)", path);
    }
    wisp_brick_info b;
    memset(&b, 0, sizeof b);
    b.size = sizeof b;
    b.source = get_u64(h + 8);
    uint32_t idx = get_u32(h + 16), cnt = get_u32(h + 20);
    b.index = idx > 0x7fffffffu ? -1 : (int)idx;
    b.count = cnt > 0x7fffffffu ? -1 : (int)cnt;
    for (int a = 0; a < 3; a++) {
        uint64_t d = get_u64(h + 24 + 8 * a);
        b.dims[a] = d > SIZE_MAX ? 0 : (size_t)d;
        b.min[a] = get_f64(h + 72 + 8 * a);
        b.max[a] = get_f64(h + 96 + 8 * a);
    }
    uint64_t z0 = get_u64(h + 48), z1 = get_u64(h + 56);
    b.z0 = z0 > SIZE_MAX ? SIZE_MAX : (size_t)z0;
    b.z1 = z1 > SIZE_MAX ? SIZE_MAX : (size_t)z1;
    b.time = get_f64(h + 64);
    memcpy(b.volume, h + 120, 64);
    memcpy(b.model, h + 184, 32);
    wisp_status s = check_info(ctx, path, &b);
    if (s != WISP_STATUS_OK) {
        fclose(fp);
        return s;
    }
    size_t n = slab_voxels(&b);
    if (n == 0 || (uint64_t)n > (size - BRICK_HEADER) / 4 || size - BRICK_HEADER != 4 * (uint64_t)n) {
        fclose(fp);
        return wisp_fail(ctx, WISP_STATUS_PARSE,
                         "%s: truncated or overlong brick: %llu data bytes, brick %d of %d of a "
                         "%zu x %zu x %zu grid needs %llu",
                         path, (unsigned long long)(size - BRICK_HEADER), b.index, b.count, b.dims[0],
                         b.dims[1], b.dims[2],
                         (unsigned long long)b.dims[0] * b.dims[1] * (unsigned long long)(b.z1 - b.z0) * 4ull);
    }
    wisp_grid *g = NULL;
    s = grid_alloc(ctx, b.dims[0], b.dims[1], b.z1 - b.z0, path, &g);
    if (s != WISP_STATUS_OK) {
        fclose(fp);
        return s;
    }
    const size_t chunk = 1u << 18;
    unsigned char *buf = malloc(4 * chunk);
    uint64_t hash = FNV_OFFSET;
    int ok = buf != NULL;
    for (size_t i = 0; ok && i < n; i += chunk) {
        size_t m = n - i < chunk ? n - i : chunk;
        ok = fread(buf, 4, m, fp) == m;
        if (!ok)
            break;
        hash = fnv1a(hash, buf, 4 * m);
        for (size_t j = 0; j < m; j++) {
            uint32_t v = get_u32(buf + 4 * j);
            memcpy(&g->data[i + j], &v, 4);
        }
    }
    free(buf);
    fclose(fp);
    if (!ok) {
        grid_destroy(g);
        return wisp_fail(ctx, WISP_STATUS_IO, "%s: cannot read the brick's data", path);
    }
    if (hash != get_u64(h + 216)) {
        grid_destroy(g);
        return wisp_fail(ctx, WISP_STATUS_PARSE,
                         "%s: the brick's data does not match its checksum (damaged file)", path);
    }
    size_t bad = n;
    for (size_t i = 0; i < n; i++)
        if (!(g->data[i] >= 0.0f) || !isfinite(g->data[i])) {
            bad = i;
            break;
        }
    if (bad < n) {
        grid_destroy(g);
        return wisp_fail(ctx, WISP_STATUS_PARSE, "%s: voxel %zu holds a density below 0 or not finite",
                         path, bad);
    }
    for (int a = 0; a < 3; a++) {
        g->min[a] = b.min[a];
        g->max[a] = b.max[a];
    }
    *info = b;
    if (slab)
        *slab = g;
    else
        grid_destroy(g);
    return WISP_STATUS_OK;
}

/* The first field in which brick b differs from the reference r, or NULL. */
static const char *foreign_field(const wisp_brick_info *r, const wisp_brick_info *b)
{
    if (b->source != r->source)
        return "it was baked from another scene or volume";
    if (memcmp(b->dims, r->dims, sizeof b->dims) != 0)
        return "its grid has another resolution";
    if (b->count != r->count)
        return "it was split into another number of bricks";
    if (memcmp(&b->time, &r->time, sizeof b->time) != 0)
        return "it was baked at another time (frame)";
    if (memcmp(b->min, r->min, sizeof b->min) != 0 || memcmp(b->max, r->max, sizeof b->max) != 0)
        return "its bounds differ";
    if (strcmp(b->volume, r->volume) != 0 || strcmp(b->model, r->model) != 0)
        return "it is of another volume";
    return NULL;
}

wisp_status brick_merge(wisp_context *ctx, const char *const *paths, size_t count,
                        wisp_brick_info *info, wisp_grid **out)
{
    if (!out)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "merge bricks: out is NULL");
    *out = NULL;
    if (!paths || count == 0)
        return wisp_fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "merge bricks: no bricks given");
    wisp_brick_info first, b;
    wisp_grid *slab = NULL, *g = NULL;
    const char **seen = NULL;
    wisp_status s = brick_read(ctx, paths[0], &first, NULL);
    if (s != WISP_STATUS_OK)
        return s;
    seen = calloc((size_t)first.count, sizeof *seen);
    if (!seen)
        return wisp_fail(ctx, WISP_STATUS_OUT_OF_MEMORY, "merge bricks: out of memory");
    s = grid_alloc(ctx, first.dims[0], first.dims[1], first.dims[2], "merge", &g);
    if (s != WISP_STATUS_OK)
        goto fail;
    const size_t layer = first.dims[0] * first.dims[1];
    for (size_t i = 0; i < count; i++) {
        s = brick_read(ctx, paths[i], &b, &slab);
        if (s != WISP_STATUS_OK)
            goto fail;
        const char *why = foreign_field(&first, &b);
        if (why) {
            s = wisp_fail(ctx, WISP_STATUS_PARSE, "%s: not a brick of the same bake as %s: %s",
                          paths[i], paths[0], why);
            goto fail;
        }
        if (seen[b.index - 1]) {
            s = wisp_fail(ctx, WISP_STATUS_PARSE, "%s: brick %d of %d is given twice (also %s)",
                          paths[i], b.index, b.count, seen[b.index - 1]);
            goto fail;
        }
        seen[b.index - 1] = paths[i];
        memcpy(g->data + b.z0 * layer, slab->data, (b.z1 - b.z0) * layer * sizeof(float));
        grid_destroy(slab);
        slab = NULL;
    }
    for (int k = 0; k < first.count; k++)
        if (!seen[k]) {
            s = wisp_fail(ctx, WISP_STATUS_PARSE,
                          "brick %d of %d is missing (%zu of %d bricks given, first %s)", k + 1,
                          first.count, count, first.count, paths[0]);
            goto fail;
        }
    for (int a = 0; a < 3; a++) {
        g->min[a] = first.min[a];
        g->max[a] = first.max[a];
    }
    free(seen);
    if (info)
        *info = first;
    *out = g;
    return WISP_STATUS_OK;
fail:
    grid_destroy(slab);
    grid_destroy(g);
    free(seen);
    return s;
}
