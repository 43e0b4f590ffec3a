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
    "sky_form.json": 'background.sky.form: unknown value "tiled"',
    "gas_falloff.json": "volumes[0].params.falloff: 2 is above the maximum 1",
    "gas_veins.json": "volumes[0].params.veins: 0.5 is not a whole number",
    "gas_base_width.json": "volumes[0].params.base_width: 0 is below the minimum 0.05",
    "gas_turbulence_scale.json": "volumes[0].params.turbulence_scale: -1 is below the minimum 0",
    "gas_rise_start.json": "volumes[0].params.rise_start: 1 is above the maximum 0.95",
    "gas_rise_noise.json": "volumes[0].params.rise_noise: 2 is above the maximum 1",
    "transform_singular.json": "volumes[0].transform.matrix: the matrix is singular",
    "transform_scale_0.json": "volumes[0].transform.scale: the scale on y is 0",
    "transform_rotate_length.json": "volumes[0].transform.rotate: expected an array of 3 numbers",
    "transform_matrix_length.json": "volumes[0].transform.matrix: 12 entries",
    "transform_matrix_and_rotate.json": 'volumes[0].transform.matrix: a matrix is the whole transform',
    "transform_projective.json": "volumes[0].transform.matrix: the last row is [0, 0, -1, 0]",
    "transform_matrix_huge.json": "volumes[0].transform.matrix[0]: 1e+300 is too large",
    "transform_unknown_key.json": 'volumes[0].transform.rotation: unknown key; did you mean "rotate"?',
    "noise_target_negative.json": "march.noise_target: -0.1 is below the minimum 0",
    "noise_target_one.json": "march.noise_target: 1 must be less than 1",
    "noise_target_nan.json": "JSON has no NaN",
    "noise_target_string.json": "march.noise_target: expected a number",
    "pov37_multiple_scattering.json": "march.pov37.multiple_scattering: expected true or false",
    "gen_unknown_type.json": 'volumes[0].shape.generate: unknown value "cumulus_tallus"',
    "gen_size_zero.json": "volumes[0].shape.size[1]: 0 must be greater than 0",
    "gen_seed_negative.json": "volumes[0].shape.seed: -3 is below the minimum 0",
    "layer_coverage.json": "volumes[0].params.coverage: 1.5 is above the maximum 1",
    "layer_base_top.json": "volumes[0].params.top: top 2000 m is not above base 3000 m",
    "layer_map_missing.json": 'volumes[0].weather_map: cannot open the weather map "does-not-exist.png"',
    "layer_map_colour.json": 'volumes[0].weather_map: the weather map "colour_map.png" is not greyscale',
    "layer_map_not_png.json": 'volumes[0].weather_map: the weather map "not_a_png.png" is not a readable PNG',
    "layer_map_wrong_model.json": "volumes[0].weather_map: only the cloud_layer model reads a weather map",
    "layer_map_folder.json": "is a folder, not a PNG weather map",  # path: test below
    "layer_map_number.json": "volumes[0].weather_map: expected a greyscale PNG file name",
    "layer_map_empty_name.json": 'volumes[0].weather_map: expected a greyscale PNG file name (relative to the scene\'s folder), got the string ""',
    "layer_map_truncated.json": 'volumes[0].weather_map: the weather map "truncated_map.png" is not a readable PNG: ',
    "emission_grid_missing.json": "fire.vdb: no grid named 'fuel'",
    "emission_grid_vec3.json": "fire.vdb: grid 'velocity' holds vec3s",
    "emission_grid_negative_temperature.json":
        "volumes[0].emission_grid.temperature: -300 must be greater than 0",
    "emission_grid_no_name.json": 'volumes[0].emission_grid: an emission grid needs "grid"',
    "emission_grid_on_cloud.json": "volumes[0].emission_grid: only a grid volume reading a .vdb",
    "emission_grid_mode.json": 'volumes[0].emission_grid.mode: unknown value "plasma"',
    "emission_grid_mixed_keys.json":
        'volumes[0].emission_grid.temperature: "temperature" belongs to the blackbody mode',
    "emission_grid_intensity.json": "volumes[0].emission_grid.intensity: 2 is above the maximum 1",
    "emission_grid_negative_color.json": "volumes[0].emission_grid.color[1]: -0.5 is negative",
    "basis_name.json": 'volumes[0].params.basis: unknown value "simplex"',
}
# The image limit is checked against WISP_MAX_ALLOC (else physical memory):
# set it so that huge_image.json fails the same way on every machine.
ENV = {"WISP_MAX_ALLOC": str(512 << 20)}


def test_every_bad_file_is_listed():
    files = sorted(f for f in os.listdir(BAD_DIR) if f.endswith(".json"))
    assert files == sorted(EXPECT) and len(files) >= 15


def copy_bad(tmp_path, name):
    # Work on a copy so that messages name a path we know; grid files and
    # weather maps beside it.
    for f in os.listdir(BAD_DIR):
        if f == name or f.endswith((".df3", ".png", ".vdb")):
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
          "missing_df3.json", "unknown_key.json", "layer_map_colour.json", "layer_base_top.json",
          "emission_grid_missing.json", "emission_grid_negative_temperature.json"]


@pytest.mark.parametrize("name", RENDER)
def test_bad_scene_render_keeps_old_output(tmp_path, name):
    scene = copy_bad(tmp_path, name)
    out = tmp_path / "out.png"
    out.write_bytes(b"precious")
    check(run("render", scene, "-o", out, "--quiet", env=ENV), scene, name)
    assert out.read_bytes() == b"precious"
    assert not [p for p in tmp_path.iterdir() if ".tmp" in p.name]


def test_weather_map_folder_names_the_path(tmp_path):
    # the message names the folder it met, so the JSON path comes first
    scene = copy_bad(tmp_path, "layer_map_folder.json")
    r = run("bake", scene, "-o", tmp_path / "out.df3", "--res", "4", env=ENV)
    check(r, scene, "layer_map_folder.json")
    assert ('volumes[0].weather_map: "%s/." is a folder' % tmp_path) in r.stderr, r.stderr


def test_bad_scene_bake_keeps_old_output(tmp_path):
    scene = copy_bad(tmp_path, "param_range.json")
    out = tmp_path / "out.df3"
    out.write_bytes(b"precious")
    check(run("bake", scene, "-o", out, "--res", "4", env=ENV), scene, "param_range.json")
    assert out.read_bytes() == b"precious"
