"""Hostile images (through `wisp compare`, which reads PNG, EXR and PFM) and
hostile .vdb files (through `wisp info` and `wisp import`): refused with
exit 2 and one clear line, in bounded time and memory, before allocating
what a header claims."""
import struct
from pathlib import Path
import subprocess
import zlib

import pytest

from conftest import (SOURCE_DIR, assert_bad_input, cloud_volume, run, write_json)


def chunk(kind, data):
    return (struct.pack(">I", len(data)) + kind + data +
            struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))


def png(w, h, raw):
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


@pytest.fixture
def good_png(tmp):
    path = tmp / "good.png"
    path.write_bytes(png(2, 2, b"\0" * (2 * (2 * 3 + 1))))
    return path


def compare(tmp, name, data, good):
    (tmp / name).write_bytes(data)
    return run(["compare", tmp / name, good], timeout=20)


def test_png_header_claims_10_to_12_pixels(tmp, good_png):
    r = compare(tmp, "huge.png", png(1000000, 1000000, b"\0" * 100), good_png)
    assert_bad_input(r, "1000000")
    assert r.seconds < 5


def test_png_header_claims_60000_squared(tmp, good_png):
    # 60000^2 RGB floats is 43 GB: above the limit, refused before reading.
    r = compare(tmp, "big.png", png(60000, 60000, b"\0" * 100), good_png)
    assert_bad_input(r, "60000")


def test_truncated_png(tmp, good_png):
    r = compare(tmp, "trunc.png", png(64, 64, b"\0" * (64 * 193))[:80], good_png)
    assert_bad_input(r, "trunc.png")


def test_truncated_png_one_line_message(tmp, good_png):
    # libpng's default error handler would also print "libpng error: Read
    # Error" on stderr; wisp's message is the only line.
    r = compare(tmp, "trunc.png", png(64, 64, b"\0" * (64 * 193))[:80], good_png)
    lines = [l for l in r.err.splitlines() if l.strip()]
    assert len(lines) == 1, r


def test_png_with_a_bad_crc(tmp, good_png):
    data = bytearray(png(2, 2, b"\0" * 14))
    data[29] ^= 0xff  # inside the IHDR crc
    r = compare(tmp, "crc.png", bytes(data), good_png)
    assert_bad_input(r, "crc.png")


@pytest.mark.parametrize("header", [b"PF\n99999999 99999999\n-1.0\n", b"PF\n-5 3\n-1.0\n",
                                    b"PF\n2 2\nnan\n", b"PF\n2 2\n0\n", b"PX\n2 2\n-1.0\n"])
def test_bad_pfm_headers(tmp, good_png, header):
    r = compare(tmp, "bad.pfm", header + b"\0" * 100, good_png)
    assert_bad_input(r, "bad.pfm")


def test_truncated_pfm(tmp, good_png):
    r = compare(tmp, "short.pfm", b"PF\n2 2\n-1.0\n" + b"\0" * 10, good_png)
    assert_bad_input(r, "short.pfm")


def test_pfm_with_nan_pixels(tmp, good_png):
    # A PFM may hold NaN; comparing it, even with itself, must not pass.
    data = b"PF\n2 2\n-1.0\n" + struct.pack("<12f", *([float("nan")] * 12))
    (tmp / "nan.pfm").write_bytes(data)
    r = run(["compare", tmp / "nan.pfm", tmp / "nan.pfm"])
    assert r.rc in (0, 1, 2), r
    if r.rc == 0:
        assert "within_tolerance: 0" in r.out, r


@pytest.fixture
def good_vdb(tmp):
    scene = write_json(tmp / "scene.json", {"volumes": [cloud_volume()]})
    out = tmp / "good.vdb"
    r = run(["bake", scene, "--res", "16", "-o", out, "--quiet"])
    assert r.rc == 0, r
    return out


def test_garbage_vdb(tmp):
    (tmp / "g.vdb").write_bytes(b"\x20BDV" + b"\xff" * 1000)
    assert_bad_input(run(["info", tmp / "g.vdb"]), "g.vdb")


@pytest.mark.parametrize("fraction", [0.005, 0.05, 0.15, 0.5, 0.95])
def test_truncated_vdb(tmp, good_vdb, fraction):
    # OpenVDB trusts the lengths inside the file: on a truncated .vdb,
    # openvdb::math::Transform::read would build a string of a garbage
    # length (gigabytes of memset, or the OOM killer) before failing with a
    # message thousands of characters long.  wisp refuses a truncated file
    # before OpenVDB reads it, quickly and in one line.
    data = good_vdb.read_bytes()
    (tmp / "t.vdb").write_bytes(data[:max(8, int(len(data) * fraction))])
    try:
        r = run(["info", tmp / "t.vdb"], timeout=8)
    except subprocess.TimeoutExpired:
        pytest.fail("wisp info on a truncated .vdb (%d of %d bytes) ran for more than 8 s"
                    % (max(8, int(len(data) * fraction)), len(data)))
    assert r.seconds < 5, r
    assert_bad_input(r, "t.vdb")


def vdb_u32(data, o):
    return struct.unpack_from("<I", data, o)[0]


def vdb_string_end(data, o):
    """The end of the string at o (a uint32 length, then its bytes)."""
    return o + 4 + vdb_u32(data, o)


def vdb_grid_count_offset(data):
    """Byte offset of a .vdb's grid count: io::Archive's header (magic, file
    and library versions, offsets flag, UUID), then the file's metadata
    (per entry a name, a type, a byte count and the value)."""
    o = 8 + 4 + 4 + 4 + 1 + 36
    count, o = vdb_u32(data, o), o + 4
    for _ in range(count):
        o = vdb_string_end(data, vdb_string_end(data, o))
        o += 4 + vdb_u32(data, o)
    return o


def root_counts_offset(data):
    """Byte offset of the first grid's root tile count in a .vdb that wisp
    wrote (one float grid, an axis-aligned scale-translate map): the layout
    of io::Archive's header, a grid descriptor, the grid's metadata and
    transform, Tree::readTopology's buffer count and the root's background
    value."""
    def u32(o):
        return vdb_u32(data, o)

    def string(o):
        return vdb_string_end(data, o)

    o = vdb_grid_count_offset(data)
    assert u32(o) >= 1
    o = string(string(string(o + 4)))  # grid count; name, type, instance parent
    o = struct.unpack_from("<q", data, o)[0]  # the grid's position
    o += 4                                    # compression flags
    count, o = u32(o), o + 4
    for _ in range(count):
        o = string(string(o))
        o += 4 + u32(o)
    n = u32(o)
    assert data[o + 4:o + 4 + n] in (b"UniformScaleTranslateMap", b"ScaleTranslateMap")
    o += 4 + n + 6 * 24  # translation, scale, voxel size, inverse scale, its square, 1 / 2 scale
    return o + 4 + 4     # buffer count, float background


@pytest.mark.parametrize("tiles,children", [(0xFFFFFFF0, 1), (0, 0x7FFFFFFF)])
def test_vdb_root_claiming_billions_of_nodes(tmp, good_vdb, tiles, children):
    # OpenVDB's RootNode::readTopology loops over the tile and child counts
    # the file gives, reading on past the end of the file: a 10 kB file
    # claiming 1.8 billion tiles (found by fuzz_vdb, kept below) kept it busy
    # for minutes.  wisp checks the counts against the grid's bytes first.
    data = bytearray(good_vdb.read_bytes())
    o = root_counts_offset(bytes(data))
    struct.pack_into("<II", data, o, tiles, children)
    (tmp / "t.vdb").write_bytes(bytes(data))
    r = run(["info", tmp / "t.vdb"], timeout=8)
    assert r.seconds < 5, r
    assert_bad_input(r, "t.vdb", "corrupt tree", "in grid 'density'")


@pytest.mark.parametrize("name", ["vdb_root_claims_1.8e9_tiles.vdb",
                                  # written to a stream (no grid offsets): 43 s before
                                  # the pre-flight walked such files too
                                  "vdb_stream_root_claims_2e9_tiles.vdb"])
def test_fuzzed_vdb_root_claims_are_refused_at_once(tmp, name):
    bad = Path(SOURCE_DIR) / "tests" / "data" / "bad" / name
    for cmd in (["info", bad], ["import", bad, "-o", tmp / "s.json"]):
        r = run(cmd, timeout=8)
        assert r.seconds < 5, r
        assert_bad_input(r, name, "corrupt tree")
    assert not (tmp / "s.json").exists()


def test_stream_written_vdb_reads_as_the_same_grid(tmp, good_vdb):
    # io::Archive writes a grid's bytes right after its descriptor whether
    # the stream is seekable or not; only the header's offsets flag (byte
    # 20) tells OpenVDB to read the grids in sequence.  The pre-flight walks
    # such a file grid by grid, and it reads as the same grid.
    data = bytearray(good_vdb.read_bytes())
    assert data[20] == 1
    data[20] = 0
    (tmp / "s.vdb").write_bytes(bytes(data))
    a, b = run(["info", good_vdb]), run(["info", tmp / "s.vdb"])
    assert a.rc == 0 and b.rc == 0, (a, b)
    tail = a.out[a.out.index("dimensions"):]
    assert tail == b.out[b.out.index("dimensions"):] and "mean" in tail, (a.out, b.out)


def test_fuzzed_vdb_root_key_off_its_node_grid(tmp):
    # A root child whose key in the file is not a multiple of its node's
    # 4096 voxels: OpenVDB reads it, then its own walks (the active box,
    # copyToDense) read outside the tree's nodes and crash (found by
    # fuzz_vdb). wisp's pre-flight checks the root's keys before the read.
    bad = Path(SOURCE_DIR) / "tests" / "data" / "bad" / "vdb_root_key_off_node_grid.vdb"
    for cmd in (["info", bad], ["import", bad, "-o", tmp / "s.json"]):
        r = run(cmd, timeout=20)
        assert_bad_input(r, "vdb_root_key_off_node_grid.vdb", "corrupt tree", "4096-voxel grid",
                         "grid 'density'")
    assert not (tmp / "s.json").exists()


def last_chunk(data):
    """Offset and value of the size field of a one-grid .vdb's last chunk
    (its last leaf's values): the int64, negative when the chunk is stored
    uncompressed, that counts the bytes from it to the file's end."""
    for o in range(len(data) - 8, 0, -1):
        n = struct.unpack_from("<q", data, o)[0]
        if n and abs(n) == len(data) - o - 8:
            return o, n
    raise AssertionError("no chunk runs to the end of the file")


def refused_by_info_and_import(tmp, data, *needles):
    (tmp / "t.vdb").write_bytes(data)
    for cmd in (["info", tmp / "t.vdb"], ["import", tmp / "t.vdb", "-o", tmp / "s.json"]):
        r = run(cmd, timeout=8)
        assert r.seconds < 5, r
        assert_bad_input(r, "t.vdb", "corrupt tree", "in grid 'density'", *needles)
    assert not (tmp / "s.json").exists()


def test_vdb_chunk_stored_uncompressed_claims_more_than_its_leaf(tmp, good_vdb):
    # OpenVDB 10's io::bloscFromStream reads a chunk stored uncompressed
    # (a negative size) into the leaf's buffer before it compares the two
    # sizes: 4 kB more than the leaf holds is a heap overflow (found by
    # fuzz_vdb, kept in tests/data/bad/).  The pre-flight walks every
    # node's and leaf's chunk first.
    data = good_vdb.read_bytes() + bytes(4096)
    o, n = last_chunk(good_vdb.read_bytes())
    data = data[:o] + struct.pack("<q", -(len(data) - o - 8)) + data[o + 8:]
    refused_by_info_and_import(tmp, data, "uncompressed", "where the node holds")


@pytest.mark.parametrize("field,delta,needle", [(12, 64, "blosc chunk claiming"),
                                                (4, 4096, "blosc chunk claiming"),
                                                (None, 1 << 40, "compressed bytes")])
def test_vdb_blosc_chunk_claims_more_than_it_has(tmp, good_vdb, field, delta, needle):
    # Blosc 1 trusts its header's compressed size (field 12) as the size of
    # the buffer OpenVDB reads the chunk into, and OpenVDB allocates the
    # chunk's own size (field None) as claimed; the header's uncompressed
    # size (field 4) must be the leaf's.
    data = bytearray(good_vdb.read_bytes())
    o, n = last_chunk(bytes(data))
    assert n > 0 and data[o + 8] == 2, "wisp writes blosc chunks (version 2 headers)"
    if field is None:
        struct.pack_into("<q", data, o, n + delta)
    else:
        at = o + 8 + field
        struct.pack_into("<I", data, at, struct.unpack_from("<I", data, at)[0] + delta)
    refused_by_info_and_import(tmp, bytes(data), needle)


@pytest.mark.parametrize("value", [-5.0, float("nan"), 1e300])
def test_vdb_voxel_size_that_is_not_its_scale(tmp, good_vdb, value):
    # A ScaleTranslateMap stores its voxel size beside its scale and OpenVDB
    # reads both as stored: fuzz_vdb made one whose voxel size was
    # -3 x 10^231 beside a scale of 1, and wisp placed the grid in a world
    # box that ran backwards.  The pre-flight compares the two.
    data = bytearray(good_vdb.read_bytes())
    o = root_counts_offset(bytes(data)) - 8 - 6 * 24 + 2 * 24  # the map's voxel size
    assert struct.unpack_from("<d", data, o)[0] == struct.unpack_from("<d", data, o - 24)[0]
    struct.pack_into("<d", data, o, value)
    (tmp / "t.vdb").write_bytes(bytes(data))
    for cmd in (["info", tmp / "t.vdb"], ["import", tmp / "t.vdb", "-o", tmp / "s.json"]):
        assert_bad_input(run(cmd), "t.vdb", "corrupt transform", "voxel size", "in grid 'density'")
    assert not (tmp / "s.json").exists()


def test_fuzzed_vdb_with_an_oversized_uncompressed_chunk(tmp):
    bad = Path(SOURCE_DIR) / "tests" / "data" / "bad" / "vdb_uncompressed_chunk_overflows_node.vdb"
    for cmd in (["info", bad], ["import", bad, "-o", tmp / "s.json"]):
        r = run(cmd, timeout=8)
        assert_bad_input(r, "vdb_uncompressed_chunk_overflows_node.vdb", "corrupt tree",
                         "uncompressed")
    assert not (tmp / "s.json").exists()


def test_half_float_vdb_reads_its_values(tmp):
    # A grid saved as half floats has chunks of 2-byte values and tiles of
    # 4-byte ones: the walk must follow both, and the values read are the
    # halves OpenVDB stored.
    vdb = pytest.importorskip("pyopenvdb")
    np = pytest.importorskip("numpy")
    values = (0.1 + 0.37 * np.arange(10 * 9 * 8).reshape(10, 9, 8) % 1.0).astype(np.float32)
    grid = vdb.FloatGrid()
    grid.copyFromArray(values)
    grid.name = "density"
    grid.saveFloatAsHalf = True
    vdb.write(str(tmp / "h.vdb"), grids=[grid])
    r = run(["info", tmp / "h.vdb"])
    assert r.rc == 0, r
    mean = float(r.out.split("mean")[1].split()[0])
    expect = float(values.astype(np.float16).astype(np.float64).mean())
    assert abs(mean - expect) < 1e-6 * expect, (mean, expect)  # printed to 9 digits


def test_vdb_grid_beyond_2_to_the_30_voxels_from_the_origin(tmp):
    # OpenVDB's parallel copyToDense splits the box at (min + max) >> 1 in
    # int32, which overflows for a box beyond 2^30 (fuzz_vdb's grid at
    # z = 1.1 x 10^9 crashed `wisp info`): such a box is copied serially.
    vdb = pytest.importorskip("pyopenvdb")
    grid = vdb.FloatGrid()
    grid.name = "density"
    acc = grid.getAccessor()
    z0 = 1107296256
    values = {(0, 0, z0): 0.25, (1, 0, z0): 0.5, (0, 1, z0 + 1): 1.0, (1, 1, z0 + 1): 2.0}
    for ijk, v in values.items():
        acc.setValueOn(ijk, v)
    vdb.write(str(tmp / "far.vdb"), grids=[grid])
    r = run(["info", tmp / "far.vdb"])
    assert r.rc == 0, r
    assert "[0, 0, %d] to [1, 1, %d]" % (z0, z0 + 1) in r.out, r
    mean = float(r.out.split("mean")[1].split()[0])
    assert abs(mean - sum(values.values()) / 8) < 1e-7, r  # the 2 x 2 x 2 box
    # a scene of it cannot be made: its bounds are floats, which cannot
    # tell z = 1107296256 from z + 2; import says so naming the .vdb
    r = run(["import", tmp / "far.vdb", "-o", tmp / "s.json"])
    assert_bad_input(r, "far.vdb", "the scene made of it does not load", "bounds")
    assert ".tmp" not in r.err, r
    assert not (tmp / "s.json").exists()


def with_grid_type(data, old, new):
    """The .vdb `data` (written with grid offsets) with its first
    descriptor's grid type `old` renamed `new`, and every grid's three byte
    positions moved to match: each descriptor is a name, a type and an
    instance parent, then the grid's, block's and end's positions (0 for an
    instance's block), and the next descriptor follows the grid's end."""
    def string(o):
        return vdb_string_end(data, o)

    o = vdb_grid_count_offset(data)
    grids, o = vdb_u32(data, o), o + 4
    at, descs = None, []
    for _ in range(grids):
        t = string(o)                  # the type, after the name
        if at is None:
            assert data[t + 4:string(t)] == old, data[t + 4:string(t)]
            at = t
        j = string(string(t))          # after the parent
        descs.append(j)
        o = struct.unpack_from("<q", data, j + 16)[0]  # the grid's end: the next descriptor
    delta = len(new) - len(old)
    out = bytearray(data)
    for j in descs:
        struct.pack_into("<3q", out, j, *[v + delta if v else 0
                                          for v in struct.unpack_from("<3q", data, j)])
    return bytes(out[:at]) + struct.pack("<I", len(new)) + new + bytes(out[at + 4 + len(old):])


def instanced_vdb(path):
    """pyopenvdb's file of a grid 'other' and a grid 'density' sharing its
    tree (io::Archive writes the second as an instance: no tree, block
    position 0)."""
    vdb = pytest.importorskip("pyopenvdb")
    grid = vdb.FloatGrid()
    grid.name = "other"
    acc = grid.getAccessor()
    for i in range(4):
        acc.setValueOn((i, 0, 0), 0.25 * (i + 1))
    inst = grid.copy()
    inst.name = "density"
    vdb.write(str(path), grids=[grid, inst])
    return path


def test_vdb_instance_grid_reads_its_parents_tree(tmp):
    # The pre-flight refused every instanced file ("corrupt offsets") for
    # its instance's block position 0.
    path = instanced_vdb(tmp / "inst.vdb")
    r = run(["info", path])
    assert r.rc == 0, r
    assert "grid 'other': float" in r.out and "grid 'density': float" in r.out, r
    mean = float(r.out.split("mean")[1].split()[0])
    assert abs(mean - 0.625) < 1e-7, r  # 0.25 + 0.5 + 0.75 + 1 over the 4 x 1 x 1 box
    r = run(["import", path, "-o", tmp / "s.json"])
    assert r.rc == 0, r


def test_vdb_instance_of_a_tree_the_walk_does_not_know(tmp):
    # 'density' is a float grid, but its tree is its parent's, typed as a
    # points tree the walk does not check: the tree is never read.  import
    # refuses it; info lists the grids from their metadata, where an
    # instance has no statistics, so it shows 'density' as empty (a known
    # limit of the metadata listing) and reads nothing.
    data = instanced_vdb(tmp / "inst.vdb").read_bytes()
    (tmp / "p.vdb").write_bytes(with_grid_type(data, b"Tree_float_5_4_3", b"Tree_ptidx32_5_4_3"))
    r = run(["import", tmp / "p.vdb", "-o", tmp / "s.json"])
    assert_bad_input(r, "p.vdb", "grid 'density' shares the tree of a grid whose tree")
    assert not (tmp / "s.json").exists()
    r = run(["info", tmp / "p.vdb"])
    assert r.rc == 0 and "grid 'other': ptidx32" in r.out, r


def test_vdb_grid_of_a_tree_the_walk_does_not_know(tmp, good_vdb):
    # A points tree (here a float grid's bytes under a point-index type) has
    # leaves the walk does not check, so its tree is never read: info lists
    # it from its metadata's statistics, and says, as import does, that
    # this 'density' holds no densities.
    data = with_grid_type(good_vdb.read_bytes(), b"Tree_float_5_4_3", b"Tree_ptidx32_5_4_3")
    (tmp / "p.vdb").write_bytes(data)
    good = run(["info", good_vdb])
    r = run(["info", tmp / "p.vdb"])
    assert_bad_input(r, "p.vdb", "holds ptidx32 values")
    assert "grid 'density': ptidx32" in r.out, r
    count = good.out.split("active voxels")[0].split()[-1]
    assert "%s active voxels" % count in r.out, (good.out, r.out)
    assert good.out.split("index bbox")[1].split("\n")[0] in r.out, r
    r = run(["import", tmp / "p.vdb", "-o", tmp / "s.json"])
    assert_bad_input(r, "p.vdb", "ptidx32")
    assert not (tmp / "s.json").exists()


def test_import_truncated_vdb_writes_nothing(tmp, good_vdb):
    data = good_vdb.read_bytes()
    (tmp / "t.vdb").write_bytes(data[:len(data) // 2])
    try:
        r = run(["import", tmp / "t.vdb", "-o", tmp / "scene2.json"], timeout=8)
    except subprocess.TimeoutExpired:
        pytest.fail("wisp import of a truncated .vdb ran for more than 8 s")
    assert r.rc in (1, 2), r
    assert not (tmp / "scene2.json").exists()


@pytest.fixture
def good_exr(tmp):
    scene = write_json(tmp / "s.json", {"image": {"width": 24, "height": 20},
                                        "volumes": [cloud_volume()]})
    out = tmp / "good.exr"
    r = run(["render", scene, "-o", out, "--quiet"], timeout=60)
    assert r.rc == 0, r
    return out


def exr_with_data_window(good, max_x, max_y):
    data = good.read_bytes()
    key = b"dataWindow\0box2i\0"
    i = data.index(key) + len(key) + 4  # after the attribute's size
    return data[:i] + struct.pack("<4i", 0, 0, max_x, max_y) + data[i + 16:]


def test_exr_header_claims_huge_sizes(tmp, good_exr):
    # 10^12 and 3.6e9 pixels: refused from the header, before allocating,
    # naming the file; a window past int32 is OpenEXR's own refusal.
    for mx, needle in ((999999, "1000000"), (60000, "60001"), (2 ** 31 - 2, "data window")):
        r = compare(tmp, "huge.exr", exr_with_data_window(good_exr, mx, mx if mx < 2 ** 30 else 5),
                    good_exr)
        assert_bad_input(r, "huge.exr", needle)
        assert r.seconds < 5, r
        assert len([l for l in r.err.splitlines() if l.strip()]) == 1, r


def test_not_an_exr_and_truncated_exr(tmp, good_exr):
    r = compare(tmp, "junk.exr", b"not an exr file\n" * 10, good_exr)
    assert_bad_input(r, "junk.exr", "not a readable openexr")
    data = good_exr.read_bytes()
    for frac in (0.05, 0.3, 0.6, 0.95):
        r = compare(tmp, "cut.exr", data[:int(len(data) * frac)], good_exr)
        assert_bad_input(r, "cut.exr")
        assert len([l for l in r.err.splitlines() if l.strip()]) == 1, r
