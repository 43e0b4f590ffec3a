/* io_vdb.cpp: .vdb read/write over OpenVDB, the module libwisp_vdb.so
 * that vdb_loader.c opens on first use (vdb_module.h says why it is a
 * module); with vdb_preflight.cpp, the only C++ in wisp.  It calls nothing
 * of libwisp directly: errors, grids and files go through the host table
 * it is handed.
 *
 * Built only when CMake finds OpenVDB; otherwise the loader reports that
 * .vdb files are unavailable.  No exception ever leaves this file: each
 * entry point catches everything and turns it into a status plus a message.
 *
 * Voxel placement.  OpenVDB puts the sample of index (i,j,k) at the
 * index-space point (i,j,k) itself, world = transform(i,j,k) (cell-centred:
 * the voxel's box is index +-1/2; OpenVDB cookbook "Transforms and maps").
 * wisp's grid voxel (i,j,k) covers [min + i h, min + (i+1) h) per axis with
 * its sample at the centre min + (i + 1/2) h (wisp.h).  So the writer maps
 * voxel i to the OpenVDB voxel whose centre is that point, and the reader
 * gives the dense block of the active bounding box with bounds its voxel
 * boxes, transform(index -+ 1/2); the grid is then sampled as OpenVDB
 * samples it (GRID_SAMPLE_VDB_BOX, grid.h), through this module's sample
 * entry: tools::BoxSampler over the block, the background beyond it.
 * Blender's importer uses the same convention. */
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <sstream>
#include <string>

/* wisp builds with -fvisibility=hidden; OpenVDB's grid-type registry relies
 * on its templates' static members being shared with libopenvdb.so, and
 * hiding them makes openvdb::initialize() crash.  So its headers keep
 * default visibility; only wisp_* is exported all the same (extern "C" below
 * is declared WISP_API through wisp.h). */
#pragma GCC visibility push(default)
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/LevelSetUtil.h>
#pragma GCC visibility pop

#include "vdb_module.h"
#include "vdb_preflight.h"

namespace {

typedef openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> DenseXYZ; /* x fastest, as wisp */

/* OpenVDB's registry is process-wide and initialize() is idempotent and
 * thread-safe (it takes its own lock), so calling it per use is the simple
 * way to need no init call in the API. */
void vdb_init() { openvdb::initialize(); }


int dim_fits(size_t n) { return n > 0 && n <= (size_t)INT32_MAX; }

/* h per axis from the bounds; wisp grids need not have cubic voxels.  The
 * transform scales by h; *origin gets the OpenVDB index of wisp voxel
 * (0,0,0), whose centre is min + h/2.  When every centre sits on a whole
 * multiple of h (the bounds came from a .vdb written without a
 * translation), that index is the multiple and the transform has no
 * translation, so an import -> bake -> write round trip gives back the
 * file's own index coordinates; otherwise the index is 0 and the transform
 * translates by min + h/2. */
openvdb::math::Transform::Ptr make_transform(const double mn[3], const double mx[3],
                                             const size_t dims[3], openvdb::Coord *origin)
{
    openvdb::Vec3d h, t, o;
    bool aligned = true;
    for (int a = 0; a < 3; a++) {
        h[a] = (mx[a] - mn[a]) / (double)dims[a];
        t[a] = mn[a] + 0.5 * h[a];
        o[a] = t[a] / h[a];
        /* 1e-5 of a voxel: far below any visible offset, above the
         * rounding of a volume's bounds, which are floats (2^-24 of the
         * coordinate: 1e-6 voxel for a box 10 voxels from the origin) */
        aligned = aligned && std::fabs(o[a]) + (double)dims[a] < 2e9 &&
                  std::fabs(o[a] - std::nearbyint(o[a])) < 1e-5;
    }
    openvdb::math::Transform::Ptr xf;
    if (h[0] == h[1] && h[1] == h[2]) {
        xf = openvdb::math::Transform::createLinearTransform(h[0]);
    } else {
        openvdb::Mat4d m = openvdb::Mat4d::identity();
        m.setToScale(h);
        xf = openvdb::math::Transform::createLinearTransform(m);
    }
    if (aligned) {
        *origin = openvdb::Coord((int)std::nearbyint(o[0]), (int)std::nearbyint(o[1]),
                                 (int)std::nearbyint(o[2]));
    } else {
        *origin = openvdb::Coord(0, 0, 0);
        xf->postTranslate(t);
    }
    return xf;
}

/* A grid_block as a read-only tree for OpenVDB's samplers, which
 * need only ValueType and getValue(Coord): inside the block its value,
 * outside the background, as the tree it was copied from holds it. */
struct BlockTree {
    typedef float ValueType;
    const grid_block *b;
    float getValue(const openvdb::Coord &c) const
    {
        if (c.x() < 0 || c.y() < 0 || c.z() < 0 || (size_t)c.x() >= b->n[0] ||
            (size_t)c.y() >= b->n[1] || (size_t)c.z() >= b->n[2])
            return b->background;
        return b->data[(size_t)c.x() + b->n[0] * ((size_t)c.y() + b->n[1] * (size_t)c.z())];
    }
};

float vdb_sample(const grid_block *block, int nearest, const double ijk[3])
{
    BlockTree tree = {block};
    const openvdb::Vec3R p(ijk[0], ijk[1], ijk[2]);
    return nearest ? openvdb::tools::PointSampler::sample(tree, p)
                   : openvdb::tools::BoxSampler::sample(tree, p);
}

/* io::Archive can write to any std::ostream with grid offsets (seekable),
 * but only File exposes that, and File writes through its own ofstream
 * whose errors nobody checks (a full disk left a truncated .vdb behind).
 * So the writer serialises into memory through this subclass and hands the
 * bytes to atomic_file, which checks every write and fsync and renames (or
 * writes a device directly).  The file is the same as io::File would write. */
class MemoryArchive : public openvdb::io::Archive {
public:
    void write_to(std::ostream &os, const openvdb::GridCPtrVec &grids) const
    {
        openvdb::io::Archive::write(os, grids, /*seekable=*/true);
    }
};

/* OpenVDB's header holds a UUID it draws at random on every write (36
 * characters after magic, versions and the offsets flag: 21 bytes in).
 * wisp puts in its place a UUID made from the file's other bytes (two
 * FNV-1a 64 hashes, formatted as an RFC 9562 version-8 UUID), so the same
 * grid always gives the same file: a merged split bake equals a single
 * bake byte for byte, and a re-bake changes no file that did not change.
 * Readers use the UUID only to tell files apart, which this still does. */
static void content_uuid(std::string &bytes)
{
    const size_t at = 21, len = 36;
    if (bytes.size() < at + len || bytes[at + 8] != '-' || bytes[at + 13] != '-')
        return;
    uint64_t h[2] = {0xcbf29ce484222325ull, 0x84222325cbf29ce4ull};
    for (size_t i = 0; i < bytes.size(); i++) {
        if (i >= at && i < at + len)
            continue;
        for (int k = 0; k < 2; k++)
            h[k] = (h[k] ^ (unsigned char)bytes[i]) * 0x100000001b3ull;
    }
    unsigned char u[16];
    for (int i = 0; i < 8; i++) {
        u[i] = (unsigned char)(h[0] >> (8 * i));
        u[8 + i] = (unsigned char)(h[1] >> (8 * i));
    }
    u[6] = (unsigned char)((u[6] & 0x0f) | 0x80); /* version 8 */
    u[8] = (unsigned char)((u[8] & 0x3f) | 0x80); /* variant 10 */
    char text[37];
    snprintf(text, sizeof text,
             "%02x%02x%02x%02x-%02x%02x-%02x%02x-%02x%02x-%02x%02x%02x%02x%02x%02x", u[0], u[1],
             u[2], u[3], u[4], u[5], u[6], u[7], u[8], u[9], u[10], u[11], u[12], u[13], u[14],
             u[15]);
    bytes.replace(at, len, text, len);
}

wisp_status vdb_write(const vdb_host *host, const wisp_grid *grid, const char *path)
{
    wisp_context *ctx = grid->ctx;
    if (!path || !*path)
        return host->fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "vdb: output path is empty");
    const size_t *dims = grid->dims;
    const double *mn = grid->min, *mx = grid->max;
    for (int a = 0; a < 3; a++) {
        if (!dim_fits(dims[a]))
            return host->fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                             "%s: grid dimension %zu on axis %d: a .vdb needs 1 to 2^31-1 voxels "
                             "per axis (OpenVDB's coordinates are 32-bit)",
                             path, dims[a], a);
        if (!(mx[a] > mn[a]) || !std::isfinite(mn[a]) || !std::isfinite(mx[a]))
            return host->fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                             "%s: grid bounds are empty or not finite on axis %d", path, a);
    }
    atomic_file f;
    wisp_status s = host->file_open(ctx, &f, path);
    if (s != WISP_STATUS_OK)
        return s;
    try {
        vdb_init();
        openvdb::FloatGrid::Ptr g = openvdb::FloatGrid::create(0.0f);
        g->setName("density");
        g->setGridClass(openvdb::GRID_FOG_VOLUME);
        openvdb::Coord o;
        openvdb::math::Transform::Ptr xf = make_transform(mn, mx, dims, &o);
        if (grid->has_xform) {
            /* then the grid's placement: world = xform own, for row
             * vectors its transpose */
            openvdb::Mat4d p;
            for (int r = 0; r < 4; r++)
                for (int c = 0; c < 4; c++)
                    p(c, r) = grid->xform[4 * r + c];
            xf->postMult(p);
        }
        g->setTransform(xf);
        openvdb::CoordBBox box(o, o + openvdb::Coord((int)dims[0] - 1, (int)dims[1] - 1,
                                                     (int)dims[2] - 1));
        /* Dense wants a mutable pointer but copyFromDense only reads it. */
        DenseXYZ dense(box, const_cast<float *>(grid->data));
        /* Tolerance 0: every non-zero voxel is active and keeps its exact
         * value, so a read-back is bit-identical; zeros are background. */
        openvdb::tools::copyFromDense(dense, *g, 0.0f);
        g->insertMeta("creator", openvdb::StringMetadata("wisp " WISP_VERSION_STRING));
        openvdb::GridCPtrVec grids;
        grids.push_back(g);
        std::stringstream mem(std::ios::in | std::ios::out | std::ios::binary);
        MemoryArchive().write_to(mem, grids);
        if (!mem)
            throw std::runtime_error("serialising the grid into memory failed");
        std::string bytes = mem.str();
        content_uuid(bytes);
        errno = 0;
        if (fwrite(bytes.data(), 1, bytes.size(), f.fp) != bytes.size()) {
            int e = errno ? errno : EIO;
            host->file_abort(&f);
            return host->fail(ctx, WISP_STATUS_IO, "%s: write failed: %s", path, strerror(e));
        }
    } catch (const std::exception &e) {
        host->file_abort(&f);
        return host->fail(ctx, WISP_STATUS_IO, "%s: OpenVDB write failed: %s", path, e.what());
    } catch (...) {
        host->file_abort(&f);
        return host->fail(ctx, WISP_STATUS_INTERNAL, "%s: OpenVDB write failed (unknown exception)", path);
    }
    return host->file_commit(ctx, &f);
}

/* "fog volume", "level set", ... : OpenVDB's own words for a grid class. */
std::string class_name(const openvdb::GridBase &g)
{
    return openvdb::GridBase::gridClassToString(g.getGridClass());
}

/* "density (float, fog volume), vel (vec3s, unknown)" for messages. */
std::string list_of(const openvdb::GridPtrVec &grids)
{
    std::string out;
    for (size_t i = 0; i < grids.size(); i++) {
        if (i)
            out += ", ";
        out += "'" + grids[i]->getName() + "' (" + grids[i]->valueType() + ", " +
               class_name(*grids[i]) + ")";
    }
    return out.empty() ? std::string("none") : out;
}

/* An OpenVDB message cut to one readable line. */
std::string short_what(const std::exception &e)
{
    std::string why(e.what());
    if (why.size() > 200)
        why = why.substr(0, 200) + "...";
    return why;
}

/* Why wisp cannot place this transform, or "" when it is axis-aligned
 * affine with a positive scale on every axis. */
std::string transform_problem(const openvdb::math::Transform &xf)
{
    openvdb::math::MapBase::ConstPtr map = xf.baseMap();
    if (!map->isLinear())
        return "a " + map->type() +
               " transform (not affine: a frustum's voxels taper with distance); wisp reads "
               "grids whose transform is an axis-aligned scale and translation";
    openvdb::Mat4d m = map->getAffineMap()->getMat4();
    if (m(0, 1) != 0 || m(0, 2) != 0 || m(1, 0) != 0 || m(1, 2) != 0 || m(2, 0) != 0 ||
        m(2, 1) != 0)
        return "a rotated or sheared transform (" + map->type() +
               "); wisp reads grids whose transform is an axis-aligned scale and translation";
    if (!(m(0, 0) > 0 && m(1, 1) > 0 && m(2, 2) > 0))
        return "a mirrored or degenerate transform (a scale <= 0 on an axis); wisp reads grids "
               "whose transform is an axis-aligned positive scale and translation";
    return "";
}

/* The world box of an index box's voxels (index -+ 1/2) through xf.  For an
 * axis-aligned transform the low corner is transformed and the high one is
 * the low plus voxels times the voxel size, as the writer computed its
 * transform from the bounds (wisp bounds come back to the last bit); any
 * other transform gets OpenVDB's box of the transformed corners. */
void world_box(const openvdb::math::Transform &xf, const openvdb::CoordBBox &box, double mn[3],
               double mx[3])
{
    openvdb::BBoxd ib(box.min().asVec3d() - openvdb::Vec3d(0.5),
                      box.max().asVec3d() + openvdb::Vec3d(0.5));
    openvdb::BBoxd wb = xf.indexToWorld(ib);
    const bool aligned = transform_problem(xf).empty();
    openvdb::Vec3d lo = xf.indexToWorld(ib.min()), h = xf.voxelSize();
    openvdb::Coord d = box.dim();
    for (int a = 0; a < 3; a++) {
        mn[a] = aligned ? lo[a] : wb.min()[a];
        mx[a] = aligned ? lo[a] + h[a] * (double)d[a] : wb.max()[a];
    }
}

/* An affine transform that rotates, shears or mirrors, split into the
 * grid's own frame and its placement: the own frame is the index space
 * scaled by each index axis's world length h (so a voxel is h wide there,
 * centred on i h), and m (row-major, column vectors: world = m own) is the
 * rest, L diag(1/h) and the translation.  mn/mx get the index box's voxel
 * boxes in the own frame.  Returns false for an axis of length 0. */
bool own_frame(const openvdb::math::Transform &xf, const openvdb::CoordBBox &box, double mn[3],
               double mx[3], double m[16])
{
    /* OpenVDB's matrices act on row vectors: row a is index axis a's image,
     * row 3 the translation */
    openvdb::Mat4d a = xf.baseMap()->getAffineMap()->getMat4();
    double h[3];
    for (int r = 0; r < 3; r++) {
        h[r] = std::sqrt(a(r, 0) * a(r, 0) + a(r, 1) * a(r, 1) + a(r, 2) * a(r, 2));
        if (!(h[r] > 0) || !std::isfinite(h[r]))
            return false;
    }
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++)
            m[4 * r + c] = a(c, r) / h[c];
        m[4 * r + 3] = a(3, r);
        m[12 + r] = 0.0;
    }
    m[15] = 1.0;
    openvdb::Coord d = box.dim();
    for (int k = 0; k < 3; k++) {
        mn[k] = ((double)box.min()[k] - 0.5) * h[k];
        mx[k] = mn[k] + h[k] * (double)d[k];
    }
    return true;
}

/* Whether TBB may split box as OpenVDB's parallel tools do: the splitting
 * constructor of CoordBBox halves an axis at (min + max) >> 1 in int32,
 * which overflows once both ends lie beyond 2^30 on one side (a fuzzed
 * grid at z = 1.1 x 10^9 sent copyToDense's writes outside the dense
 * block).  A box there is copied serially, which splits nothing. */
bool splits_safely(const openvdb::CoordBBox &box)
{
    const openvdb::Int32 lim = (openvdb::Int32)1 << 30;
    for (int a = 0; a < 3; a++)
        if (box.min()[a] <= -lim || box.max()[a] >= lim)
            return false;
    return true;
}

wisp_status vdb_read(const vdb_host *host, wisp_context *ctx, const char *path,
                     const wisp_vdb_read_options *opt, wisp_grid **out)
{
    if (!out)
        return host->fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "vdb: out is NULL");
    *out = NULL;
    if (!path || !*path)
        return host->fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "vdb: input path is empty");
    const std::string name = opt && opt->grid && *opt->grid ? opt->grid : "density";
    const char *gn = name.c_str();
    wisp_grid *grid = NULL;
    try {
        vdb_init();
        const vdb_preflight_result pre = vdb_preflight(path);
        if (!pre.error.empty())
            return host->fail(ctx, WISP_STATUS_PARSE, "%s: bad .vdb file: %s", path, pre.error.c_str());
        openvdb::io::File file(path);
        /* Delayed loading off: every byte is read now, under this try,
         * not later from a memory-mapped file that may have changed. */
        file.open(/*delayLoad=*/false);
        /* The grid of that name and no other: never a stand-in. */
        openvdb::GridPtrVecPtr meta = file.readAllGridMetadata();
        size_t matches = 0;
        openvdb::GridBase::Ptr found;
        for (const openvdb::GridBase::Ptr &g : *meta)
            if (g->getName() == name) {
                matches++;
                found = g;
            }
        if (matches == 0) {
            std::string all = list_of(*meta);
            file.close();
            return host->fail(ctx, WISP_STATUS_PARSE,
                              "%s: no grid named '%s'; the file's grids: %s (choose one by name: "
                              "--grid, or the scene's \"grid\")",
                              path, gn, all.c_str());
        }
        if (matches > 1) {
            file.close();
            return host->fail(ctx, WISP_STATUS_PARSE,
                              "%s: %zu grids are named '%s'; wisp will not guess which one is "
                              "meant (rename all but one, e.g. with vdb_tool)",
                              path, matches, gn);
        }
        if (found->valueType() != "float") {
            file.close();
            return host->fail(ctx, WISP_STATUS_PARSE,
                              "%s: grid '%s' holds %s values; a density grid holds float "
                              "(scalar) values (the file's grids: %s)",
                              path, gn, found->valueType().c_str(), list_of(*meta).c_str());
        }
        if (pre.unchecked.count(name)) {
            file.close();
            return host->fail(ctx, WISP_STATUS_PARSE,
                              "%s: grid '%s' shares the tree of a grid whose tree wisp cannot check "
                              "before OpenVDB reads it",
                              path, gn);
        }
        openvdb::FloatGrid::Ptr fg = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid(name));
        file.close();
        if (!fg)
            return host->fail(ctx, WISP_STATUS_PARSE, "%s: grid '%s' is not a float grid", path, gn);
        if (!fg->transform().baseMap()->isLinear())
            return host->fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "%s: grid '%s' has %s", path, gn,
                              transform_problem(fg->transform()).c_str());
        if (fg->getGridClass() == openvdb::GRID_LEVEL_SET) {
            if (!opt || !opt->level_set_to_fog)
                return host->fail(ctx, WISP_STATUS_PARSE,
                                  "%s: grid '%s' is a level set (a signed distance to a surface), "
                                  "not a fog volume of densities; convert it with --level-set "
                                  "(OpenVDB's sdfToFogVolume: 1 inside, 0 outside)",
                                  path, gn);
            openvdb::tools::sdfToFogVolume(*fg);
        }
        const float bg = fg->background();
        if (!(bg >= 0.0f) || !std::isfinite(bg))
            return host->fail(ctx, WISP_STATUS_PARSE,
                              "%s: grid '%s' has background %g; a density must be finite and >= 0",
                              path, gn, (double)bg);
        openvdb::CoordBBox box = fg->evalActiveVoxelBoundingBox();
        if (box.empty())
            return host->fail(ctx, WISP_STATUS_PARSE,
                              "%s: grid '%s' has no active voxels: nothing to render (wisp info "
                              "describes it)",
                              path, gn);
        openvdb::Coord d = box.dim();
        wisp_status s = host->grid_alloc(ctx, (size_t)d.x(), (size_t)d.y(), (size_t)d.z(), path, &grid);
        if (s != WISP_STATUS_OK)
            return s;
        DenseXYZ dense(box, grid->data);
        openvdb::tools::copyToDense(*fg, dense, /*serial=*/!splits_safely(box));
        const size_t n = (size_t)d.x() * (size_t)d.y() * (size_t)d.z();
        for (size_t i = 0; i < n; i++) {
            float v = grid->data[i];
            if (v >= 0.0f && std::isfinite(v))
                continue;
            size_t nx = (size_t)d.x(), ny = (size_t)d.y();
            openvdb::Coord c = box.min() + openvdb::Coord((int)(i % nx), (int)((i / nx) % ny),
                                                          (int)(i / nx / ny));
            host->grid_destroy(grid);
            return host->fail(ctx, WISP_STATUS_PARSE,
                              "%s: grid '%s': value %g at index [%d, %d, %d]; a density must be "
                              "finite and >= 0",
                              path, gn, (double)v, c.x(), c.y(), c.z());
        }
        double wmin[3], wmax[3];
        if (transform_problem(fg->transform()).empty()) {
            world_box(fg->transform(), box, wmin, wmax);
        } else if (!own_frame(fg->transform(), box, wmin, wmax, grid->xform)) {
            host->grid_destroy(grid);
            return host->fail(ctx, WISP_STATUS_INVALID_ARGUMENT,
                              "%s: grid '%s' has a singular transform (an index axis of length "
                              "0): its voxels have no volume",
                              path, gn);
        } else {
            grid->has_xform = 1;
        }
        for (int a = 0; a < 3; a++) {
            grid->min[a] = wmin[a];
            grid->max[a] = wmax[a];
            grid->index_min[a] = box.min()[a];
        }
        grid->sampling = GRID_SAMPLE_VDB_BOX;
        grid->background = bg;
    } catch (const std::exception &e) {
        if (grid) host->grid_destroy(grid);
        return host->fail(ctx, WISP_STATUS_PARSE, "%s: OpenVDB read failed: %s", path,
                          short_what(e).c_str());
    } catch (...) {
        if (grid) host->grid_destroy(grid);
        return host->fail(ctx, WISP_STATUS_INTERNAL, "%s: OpenVDB read failed (unknown exception)", path);
    }
    *out = grid;
    return WISP_STATUS_OK;
}

/* A grid's active voxel count and their index box: from its tree, or
 * without one from the statistics in its metadata (GridBase's
 * file_voxel_count, file_bbox_min and file_bbox_max; none: 0 and empty). */
uint64_t active_voxels(const openvdb::GridBase &g, bool tree, openvdb::CoordBBox &box)
{
    if (tree) {
        box = g.evalActiveVoxelBoundingBox();
        return (uint64_t)g.activeVoxelCount();
    }
    box = openvdb::CoordBBox();
    auto n = g.getMetadata<openvdb::Int64Metadata>(openvdb::GridBase::META_FILE_VOXEL_COUNT);
    auto lo = g.getMetadata<openvdb::Vec3IMetadata>(openvdb::GridBase::META_FILE_BBOX_MIN);
    auto hi = g.getMetadata<openvdb::Vec3IMetadata>(openvdb::GridBase::META_FILE_BBOX_MAX);
    if (!n || n->value() <= 0)
        return 0;
    if (lo && hi)
        box = openvdb::CoordBBox(openvdb::Coord(lo->value()), openvdb::Coord(hi->value()));
    return (uint64_t)n->value();
}

void copy_name(char *dst, size_t len, const std::string &src)
{
    snprintf(dst, len, "%s", src.c_str());
}

wisp_status vdb_list(const vdb_host *host, wisp_context *ctx, const char *path,
                     wisp_vdb_grid_info *out, size_t cap, size_t *count)
{
    *count = 0;
    if (!path || !*path)
        return host->fail(ctx, WISP_STATUS_INVALID_ARGUMENT, "vdb: input path is empty");
    try {
        vdb_init();
        const vdb_preflight_result pre = vdb_preflight(path);
        if (!pre.error.empty())
            return host->fail(ctx, WISP_STATUS_PARSE, "%s: bad .vdb file: %s", path, pre.error.c_str());
        openvdb::io::File file(path);
        file.open(/*delayLoad=*/false);
        /* Trees the pre-flight could not check (points) are never read:
         * then every grid is described from its metadata, whose statistics
         * OpenVDB writes with each grid. */
        const bool trees = pre.unchecked.empty();
        openvdb::GridPtrVecPtr grids = trees ? file.getGrids() : file.readAllGridMetadata();
        file.close();
        for (size_t gi = 0; gi < grids->size() && gi < cap; gi++) {
            const openvdb::GridBase &g = *(*grids)[gi];
            wisp_vdb_grid_info *r = &out[gi];
            memset(r, 0, sizeof *r);
            r->size = sizeof *r;
            copy_name(r->name, sizeof r->name, g.getName());
            copy_name(r->value_type, sizeof r->value_type, g.valueType());
            copy_name(r->grid_class, sizeof r->grid_class, class_name(g));
            openvdb::CoordBBox box;
            r->active_voxels = active_voxels(g, trees, box);
            r->empty = box.empty();
            const openvdb::math::Transform &xf = g.transform();
            if (!r->empty) {
                world_box(xf, box, r->world_min, r->world_max);
                for (int a = 0; a < 3; a++) {
                    r->index_min[a] = box.min()[a];
                    r->index_max[a] = box.max()[a];
                }
            }
            openvdb::Vec3d h = xf.voxelSize();
            for (int a = 0; a < 3; a++)
                r->voxel_size[a] = h[a];
            openvdb::math::MapBase::ConstPtr map = xf.baseMap();
            copy_name(r->transform, sizeof r->transform, map->type());
            r->affine = map->isLinear();
            r->axis_aligned = transform_problem(xf).empty();
            if (r->affine) {
                /* OpenVDB's matrices act on row vectors (translation in
                 * row 3); written here for column vectors. */
                openvdb::Mat4d m = map->getAffineMap()->getMat4();
                for (int i = 0; i < 4; i++)
                    for (int j = 0; j < 4; j++)
                        r->matrix[4 * i + j] = m(j, i);
            }
            if (const openvdb::FloatGrid *f = dynamic_cast<const openvdb::FloatGrid *>(&g))
                r->background = f->background();
            else if (const openvdb::DoubleGrid *dg = dynamic_cast<const openvdb::DoubleGrid *>(&g))
                r->background = dg->background();
        }
        *count = grids->size();
    } catch (const std::exception &e) {
        return host->fail(ctx, WISP_STATUS_PARSE, "%s: OpenVDB read failed: %s", path,
                          short_what(e).c_str());
    } catch (...) {
        return host->fail(ctx, WISP_STATUS_INTERNAL, "%s: OpenVDB read failed (unknown exception)", path);
    }
    return WISP_STATUS_OK;
}

const vdb_module the_module = {VDB_MODULE_ABI, vdb_write, vdb_read, vdb_list, vdb_sample};

} // namespace

/* The module's one exported symbol (vdb_module.h). */
extern "C" __attribute__((visibility("default"))) const vdb_module *wisp_vdb_module(void)
{
    return &the_module;
}
