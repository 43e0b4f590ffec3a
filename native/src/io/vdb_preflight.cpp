/* vdb_preflight.cpp: the walk of a .vdb file that vdb_preflight.h
 * describes.  It mirrors OpenVDB 10's reader (io::Archive::readHeader,
 * File::readGridDescriptors, Archive::readGrid, MetaMap::readMeta, and the
 * readTopology and readBuffers of Tree, RootNode, InternalNode and the
 * three kinds of LeafNode, with io::readCompressedValues for every node's
 * values), reading each length and comparing it with the bytes left before
 * anything follows it.  Lengths only: values are never interpreted, so the
 * walk needs no knowledge of the value types beyond their sizes, which it
 * takes from OpenVDB's own types. */
#include "vdb_preflight.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <type_traits>
#include <vector>

/* OpenVDB's headers keep default visibility (io_vdb.cpp says why). */
#pragma GCC visibility push(default)
#include <openvdb/openvdb.h>
#include <openvdb/io/Compression.h>
#pragma GCC visibility pop

namespace {

/* A bounds-checked cursor over the file.  `size` is the end of what may be
 * read: the file's end, or while a grid is walked, the grid's end.  Reads
 * go through a window of the file, so the walk's many small reads and
 * skips (a leaf's mask, a chunk's header, then its bytes skipped) cost a
 * pread per window, not a seek and a refill each. */
enum { WINDOW = 1 << 16 };

struct Cursor {
    int fd;
    uint64_t size;
    uint64_t pos;
    const char *what; /* first failure, for the message */
    std::vector<unsigned char> win; /* file bytes [win_at, win_at + win_len) */
    uint64_t win_at, win_len;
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
    unsigned char *out = static_cast<unsigned char *>(dst);
    while (n) {
        if (!(c.pos >= c.win_at && c.pos < c.win_at + c.win_len)) {
            c.win.resize(WINDOW);
            ssize_t got = pread(c.fd, c.win.data(), WINDOW, (off_t)c.pos);
            if (got <= 0)
                return cur_fail(c, what);
            c.win_at = c.pos;
            c.win_len = (uint64_t)got;
        }
        uint64_t k = std::min<uint64_t>(n, c.win_at + c.win_len - c.pos);
        memcpy(out, c.win.data() + (c.pos - c.win_at), (size_t)k);
        out += k;
        c.pos += k;
        n -= k;
    }
    return true;
}

bool cur_seek(Cursor &c, uint64_t to, const char *what)
{
    if (to > c.size)
        return cur_fail(c, what);
    c.pos = to;
    return true;
}

bool cur_skip(Cursor &c, uint64_t n, const char *what)
{
    if (n > c.size - c.pos)
        return cur_fail(c, what);
    return cur_seek(c, c.pos + n, what);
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
bool grid_meta_fits(Cursor &c, uint32_t &flags)
{
    uint32_t count = 0;
    bool ok = cur_u32(c, flags, "grid compression") && cur_u32(c, count, "grid metadata count");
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
    return ok;
}

/* A linear map's fields as the file gives them (math::ScaleMap and its
 * kin store their voxel size beside their scale, and OpenVDB reads both
 * as stored): every entry finite, and the voxel size the length of each
 * index axis in the world, as OpenVDB computes it for a map it builds.
 * A fuzzed file gave a scale of 1 and a voxel size of -3 x 10^231, and so
 * a grid whose world box ran backwards.  "" when consistent. */
std::string transform_consistent(const openvdb::math::Transform &xf)
{
    openvdb::math::MapBase::ConstPtr map = xf.baseMap();
    if (!map->isLinear())
        return "";
    const openvdb::Mat4d m = map->getAffineMap()->getMat4();
    const openvdb::Vec3d h = xf.voxelSize();
    for (int a = 0; a < 3; a++) {
        /* OpenVDB's matrices act on row vectors: index axis a is row a */
        const double len = std::sqrt(m(a, 0) * m(a, 0) + m(a, 1) * m(a, 1) + m(a, 2) * m(a, 2));
        bool ok = std::isfinite(len) && std::isfinite(h[a]) && std::isfinite(m(3, a)) &&
                  std::fabs(h[a] - len) <= 1e-6 * len;
        if (!ok)
        {
            char buf[160];
            snprintf(buf, sizeof buf, "voxel size %g on axis %d is not its matrix's %g", h[a], a, len);
            return "corrupt transform (a " + map->type() + " whose " + buf + ")";
        }
    }
    return "";
}

/* The grid's transform, read by OpenVDB itself (math::Transform::read)
 * from a copy of at most 4 kB of its bytes, to learn its length: every map
 * OpenVDB knows is a name and a few hundred bytes at most. */
bool transform_fits(Cursor &c, uint32_t version, uint32_t major, uint32_t minor, std::string &why)
{
    std::string head((size_t)std::min<uint64_t>(c.size - c.pos, 4096), '\0');
    const uint64_t start = c.pos;
    uint32_t name_len = 0;
    if (head.size() < 4 || !cur_read(c, &head[0], head.size(), "grid transform")) {
        why = "truncated in the grid's transform";
        return false;
    }
    memcpy(&name_len, head.data(), 4);
    if (name_len > head.size() - 4) {
        why = "corrupt transform (its type name claims more bytes than the grid holds)";
        return false;
    }
    std::istringstream ss(head);
    ss.exceptions(std::ios::failbit | std::ios::badbit);
    openvdb::io::setVersion(ss, openvdb::VersionId(major, minor), version);
    try {
        openvdb::math::Transform xf;
        xf.read(ss);
        why = transform_consistent(xf);
        if (!why.empty())
            return false;
        if (cur_seek(c, start + (uint64_t)ss.tellg(), "grid transform"))
            return true;
        why = "truncated in the grid's transform";
        return false;
    } catch (...) {
        std::string type = head.substr(4, std::min<uint32_t>(name_len, 40));
        for (char &ch : type)
            if (ch < 0x20 || ch > 0x7e)
                ch = '?';
        why = "a transform OpenVDB cannot read (type '" + type + "')";
        return false;
    }
}

/* What OpenVDB's standard tree of one grid type reads, taken from its
 * types (a grid type of openvdb::GridTypes whose leaves are LeafNode's, so
 * not the two points grids): the value's size in a tile, in a chunk (a
 * half float when the grid is saved as half and its type is real,
 * io::RealToHalf), the kind of leaf, and the log2 sizes of the two
 * internal levels and the leaf. */
enum LeafKind { LEAF_VALUES, LEAF_BOOL, LEAF_MASK };

struct TreeLayout {
    uint64_t value_bytes;
    uint64_t chunk_value_bytes;
    bool half_real; /* io::HalfReader<true>: reads nothing for 0 values */
    LeafKind leaf;
    unsigned log2[3];
};

const char HALF_SUFFIX[] = "_HalfFloat"; /* GridDescriptor's, on a half grid's type */

bool tree_layout(const std::string &grid_type, TreeLayout &out)
{
    std::string type = grid_type;
    const size_t n = sizeof HALF_SUFFIX - 1;
    const bool half = type.size() > n && type.compare(type.size() - n, n, HALF_SUFFIX) == 0;
    if (half)
        type.resize(type.size() - n);
    openvdb::GridBase::Ptr grid;
    try {
        if (!openvdb::GridBase::isRegistered(type))
            return false;
        grid = openvdb::GridBase::createGrid(type);
    } catch (...) {
        return false;
    }
    bool plain = false; /* OpenVDB's own LeafNode, not a points leaf */
    return grid && grid->apply<openvdb::GridTypes>([&](const auto &typed) {
        using TreeT = typename std::decay_t<decltype(typed)>::TreeType;
        using ValueT = typename TreeT::ValueType;
        using N1 = typename TreeT::RootNodeType::ChildNodeType;
        using N2 = typename N1::ChildNodeType;
        using LeafT = typename N2::ChildNodeType;
        using Half = openvdb::io::RealToHalf<ValueT>;
        plain = std::is_same<LeafT, openvdb::tree::LeafNode<ValueT, LeafT::LOG2DIM>>::value;
        out.value_bytes = sizeof(ValueT);
        out.half_real = half && Half::isReal;
        out.chunk_value_bytes = out.half_real ? sizeof(typename Half::HalfT) : sizeof(ValueT);
        out.leaf = std::is_same<ValueT, bool>::value                  ? LEAF_BOOL
                   : std::is_same<ValueT, openvdb::ValueMask>::value ? LEAF_MASK
                                                                     : LEAF_VALUES;
        out.log2[0] = N1::LOG2DIM;
        out.log2[1] = N2::LOG2DIM;
        out.log2[2] = LeafT::LOG2DIM;
    }) && plain;
}

typedef std::array<int32_t, 3> Key;

std::string key_text(const Key &k)
{
    return "[" + std::to_string(k[0]) + ", " + std::to_string(k[1]) + ", " + std::to_string(k[2]) + "]";
}

/* One grid's tree: Tree::readTopology, then Tree::readBuffers. */
struct TreeWalk {
    Cursor &c;
    const TreeLayout &L;
    uint32_t compression;
    std::string why;
    /* per leaf in topology order: its value mask (words of 64 bits) and
     * origin, which the buffers must repeat */
    std::vector<uint64_t> leaf_masks;
    std::vector<Key> leaf_origins;

    bool fail(const std::string &w)
    {
        if (why.empty())
            why = w;
        return false;
    }

    bool mask(std::vector<uint64_t> &words, unsigned log2, const char *what)
    {
        words.assign(((size_t)1 << (3 * log2)) / 64, 0);
        return cur_read(c, words.data(), words.size() * 8, what) || fail(what);
    }

    static uint64_t count_on(const uint64_t *w, size_t n)
    {
        uint64_t k = 0;
        for (size_t i = 0; i < n; i++)
            k += (uint64_t)__builtin_popcountll(w[i]);
        return k;
    }

    /* io::bloscFromStream, io::unzipFromStream, or raw bytes: one chunk
     * that must decode to exactly `bytes`. */
    bool chunk(uint64_t bytes, const char *node)
    {
        const std::string where = std::string(node) + "'s values";
        if (!(compression & (openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ZIP)))
            return cur_skip(c, bytes, "truncated in a node's values") ||
                   fail("truncated in " + where);
        int64_t n = 0;
        if (!cur_i64(c, n, "truncated in a node's values"))
            return fail("truncated in " + where);
        if (n <= 0) {
            const uint64_t stored = (uint64_t)0 - (uint64_t)n;
            if (stored != bytes)
                return fail("corrupt tree (" + where + " are stored as " + std::to_string(stored) +
                            " bytes uncompressed, where the node holds " + std::to_string(bytes) + ")");
            return cur_skip(c, stored, "") || fail("truncated in " + where);
        }
        if ((uint64_t)n > c.size - c.pos)
            return fail("corrupt tree (" + where + " claim " + std::to_string(n) +
                        " compressed bytes; the grid has " + std::to_string(c.size - c.pos) + " left)");
        if (compression & openvdb::io::COMPRESS_BLOSC) {
            /* Blosc 1's header (blosc.h): version, versionlz, flags,
             * typesize, then uint32 nbytes, blocksize, cbytes.  Blosc trusts
             * cbytes as the size of the buffer OpenVDB hands it. */
            unsigned char h[16];
            if (n < 16 || !cur_read(c, h, 16, ""))
                return fail("corrupt tree (" + where + " are a blosc chunk of " + std::to_string(n) +
                            " bytes, shorter than its header)");
            uint32_t nbytes, cbytes;
            memcpy(&nbytes, h + 4, 4);
            memcpy(&cbytes, h + 12, 4);
            const bool memcpyed = h[2] & 0x2;
            if (nbytes != bytes || cbytes > (uint64_t)n || cbytes < 16 ||
                (memcpyed && 16 + (uint64_t)nbytes > cbytes))
                return fail("corrupt tree (" + where + " are a blosc chunk claiming " +
                            std::to_string(nbytes) + " bytes in " + std::to_string(cbytes) +
                            ", stored in " + std::to_string(n) + ", where the node holds " +
                            std::to_string(bytes) + ")");
            return cur_skip(c, (uint64_t)n - 16, "") || fail("truncated in " + where);
        }
        return cur_skip(c, (uint64_t)n, "") || fail("truncated in " + where);
    }

    /* io::readCompressedValues for a node of `count` values whose value
     * mask is `mask` (file version 222 on). */
    bool values(uint64_t count, const std::vector<uint64_t> &mask, const char *node)
    {
        int8_t meta = openvdb::io::NO_MASK_AND_ALL_VALS;
        if (!cur_read(c, &meta, 1, ""))
            return fail(std::string("truncated in ") + node + "'s values");
        using namespace openvdb::io;
        uint64_t extra = 0;
        if (meta == NO_MASK_AND_ONE_INACTIVE_VAL || meta == MASK_AND_ONE_INACTIVE_VAL)
            extra = L.value_bytes;
        else if (meta == MASK_AND_TWO_INACTIVE_VALS)
            extra = 2 * L.value_bytes;
        if (meta == MASK_AND_NO_INACTIVE_VALS || meta == MASK_AND_ONE_INACTIVE_VAL ||
            meta == MASK_AND_TWO_INACTIVE_VALS)
            extra += mask.size() * 8; /* the selection mask */
        if (!cur_skip(c, extra, ""))
            return fail(std::string("truncated in ") + node + "'s values");
        if ((compression & COMPRESS_ACTIVE_MASK) && meta != NO_MASK_AND_ALL_VALS)
            count = count_on(mask.data(), mask.size());
        if (L.half_real && count < 1)
            return true;
        return chunk(count * L.chunk_value_bytes, node);
    }

    /* InternalNode::readTopology at level 0 or 1, origin `o`. */
    bool internal(unsigned level, const Key &o)
    {
        const char *node = level == 0 ? "an upper internal node" : "a lower internal node";
        std::vector<uint64_t> child, value;
        if (!mask(child, L.log2[level], "truncated in an internal node's masks") ||
            !mask(value, L.log2[level], "truncated in an internal node's masks") ||
            !values((uint64_t)child.size() * 64, value, node))
            return false;
        const unsigned log2 = L.log2[level];
        unsigned child_total = 0;
        for (unsigned k = level + 1; k < 3; k++)
            child_total += L.log2[k];
        for (size_t w = 0; w < child.size(); w++)
            for (uint64_t bits = child[w]; bits; bits &= bits - 1) {
                const uint64_t i = w * 64 + (uint64_t)__builtin_ctzll(bits);
                const Key co = {o[0] + (int32_t)((i >> (2 * log2)) << child_total),
                                o[1] + (int32_t)(((i >> log2) & ((1u << log2) - 1)) << child_total),
                                o[2] + (int32_t)((i & ((1u << log2) - 1)) << child_total)};
                if (level == 1) {
                    std::vector<uint64_t> m;
                    if (!mask(m, L.log2[2], "truncated in a leaf's mask"))
                        return false;
                    leaf_masks.insert(leaf_masks.end(), m.begin(), m.end());
                    leaf_origins.push_back(co);
                } else if (!internal(level + 1, co)) {
                    return false;
                }
            }
        return true;
    }

    /* LeafNode::readBuffers of leaf `k`, of each kind (version 222 on). */
    bool leaf(size_t k)
    {
        const size_t words = ((size_t)1 << (3 * L.log2[2])) / 64;
        std::vector<uint64_t> m;
        Key origin;
        if (L.leaf == LEAF_MASK)
            return mask(m, L.log2[2], "truncated in a leaf's buffer") &&
                   (cur_read(c, origin.data(), 12, "") || fail("truncated in a leaf's buffer")) &&
                   same_origin(origin, k);
        if (!mask(m, L.log2[2], "truncated in a leaf's buffer"))
            return false;
        if (L.leaf == LEAF_BOOL)
            return (cur_read(c, origin.data(), 12, "") || fail("truncated in a leaf's buffer")) &&
                   same_origin(origin, k) && mask(m, L.log2[2], "truncated in a leaf's buffer");
        /* OpenVDB keeps the topology's mask or reloads this one, as its
         * stream is seekable or not; a writer writes the same mask twice. */
        if (memcmp(m.data(), &leaf_masks[k * words], words * 8) != 0)
            return fail("corrupt tree (a leaf's buffer at " + key_text(leaf_origins[k]) +
                        " has another value mask than its topology)");
        return values((uint64_t)words * 64, m, "a leaf");
    }

    /* A bool or mask leaf's buffer repeats its origin, which OpenVDB
     * takes as the leaf's: another origin would break the tree as a root
     * key off its grid does. */
    bool same_origin(const Key &origin, size_t k)
    {
        if (origin != leaf_origins[k])
            return fail("corrupt tree (a leaf's buffer gives origin " + key_text(origin) +
                        " to the leaf at " + key_text(leaf_origins[k]) + ")");
        return true;
    }

    /* Tree::readTopology (a uint32 buffer count), RootNode::readTopology
     * (the background, tile and child counts, the tiles, the children with
     * their topology), then Tree::readBuffers: each leaf's buffer, for the
     * root's children in the order of its map, sorted by key. */
    bool tree()
    {
        uint32_t buffers = 0, tiles = 0, children = 0;
        if (!cur_u32(c, buffers, "") || !cur_skip(c, L.value_bytes, "") || !cur_u32(c, tiles, "") ||
            !cur_u32(c, children, ""))
            return fail("truncated in the tree's root");
        if (buffers != 1)
            return fail("corrupt tree (its buffer count is " + std::to_string(buffers) +
                        "; OpenVDB writes 1)");
        const uint64_t need = (uint64_t)tiles * (12 + L.value_bytes + 1) + (uint64_t)children * 12;
        if (need > c.size - c.pos)
            return fail("corrupt tree (its root claims " + std::to_string(tiles) + " tiles and " +
                        std::to_string(children) + " children, which need at least " +
                        std::to_string(need) + " bytes; the grid has " + std::to_string(c.size - c.pos) +
                        ")");
        const int32_t dim = (int32_t)1 << (L.log2[0] + L.log2[1] + L.log2[2]);
        std::map<Key, std::pair<size_t, size_t>> order; /* child key -> its leaves */
        std::set<Key> keys;
        for (uint64_t n = 0; n < (uint64_t)tiles + children; n++) {
            Key k;
            if (!cur_read(c, k.data(), 12, ""))
                return fail("truncated in the tree's root");
            for (int a = 0; a < 3; a++)
                if ((k[a] & ~(dim - 1)) != k[a])
                    return fail("corrupt tree (a root entry at " + key_text(k) + " is not on its node's " +
                                std::to_string(dim) + "-voxel grid)");
            if (!keys.insert(k).second)
                return fail("corrupt tree (two root entries at " + key_text(k) + ")");
            if (n < tiles) {
                if (!cur_skip(c, L.value_bytes + 1, ""))
                    return fail("truncated in the tree's root");
                continue;
            }
            const size_t first = leaf_origins.size();
            if (!internal(0, k))
                return false;
            order[k] = std::make_pair(first, leaf_origins.size());
        }
        for (const auto &e : order)
            for (size_t k = e.second.first; k < e.second.second; k++)
                if (!leaf(k))
                    return false;
        return true;
    }
};

/* One grid's bytes from its position to `end`: compression flags and
 * metadata, transform, and unless it is an instance its tree.  Returns
 * false with why; *checked is false for a tree of a kind the walk does not
 * know (then the cursor has not moved past the transform). */
bool grid_fits(Cursor &c, uint32_t version, uint32_t major, uint32_t minor, const std::string &type,
               bool instance, uint64_t end, bool *checked, std::string &why)
{
    const uint64_t file_size = c.size;
    c.size = end; /* nothing of this grid lies beyond its end */
    uint32_t flags = 0;
    bool ok = true;
    *checked = true;
    TreeLayout L;
    if (!grid_meta_fits(c, flags)) {
        why = "corrupt metadata";
        ok = false;
    } else if (!transform_fits(c, version, major, minor, why)) {
        ok = false;
    } else if (instance) {
        /* the parent's tree */
    } else if (!tree_layout(type, L)) {
        *checked = false;
    } else {
        TreeWalk w{c, L, flags, "", {}, {}};
        ok = w.tree();
        why = w.why;
    }
    c.size = file_size;
    return ok;
}

/* A descriptor's unique name: the grid's name, then for the second and
 * later grids of one name a separator and a number (GridDescriptor). */
std::string grid_name(const std::string &unique)
{
    return unique.substr(0, unique.find('\x1e'));
}

} // namespace

/* Walks the .vdb layout that io::Archive::readHeader, MetaMap::readMeta and
 * io::File::readGridDescriptors read, then each grid (grid_fits), without
 * trusting a single length: magic, versions, offsets flag, UUID, file
 * metadata, grid count, then per grid its descriptor (name, type, instance
 * parent, grid/block/end byte positions) and its bytes. */
vdb_preflight_result vdb_preflight(const char *path)
{
    vdb_preflight_result r;
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        r.error = std::string("cannot open: ") + strerror(errno);
        return r;
    }
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        r.error = "not a regular file";
        return r;
    }
    Cursor c = {fd, (uint64_t)st.st_size, 0, NULL, {}, 0, 0};
    std::string &err = r.error;
    int64_t magic = 0;
    uint32_t version = 0, major = 0, minor = 0;
    int32_t count = 0, grids = 0;
    char offsets = 1;
    if (!cur_i64(c, magic, "file too short for the .vdb magic number")) {
        err = c.what;
    } else if (magic != (int64_t)openvdb::OPENVDB_MAGIC) {
        err = "not a .vdb file (wrong magic number)";
    } else if (!cur_u32(c, version, "truncated in the header (file version)")) {
        err = c.what;
    } else if (version < openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION ||
               version > openvdb::OPENVDB_FILE_VERSION + 16) {
        /* 222 is OpenVDB 2.0's (2013) format; OpenVDB 12 reads nothing
         * before 221 either. */
        err = "unsupported .vdb file version " + std::to_string(version) +
              " (wisp reads 222, OpenVDB 2.0's, and later; save it again with a current OpenVDB)";
    } else if (!cur_u32(c, major, "truncated in the header (library version)") ||
               !cur_u32(c, minor, "truncated in the header (library version)") ||
               !cur_read(c, &offsets, 1, "truncated in the header") ||
               !cur_skip(c, 36, "truncated in the header (UUID)") ||
               !cur_read(c, &count, 4, "truncated in the file metadata")) {
        err = c.what;
    } else if (count < 0) {
        err = "corrupt file metadata (negative count)";
    }
    /* File metadata: name, type name, then uint32 byte count + value. */
    for (int32_t i = 0; err.empty() && i < count; i++) {
        uint32_t nbytes;
        if (!cur_string(c, NULL, "truncated in the file metadata") ||
            !cur_string(c, NULL, "truncated in the file metadata") ||
            !cur_u32(c, nbytes, "truncated in the file metadata") ||
            !cur_skip(c, nbytes, "truncated in the file metadata"))
            err = c.what;
    }
    if (err.empty() && !cur_read(c, &grids, 4, "truncated before the grid count"))
        err = c.what;
    else if (err.empty() && grids < 0)
        err = "corrupt grid count";
    std::map<std::string, bool> checked_by_name; /* unique name -> tree checked */
    for (int32_t i = 0; err.empty() && i < grids; i++) {
        int64_t gpos, bpos, epos;
        std::string name, type, parent, why;
        const std::string which = "grid " + std::to_string(i);
        if (!cur_string(c, &name, "truncated in a grid descriptor (name)") ||
            !cur_string(c, &type, "truncated in a grid descriptor (type)") ||
            !cur_string(c, &parent, "truncated in a grid descriptor (parent)") ||
            !cur_i64(c, gpos, "truncated in a grid descriptor (offsets)") ||
            !cur_i64(c, bpos, "truncated in a grid descriptor (offsets)") ||
            !cur_i64(c, epos, "truncated in a grid descriptor (offsets)")) {
            err = c.what;
            break;
        }
        const std::string named = "grid '" + grid_name(name) + "' (number " + std::to_string(i) + ")";
        uint64_t end = c.size;
        if (offsets) {
            /* an instance has no tree, so no block: Archive::writeGridInstance
             * leaves its block position 0 */
            const bool block = (gpos <= bpos && bpos <= epos) || (!parent.empty() && bpos == 0);
            if (!((uint64_t)gpos == c.pos && gpos <= epos && block)) {
                err = "corrupt offsets in grid descriptor " + std::to_string(i);
                break;
            }
            if ((uint64_t)epos > c.size) {
                err = "truncated: " + which + " ends at byte " + std::to_string(epos) +
                      " but the file has " + std::to_string(c.size);
                break;
            }
            end = (uint64_t)epos;
        }
        bool checked = true;
        if (!grid_fits(c, version, major, minor, type, !parent.empty(), end, &checked, why)) {
            err = why + " in " + named;
            break;
        }
        if (!parent.empty()) {
            auto p = checked_by_name.find(parent);
            checked = p != checked_by_name.end() && p->second;
        }
        if (!checked && !offsets) {
            err = named + " holds a tree of type " + type +
                  ", which wisp cannot check before OpenVDB reads it, and the file has no grid "
                  "offsets (written to a stream), so OpenVDB reads every grid";
            break;
        }
        checked_by_name[name] = checked;
        if (!checked)
            r.unchecked.insert(grid_name(name));
        if (offsets && !cur_seek(c, end, "corrupt grid end offset"))
            err = c.what;
    }
    close(fd);
    return r;
}
