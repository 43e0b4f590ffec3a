"""`wisp info` on real and broken grids, and `wisp import`: the scene it
writes loads, frames the grid and bakes back to the same values."""
import json
import os

import pytest

from conftest import BAD_DIR, df3_values, info, run, write_scene

SPIRAL = "/usr/share/povray-3.7/include/spiral.df3"


@pytest.mark.skipif(not os.path.exists(SPIRAL), reason="povray-includes is not installed")
def test_info_povray_spiral():
    i = info(SPIRAL)
    # POVRAY.md 1: spiral.df3 is 50 x 50 x 5; its width follows from its size.
    assert i["dims"] == [50, 50, 5]
    assert i["bytes_per_voxel"] == (os.path.getsize(SPIRAL) - 6) // (50 * 50 * 5)
    assert 0 <= i["min"] <= i["mean"] <= i["max"] <= 1
    r = run("info", SPIRAL)
    assert r.returncode == 0 and "50 x 50 x 5" in r.stdout


def test_info_values_against_an_independent_reader(tmp_path):
    scene = write_scene(tmp_path / "c.json", {"volumes": [{"model": "gas", "params": {"seed": 1}}]})
    out = tmp_path / "g.df3"
    assert run("bake", scene, "--res", "6,5,4", "--bits", 8, "-o", out, "--quiet").returncode == 0
    dims, vals, width = df3_values(out)
    i = info(out)
    assert i["dims"] == list(dims) and i["bytes_per_voxel"] == width == 1
    assert i["min"] == pytest.approx(min(vals) / 255, abs=1e-7)
    assert i["max"] == pytest.approx(max(vals) / 255, abs=1e-7)
    assert i["mean"] == pytest.approx(sum(vals) / len(vals) / 255, abs=1e-7)


def test_info_empty_df3(tmp_path):
    """A df3 with a zero size (POVRAY.md 1: POV-Ray reads it as density 0)
    has no voxels to tell its width from: info says so instead of guessing."""
    out = tmp_path / "empty.df3"
    out.write_bytes(bytes([0, 0, 0, 4, 0, 4]))  # 0 x 4 x 4, big-endian header only
    i = info(out)
    assert i["dims"] == [0, 4, 4] and i["voxels"] == 0 and i["bytes_per_voxel"] == 0
    r = run("info", out)
    assert r.returncode == 0 and "no voxels" in r.stdout and "bit" not in r.stdout


@pytest.mark.parametrize("name", ["truncated.df3", "trailing.df3"])
def test_info_broken_df3(name):
    r = run("info", os.path.join(BAD_DIR, name))
    assert r.returncode == 2 and name in r.stderr and r.stdout == ""


def test_info_bad_usage(tmp_path):
    assert run("info").returncode == 2
    r = run("info", tmp_path / "none.df3")
    assert r.returncode == 2 and "none.df3" in r.stderr
    (tmp_path / "x.txt").write_text("hi")
    assert run("info", tmp_path / "x.txt").returncode == 2


def baked_cloud(tmp_path):
    scene = write_scene(tmp_path / "cloud.json", {"volumes": [{"model": "cloud", "params": {"seed": 2}}]})
    grid = tmp_path / "cloud.df3"
    assert run("bake", scene, "--res", "8,6,4", "-o", grid, "--quiet").returncode == 0
    return grid


def test_import_writes_a_scene_that_loads_and_frames_the_grid(tmp_path):
    grid = baked_cloud(tmp_path)
    out = tmp_path / "imported.json"
    r = run("import", grid, "-o", out, "--density", 4)
    assert r.returncode == 0, r.stderr
    s = json.loads(out.read_text())
    v = s["volumes"][0]
    assert v["model"] == "grid" and v["file"] == "cloud.df3" and v["params"] == {"density": 4}
    # A df3 gets a box of longest side 2 with the grid's proportions 8:6:4.
    assert v["bounds"] == {"min": [-1, -0.75, -0.5], "max": [1, 0.75, 0.5]}
    cam = s["camera"]
    assert cam["look_at"] == [0, 0, 0] and cam["position"][1] < -1 and cam["position"][2] > 0
    assert s["lights"] and s["lights"][0]["type"] == "directional"
    # It loads and bakes: the same dims over its bounds.
    b = tmp_path / "again.df3"
    r = run("bake", out, "--res", "8,6,4", "-o", b, "--quiet")
    assert r.returncode == 0, r.stderr
    assert info(b)["dims"] == [8, 6, 4] and info(b)["max"] > 0


def test_import_bounds_and_paths_outside_the_folder(tmp_path):
    grid = baked_cloud(tmp_path)
    (tmp_path / "sub").mkdir()
    out = tmp_path / "sub" / "s.json"
    r = run("import", grid, "-o", out, "--bounds", "0,0,0,4,3,2", "--name", "smoke")
    assert r.returncode == 0, r.stderr
    v = json.loads(out.read_text())["volumes"][0]
    assert v["name"] == "smoke" and v["file"] == str(grid.resolve())
    assert v["bounds"] == {"min": [0, 0, 0], "max": [4, 3, 2]}
    assert run("bake", out, "--res", 2, "-o", tmp_path / "x.df3", "--quiet").returncode == 0


def test_import_vdb_keeps_its_bounds(tmp_path):
    scene = write_scene(tmp_path / "u.json", {"volumes": [{"model": "uniform",
                                                           "bounds": {"min": [1, 2, 3], "max": [2, 4, 4]}}]})
    vdb = tmp_path / "u.vdb"
    r = run("bake", scene, "--res", "2,4,2", "-o", vdb, "--quiet")
    if r.returncode == 1 and "without OpenVDB" in r.stderr:
        pytest.skip("built without OpenVDB")
    assert r.returncode == 0, r.stderr
    out = tmp_path / "v.json"
    assert run("import", vdb, "-o", out).returncode == 0
    v = json.loads(out.read_text())["volumes"][0]
    assert v["file"] == "u.vdb" and v["bounds"] == {"min": [1, 2, 3], "max": [2, 4, 4]}
    # The scene reads the vdb back (through the grid model): uniform 1 in,
    # 1 out at every voxel centre with nearest sampling.
    s = json.loads(out.read_text())
    s["volumes"][0]["params"] = {"interpolate": 0}
    back = tmp_path / "back.df3"
    r = run("bake", write_scene(tmp_path / "n.json", s), "--res", "2,4,2", "--scale", 1, "-o", back,
            "--quiet")
    assert r.returncode == 0, r.stderr
    dims, vals, _ = df3_values(back)
    assert dims == (2, 4, 2) and set(vals) == {65535}


@pytest.mark.parametrize("args,needle", [
    (["--bounds", "0,0,0,1,1"], "--bounds"),
    (["--bounds", "0,0,0,1,-1,1"], "--bounds"),
    (["--density", "-3"], "--density"),
    (["--density", "x"], "--density"),
    (["--name", "a/b"], "--name"),
])
def test_import_bad_usage_writes_nothing(tmp_path, args, needle):
    grid = baked_cloud(tmp_path)
    out = tmp_path / "s.json"
    out.write_text("keep")
    r = run("import", grid, "-o", out, *args)
    assert r.returncode == 2 and needle in r.stderr
    assert out.read_text() == "keep"
    assert not [p for p in tmp_path.iterdir() if ".tmp" in p.name]


@pytest.mark.parametrize("name", ["truncated.df3", "trailing.df3", "missing.df3"])
def test_import_bad_grid(tmp_path, name):
    out = tmp_path / "s.json"
    r = run("import", os.path.join(BAD_DIR, name), "-o", out)
    assert r.returncode == 2 and name in r.stderr and not out.exists()


def test_import_unwritable(tmp_path):
    grid = baked_cloud(tmp_path)
    r = run("import", grid, "-o", tmp_path / "no" / "dir" / "s.json")
    assert r.returncode == 1 and "s.json" in r.stderr
