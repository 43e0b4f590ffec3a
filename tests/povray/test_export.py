"""`wisp export-pov` files, without rendering: what the .pov says, absolute density in 16-bit,
df3 files equal to `wisp bake`'s and readable back into the grid model,
frame sequences, cancellation and bad arguments."""
import json
import os
import re
import signal
import subprocess
import time

from povtest import SCENES, df3_read, load_scene, wisp, wisp_bin, workdir, write_scene


def export(work, scene_doc, *args, name="s"):
    scene = write_scene(work, name + ".json", scene_doc)
    out = os.path.join(work, name + ".pov")
    wisp("export-pov", scene, "-o", out, "-q", *args)
    with open(out) as f:
        return out, f.read()


def gas_scene(density=2.0, **optics):
    doc = load_scene("absorption.json")
    doc["volumes"] = [doc["volumes"][0]]
    doc["volumes"][0]["params"]["density"] = density
    doc["volumes"][0]["optics"] = dict({"absorption": [0.5, 0.4, 0.3], "scattering": 0.7},
                                       **optics)
    doc["lights"] = [{"type": "directional", "direction": [1, 0, -1]}]
    return doc


def test_header_says_what_pov_ray_cannot_carry():
    """POV-Ray 3.7's media scatter once: the header says so, and names the
    sky light when the scene has one; a phase POV-Ray lacks is written as
    Henyey-Greenstein with its mean cosine, with a comment saying so."""
    work = workdir("light")
    doc = gas_scene(phase={"type": "dual_hg", "g": 0.8, "g_back": -0.3, "weight": 0.2})
    _, text = export(work, doc, "--res", "12")
    head = text[:text.index("#version")]
    assert "single scattering only" in head and "sky light" not in head
    assert "has no POV-Ray equivalent" in text
    # mean cosine of the blend: 0.8 * 0.8 + 0.2 * (-0.3) = 0.58
    assert "scattering { 5," in text and "eccentricity 0.58" in text
    doc["sky_light"] = True
    _, text = export(work, doc, "--res", "12", name="sky")
    assert "neither is the sky light" in text[:text.index("#version")]


def test_pov_text_is_what_a_careful_user_writes():
    work = workdir("text")
    doc = gas_scene()
    doc["march"] = {"pov37": {"intervals": 3, "samples": 7, "aa_level": 4, "aa_threshold": 0.05}}
    doc["volumes"][0]["self_shadow"] = False
    doc["volumes"][0]["optics"]["phase"] = {"type": "hg", "g": 0.35}
    doc["ambient"] = [0.2, 0.1, 0.0]
    pov, text = export(work, doc, "--res", "20")
    assert text.startswith("// s.pov: a POV-Ray 3.7 scene exported by wisp")
    assert "\n#version 3.7;\n" in text
    assert re.search(r"global_settings \{\n  assumed_gamma 1.0\n", text)
    assert "max_trace_level" in text and "ambient_light rgb <0.2, 0.1, 0>" in text
    assert "#include" not in text  # self-contained
    # The media block: sampling from march.pov37, hollow, transparent, df3.
    assert "method 3 intervals 3 samples 7, 7 aa_level 4 aa_threshold 0.05 jitter 0" in text
    assert "pigment { rgbt 1 }\n  hollow\n" in text
    assert re.search(r'density_file df3 "s_gas\.df3" interpolate 1\n', text)
    assert "eccentricity 0.35" in text and "scattering { 5," in text
    assert "no_shadow" in text  # self_shadow false
    # Transforms after interior{}: the last scale/translate follow its close.
    tail = text[text.rindex("interior {"):]
    assert re.search(r"\n  \}\n  no_shadow[^\n]*\n  //[^\n]*\n  scale <[^>]+>\n  translate <[^>]+>\n\}",
                     tail), tail
    # Swap y and z: bounds min (-0.2, -0.6, -0.6) -> translate <-0.2, -0.6, -0.6>
    # and extents (1.8, 1.2, 1.8) -> scale <1.8, 1.8, 1.2>.
    assert "scale <1.8, 1.8, 1.2>\n  translate <-0.2, -0.6, -0.6>" in text
    # wisp's ambient in-scattering becomes emission: S * scale * ambient.
    scale = float(re.search(r"value 1 stands for density ([0-9.e+-]+)", text).group(1))
    em = re.search(r"emission rgb <([^>]+)>", text).group(1).split(",")
    for got, amb in zip(em[:2], (0.2, 0.1)):
        assert abs(float(got) - 0.7 * scale * amb) < 1e-5 * scale
    # The df3 beside it: the grid plus 2 zero voxels per side.
    dims, bits, vals = df3_read(os.path.join(work, "s_gas.df3"))
    assert bits == 16 and max(vals) == 65535
    n = re.search(r"baked at (\d+)x(\d+)x(\d+) voxel centres plus 2", text)
    assert dims == tuple(int(n.group(i)) + 4 for i in (1, 2, 3))
    assert dims[0] == 20 + 4  # the longest side gets --res voxels


def test_sixteen_bit_keeps_absolute_density():
    work = workdir("absolute")
    _, t1 = export(work, gas_scene(density=2.0), "--res", "16", name="one")
    _, t2 = export(work, gas_scene(density=4.0), "--res", "16", name="two")
    d1 = df3_read(os.path.join(work, "one_gas.df3"))
    d2 = df3_read(os.path.join(work, "two_gas.df3"))
    assert d1 == d2  # the same integers ...
    s1 = float(re.search(r"value 1 stands for density ([0-9.e+-]+)", t1).group(1))
    s2 = float(re.search(r"value 1 stands for density ([0-9.e+-]+)", t2).group(1))
    assert abs(s2 / s1 - 2.0) < 1e-5  # ... twice the scale
    a1 = float(re.search(r"absorption rgb <([^,]+),", t1).group(1))
    a2 = float(re.search(r"absorption rgb <([^,]+),", t2).group(1))
    assert abs(a2 / a1 - 2.0) < 1e-5 and abs(a1 - 0.5 * s1) < 1e-5 * s1


def test_df3_equals_wisp_bake_and_reopens_in_the_grid_model():
    work = workdir("reopen")
    pov, text = export(work, gas_scene(), "--res", "24", name="e")
    df3 = os.path.join(work, "e_gas.df3")
    n = [int(v) for v in re.search(r"baked at (\d+)x(\d+)x(\d+) voxel", text).groups()]
    scale = float(re.search(r"value 1 stands for density ([0-9.e+-]+)", text).group(1))
    # The same bake through `wisp bake` (the command line's path) gives the same bytes.
    baked = os.path.join(work, "bake.df3")
    wisp("bake", os.path.join(work, "e.json"), "--res", "%d,%d,%d" % tuple(n), "--pad", "2",
         "--bits", "16", "-o", baked, "--quiet")
    with open(df3, "rb") as a, open(baked, "rb") as b:
        assert a.read() == b.read()
    # wisp info reads it.
    info = json.loads(wisp("info", df3, "--json").stdout)
    flat = json.dumps(info)
    for d in (n[0] + 4, n[1] + 4, n[2] + 4):
        assert str(d) in flat
    # Reopened as a grid volume (nearest, density = the scale) and baked at
    # its own voxel centres, it gives back exactly the exported integers.
    dims = [v + 4 for v in n]
    doc = {"volumes": [{"name": "back", "model": "grid", "file": df3,
                        "params": {"density": scale, "interpolate": 0},
                        "bounds": {"min": [0, 0, 0], "max": [1, 1, 1]}}]}
    scene = write_scene(work, "back.json", doc)
    again = os.path.join(work, "again.df3")
    wisp("bake", scene, "--res", "%d,%d,%d" % tuple(dims), "--scale", repr(scale), "--bits", "16",
         "-o", again, "--quiet")
    assert df3_read(again) == df3_read(df3)


def test_frames_write_one_pov_and_df3_set_per_frame():
    work = workdir("frames")
    doc = gas_scene()
    doc["volumes"][0]["params"]["rise_speed"] = 0.5
    scene = write_scene(work, "anim.json", doc)
    out = os.path.join(work, "anim.pov")
    wisp("export-pov", scene, "-o", out, "--frames", "3-4", "--fps", "2", "--res", "12", "-q")
    names = sorted(os.listdir(work))
    assert names == ["anim.json", "anim_0003.pov", "anim_0003_gas.df3", "anim_0004.pov",
                     "anim_0004_gas.df3"], names
    with open(os.path.join(work, "anim_0004.pov")) as f:
        t4 = f.read()
    assert "wisp time 2 s" in t4 and '"anim_0004_gas.df3"' in t4
    # The gas rises between the frames: the files differ.
    assert df3_read(os.path.join(work, "anim_0003_gas.df3")) != \
        df3_read(os.path.join(work, "anim_0004_gas.df3"))


def test_ctrl_c_cancels_with_130_and_leaves_nothing():
    work = workdir("cancel")
    doc = load_scene("scatter_side.json")
    scene = write_scene(work, "big.json", doc)
    out = os.path.join(work, "big.pov")
    p = subprocess.Popen([wisp_bin(), "export-pov", scene, "-o", out, "--res", "600", "-q"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    time.sleep(1.0)
    assert p.poll() is None, "the export finished before it could be cancelled"
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert sorted(os.listdir(work)) == ["big.json"]


def test_bad_arguments_exit_2_with_a_message():
    work = workdir("bad")
    scene = write_scene(work, "s.json", gas_scene())
    p = wisp("export-pov", scene, "-o", os.path.join(work, "x.pov"), "--bits", "12", check=False)
    assert p.returncode == 2 and "--bits" in p.stderr
    p = wisp("export-pov", scene, check=False)
    assert p.returncode == 2 and "-o" in p.stderr
    p = wisp("export-pov", os.path.join(work, "missing.json"), "-o", "x.pov", check=False)
    assert p.returncode in (1, 2) and "missing.json" in p.stderr
    p = wisp("export-pov", scene, "-o", os.path.join(work, "no", "such", "x.pov"), check=False)
    assert p.returncode == 1 and "x.pov" in p.stderr
    assert sorted(os.listdir(work)) == ["s.json"]
