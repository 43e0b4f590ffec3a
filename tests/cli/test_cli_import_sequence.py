"""`wisp import` of a numbered sequence (fluid_data_####.vdb): one scene
whose grid volume names the pattern, with one camera and one density for
the whole sequence, picked over every frame.

The frames are made here with Debian's python3-openvdb: a block that grows
and rises frame by frame, after a first frame with an empty grid (as
Mantaflow's first frames are).  The reference is the single-file import
of a .vdb holding the union of every frame's voxels: its camera and density
are what the sequence's must be, since they depend on the bounds alone."""
import json
import os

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


def grid(blocks, value=0.5):
    g = vdb.FloatGrid(0.0)
    g.name = "density"
    g.gridClass = vdb.GridClass.FOG_VOLUME
    g.transform = vdb.createLinearTransform(voxelSize=0.1)
    for origin, shape in blocks:
        g.copyFromArray(np.full(shape, value, np.float32), ijk=origin, tolerance=0)
    return g


def frame_block(f):
    return (0, 0, f), (4 + f, 4 + f, 2 * f)


def make_sequence(folder, frames=range(1, 6), bad=None):
    os.makedirs(folder, exist_ok=True)
    for f in frames:
        blocks = [] if f == 1 else [frame_block(f)]
        vdb.write(os.path.join(folder, "fluid_data_%04d.vdb" % f),
                  grids=[grid(blocks, -0.5 if f == bad else 0.5)])


def test_one_scene_one_camera_one_density(tmp_path):
    make_sequence(tmp_path / "cache")
    r = run("import", tmp_path / "cache" / "fluid_data_####.vdb", "-o", tmp_path / "seq.json")
    assert r.returncode == 0, r.stderr
    assert "frames 1 to 5, 5 files, 1 with an empty grid" in r.stderr
    seq = json.loads((tmp_path / "seq.json").read_text())
    v = seq["volumes"][0]
    assert v["file"] == "cache/fluid_data_####.vdb"
    assert "bounds" not in v  # each frame keeps its own
    # the reference: one .vdb with every frame's voxels (frames 2..5)
    vdb.write(str(tmp_path / "union.vdb"), grids=[grid([frame_block(f) for f in range(2, 6)])])
    r = run("import", tmp_path / "union.vdb", "-o", tmp_path / "union.json")
    assert r.returncode == 0, r.stderr
    uni = json.loads((tmp_path / "union.json").read_text())
    assert seq["camera"] == uni["camera"]
    assert v["params"]["density"] == uni["volumes"][0]["params"]["density"]
    # and the per-frame imports would each pick another density (why this exists)
    dens = set()
    for f in (2, 5):
        r = run("import", tmp_path / "cache" / ("fluid_data_%04d.vdb" % f), "-o", tmp_path / "f.json")
        assert r.returncode == 0, r.stderr
        dens.add(json.loads((tmp_path / "f.json").read_text())["volumes"][0]["params"]["density"])
    assert len(dens) == 2
    # each non-empty frame, put in place of the pattern, renders with the scene's camera
    for f in (2, 5):
        text = (tmp_path / "seq.json").read_text().replace("####", "%04d" % f)
        (tmp_path / ("f%d.json" % f)).write_text(text)
        r = run("render", tmp_path / ("f%d.json" % f), "-o", tmp_path / ("f%d.png" % f),
                "--width", "32", "--height", "18", "--quiet")
        assert r.returncode == 0, r.stderr


def test_bad_frame_exits_2_naming_its_file(tmp_path):
    make_sequence(tmp_path / "cache", bad=4)
    out = tmp_path / "seq.json"
    out.write_text("precious")
    r = run("import", tmp_path / "cache" / "fluid_data_####.vdb", "-o", out)
    assert r.returncode == 2, r.stderr
    assert "fluid_data_0004.vdb" in r.stderr and "'density'" in r.stderr, r.stderr
    assert out.read_text() == "precious"
    assert not [p for p in tmp_path.iterdir() if ".tmp" in p.name]


@pytest.mark.parametrize("case,args,message", [
    ("no_match", ["cache/other_####.vdb"], "no file matches"),
    ("two_runs", ["cache/f_##_##.vdb"], "one run of '#'"),
    ("bounds", ["cache/fluid_data_####.vdb", "--bounds", "0,0,0,1,1,1"], "--bounds would stretch"),
    ("df3", ["cache/fluid_data_####.df3"], "a numbered sequence is read from .vdb files"),
    ("all_empty", ["cache/empty_####.vdb"], "has no active voxels in any of the 2 frames"),
])
def test_bad_sequences_exit_2(tmp_path, case, args, message):
    make_sequence(tmp_path / "cache")
    for f in (1, 2):
        vdb.write(str(tmp_path / "cache" / ("empty_%04d.vdb" % f)), grids=[grid([])])
    r = run("import", *[str(tmp_path / a) if a.startswith("cache/") else a for a in args],
            "-o", tmp_path / "seq.json")
    assert r.returncode == 2, (case, r.stderr)
    assert message in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "seq.json").exists()


def test_empty_frames_render_the_background(tmp_path):
    # Frame 1's grid is empty (before the simulation makes smoke): `render
    # --frames` renders it as the bare background, and goes on to the frames
    # that have smoke, rather than refusing the frame.
    make_sequence(tmp_path / "cache", frames=range(1, 3))
    r = run("import", tmp_path / "cache" / "fluid_data_####.vdb", "-o", tmp_path / "seq.json")
    assert r.returncode == 0, r.stderr
    seq = json.loads((tmp_path / "seq.json").read_text())
    seq["background"] = [0.25, 0.5, 0.75]
    (tmp_path / "seq.json").write_text(json.dumps(seq))
    r = run("render", tmp_path / "seq.json", "--frames", "1-2", "-o", tmp_path / "f_####.pfm",
            "--width", "32", "--height", "18", "--quiet")
    assert r.returncode == 0, r.stderr

    def pixels(path):
        data = open(path, "rb").read()
        head = data.split(b"\n", 3)
        w, h = map(int, head[1].split())
        return np.frombuffer(head[3][:w * h * 12], dtype="<f4").reshape(h, w, 3)

    empty, smoke = pixels(tmp_path / "f_0001.pfm"), pixels(tmp_path / "f_0002.pfm")
    # the background exactly (float32 of 0.25, 0.5, 0.75), every pixel
    assert np.array_equal(empty, np.broadcast_to(np.float32([0.25, 0.5, 0.75]), empty.shape))
    assert np.abs(smoke - empty).max() > 0.01  # frame 2's smoke shows
