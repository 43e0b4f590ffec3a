/* io_vdb.cpp: .vdb read/write over OpenVDB, the only C++ in wisp: the
 * module libwisp_vdb.so that vdb_loader.c opens on first use (vdb_module.h
 * says why it is a module).  It calls nothing of libwisp directly: errors,
 * grids and files go through the host table it is handed.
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
#include <sys/stat.h>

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

/* A bounds-checked cursor over the file, for the pre-flight check below.
 * Every length read from the file is compared with the bytes left before
 * anything is skipped, so garbage cannot make us allocate or seek far. */
struct Cursor {
    FILE *fp;
    uint64_t size;
    uint64_t pos;
    const char *what; /* first failure, for the message */
};

bool cur_fail(Cursor &c, const char *what)
{
    if (!c.what)
        c.what = what;
    return false;
}

bool cur_read(Cursor &c, void *dst, uint64_t n, const char *what)
{
    if (n > c.size - c.pos)
        return cur_fail(c, what);
    if (n && fread(dst, 1, (size_t)n, c.fp) != (size_t)n)
        return cur_fail(c, what);
    c.pos += n;
    return true;
}

bool cur_skip(Cursor &c, uint64_t n, const char *what)
{
    if (n > c.size - c.pos)
        return cur_fail(c, what);
    c.pos += n;
    if (fseeko(c.fp, (off_t)c.pos, SEEK_SET) != 0)
        return cur_fail(c, what);
    return true;
}

bool cur_seek(Cursor &c, uint64_t to, const char *what)
{
    if (to > c.size)
        return cur_fail(c, what);
    c.pos = to;
    if (fseeko(c.fp, (off_t)c.pos, SEEK_SET) != 0)
        return cur_fail(c, what);
    return true;
}

/* OpenVDB writes host-order (little-endian on every platform it supports)
 * fixed-size integers; a string is a uint32 length then its bytes
 * (openvdb/util/Name.h). */
bool cur_u32(Cursor &c, uint32_t &v, const char *what) { return cur_read(c, &v, 4, what); }
bool cur_i64(Cursor &c, int64_t &v, const char *what) { return cur_read(c, &v, 8, what); }

bool cur_string(Cursor &c, std::string *out, const char *what)
{
    uint32_t n;
    if (!cur_u32(c, n, what))
        return false;
    if (n > c.size - c.pos)
        return cur_fail(c, what);
    if (!out)
        return cur_skip(c, n, what);
    out->assign((size_t)n, '\0');
    return cur_read(c, n ? &(*out)[0] : NULL, n, what);
}

/* A grid's own metadata, which io::Archive::readGrid reads first at the
 * grid's position: compression flags (file version 222 on), then
 * MetaMap::readMeta's uint32 count and per entry a name, a type name, a
 * uint32 byte count and the value.  OpenVDB allocates a string's or an
 * unregistered type's byte count as claimed (a 2.7 GB claim in a 10 kB file
 * was found by fuzzing), so every length must fit before the grid's end.
 * A registered fixed-size type (a new one has a size) is read as that size
 * whatever the count says, so a count that differs is refused, or OpenVDB
 * would read the following entries from elsewhere than this walk. */
bool grid_meta_fits(Cursor &c, uint32_t version, uint64_t end)
{
    const uint64_t file_size = c.size;
    c.size = end; /* nothing of this grid lies beyond its end */
    uint32_t count = 0, flags = 0;
    bool ok = (version < openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION ||
               cur_u32(c, flags, "grid compression")) &&
              cur_u32(c, count, "grid metadata count");
    for (uint32_t k = 0; ok && k < count; k++) {
        std::string type;
        uint32_t nbytes = 0;
        ok = cur_string(c, NULL, "grid metadata name") && cur_string(c, &type, "grid metadata type") &&
             cur_u32(c, nbytes, "grid metadata size");
        if (ok && type != "string" && openvdb::Metadata::isRegisteredType(type)) {
            const openvdb::Index32 fixed = openvdb::Metadata::createMetadata(type)->size();
            ok = fixed == 0 || fixed == nbytes;
        }
        ok = ok && cur_skip(c, nbytes, "grid metadata value");
    }
    c.size = file_size;
    return ok;
}

/* Bytes of one value of a tree whose value type OpenVDB names t (what
 * RootNode::writeTopology writes per tile and for the background, also
 * for grids saved as half float); 0 for a type not listed here. */
uint64_t tree_value_bytes(const std::string &t)
{
    static const struct {
        const char *name;
        uint64_t bytes;
    } sizes[] = {{"bool", 1},  {"mask", 1},   {"float", 4},  {"double", 8},      {"int32", 4},
                 {"int64", 8}, {"vec3s", 12}, {"vec3d", 24}, {"vec3i", 12},      {"uint32", 4},
                 {"half", 2},  {"ptdataidx32", 4}, {"ptdataidx64", 8}};
    for (const auto &e : sizes)
        if (t == e.name)
            return e.bytes;
    return 0;
}

/* The tree's root, which follows the grid's metadata and transform (file
 * version 216 on; Archive::readGrid): Tree::readTopology's uint32 buffer
 * count, then RootNode::readTopology's background value, tile count and
 * child count, then per tile 3 int32 + a value + a bool and per child 3
 * int32 + its own topology.  OpenVDB loops over both counts as read, also
 * past the end of the file: a 10 kB file claiming 4 x 10^9 tiles kept it
 * busy for minutes (found by fuzzing).  Every count must fit in the bytes
 * before the grid's buffers (block position bpos).  The transform is read
 * by OpenVDB itself from a copy of its bytes, to learn its length; where
 * anything here is not understood (an unregistered map, an unknown value
 * type) the check passes and OpenVDB's reader decides, as before.  Returns
 * false, with why, only for counts that cannot fit. */
bool root_counts_fit(Cursor &c, uint32_t version, uint32_t major, uint32_t minor,
                     const std::string &grid_type, uint64_t bpos, std::string &why)
{
    if (version < openvdb::OPENVDB_FILE_VERSION_GRID_INSTANCING || bpos <= c.pos)
        return true;
    std::string head((size_t)std::min<uint64_t>(bpos - c.pos, 4096), '\0');
    const uint64_t start = c.pos;
    if (!cur_read(c, &head[0], head.size(), "grid transform"))
        return true;
    uint32_t name_len = 0;
    if (head.size() >= 4)
        memcpy(&name_len, head.data(), 4);
    if (head.size() < 4 || name_len > bpos - start - 4) {
        why = "corrupt transform (its type name claims more bytes than the grid holds)";
        return false;
    }
    std::istringstream ss(head);
    ss.exceptions(std::ios::failbit | std::ios::badbit);
    openvdb::io::setVersion(ss, openvdb::VersionId(major, minor), version);
    uint64_t consumed;
    try {
        openvdb::math::Transform xf;
        xf.read(ss);
        consumed = (uint64_t)ss.tellg();
    } catch (...) {
        return true;
    }
    openvdb::GridBase::Ptr grid;
    try {
        grid = openvdb::GridBase::createGrid(openvdb::io::GridDescriptor::stripSuffix(grid_type));
    } catch (...) {
        return true;
    }
    const uint64_t vbytes = grid ? tree_value_bytes(grid->valueType()) : 0;
    if (!vbytes)
        return true;
    const uint64_t root = start + consumed; /* buffer count, then the root */
    if (root + 4 + vbytes + 8 > bpos)
        return true;
    uint32_t tiles, children;
    if (!cur_seek(c, root + 4 + vbytes, "grid tree") || !cur_u32(c, tiles, "grid tree") ||
        !cur_u32(c, children, "grid tree"))
        return true;
    const uint64_t need = (uint64_t)tiles * (12 + vbytes + 1) + (uint64_t)children * 12;
    if (need > bpos - c.pos) {
        why = "corrupt tree (its root claims " + std::to_string(tiles) + " tiles and " +
              std::to_string(children) + " children, which need at least " +
              std::to_string(need) + " bytes; the grid's topology has " +
              std::to_string(bpos - c.pos) + ")";
        return false;
    }
    return true;
}

/* Where the root of a tree that OpenVDB has read is inconsistent, or "".
 * The root keeps its tiles and children in a map keyed by coordinates read
 * from the file; a key that is not a multiple of the child node's size (a
 * child's key differing from the origin the child took) breaks the tree's
 * lookups, and OpenVDB's own walks (the active box, copyToDense) then read
 * outside its nodes: a 10 kB file from fuzz_vdb crashed both. */
std::string coord_text(const openvdb::Coord &c)
{
    return "[" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ", " + std::to_string(c.z()) + "]";
}

template <typename GridT>
std::string root_problem(const GridT &g)
{
    using RootT = typename GridT::TreeType::RootNodeType;
    const openvdb::Int32 dim = (openvdb::Int32)RootT::ChildNodeType::DIM;
    const RootT &root = g.tree().root();
    for (auto c = root.cbeginChildOn(); c; ++c)
        if (c.getCoord() != c->origin())
            return "corrupt tree (a root entry at " + coord_text(c.getCoord()) +
                   " is not on its node's " + std::to_string(dim) + "-voxel grid)";
    for (auto v = root.cbeginValueAll(); v; ++v) {
        const openvdb::Coord k = v.getCoord();
        if ((k & ~(dim - 1)) != k)
            return "corrupt tree (a root entry at " + coord_text(k) + " is not on its node's " +
                   std::to_string(dim) + "-voxel grid)";
    }
    return "";
}

/* root_problem of a grid of any of OpenVDB's standard types ("" for
 * another type). */
std::string root_problem_any(const openvdb::GridBase &g)
{
    std::string bad;
    g.apply<openvdb::GridTypes>([&](const auto &typed) { bad = root_problem(typed); });
    return bad;
}

/* Walks the .vdb layout that io::Archive::readHeader, MetaMap::readMeta and
 * io::File::readGridDescriptors read, without trusting a single length:
 * magic, versions, offsets flag, UUID, file metadata, grid count, then per
 * grid its descriptor (name, type, instance parent, grid/block/end byte
 * positions), its metadata (grid_meta_fits), its tree's root counts
 * (root_counts_fit) and a jump to its end.  OpenVDB itself trusts these numbers:
 * on a truncated file it builds strings of garbage length (gigabytes of
 * memset, the "hang") or seeks into nowhere.  Returns an empty string when
 * the file is sound enough for OpenVDB, else what is wrong. */
std::string vdb_preflight(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return std::string("cannot open: ") + strerror(errno);
    struct stat st;
    if (fstat(fileno(fp), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(fp);
        return "not a regular file";
    }
    Cursor c = {fp, (uint64_t)st.st_size, 0, NULL};
    std::string err;
    char buf[64];
    int64_t magic = 0;
    uint32_t version = 0, major = 0, minor = 0;
    int32_t count = 0;
    char offsets = 1;
    if (!cur_i64(c, magic, "file too short for the .vdb magic number")) {
        err = c.what;
    } else if (magic != (int64_t)openvdb::OPENVDB_MAGIC) {
        err = "not a .vdb file (wrong magic number)";
    } else if (!cur_u32(c, version, "truncated in the header (file version)")) {
        err = c.what;
    } else if (version < openvdb::OPENVDB_FILE_VERSION_ROOTNODE_MAP ||
               version > openvdb::OPENVDB_FILE_VERSION + 16) {
        snprintf(buf, sizeof buf, "unsupported .vdb file version %u", (unsigned)version);
        err = buf;
    } else if (!cur_u32(c, major, "truncated in the header (library version)") ||
               !cur_u32(c, minor, "truncated in the header (library version)") ||
               !cur_read(c, &offsets, 1, "truncated in the header") ||
               !cur_skip(c, version >= openvdb::OPENVDB_FILE_VERSION_SELECTIVE_COMPRESSION ? 36
                            : version >= openvdb::OPENVDB_FILE_VERSION_BOOST_UUID ? 16 : 0,
                         "truncated in the header (UUID)") ||
               !cur_read(c, &count, 4, "truncated in the file metadata")) {
        err = c.what;
    } else if (count < 0) {
        err = "corrupt file metadata (negative count)";
    } else {
        /* File metadata: name, type name, then uint32 byte count + value. */
        for (int32_t i = 0; i < count && err.empty(); i++) {
            uint32_t nbytes;
            if (!cur_string(c, NULL, "truncated in the file metadata") ||
                !cur_string(c, NULL, "truncated in the file metadata") ||
                !cur_u32(c, nbytes, "truncated in the file metadata") ||
                !cur_skip(c, nbytes, "truncated in the file metadata"))
                err = c.what;
        }
        if (err.empty() && !offsets) {
            /* Stream-written file without offsets: nothing more to check
             * cheaply; OpenVDB reads it sequentially. */
        } else if (err.empty()) {
            int32_t grids = 0;
            if (!cur_read(c, &grids, 4, "truncated before the grid count")) {
                err = c.what;
            } else if (grids < 0) {
                err = "corrupt grid count";
            }
            for (int32_t i = 0; i < grids && err.empty(); i++) {
                int64_t gpos, bpos, epos;
                std::string type, parent, why;
                if (!cur_string(c, NULL, "truncated in a grid descriptor (name)") ||
                    !cur_string(c, &type, "truncated in a grid descriptor (type)") ||
                    (version >= openvdb::OPENVDB_FILE_VERSION_GRID_INSTANCING &&
                     !cur_string(c, &parent, "truncated in a grid descriptor (parent)")) ||
                    !cur_i64(c, gpos, "truncated in a grid descriptor (offsets)") ||
                    !cur_i64(c, bpos, "truncated in a grid descriptor (offsets)") ||
                    !cur_i64(c, epos, "truncated in a grid descriptor (offsets)")) {
                    err = c.what;
                } else if (!((uint64_t)gpos == c.pos && gpos <= bpos && bpos <= epos)) {
                    snprintf(buf, sizeof buf, "corrupt offsets in grid descriptor %d", (int)i);
                    err = buf;
                } else if ((uint64_t)epos > c.size) {
                    err = "truncated: grid " + std::to_string(i) + " ends at byte " +
                          std::to_string(epos) + " but the file has " + std::to_string(c.size);
                } else if (!grid_meta_fits(c, version, (uint64_t)epos)) {
                    snprintf(buf, sizeof buf, "corrupt metadata in grid %d", (int)i);
                    err = buf;
                } else if (parent.empty() &&
                           !root_counts_fit(c, version, major, minor, type, (uint64_t)bpos, why)) {
                    err = why + " in grid " + std::to_string(i);
                } else if (!cur_seek(c, (uint64_t)epos, "corrupt grid end offset")) {
                    err = c.what;
                }
            }
        }
    }
    fclose(fp);
    return err;
}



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
        std::string bad = vdb_preflight(path);
        if (!bad.empty())
            return host->fail(ctx, WISP_STATUS_PARSE, "%s: bad .vdb file: %s", path, bad.c_str());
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
        openvdb::FloatGrid::Ptr fg = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid(name));
        file.close();
        if (!fg)
            return host->fail(ctx, WISP_STATUS_PARSE, "%s: grid '%s' is not a float grid", path, gn);
        /* before anything walks the tree (sdfToFogVolume, the active box) */
        std::string tree_bad = root_problem(*fg);
        if (!tree_bad.empty())
            return host->fail(ctx, WISP_STATUS_PARSE, "%s: bad .vdb file: %s in grid '%s'", path,
                              tree_bad.c_str(), gn);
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
        openvdb::tools::copyToDense(*fg, dense);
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
        std::string bad = vdb_preflight(path);
        if (!bad.empty())
            return host->fail(ctx, WISP_STATUS_PARSE, "%s: bad .vdb file: %s", path, bad.c_str());
        openvdb::io::File file(path);
        file.open(/*delayLoad=*/false);
        openvdb::GridPtrVecPtr grids = file.getGrids();
        file.close();
        for (size_t gi = 0; gi < grids->size() && gi < cap; gi++) {
            const openvdb::GridBase &g = *(*grids)[gi];
            std::string tree_bad = root_problem_any(g);
            if (!tree_bad.empty())
                return host->fail(ctx, WISP_STATUS_PARSE, "%s: bad .vdb file: %s in grid '%s'",
                                  path, tree_bad.c_str(), g.getName().c_str());
            wisp_vdb_grid_info *r = &out[gi];
            memset(r, 0, sizeof *r);
            r->size = sizeof *r;
            copy_name(r->name, sizeof r->name, g.getName());
            copy_name(r->value_type, sizeof r->value_type, g.valueType());
            copy_name(r->grid_class, sizeof r->grid_class, class_name(g));
            r->active_voxels = (uint64_t)g.activeVoxelCount();
            openvdb::CoordBBox box = g.evalActiveVoxelBoundingBox();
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
