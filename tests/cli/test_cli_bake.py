"""`wisp bake` and `wisp info`: grid sizes, values that survive the round
trip, the options, and failures that leave no file behind."""
import json
import os
import signal
import subprocess
import time

import pytest

from conftest import WISP, df3_values, info, run, write_scene

UNIFORM = {"volumes": [{"name": "u", "model": "uniform",
                        "bounds": {"min": [0, 0, 0], "max": [1, 2, 0.5]},
                        "params": {"density": 0.5}}]}


@pytest.fixture
def uniform(tmp_path):
    return write_scene(tmp_path / "u.json", UNIFORM)


def test_res_per_axis_and_values(tmp_path, uniform):
    out = tmp_path / "u.df3"
    r = run("bake", uniform, "--res", "2,3,4", "--scale", 1, "-o", out)
    assert r.returncode == 0, r.stderr
    # One summary line: volume, dims, time, rate, path.
    assert "2x3x4" in r.stderr and str(out) in r.stderr and "Mvoxel/s" in r.stderr
    dims, vals, width = df3_values(out)
    assert dims == (2, 3, 4) and width == 2
    # density 0.5 with scale 1 in 16 bits: within half a quantisation step.
    assert all(abs(v / 65535 - 0.5) <= 0.5 / 65535 for v in vals)
    i = info(out)
    assert i["dims"] == [2, 3, 4] and i["bytes_per_voxel"] == 2 and i["voxels"] == 24
    assert abs(i["min"] - 0.5) <= 0.5 / 65535 and abs(i["max"] - 0.5) <= 0.5 / 65535
    assert abs(i["mean"] - 0.5) <= 0.5 / 65535 and i["nonzero"] == 24


def test_res_cube_and_default_scale(tmp_path, uniform):
    out = tmp_path / "u.df3"
    assert run("bake", uniform, "--res", 3, "-o", out, "--quiet").returncode == 0
    dims, vals, width = df3_values(out)
    # Without --scale the grid's maximum maps to the largest integer.
    assert dims == (3, 3, 3) and set(vals) == {65535}


@pytest.mark.parametrize("voxel,dims", [("0.25", [4, 8, 2]), ("0.3", [4, 7, 2]), ("5", [1, 1, 1])])
def test_voxel_size(tmp_path, uniform, voxel, dims):
    # ceil(extent / size) per axis over bounds 1 x 2 x 0.5.
    out = tmp_path / "v.df3"
    r = run("bake", uniform, "--voxel", voxel, "-o", out, "--quiet")
    assert r.returncode == 0, r.stderr
    assert info(out)["dims"] == dims


@pytest.mark.parametrize("bits,width", [(8, 1), (16, 2), (32, 4)])
def test_bits(tmp_path, uniform, bits, width):
    out = tmp_path / "b.df3"
    assert run("bake", uniform, "--res", 2, "--bits", bits, "--scale", 1, "-o", out,
               "--quiet").returncode == 0
    dims, vals, w = df3_values(out)
    top = (1 << (8 * width)) - 1
    assert w == width and all(abs(v / top - 0.5) <= 0.5 / top for v in vals)
    assert info(out)["bytes_per_voxel"] == width


def test_pad(tmp_path, uniform):
    out = tmp_path / "p.df3"
    assert run("bake", uniform, "--res", "2,3,4", "--pad", 2, "-o", out, "--quiet").returncode == 0
    (nx, ny, nz), vals, _ = df3_values(out)
    assert (nx, ny, nz) == (6, 7, 8)
    inside = [vals[x + nx * (y + ny * z)] for z in range(2, 6) for y in range(2, 5) for x in range(2, 4)]
    assert set(inside) == {65535} and sum(vals) == 65535 * 24


def test_vdb_round_trip(tmp_path, uniform):
    out = tmp_path / "u.vdb"
    r = run("bake", uniform, "--res", "2,3,4", "-o", out, "--quiet")
    if r.returncode == 1 and "without OpenVDB" in r.stderr:
        pytest.skip("built without OpenVDB")
    assert r.returncode == 0, r.stderr
    i = info(out)
    # Floats are stored as they are: 0.5 exactly, bounds from the volume.
    assert i["dims"] == [2, 3, 4] and i["min"] == 0.5 and i["max"] == 0.5 and i["mean"] == 0.5
    assert i["bounds"] == {"min": [0, 0, 0], "max": [1, 2, 0.5]}


def test_nearest_grid_reproduces_a_bake_byte_for_byte(tmp_path):
    # cloud -> df3 (scale 10) -> grid volume (nearest, density 10) -> df3:
    # sampling a nearest-voxel grid at its own voxel centres returns each
    # stored value, so the second file must equal the first.
    cloud = {"volumes": [{"name": "c", "model": "cloud",
                          "params": {"seed": 5, "octaves": 3},
                          "shape": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.7}],
                          "bounds": {"min": [-1, -1, -1], "max": [1, 1, 1]}}]}
    a = tmp_path / "a.df3"
    r = run("bake", write_scene(tmp_path / "c.json", cloud), "--res", "10,9,8", "--scale", 10,
            "-o", a, "--quiet")
    assert r.returncode == 0, r.stderr
    assert info(a)["max"] > 0
    grid = {"volumes": [{"model": "grid", "file": "a.df3",
                         "bounds": {"min": [-1, -1, -1], "max": [1, 1, 1]},
                         "params": {"density": 10, "interpolate": 0}}]}
    b = tmp_path / "b.df3"
    r = run("bake", write_scene(tmp_path / "g.json", grid), "--res", "10,9,8", "--scale", 10,
            "-o", b, "--quiet")
    assert r.returncode == 0, r.stderr
    assert a.read_bytes() == b.read_bytes()


def test_threads_and_time(tmp_path):
    gas = {"volumes": [{"name": "steam", "model": "gas", "params": {"seed": 3}}]}
    scene = write_scene(tmp_path / "gas.json", gas)
    outs = []
    for threads, t in ((1, 0), (2, 0), (2, 1.5)):
        out = tmp_path / ("g%d_%s.df3" % (threads, t))
        r = run("bake", scene, "--res", 12, "--threads", threads, "--time", t, "--scale", 8,
                "-o", out, "--quiet")
        assert r.returncode == 0, r.stderr
        outs.append(out.read_bytes())
    assert outs[0] == outs[1]   # any thread count, same bytes
    assert outs[0] != outs[2]   # the gas moves with time


def test_volume_by_name(tmp_path):
    two = {"volumes": [{"name": "a", "model": "uniform", "params": {"density": 1}},
                       {"name": "b", "model": "uniform", "params": {"density": 0.25}}]}
    scene = write_scene(tmp_path / "two.json", two)
    out = tmp_path / "b.df3"
    r = run("bake", scene, "--res", 2, "--volume", "b", "--scale", 1, "-o", out)
    assert r.returncode == 0 and "b (uniform)" in r.stderr
    assert abs(info(out)["mean"] - 0.25) <= 0.5 / 65535
    r = run("bake", scene, "--res", 2, "--volume", "c", "-o", out)
    assert r.returncode == 2 and '"c"' in r.stderr and "a, b" in r.stderr


def test_quiet(tmp_path, uniform):
    r = run("bake", uniform, "--res", 2, "-o", tmp_path / "q.df3", "--quiet")
    assert r.returncode == 0 and r.stderr == "" and r.stdout == ""


BAD_USAGE = [
    ([], "which scene"),
    (["--res", "4"], "no output"),
    (["--voxel", "0.1", "--res", "4"], "not both"),
    ([], "--res"),
    (["--res", "0"], "--res 0"),
    (["--res", "-4"], "--res -4"),
    (["--res", "2,3"], "--res 2,3"),
    (["--res", "2,3,4,5"], "--res 2,3,4,5"),
    (["--res", "four"], "--res four"),
    (["--voxel", "0"], "--voxel 0"),
    (["--voxel", "-1"], "--voxel -1"),
    (["--res", "4", "--bits", "12"], "--bits 12"),
    (["--res", "4", "--pad", "-1"], "--pad -1"),
    (["--res", "4", "--threads", "x"], "--threads x"),
    (["--res", "4", "--time", "nan"], "--time nan"),
    (["--res", "4", "--volume"], "--volume needs a value"),
    (["--res", "100000"], "65535"),
]


@pytest.mark.parametrize("args,needle", BAD_USAGE)
def test_bad_usage(tmp_path, uniform, args, needle):
    out = tmp_path / "out.df3"
    full = ["bake"] + ([] if needle == "which scene" else [uniform])
    if needle != "no output":
        full += ["-o", out]
    full += args
    r = run(*full)
    assert r.returncode == 2, (args, r.stderr)
    assert needle in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not out.exists()


def test_wrong_output_extension(tmp_path, uniform):
    r = run("bake", uniform, "--res", 2, "-o", tmp_path / "out.raw")
    assert r.returncode == 2 and "out.raw" in r.stderr and ".df3" in r.stderr
    r = run("bake", uniform, "--res", 2, "--bits", 8, "-o", tmp_path / "out.vdb")
    assert r.returncode == 2 and not (tmp_path / "out.vdb").exists()


def test_grid_larger_than_memory_is_bad_input(tmp_path, uniform):
    out = tmp_path / "big.df3"
    # 200^3 floats are 32 MB; WISP_MAX_ALLOC allows 1 MB.
    r = run("bake", uniform, "--res", 200, "-o", out, env={"WISP_MAX_ALLOC": "1000000"})
    assert r.returncode == 2 and "--res 200" in r.stderr and not out.exists()
    # 60000^3 floats are 864 TB: above any machine's memory.
    r = run("bake", uniform, "--res", 60000, "-o", out)
    assert r.returncode == 2 and "--res 60000" in r.stderr and not out.exists()


def test_missing_scene_is_bad_input(tmp_path):
    r = run("bake", tmp_path / "nope.json", "--res", 2, "-o", tmp_path / "o.df3")
    assert r.returncode == 2 and "nope.json" in r.stderr


def test_unwritable_output_exits_1(tmp_path, uniform):
    r = run("bake", uniform, "--res", 2, "-o", tmp_path / "no" / "such" / "dir" / "o.df3")
    assert r.returncode == 1 and "o.df3" in r.stderr
    (tmp_path / "adir.df3").mkdir()
    r = run("bake", uniform, "--res", 2, "-o", tmp_path / "adir.df3")
    assert r.returncode == 1 and (tmp_path / "adir.df3").is_dir()
    assert not [p for p in tmp_path.iterdir() if ".tmp" in p.name]


def test_ctrl_c_cancels_leaving_no_file(tmp_path):
    scene = write_scene(tmp_path / "c.json", {"volumes": [{"model": "cloud"}]})
    out = tmp_path / "big.df3"
    out.write_bytes(b"old contents")
    p = subprocess.Popen([WISP, "bake", str(scene), "--res", "400", "-o", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)
    assert p.poll() is None, "the bake finished before it could be interrupted"
    start = time.monotonic()
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=30)
    assert p.returncode == 130, err
    assert time.monotonic() - start < 10, "cancelling took too long"
    assert "cancelled" in err
    assert out.read_bytes() == b"old contents"
    assert sorted(x.name for x in tmp_path.iterdir()) == ["big.df3", "c.json"]


def test_df3_side_file_records_scale_and_placement(tmp_path, uniform):
    # A df3 holds no scale or placement; the bake writes them beside it
    # (OUT.df3.json), prints the scale, and wisp info shows it.
    out = tmp_path / "u.df3"
    r = run("bake", uniform, "--res", "2,3,4", "--pad", 2, "-o", out)
    assert r.returncode == 0, r.stderr
    assert "value 1 = density 0.5 (df3 integer 65535)" in r.stderr  # the grid's maximum
    side = json.loads((tmp_path / "u.df3.json").read_text())
    assert side["df3"] == "u.df3" and side["scale"] == 0.5 and side["bits"] == 16
    assert side["voxels"] == [2, 3, 4] and side["pad"] == 2
    assert side["bounds"] == {"min": [0, 0, 0], "max": [1, 2, 0.5]}
    assert side["pov_bounds"] == {"min": [0, 0, 0], "max": [1, 0.5, 2]}  # POV-Ray's <x, z, y>
    # the df3's integers times the scale give the density back
    (nx, ny, nz), vals, _ = df3_values(out)
    assert max(vals) * side["scale"] / 65535 == 0.5
    i = info(out)
    assert i["side_file"]["valid"] and i["side_file"]["scale"] == 0.5 and i["side_file"]["pad"] == 2
    # an explicit --scale is what is recorded; --quiet prints nothing
    r = run("bake", uniform, "--res", "2", "--scale", 2, "--bits", 8, "-o", out, "--quiet")
    assert r.returncode == 0 and r.stderr == "", r.stderr
    side = json.loads((tmp_path / "u.df3.json").read_text())
    assert side["scale"] == 2 and side["bits"] == 8 and side["pad"] == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["u.df3", "u.df3.json", "u.json"]


def test_df3_side_file_of_a_transformed_volume_shows_in_info(tmp_path):
    # A transformed volume bakes in its own frame; the side file records the
    # placement (world = matrix own) and wisp info prints it.
    import math
    scene = write_scene(tmp_path / "r.json", {"volumes": [{
        "model": "uniform", "bounds": {"min": [0, 0, 0], "max": [1, 2, 1]},
        "transform": {"rotate": [0, 0, 30], "translate": [1, 2, 3]}}]})
    out = tmp_path / "r.df3"
    r = run("bake", scene, "--res", 4, "-o", out, "--quiet")
    assert r.returncode == 0, r.stderr
    m = info(out)["side_file"]["transform"]["matrix"]
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    assert m == pytest.approx([c, -s, 0, 1, s, c, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1], abs=1e-12)
    text = run("info", out).stdout
    assert "placed by" in text and "[0, 0, 1, 3]" in text, text


def test_failed_bake_writes_no_side_file(tmp_path, uniform):
    out = tmp_path / "nodir" / "u.df3"
    r = run("bake", uniform, "--res", "2", "-o", out)
    assert r.returncode == 1, r
    assert not (tmp_path / "nodir").exists()
    bad = tmp_path / "bad.json"
    bad.write_text('{"volumes": [{"model": "uniform", "params": {"density": -1}}]}')
    assert run("bake", bad, "--res", "2", "-o", tmp_path / "b.df3").returncode == 2
    assert not (tmp_path / "b.df3").exists() and not (tmp_path / "b.df3.json").exists()


def test_layer_bake_larger_than_memory_is_bad_input(tmp_path):
    # A 10 km cloud layer at 2 m voxels, 5000 x 5000 x 1250 floats (125 GB):
    # refused as bad input before any noise is evaluated, no file written;
    # an existing output stays as it was.
    scene = write_scene(tmp_path / "layer.json",
                        {"volumes": [{"model": "cloud_layer", "params": {"coverage": 0.3}}]})
    out = tmp_path / "sky.df3"
    out.write_bytes(b"precious")
    r = run("bake", scene, "--res", "5000,5000,1250", "-o", out, env={"WISP_MAX_ALLOC": str(256 << 20)})
    assert r.returncode == 2 and "--res" in r.stderr, r.stderr
    assert out.read_bytes() == b"precious"
    assert not [p for p in tmp_path.iterdir() if ".tmp" in p.name]
