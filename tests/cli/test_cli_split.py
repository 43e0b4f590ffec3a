"""Split work on one machine: `wisp bake --frames/--brick`, `wisp merge`,
`wisp render --frames/--tile/--merge-tiles` and `wisp farm slurm` without
Slurm.  A split gives the bytes of the whole; every bad value exits 2 with
one line naming what is wrong, and leaves no file and any old file as it
was.  (The Slurm tier, tests/slurm, runs the same on a cluster.)"""
import json
import os
import shutil

import pytest

from conftest import BAD_DIR, SOURCE_DIR, run

SCENE = os.path.join(SOURCE_DIR, "examples", "default.json")
HEADER = 224  # a brick's header bytes (native/src/io/brick.c)


def bricks(tmp_path, res=16, n=2, frame=3, name="b"):
    paths = []
    for k in range(1, n + 1):
        p = tmp_path / ("%s_%d.wbrick" % (name, k))
        r = run("bake", SCENE, "--res", res, "--frames", "%d-%d" % (frame, frame), "--brick",
                "%d/%d" % (k, n), "-o", p, "--quiet")
        assert r.returncode == 0, r.stderr
        paths.append(p)
    return paths


def one_line_exit_2(r, *words):
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    for w in words:
        assert str(w) in lines[0], (w, lines[0])


@pytest.mark.parametrize("ext", ["vdb", "df3"])
def test_merge_in_any_order_is_the_single_bake(tmp_path, ext):
    whole = tmp_path / ("whole_####." + ext)
    r = run("bake", SCENE, "--res", 24, "--frames", "3-4", "-o", whole, "--quiet")
    assert r.returncode == 0, r.stderr
    b = bricks(tmp_path, res=24, n=3)
    out = tmp_path / ("merged." + ext)
    r = run("merge", "-o", out, b[2], b[0], b[1], "--quiet")
    assert r.returncode == 0, r.stderr
    single = open(tmp_path / ("whole_0003." + ext), "rb").read()
    assert open(out, "rb").read() == single
    # frame 4 is another time (the cloud drifts): another grid
    assert open(tmp_path / ("whole_0004." + ext), "rb").read() != single
    if ext == "df3":
        side = open(str(out) + ".json").read().replace("merged.df3", "whole_0003.df3")
        assert side == open(tmp_path / "whole_0003.df3.json").read()


def test_brick_sizes_cover_the_grid(tmp_path):
    # 16 z layers in 3 bricks: floor(k 16 / 3) gives 5, 5 and 6 layers.
    for p, layers in zip(bricks(tmp_path, res=16, n=3), (5, 5, 6)):
        assert os.path.getsize(p) == HEADER + 4 * 16 * 16 * layers


def test_resume_skips_a_finished_output(tmp_path):
    out = tmp_path / "c_##.vdb"
    assert run("bake", SCENE, "--res", 16, "--frames", "1-2", "-o", out, "--quiet").returncode == 0
    before = os.stat(tmp_path / "c_01.vdb").st_mtime_ns
    r = run("bake", SCENE, "--res", 16, "--frames", "1-2", "--resume", "-o", out)
    assert r.returncode == 0 and r.stderr.count("already done") == 2, r.stderr
    assert os.stat(tmp_path / "c_01.vdb").st_mtime_ns == before


def test_render_tiles_merge_to_the_single_render(tmp_path):
    size = ["--width", 48, "--height", 30]
    for ext in ("png", "exr"):
        whole = tmp_path / ("whole." + ext)
        assert run("render", SCENE, *size, "-o", whole, "--quiet").returncode == 0
        tiles = []
        for k in (1, 2, 3, 4):
            t = tmp_path / ("t%d.wbrick" % k)
            r = run("render", SCENE, *size, "--tile", "%d/4" % k, "-o", t, "--quiet")
            assert r.returncode == 0, r.stderr
            tiles.append(t)
        out = tmp_path / ("merged." + ext)
        r = run("render", SCENE, *size, "--merge-tiles", "-o", out, tiles[3], tiles[1], tiles[0], tiles[2],
                "--quiet")
        assert r.returncode == 0, r.stderr
        assert open(out, "rb").read() == open(whole, "rb").read()
    # Tiles of another size are another render's: refused.
    r = run("render", SCENE, "--width", 48, "--height", 31, "--merge-tiles", "-o", tmp_path / "x.png", *tiles)
    one_line_exit_2(r, "another render")
    assert not (tmp_path / "x.png").exists()


def test_render_frames_walk_the_time(tmp_path):
    size = ["--width", 32, "--height", 18]
    assert run("render", SCENE, *size, "--frames", "5-6", "-o", tmp_path / "f_####.png", "--quiet").returncode == 0
    assert run("render", SCENE, *size, "--time", 6 / 24, "-o", tmp_path / "t6.png", "--quiet").returncode == 0
    assert open(tmp_path / "f_0006.png", "rb").read() == open(tmp_path / "t6.png", "rb").read()
    assert open(tmp_path / "f_0005.png", "rb").read() != open(tmp_path / "t6.png", "rb").read()


BAD_FRAMES = [("", "--frames ''"), ("5-3", "reversed"), ("-2-4", "--frames '-2-4'"), ("-1", "--frames '-1'"),
              ("a-b", "expected A-B"), ("3-", "expected A-B"), ("1-100000", "0..99999")]


@pytest.mark.parametrize("verb", ["bake", "render"])
@pytest.mark.parametrize("value,words", BAD_FRAMES)
def test_bad_frames(tmp_path, verb, value, words):
    out = tmp_path / ("c_####." + ("vdb" if verb == "bake" else "png"))
    extra = ["--res", 8] if verb == "bake" else []
    r = run(verb, SCENE, *extra, "--frames", value, "-o", out)
    one_line_exit_2(r, words)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("value,words", [("0/3", "outside 1..3"), ("4/3", "outside 1..3"), ("3/9", "8 z layers"),
                                         ("1/0", "expected K/N"), ("x/2", "expected K/N"), ("2", "expected K/N")])
def test_bad_brick(tmp_path, value, words):
    r = run("bake", SCENE, "--res", 8, "--brick", value, "-o", tmp_path / "b.wbrick")
    one_line_exit_2(r, "--brick", words)
    assert os.listdir(tmp_path) == []


def test_brick_of_a_transformed_volume_is_refused(tmp_path):
    # A brick file holds no placement: the merge would drop the transform.
    scene = json.load(open(SCENE))
    scene["volumes"][0]["transform"] = {"rotate": [0, 0, 30]}
    path = tmp_path / "rotated.json"
    path.write_text(json.dumps(scene))
    out = tmp_path / "b.wbrick"
    r = run("bake", path, "--res", 8, "--brick", "1/2", "-o", out)
    one_line_exit_2(r, "--brick", "transform", "bake it whole")
    assert not out.exists()


@pytest.mark.parametrize("value,words", [("0/4", "outside 1..4"), ("5/4", "outside 1..4"),
                                         ("3/40", "20 z layers")])
def test_bad_tile(tmp_path, value, words):
    r = run("render", SCENE, "--width", 8, "--height", 20, "--tile", value, "-o", tmp_path / "t.wbrick")
    one_line_exit_2(r, "--tile", words)
    assert os.listdir(tmp_path) == []


def test_bad_merges_write_nothing_and_keep_the_old_file(tmp_path):
    b = bricks(tmp_path, n=3)
    other_frame = bricks(tmp_path, n=3, frame=4, name="f4")
    other_res = bricks(tmp_path, res=24, n=3, name="r24")
    truncated = tmp_path / "truncated.wbrick"
    truncated.write_bytes(open(b[1], "rb").read()[:-5])
    damaged = tmp_path / "damaged.wbrick"
    data = bytearray(open(b[1], "rb").read())
    data[HEADER + 100] ^= 0x40
    damaged.write_bytes(bytes(data))
    other_scene = tmp_path / "other.json"
    other_scene.write_text(open(SCENE).read().replace('"seed": 11', '"seed": 12'))
    o = tmp_path / "o.wbrick"
    assert run("bake", other_scene, "--res", 16, "--frames", "3-3", "--brick", "2/3", "-o", o).returncode == 0
    shipped = tmp_path / "shipped.wbrick"
    shutil.copy(os.path.join(BAD_DIR, "truncated_brick.wbrick"), shipped)
    out = tmp_path / "out.vdb"
    out.write_bytes(b"an old file")
    cases = [
        ([b[0], b[2]], "brick 2 of 3 is missing"),
        ([b[0], b[1], b[1], b[2]], "given twice"),
        ([b[0], other_frame[1], b[2]], "another time"),
        ([b[0], other_res[1], b[2]], "another resolution"),
        ([b[0], o, b[2]], "another scene"),
        ([b[0], truncated, b[2]], "truncated"),
        ([b[0], damaged, b[2]], "checksum"),
        ([b[0], tmp_path / "nope.wbrick", b[2]], "nope.wbrick"),
        ([shipped], "truncated"),
        ([SCENE], "not a wisp brick"),
    ]
    for files, words in cases:
        r = run("merge", "-o", out, *files)
        one_line_exit_2(r, words)
        assert out.read_bytes() == b"an old file", words
    assert not [f for f in os.listdir(tmp_path) if ".tmp." in f]


def test_farm_without_sbatch_writes_the_job_files_and_says_how(tmp_path):
    env = {"PATH": "/nonexistent"}
    jobs = tmp_path / "jobs"
    r = run("farm", "slurm", "bake", SCENE, "--res", 8, "--frames", "1-2", "--bricks", 2,
            "-o", tmp_path / "out" / "c_####.vdb", "--dir", jobs, env=env)
    assert r.returncode == 2, r.stderr
    assert "sbatch is not on PATH" in r.stderr and "bash %s/bake.sh" % jobs in r.stderr, r.stderr
    assert sorted(os.listdir(jobs)) == ["bake.sh", "bricks", "farm.conf", "logs", "merge.sh"]
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("args,words", [
    (["--res", 8, "--frames", "1-2", "--bricks", 9, "-o", "c_####.vdb"], "at most 8 bricks"),
    (["--res", 8, "--frames", "2-1", "-o", "c_####.vdb"], "reversed"),
    (["--res", 8, "--frames", "1-2", "-o", "c.vdb"], "#### frame pattern"),
    (["--res", 8, "--frames", "1-2", "--time-limit", "1h", "-o", "c_####.vdb"], "--time-limit"),
    (["--res", 8, "--frames", "1-2", "--mem", 0, "-o", "c_####.vdb"], "--mem 0"),
])
def test_farm_bad_options(tmp_path, args, words):
    args = [str(tmp_path / a) if str(a).startswith("c") and "." in str(a) else a for a in args]
    r = run("farm", "slurm", "bake", SCENE, *args, "--dir", tmp_path / "jobs", "--no-submit")
    one_line_exit_2(r, words)
    assert not (tmp_path / "jobs").exists()


@pytest.mark.parametrize("verb", ["bake", "render"])
@pytest.mark.parametrize("args,words", [
    (["--frames", "1-3", "-o", "c.EXT"], "#### frame pattern"),
    (["-o", "c_##.EXT"], "no --frames"),
    (["--frames", "1-3", "--time", "2", "-o", "c_##.EXT"], "exclude each other"),
    (["--fps", "30", "-o", "c.EXT"], "--fps needs --frames"),
])
def test_frames_and_names_must_agree(tmp_path, verb, args, words):
    ext = "vdb" if verb == "bake" else "png"
    args = [str(tmp_path / a.replace("EXT", ext)) if a.startswith("c") else a for a in args]
    extra = ["--res", 8] if verb == "bake" else []
    r = run(verb, SCENE, *extra, *args)
    one_line_exit_2(r, words)
    assert os.listdir(tmp_path) == []


def test_grid_file_sequence_is_walked_by_frame(tmp_path):
    """A grid volume whose file holds #### reads each frame's file in
    render, bake and export-pov --frames; a missing frame's file is exit 2
    naming it."""
    assert run("bake", SCENE, "--res", 12, "--frames", "1-3", "-o", tmp_path / "cloud_####.vdb",
               "--quiet").returncode == 0
    r = run("import", tmp_path / "cloud_0001.vdb", "-o", tmp_path / "lit.json")
    assert r.returncode == 0, r.stderr
    scene = json.loads((tmp_path / "lit.json").read_text())
    assert scene["volumes"][0]["file"].endswith("cloud_0001.vdb")
    for name, file in (("seq.json", "cloud_####.vdb"), ("lit2.json", "cloud_0002.vdb")):
        scene["volumes"][0]["file"] = file
        (tmp_path / name).write_text(json.dumps(scene))
    size = ["--width", 24, "--height", 16, "--quiet"]
    assert run("render", tmp_path / "seq.json", *size, "--frames", "1-3", "-o", tmp_path / "f_####.png").returncode == 0
    assert run("render", tmp_path / "lit2.json", *size, "--frames", "2-2", "-o", tmp_path / "l2.png").returncode == 0
    f = [open(tmp_path / ("f_%04d.png" % i), "rb").read() for i in (1, 2, 3)]
    assert f[1] == open(tmp_path / "l2.png", "rb").read() and len(set(f)) == 3
    r = run("export-pov", tmp_path / "seq.json", "--frames", "2-3", "-o", tmp_path / "p.pov")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "p_0003.pov").exists()
    for verb, extra, out in (("render", size, "g_####.png"), ("bake", ["--res", 8], "b_####.vdb"),
                             ("export-pov", [], "q.pov")):
        r = run(verb, tmp_path / "seq.json", *extra, "--frames", "4-4", "-o", tmp_path / out)
        one_line_exit_2(r, "volumes[0].file", "cloud_0004.vdb")
    assert not [p for p in os.listdir(tmp_path) if p.startswith(("g_", "b_", "q"))]


@pytest.mark.parametrize("mb,n", [(1, 8), (2, 4), (3, 3), (8, 1)])
def test_farm_bricks_fit_the_memory_budget(tmp_path, mb, n):
    """128^3 floats are 64 KiB a z layer: a budget of mb MiB holds 16 mb
    layers, so ceil(128 / (16 mb)) bricks, each within it."""
    r = run("farm", "slurm", "bake", SCENE, "--res", 128, "--frames", "1-2", "--brick-mem", mb,
            "-o", tmp_path / "c_####.vdb", "--dir", tmp_path / "jobs", "--no-submit")
    assert r.returncode == 0, r.stderr
    assert "(%d tasks: 2 frames x %d bricks)" % (2 * n, n) in r.stdout, r.stdout
    assert -(-128 // n) * 65536 <= mb << 20  # the largest slab, ceil(128 / n) layers, fits
