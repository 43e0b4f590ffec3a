"""Malformed scene files (tests/data/bad/): each exits 2 with one line that
names the file and the JSON path, writes no output, and leaves an existing
output file as it was.  Checked through `wisp bake` (this tier's verb) and
`wisp render` (which reads scenes the same way)."""
import os
import shutil

import pytest

from conftest import BAD_DIR, run

# file -> what the message must contain besides the file name.
EXPECT = {
    "syntax_trailing_comma.json": ":1:",                     # line:column
    "nan.json": "NaN",
    "infinite.json": "volumes[0].params.density",
    "wrong_type_fov.json": "camera.fov: expected a number",
    "wrong_type_volumes.json": "volumes: expected an array",
    "not_an_object.json": "a scene object",
    "unknown_model.json": 'volumes[0].model: unknown model "cumulus"',
    "unknown_key.json": "volumes[0].densty",
    "unknown_top_key.json": 'lighting: unknown key; did you mean "lights"?',
    "unknown_param.json": 'volumes[0].params.octave: the gas model has no parameter "octave"',
    "param_range.json": "volumes[0].params.octaves: 40 is above the maximum 16",
    "param_not_integer.json": "volumes[0].params.seed: 2.5 is not a whole number",
    "negative_image.json": "image.width: -640",
    "zero_image.json": "image.width: 0",
    "huge_image.json": "image: 16384x16384 needs",
    "missing_df3.json": 'volumes[0].file: cannot open "does-not-exist.df3"',
    "truncated_df3.json": "volumes[0].file",
    "trailing_df3.json": "volumes[0].file",
    "grid_without_file.json": 'volumes[0]: a grid volume needs a "file"',
    "camera_along_up.json": "camera.up: the camera looks along its up vector",
    "fov_0.json": "camera.fov: 0 must be greater than 0",
    "fov_180.json": "camera.fov: 180 must be less than 180",
    "negative_color.json": "background[1]: -0.2 is negative",
    "negative_scattering.json": "volumes[0].optics.scattering: -1 is negative",
    "unknown_light.json": 'lights[0].type: unknown value "spot"',
    "duplicate_names.json": 'volumes[1].name: the name "c" is already used',
    "duplicate_key.json": "volumes[0].model: the key appears twice",
    "bounds_inverted.json": "volumes[0].bounds.max",
    "bad_primitive.json": "volumes[0].shape[0].center",
    "max_bounces_negative.json": "march.max_bounces: -1 is below the minimum 1",
    "max_bounces_fraction.json": "march.max_bounces: 2.5 is not a whole number",
    "max_bounces_nan.json": "JSON has no NaN",
    "spp_negative.json": "image.spp: -4 is below the minimum 1",
    "phase_g_outside.json": "volumes[0].optics.phase.g: 1.5 must be less than 1",
    "droplet_diameter.json": "volumes[0].optics.phase.diameter: 0.5 is below the minimum 1.5",
    "phase_weight.json": "volumes[0].optics.phase.weight: -0.1 is below the minimum 0",
    "sun_angle.json": "lights[0].angle: 200 must be less than 180",
    "ms_res.json": "march.multiple_scattering.res: 1 is below the minimum 2",
    "sky_light_type.json": "sky_light: expected true or false",
    "basis_name.json": 'volumes[0].params.basis: unknown value "simplex"',
}
# The image limit is checked against WISP_MAX_ALLOC (else physical memory):
# set it so that huge_image.json fails the same way on every machine.
ENV = {"WISP_MAX_ALLOC": str(512 << 20)}


def test_every_bad_file_is_listed():
    files = sorted(f for f in os.listdir(BAD_DIR) if f.endswith(".json"))
    assert files == sorted(EXPECT) and len(files) >= 15


def copy_bad(tmp_path, name):
    # Work on a copy so that messages name a path we know; grid files beside it.
    for f in os.listdir(BAD_DIR):
        if f == name or f.endswith(".df3"):
            shutil.copy(os.path.join(BAD_DIR, f), tmp_path / f)
    return tmp_path / name


def check(r, scene, name):
    assert r.returncode == 2, (name, r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert str(scene) in lines[0] and EXPECT[name] in lines[0], lines[0]


@pytest.mark.parametrize("name", sorted(EXPECT))
def test_bad_scene_bake_writes_nothing(tmp_path, name):
    scene = copy_bad(tmp_path, name)
    out = tmp_path / "out.df3"
    check(run("bake", scene, "-o", out, "--res", "4", env=ENV), scene, name)
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if ".tmp" in p.name]


# The same files, through the renderer: an existing output stays as it was.
RENDER = ["camera_along_up.json", "zero_image.json", "fov_0.json", "fov_180.json",
          "negative_color.json", "negative_scattering.json", "unknown_light.json", "nan.json",
          "missing_df3.json", "unknown_key.json"]


@pytest.mark.parametrize("name", RENDER)
def test_bad_scene_render_keeps_old_output(tmp_path, name):
    scene = copy_bad(tmp_path, name)
    out = tmp_path / "out.png"
    out.write_bytes(b"precious")
    check(run("render", scene, "-o", out, "--quiet", env=ENV), scene, name)
    assert out.read_bytes() == b"precious"
    assert not [p for p in tmp_path.iterdir() if ".tmp" in p.name]


def test_bad_scene_bake_keeps_old_output(tmp_path):
    scene = copy_bad(tmp_path, "param_range.json")
    out = tmp_path / "out.df3"
    out.write_bytes(b"precious")
    check(run("bake", scene, "-o", out, "--res", "4", env=ENV), scene, "param_range.json")
    assert out.read_bytes() == b"precious"
