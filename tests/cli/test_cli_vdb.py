""".vdb grids as OpenVDB means them, through the wisp command: placement
(OpenVDB's index i at world transform(i), BoxSampler between the centres,
the background beyond the active voxels), the import -> bake round trip,
grid choice by name, and every bad grid refused with exit 2 naming the file
and the grid.  The data is made here with Debian's python3-openvdb; OpenVDB
itself (pyopenvdb's transforms, vdb_render's picture) is the reference."""
import json
import math
import shutil
import struct
import subprocess

import pytest

from conftest import run

vdb = pytest.importorskip("pyopenvdb")
np = pytest.importorskip("numpy")


@pytest.fixture(scope="module", autouse=True)
def needs_openvdb(tmp_path_factory):
    d = tmp_path_factory.mktemp("probe")
    (d / "probe.json").write_text(json.dumps({"volumes": [{"model": "uniform"}]}))
    r = run("bake", d / "probe.json", "--res", "1", "-o", d / "probe.vdb", "--quiet")
    if r.returncode == 1 and "without OpenVDB" in r.stderr:
        pytest.skip("built without OpenVDB")


def fog(name="density", background=0.0, voxel=0.1):
    g = vdb.FloatGrid(background)
    g.name = name
    g.gridClass = vdb.GridClass.FOG_VOLUME
    g.transform = vdb.createLinearTransform(voxelSize=voxel)
    return g


def active(grid):
    """{(i, j, k): value} of the active voxels, read by OpenVDB."""
    out = {}
    for it in grid.iterOnValues():
        assert it.count == 1, "a tile: the tests make voxels only"
        out[tuple(it.min)] = it.value
    return out


def read_pfm(path):
    data = open(path, "rb").read()
    head = data.split(b"\n", 3)
    assert head[0] == b"PF"
    w, h = map(int, head[1].split())
    assert float(head[2]) < 0  # little-endian
    a = np.frombuffer(head[3][:w * h * 12], dtype="<f4").reshape(h, w, 3)
    return a[::-1].astype(np.float64)  # top row first


# ---- round trip ------------------------------------------------------------


def test_one_voxel_comes_back_where_openvdb_put_it(tmp_path):
    g = fog(voxel=0.5)
    g.getAccessor().setValueOn((2, 2, 2), 0.75)
    vdb.write(str(tmp_path / "one.vdb"), grids=[g])
    r = run("import", tmp_path / "one.vdb", "-o", tmp_path / "one.json", "--density", 1)
    assert r.returncode == 0, r.stderr
    vol = json.loads((tmp_path / "one.json").read_text())["volumes"][0]
    assert vol["grid"] == "density"
    # OpenVDB: index 2 at world 1.0, its voxel box 1.0 -+ 0.25
    assert vol["bounds"] == {"min": [0.75] * 3, "max": [1.25] * 3}
    r = run("bake", tmp_path / "one.json", "--res", "1", "-o", tmp_path / "back.vdb", "--quiet")
    assert r.returncode == 0, r.stderr
    b = vdb.read(str(tmp_path / "back.vdb"), "density")
    assert active(b) == {(2, 2, 2): 0.75}  # not spread over (1..2)^3 at 0.125
    assert b.transform.indexToWorld((2, 2, 2)) == pytest.approx((1, 1, 1), abs=1e-12)
    assert b.transform.voxelSize() == pytest.approx((0.5, 0.5, 0.5), abs=1e-15)


def test_finer_bake_is_boxsampler(tmp_path):
    # Baked at three voxels per source voxel over the same bounds, the
    # centres sit at source index 2 - 1/3, 2, 2 + 1/3: BoxSampler's weights
    # (1 - |d|) per axis give 0.75 (2/3)^m with m the off-centre axes.
    g = fog(voxel=0.5)
    g.getAccessor().setValueOn((2, 2, 2), 0.75)
    vdb.write(str(tmp_path / "one.vdb"), grids=[g])
    assert run("import", tmp_path / "one.vdb", "-o", tmp_path / "one.json", "--density", 1).returncode == 0
    r = run("bake", tmp_path / "one.json", "--res", "3", "-o", tmp_path / "fine.vdb", "--quiet")
    assert r.returncode == 0, r.stderr
    b = vdb.read(str(tmp_path / "fine.vdb"), "density")
    vals = active(b)
    assert len(vals) == 27
    for ijk, v in vals.items():
        w = b.transform.indexToWorld(ijk)
        m = sum(1 for c in w if abs(c - 1.0) > 1e-9)
        assert v == pytest.approx(0.75 * (2.0 / 3.0) ** m, rel=1e-6), (ijk, w)


def test_asymmetric_grid_round_trips_bit_for_bit(tmp_path):
    rng = np.random.default_rng(7)
    a = rng.uniform(0.1, 1.0, size=(5, 3, 4)).astype(np.float32)  # x, y, z
    a[4, 2, 3] = 0.0  # an inactive corner inside the box
    g = fog(voxel=0.25)
    g.copyFromArray(a, ijk=(-3, 7, 1), tolerance=0)
    g.getAccessor().setValueOff((1, 9, 4), 0.0)
    vdb.write(str(tmp_path / "a.vdb"), grids=[g])
    want = active(vdb.read(str(tmp_path / "a.vdb"), "density"))
    assert run("import", tmp_path / "a.vdb", "-o", tmp_path / "a.json", "--density", 1).returncode == 0
    r = run("bake", tmp_path / "a.json", "--res", "5,3,4", "-o", tmp_path / "b.vdb", "--quiet")
    assert r.returncode == 0, r.stderr
    b = vdb.read(str(tmp_path / "b.vdb"), "density")
    assert active(b) == want  # the same index coordinates and float values
    src = vdb.read(str(tmp_path / "a.vdb"), "density")
    for ijk in want:
        assert b.transform.indexToWorld(ijk) == pytest.approx(src.transform.indexToWorld(ijk), abs=1e-12)


# ---- placement in a render ---------------------------------------------------

H = 0.1          # voxel size
W_PX, H_PX, FRAME = 160, 120, 2.4  # image, and its width in metres
CX, CY = 0.6, 0.3                  # where the top-view camera looks


def top_view_scene(vdb_path, density=1.0, cx=CX, cy=CY):
    """Emission only (no extinction): each pixel is the column integral of
    the density, so the image is the density projected along -z."""
    return {
        "image": {"width": W_PX, "height": H_PX, "spp": 1},
        "camera": {"type": "orthographic", "position": [cx, cy, 5], "look_at": [cx, cy, 0],
                   "up": [0, 1, 0], "width": FRAME},
        "background": 0, "ambient": 0, "lights": [],
        "march": {"jitter": False, "step": H / 16},
        "volumes": [{"name": "v", "model": "grid", "file": str(vdb_path),
                     "params": {"density": density},
                     "optics": {"absorption": 0, "scattering": 0, "emission": 1}}],
    }


def pixel_of(x, y, cx=CX, cy=CY):
    """Continuous pixel coordinates (column, row from the top) of world (x, y)."""
    px = W_PX / FRAME
    return (x - cx) * px + W_PX / 2, (cy - y) * px + H_PX / 2


def render(tmp_path, scene, name):
    sp = tmp_path / (name + ".json")
    sp.write_text(json.dumps(scene))
    r = run("render", sp, "-o", tmp_path / (name + ".pfm"))
    assert r.returncode == 0, r.stderr
    return read_pfm(tmp_path / (name + ".pfm"))[:, :, 0]


def test_no_ghost_sheets_outside_the_active_voxels(tmp_path):
    # An L of value-1 voxels seen from above: a long arm along x (y index
    # 0..2) and a short arm along y (x index 0..3, y index 0..7).  OpenVDB's
    # BoxSampler is non-zero only within one voxel of an active centre;
    # beyond that, in the L's notch as outside its box, every pixel must be
    # the background, 0 exactly.  (POV-Ray's df3 wrap would put a sheet of the
    # short arm's values on the long arm's far end, inside the notch.)
    a = np.zeros((14, 8, 5), dtype=np.float32)
    a[:, :3, :] = 1.0
    a[:4, :, :] = 1.0
    g = fog()
    g.copyFromArray(a, ijk=(2, -3, 1), tolerance=0)
    vdb.write(str(tmp_path / "l.vdb"), grids=[g])
    img = render(tmp_path, top_view_scene(tmp_path / "l.vdb"), "l")
    centres = [g.transform.indexToWorld(ijk) for ijk in active(g)]
    cols = np.arange(W_PX) + 0.5
    rows = np.arange(H_PX) + 0.5
    # each pixel centre's distance (max norm, in voxels) to the nearest centre
    xs = CX + (cols - W_PX / 2) * FRAME / W_PX
    ys = CY - (rows - H_PX / 2) * FRAME / W_PX
    X, Y = np.meshgrid(xs, ys)
    near = np.full(X.shape, np.inf)
    for (x, y, _) in centres:
        near = np.minimum(near, np.maximum(abs(X - x), abs(Y - y)) / H)
    outside = near > 1.0 + 1e-6
    # the notch: x index 6..15, y index 0..4 (the active box minus the L)
    notch = outside & (X > 6 * H) & (X < 15 * H) & (Y > 0) & (Y < 4 * H)
    assert notch.sum() > 300  # a real region of the image
    assert img[outside].max() == 0.0, "density outside the active voxels' reach"
    # and the L shows.  A column through 5 voxels of 1 integrates BoxSampler's
    # field to (5 - 1/4) h = 0.475 (a plateau between the outer centres, a
    # ramp from 1 to 1/2 over the half voxel beyond each); a quarter voxel
    # off an outer centre in x and y scales it by at least 0.75 each.
    inside = near < 0.25
    assert img[inside].max() == pytest.approx(0.475, abs=1e-4)
    assert img[inside].min() >= 0.475 * 0.75 ** 2 - 1e-4


def box_field_moments(n):
    """Per voxel of an n-voxel axis (centres at 0..n-1, the volume's box
    [-1/2, n - 1/2]): the integral W of BoxSampler's hat function (1 - |x|)
    over the box and its first moment M, in voxel units.  Inside voxels
    W = 1, M = i; an outer voxel loses the hat's outer half-voxel tail,
    W = 7/8 and M shifted inward by 1/12; a lone voxel keeps
    W = 3/4, M = 0."""
    if n == 1:
        return [0.75], [0.0]
    w = [1.0] * n
    m = [float(i) for i in range(n)]
    w[0] = w[-1] = 7.0 / 8.0
    m[0] = 1.0 / 12.0
    m[-1] = (n - 1) * 7.0 / 8.0 - 1.0 / 12.0
    return w, m


def test_rendered_centroid_is_openvdb_centroid(tmp_path):
    # A hard-edged block (8 x 6 x 4 voxels at index (3, -1, 5)) whose values
    # ramp along x and y, seen straight down.  Each pixel is the column
    # integral of BoxSampler's field, so the image centroid is that field's
    # centroid: in closed form (box_field_moments) from OpenVDB's voxel
    # values and its transform.  A voxel is 8 pixels and its faces and
    # centres lie on pixel boundaries, so the pixel sums integrate the
    # piecewise-linear field exactly: the bound is float rounding, 0.01
    # pixel.  POV-Ray's df3 rule (samples half a voxel lower, the wrap) puts
    # it 1.5 pixels off in x and 0.5 in y (measured with sampling 1; a block
    # of one value would not show it: the wrap keeps it uniform).  OpenVDB's own
    # centroid of the voxel values, which ignores the outer tails, must lie
    # within a tenth of a voxel (0.8 pixel) of it.
    n = (8, 6, 4)
    i0 = (3, -1, 5)
    a = np.zeros(n, dtype=np.float32)
    for i in range(n[0]):
        for j in range(n[1]):
            a[i, j, :] = 0.3 + 0.1 * i + 0.05 * j
    g = fog()
    g.copyFromArray(a, ijk=i0, tolerance=0)
    vdb.write(str(tmp_path / "box.vdb"), grids=[g])
    (wx, mx), (wy, my) = box_field_moments(n[0]), box_field_moments(n[1])
    tot = sx = sy = 0.0
    for i in range(n[0]):
        for j in range(n[1]):
            v = float(a[i, j, 0])
            tot += v * wx[i] * wy[j]
            sx += v * mx[i] * wy[j]
            sy += v * wx[i] * my[j]
    # index -> world through OpenVDB's transform (linear: exact at any point)
    fx, fy, _ = g.transform.indexToWorld((i0[0] + sx / tot, i0[1] + sy / tot, i0[2]))
    vals = active(g)
    tv = sum(vals.values())
    dx = sum(v * g.transform.indexToWorld(ijk)[0] for ijk, v in vals.items()) / tv
    dy = sum(v * g.transform.indexToWorld(ijk)[1] for ijk, v in vals.items()) / tv
    # the image: 160 x 120 pixels over 2 x 1.5 m (8 per voxel), its left and
    # top edges on voxel faces three voxels beyond the block's
    frame = 2.0
    cx = (i0[0] - 0.5 - 3) * H + frame / 2
    cy = (i0[1] + n[1] - 0.5 + 3) * H - frame * H_PX / W_PX / 2
    sc = top_view_scene(tmp_path / "box.vdb", cx=cx, cy=cy)
    sc["camera"]["width"] = frame
    img = render(tmp_path, sc, "box")
    px = W_PX / frame
    want = ((fx - cx) * px + W_PX / 2, (cy - fy) * px + H_PX / 2)
    vdb_c = ((dx - cx) * px + W_PX / 2, (cy - dy) * px + H_PX / 2)
    rows, cols = np.indices(img.shape)
    got = ((img * (cols + 0.5)).sum() / img.sum(), (img * (rows + 0.5)).sum() / img.sum())
    print("centroid: wisp %.4f, %.4f px; BoxSampler field %.4f, %.4f; OpenVDB voxels %.4f, %.4f"
          % (got + want + vdb_c))
    assert got[0] == pytest.approx(want[0], abs=0.01)
    assert got[1] == pytest.approx(want[1], abs=0.01)
    assert got[0] == pytest.approx(vdb_c[0], abs=0.8) and got[1] == pytest.approx(vdb_c[1], abs=0.8)

    # vdb_render's orthographic picture of the same file, straight down: the
    # middle of its lit silhouette is where OpenVDB puts the block (vdb_render
    # marches BoxSampler's field out to a voxel beyond the centres, wisp to
    # half a voxel, so the silhouettes differ in size but not in centre).
    exe = shutil.which("vdb_render")
    if not exe:
        pytest.skip("vdb_render not installed (Debian libopenvdb-tools)")
    ppm = tmp_path / "box.ppm"
    subprocess.run([exe, str(tmp_path / "box.vdb"), str(ppm), "-camera", "ortho", "-frame",
                    str(frame), "-res", "%dx%d" % (W_PX, H_PX), "-translate",
                    "%.17g,%.17g,5" % (cx, cy), "-lookat", "%.17g,%.17g,0" % (cx, cy), "-up", "0,1,0",
                    "-light", "0,0,1,1,1,1", "-cpus", "1"], check=True, timeout=60,
                   capture_output=True)
    data = ppm.read_bytes()
    parts = data.split(maxsplit=4)
    assert parts[0] == b"P6"
    pw, ph = int(parts[1]), int(parts[2])
    pix = np.frombuffer(parts[4][:pw * ph * 3], dtype=np.uint8).reshape(ph, pw, 3)
    lit = pix.sum(axis=2) > 0
    r_idx, c_idx = np.nonzero(lit)
    vr = ((c_idx.min() + c_idx.max() + 1) / 2, (r_idx.min() + r_idx.max() + 1) / 2)
    wl = img > 0
    r_idx, c_idx = np.nonzero(wl)
    wr = ((c_idx.min() + c_idx.max() + 1) / 2, (r_idx.min() + r_idx.max() + 1) / 2)
    print("silhouette middle: vdb_render %.1f, %.1f px; wisp %.1f, %.1f px" % (vr + wr))
    assert vr[0] == pytest.approx(wr[0], abs=1.0) and vr[1] == pytest.approx(wr[1], abs=1.0), (vr, wr)


# ---- grid choice and bad grids ----------------------------------------------


def write(path, *grids):
    vdb.write(str(path), grids=list(grids))
    return path


def one(name="density", value=1.0, ijk=(0, 0, 0)):
    g = fog(name)
    g.getAccessor().setValueOn(ijk, value)
    return g


def assert_refused(r, *words):
    assert r.returncode == 2, r
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    assert len(lines) == 1, r.stderr
    for w in words:
        assert w in r.stderr, (w, r.stderr)
    for bad in (".tmp", "set_grid", "read_vdb", "vdb_read"):
        assert bad not in r.stderr, r.stderr


def bad_cases(tmp_path):
    ls = vdb.createLevelSetSphere(radius=0.5, voxelSize=0.1)
    ls.name = "density"
    vec = vdb.Vec3SGrid()
    vec.name = "density"
    vec.getAccessor().setValueOn((0, 0, 0), (1, 2, 3))
    fr = one()
    fr.transform = vdb.createFrustumTransform(xyzMin=(0, 0, 0), xyzMax=(10, 10, 10), taper=0.5,
                                              depth=5.0)
    neg = one()
    neg.getAccessor().setValueOn((4, -5, 6), -0.8)
    nan = one()
    nan.getAccessor().setValueOn((-4, 5, 7), float("nan"))
    return {
        "no_density": (write(tmp_path / "no_density.vdb", one("flame"), one("heat")),
                       ["no grid named 'density'", "'flame' (float", "'heat' (float"]),
        "vec3": (write(tmp_path / "vec3.vdb", vec), ["'density'", "vec3s"]),
        "two": (write(tmp_path / "two.vdb", one(), one(ijk=(1, 1, 1))),
                ["2 grids are named 'density'"]),
        "negative": (write(tmp_path / "negative.vdb", neg), ["'density'", "-0.8", "[4, -5, 6]"]),
        "nan": (write(tmp_path / "nan.vdb", nan), ["'density'", "nan", "[-4, 5, 7]"]),
        "level_set": (write(tmp_path / "level_set.vdb", ls), ["'density'", "level set", "--level-set"]),
        "frustum": (write(tmp_path / "frustum.vdb", fr), ["'density'", "Frustum"]),
    }


@pytest.mark.parametrize("case", ["no_density", "vec3", "two", "negative", "nan", "level_set",
                                  "frustum"])
def test_bad_grid_exits_2_naming_file_and_grid(tmp_path, case):
    path, words = bad_cases(tmp_path)[case]
    out = tmp_path / "scene.json"
    out.write_text("a good file that must survive")
    r = run("import", path, "-o", out)
    assert_refused(r, str(path), *words)
    assert out.read_text() == "a good file that must survive"
    assert sorted(p.name for p in tmp_path.iterdir() if "scene" in p.name) == ["scene.json"]
    # the scene reader says the same, with the scene's file and JSON path
    sp = tmp_path / "s.json"
    sp.write_text(json.dumps({"volumes": [{"model": "grid", "file": path.name}]}))
    r = run("render", sp, "-o", tmp_path / "x.png", "--width", 8, "--height", 8)
    assert_refused(r, "s.json", "volumes[0].file", path.name, *words)
    assert not (tmp_path / "x.png").exists()


def test_info_lists_every_grid_and_describes_an_empty_one(tmp_path):
    path = write(tmp_path / "m.vdb", fog("density"), one("flame", 2.0, (1, 2, 3)), vdb.Vec3SGrid())
    r = run("info", path, "--json")
    assert r.returncode == 0, r.stderr
    i = json.loads(r.stdout)
    assert i["grid_count"] == 3
    assert sorted((g["name"], g["value_type"], g["active_voxels"]) for g in i["grids"]) == [
        ("", "vec3s", 0), ("density", "float", 0), ("flame", "float", 1)]
    by_name = {g["name"]: g for g in i["grids"]}
    flame = by_name["flame"]
    assert flame["class"] == "fog volume"
    assert flame["index_bbox"] == {"min": [1, 2, 3], "max": [1, 2, 3]}
    assert flame["world_bbox"]["min"] == pytest.approx([0.05, 0.15, 0.25], abs=1e-12)
    assert flame["world_bbox"]["max"] == pytest.approx([0.15, 0.25, 0.35], abs=1e-12)
    assert flame["voxel_size"] == pytest.approx([0.1] * 3, abs=1e-15)
    assert flame["matrix"][:4] == pytest.approx([0.1, 0, 0, 0], abs=1e-15)
    assert by_name["density"]["empty"] is True and i["dims"] == [0, 0, 0]
    # the flame grid by name
    r = run("info", path, "--grid", "flame", "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["max"] == 2.0
    # a grid that is not there is an error, listing what is
    assert_refused(run("info", path, "--grid", "smoke"), str(path), "'smoke'", "'flame' (float")


def test_grid_by_name_in_import_and_scene(tmp_path):
    path = write(tmp_path / "fire.vdb", one("flame", 0.5, (1, 2, 3)), one("heat", 2.0, (4, 4, 4)))
    r = run("import", path, "--grid", "heat", "-o", tmp_path / "h.json", "--density", 1)
    assert r.returncode == 0, r.stderr
    doc = json.loads((tmp_path / "h.json").read_text())
    assert doc["volumes"][0]["grid"] == "heat"
    assert doc["volumes"][0]["bounds"]["min"] == pytest.approx([0.35] * 3, abs=1e-12)
    r = run("bake", tmp_path / "h.json", "--res", "1", "-o", tmp_path / "h.vdb", "--quiet")
    assert r.returncode == 0, r.stderr
    # 0.35 and 0.45 are not floats: the bake's centre lands a few 1e-7 of
    # a voxel off index 4 (float coordinates), and BoxSampler blends that
    # much of the background in
    back = active(vdb.read(str(tmp_path / "h.vdb"), "density"))
    assert list(back) == [(4, 4, 4)]
    assert back[(4, 4, 4)] == pytest.approx(2.0, rel=1e-5)
    doc["volumes"][0]["grid"] = "smoke"
    (tmp_path / "bad.json").write_text(json.dumps(doc))
    r = run("render", tmp_path / "bad.json", "-o", tmp_path / "x.png")
    assert_refused(r, "bad.json", "'smoke'", "'flame' (float", "'heat' (float")


def test_level_set_converted_on_request(tmp_path):
    ls = vdb.createLevelSetSphere(radius=0.5, voxelSize=0.1, halfWidth=3.0)
    ls.name = "density"
    path = write(tmp_path / "ls.vdb", ls)
    r = run("import", path, "--level-set", "-o", tmp_path / "ls.json", "--density", 1)
    assert r.returncode == 0, r.stderr
    doc = json.loads((tmp_path / "ls.json").read_text())
    assert doc["volumes"][0]["level_set_to_fog"] is True
    r = run("info", path, "--level-set", "--json")
    assert r.returncode == 0, r.stderr
    i = json.loads(r.stdout)
    # sdfToFogVolume: 1 deep inside, 0 at and beyond the surface
    assert i["max"] == 1.0 and i["min"] == 0.0
    # inside the sphere: the active box is within radius + half a voxel
    assert all(abs(c) <= 0.5 + 0.05 + 1e-9 for c in i["bounds"]["min"] + i["bounds"]["max"])


@pytest.mark.parametrize("integrator", ["exact", "pov37"])
def test_cache_and_skipping_keep_the_placement(tmp_path, integrator):
    # The density cache (a background-bordered lattice read in float) and
    # empty-space skipping (cells proved empty from that cache) must give
    # what the model gives: skipping bit for bit (it never changes a value),
    # the cache to float rounding of BoxSampler's blend (bound 1e-5 of the
    # brightest pixel; a half-voxel offset would differ by tens of percent
    # at every face).  A lit, scattering, asymmetric block with a non-zero
    # background, so shadows and the border nodes take part.
    a = np.zeros((9, 6, 4), dtype=np.float32)
    a[:, :2, :] = 1.0
    a[:3, :, :] = 0.6
    g = fog(background=0.05)
    g.copyFromArray(a, ijk=(4, -2, 3), tolerance=0)
    vdb.write(str(tmp_path / "c.vdb"), grids=[g])
    base = {
        "image": {"width": 64, "height": 48, "spp": 1},
        "camera": {"position": [0.3, -1.2, 1.4], "look_at": [0.85, 0.0, 0.5], "fov": 45},
        "background": 0, "ambient": 0.05,
        "lights": [{"type": "directional", "direction": [0.6, 0.5, -1], "color": 1}],
        "volumes": [{"name": "v", "model": "grid", "file": str(tmp_path / "c.vdb"),
                     "params": {"density": 20},
                     "optics": {"absorption": 0.1, "scattering": 1}}]}
    imgs = {}
    for cache in ("auto", "off"):
        for skip in (True, False):
            sc = json.loads(json.dumps(base))
            sc["march"] = {"integrator": integrator, "cache": cache, "skip": skip,
                           "jitter": False}
            imgs[cache, skip] = render(tmp_path, sc, "c_%s_%s" % (cache, skip))
    assert imgs["auto", True].max() > 0.05  # the block is lit and visible
    assert np.array_equal(imgs["auto", True], imgs["auto", False])
    assert np.array_equal(imgs["off", True], imgs["off", False])
    top = imgs["off", True].max()
    print("%s: cache vs model max difference %.3g of the brightest pixel %.4f" % (
        integrator, np.abs(imgs["auto", True] - imgs["off", True]).max() / top, top))
    assert np.abs(imgs["auto", True] - imgs["off", True]).max() <= 1e-5 * top


@pytest.mark.parametrize("volume,path,words", [
    ({"model": "grid", "file": "d.df3", "grid": "density"}, "volumes[0].grid", ["df3"]),
    ({"model": "cloud", "grid": "density"}, "volumes[0].grid", ["only the grid model"]),
    ({"model": "grid", "file": "one.vdb", "grid": 3}, "volumes[0].grid", []),
    ({"model": "grid", "file": "one.vdb", "grid": ""}, "volumes[0].grid", []),
    ({"model": "grid", "file": "one.vdb", "level_set_to_fog": 1}, "volumes[0].level_set_to_fog",
     ["true or false"]),
    ({"model": "grid", "file": "d.df3", "level_set_to_fog": True}, "volumes[0].level_set_to_fog",
     [".vdb"]),
])
def test_grid_keys_are_checked(tmp_path, volume, path, words):
    write(tmp_path / "one.vdb", one())
    (tmp_path / "d.df3").write_bytes(struct.pack(">HHH", 1, 1, 1) + b"\x80")
    sp = tmp_path / "s.json"
    sp.write_text(json.dumps({"volumes": [volume]}))
    r = run("render", sp, "-o", tmp_path / "x.png", "--width", 8, "--height", 8)
    assert_refused(r, "s.json", path, *words)


# ---- affine transforms -------------------------------------------------------


def l_shape(transform):
    """An L of voxels (asymmetric under every turn), placed by transform."""
    g = fog()
    g.transform = transform
    acc = g.getAccessor()
    for i in range(0, 8):
        acc.setValueOn((i, 0, 0), 1.0)
    for j in range(1, 4):
        acc.setValueOn((0, j, 0), 0.5)
    acc.setValueOn((7, 0, 1), 2.0)
    return g


def row_vector(m):
    """OpenVDB's matrices act on row vectors: the transpose of wisp's."""
    return [[m[c][r] for c in range(4)] for r in range(4)]


@pytest.mark.parametrize("integrator", ["exact", "pov37"])
def test_rotated_vdb_renders_as_its_grid_turned_by_the_scene(tmp_path, integrator):
    """A .vdb whose transform turns its index axes 90 degrees about z (and
    scales them by 0.1 and 0.15, and moves them) renders as the same voxels
    with an axis-aligned transform, turned by the scene's "transform": the
    same picture up to float rounding (cos 90 degrees is 6e-17 in the
    scene's composition, 0 in the file's matrix).  And not as the unturned
    grid: the L must turn."""
    own = [[0, -0.15, 0, 0.2], [0.1, 0, 0, -0.1], [0, 0, 0.1, 0.05], [0, 0, 0, 1]]
    turned = write(tmp_path / "turned.vdb",
                   l_shape(vdb.createLinearTransform(row_vector(own))))
    straight = write(tmp_path / "straight.vdb", l_shape(vdb.createLinearTransform(
        row_vector([[0.1, 0, 0, 0], [0, 0.15, 0, 0], [0, 0, 0.1, 0], [0, 0, 0, 1]]))))
    a = top_view_scene(turned, cx=0, cy=0.3)
    a["march"]["integrator"] = integrator
    b = json.loads(json.dumps(a))
    b["volumes"][0]["file"] = str(straight)
    b["volumes"][0]["transform"] = {"rotate": [0, 0, 90], "translate": [0.2, -0.1, 0.05]}
    c = json.loads(json.dumps(b))
    del c["volumes"][0]["transform"]
    ia, ib, ic = render(tmp_path, a, "a"), render(tmp_path, b, "b"), render(tmp_path, c, "c")
    print("turned .vdb against the scene's turn: max %.3g of peak %.3g; against unturned MAE %.3g"
          % (np.abs(ia - ib).max(), ia.max(), np.abs(ia - ic).mean()))
    assert ia.max() > 0.05
    assert np.abs(ia - ib).max() <= 1e-5 * ia.max(), np.abs(ia - ib).max()
    assert np.abs(ia - ic).mean() > 0.1 * ia.mean()
    # the L's long arm (0.8 m against 0.45 m) runs along world y when
    # turned, along x when not
    ys, xs = np.nonzero(ia > 0.05 * ia.max())
    assert np.ptp(ys) > np.ptp(xs) + 8, (np.ptp(xs), np.ptp(ys))
    ys, xs = np.nonzero(ic > 0.05 * ic.max())
    assert np.ptp(xs) > np.ptp(ys) + 8, (np.ptp(xs), np.ptp(ys))
    r = run("info", turned, "--json")
    assert r.returncode == 0, r.stderr
    # wisp import frames the placed grid: its camera looks at the world
    # centre of the L's box (own frame [-0.05, 0.75] x [-0.075, 0.525] x
    # [-0.05, 0.15] turned 90 degrees and moved by (0.2, -0.1, 0.05))
    r = run("import", turned, "-o", tmp_path / "imported.json")
    assert r.returncode == 0, r.stderr
    look = json.loads((tmp_path / "imported.json").read_text())["camera"]["look_at"]
    assert look == pytest.approx([0.2 - 0.225, -0.1 + 0.35, 0.05 + 0.05], abs=1e-9)


def test_bake_of_a_transformed_volume_writes_the_transform(tmp_path):
    """wisp bake of a turned, scaled volume to .vdb: OpenVDB places each
    voxel centre at the volume's transform of the voxel's centre in the
    volume's own frame (within 2e-7 m: the volume keeps its bounds in float,
    2^-24 of 0.5 m, times the scale 2, with a margin), and reading the file back renders the same
    picture as the volume itself: pov37 MAE below 0.01 (measured 0.0054,
    all of it at the box's edges, where the .vdb's trilinear read blends
    the hard face over a voxel, a 20x10x8 grid seen at 64x48 pixels)."""
    vol = {"name": "v", "model": "uniform", "params": {"density": 2},
           "bounds": {"min": [-0.5, -0.25, -0.2], "max": [0.5, 0.25, 0.2]},
           "transform": {"translate": [0.3, 0.1, 0], "rotate": [10, 20, 30], "scale": [1.5, 1, 2]}}
    sp = tmp_path / "s.json"
    sp.write_text(json.dumps({"volumes": [vol]}))
    out = tmp_path / "b.vdb"
    r = run("bake", sp, "--res", "20,10,8", "-o", out, "--quiet")
    assert r.returncode == 0, r.stderr
    g = vdb.read(str(out), "density")
    # T R S of the scene format (docs/scene-format.md), written out here
    lo, hi = np.array([-0.5, -0.25, -0.2]), np.array([0.5, 0.25, 0.2])
    h = (hi - lo) / np.array([20, 10, 8])
    rx, ry, rz = np.radians([10, 20, 30])
    Rx = np.array([[1, 0, 0], [0, np.cos(rx), -np.sin(rx)], [0, np.sin(rx), np.cos(rx)]])
    Ry = np.array([[np.cos(ry), 0, np.sin(ry)], [0, 1, 0], [-np.sin(ry), 0, np.cos(ry)]])
    Rz = np.array([[np.cos(rz), -np.sin(rz), 0], [np.sin(rz), np.cos(rz), 0], [0, 0, 1]])
    L = Rz @ Ry @ Rx @ np.diag([1.5, 1, 2])
    (i0, j0, k0), _ = g.evalActiveVoxelBoundingBox()
    for v in [(0, 0, 0), (19, 0, 0), (0, 9, 7), (19, 9, 7), (5, 3, 2)]:
        local = lo + (np.array(v) + 0.5) * h
        want = L @ local + np.array([0.3, 0.1, 0])
        got = np.array(g.transform.indexToWorld((i0 + v[0], j0 + v[1], k0 + v[2])))
        assert np.abs(got - want).max() < 2e-7, (v, got, want)
    # a df3 bake keeps its voxels in the volume's own frame and records the
    # placement in its side file, as the scene format writes it
    r = run("bake", sp, "--res", "20,10,8", "-o", tmp_path / "b.df3", "--quiet")
    assert r.returncode == 0, r.stderr
    side = json.loads((tmp_path / "b.df3.json").read_text())
    m = np.array(side["transform"]["matrix"]).reshape(4, 4)
    assert np.abs(m[:3, :3] - L).max() < 1e-15 and list(m[:3, 3]) == [0.3, 0.1, 0]
    assert side["bounds"]["min"] == pytest.approx([-0.5, -0.25, -0.2], abs=1e-7)
    # and the file renders where the volume does
    scene = {"image": {"width": 64, "height": 48}, "background": 1, "ambient": 0, "lights": [],
             "camera": {"position": [0.5, -4, 1], "look_at": [0.3, 0.1, 0], "fov": 40},
             "march": {"integrator": "pov37", "shadows": "none"},
             "volumes": [dict(vol, optics={"absorption": 1, "scattering": 0})]}
    ref = render(tmp_path, scene, "ref")
    scene["volumes"] = [{"name": "v", "model": "grid", "file": str(out),
                         "optics": {"absorption": 1, "scattering": 0}}]
    back = render(tmp_path, scene, "back")
    print("baked .vdb against the volume: MAE %.4g over %d box pixels" % (
        np.abs(ref - back).mean(), (ref < 0.9).sum()))
    assert (ref < 0.9).sum() > 200
    assert np.abs(ref - back).mean() < 1e-2, np.abs(ref - back).mean()
