"""The scene builder reaches what a scene file says: every example scene and
every POV-Ray cross-check scene, read as JSON by this test and rebuilt with
Scene.create and its setters (never through the library's reader), renders
bit for bit as the file wisp loads, with the exact and the path integrator,
and, where it has solids or pov37 settings (and for one sky scene), exports
the same POV-Ray text, df3 and sky image bytes.  The peer is the scene
reader; the tolerance is 0, because both hand the renderer the same numbers.

A volume key the builder cannot reach is named in UNREACHABLE with why; a
scene using one is left out, and the test fails if the list of scenes left
out changes, so that a new scene or a new builder call shows here.

Then the new setters' bad values: each fails with the documented message
(the call, the field, the range) and changes nothing."""
import glob
import json
import os

import numpy as np
import pytest

import wisp
from wisp.params import params
from wisp.scene import Scene

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENES = sorted(glob.glob(os.path.join(ROOT, "examples", "*.json")) +
                glob.glob(os.path.join(ROOT, "tests", "povray", "scenes", "*.json")))

# The scene file's defaults the builder's own defaults must meet
# (docs/scene-format.md, "Defaults").
BACKGROUND = [0.62, 0.7, 0.8]
AMBIENT = [0.1, 0.1, 0.1]

# Volume keys the builder calls cannot state, and why.
UNREACHABLE = {
    "shape.generate": "a generated macro shape: wisp_cloud_generate gives its primitives, but "
                      "its default bounds, grown from their extent by the displacement and 5%, "
                      "and the base cut made from those bounds are the reader's "
                      "(scene_generate.c); this test does not retype them",
    "no bounds": "a cloud's default bounds, grown from its primitives' extent by its displacement "
                 "and 5%, are the reader's; a builder caller states bounds",
    "cloud_layer": "a cloud layer's weather map PNG and region are read by scene_layer.c; "
                   "wisp_volume_set_grid takes the map, the region's reading is not retyped here",
    "vdb": "a grid of a .vdb with its own placement (not in these scenes; a fire's smoke and "
           "flame grids are built and compared in test_scene_builder_fire.py)",
}
LEFT_OUT = {
    "cloud_altocumulus": "shape.generate", "cloud_cumulonimbus": "shape.generate",
    "cloud_cumulus_congestus": "shape.generate", "cloud_cumulus_humilis": "shape.generate",
    "cloud_cumulus_mediocris": "shape.generate", "cloud_stratocumulus": "shape.generate",
    "fig4_1_two_clouds": "shape.generate", "minimal": "no bounds",
    "cloud_layer_low_sun": "cloud_layer", "cloud_layer": "cloud_layer",
}


def _unreachable(doc):
    for v in doc.get("volumes", []):
        if isinstance(v.get("shape"), dict):
            return "shape.generate"
        if v.get("model") == "cloud_layer":
            return "cloud_layer"
        if str(v.get("file", "")).lower().endswith(".vdb"):
            return "vdb"
        if "bounds" not in v:
            return "no bounds"
    return None


def _param_value(model, name, value):
    if isinstance(value, str):
        for p in params(model):
            if p.name == name:
                return p.choices.index(value)
    return float(value)


def _volume(v, base_dir, ctx):
    model = v.get("model", "cloud")
    vol = wisp.Volume(model, context=ctx, commit=False)
    for k, x in v.get("params", {}).items():
        if k != "comment":
            vol.set_param(k, _param_value(model, k, x))
    for p in v.get("shape", []):
        vol.add_primitive(p)
    if "file" in v:
        wisp._lib.lib().wisp_volume_load_df3(vol, wisp._lib.cstr(os.path.join(base_dir, v["file"])))
    b = v["bounds"]
    vol.set_bounds(b["min"], b["max"], b.get("shape", "box"))
    if "transform" in v:
        vol.set_transform(**v["transform"])
    optics = dict(v.get("optics", {}))
    for k in ("self_shadow", "shadow"):
        if k in v:
            optics[k] = v[k]
    return vol, optics


def build(doc, base_dir, ctx):
    """The scene doc states, made with the builder calls alone."""
    s = Scene.create(context=ctx)
    img = doc.get("image", {})
    s.set_image(img.get("width", 640), img.get("height", 360), img.get("spp", 1))
    s.set_view(img.get("exposure", 0.0), img.get("view", "standard"))
    cam = doc["camera"]
    s.set_camera(cam["position"], cam["look_at"], cam.get("up", (0, 0, 1)), fov=cam.get("fov"),
                 width=cam.get("width"), orthographic=cam.get("type") == "orthographic")
    bg = doc.get("background", BACKGROUND)
    sky = None
    if isinstance(bg, dict):
        sky = bg["sky"]
        bg = bg.get("color", BACKGROUND)
    bg = [bg] * 3 if isinstance(bg, (int, float)) else bg
    amb = doc.get("ambient", AMBIENT)
    s.set_background(bg, [amb] * 3 if isinstance(amb, (int, float)) else amb)
    if sky is not None:
        s.set_sky(sky)
    s.set_sky_light(doc.get("sky_light", False))
    if "lights" in doc:
        s.set_lights(doc["lights"])
    for solid in doc.get("solids", []):
        solid = dict(solid)
        s.add_solid(solid.pop("type"), **solid)
    s.set_march(**doc.get("march", {}))
    for i, v in enumerate(doc.get("volumes", [])):
        vol, optics = _volume(v, base_dir, ctx)
        s.add_volume(vol, v.get("name"), optics)
    return s.commit()


def _exports_new_parts(doc, name):
    """Whether the scene's POV-Ray export is compared: those with solids or
    pov37 settings, what the builder's solid and march calls state, and
    one sky scene, fig2_2_gardner_sky, for set_sky.  A sky's export writes
    a 2048 x 1024 image map (about two seconds here), so the other sky
    scenes are compared by their pictures alone."""
    sky = isinstance(doc.get("background"), dict)
    if sky:
        return name == "fig2_2_gardner_sky"
    return bool(doc.get("solids") or "pov37" in doc.get("march", {}))


def _pov(scene, folder):
    os.makedirs(folder)
    wisp.export_pov(scene, os.path.join(folder, "scene.pov"), res=12, width=20, height=12)
    out = {}
    for f in sorted(os.listdir(folder)):
        with open(os.path.join(folder, f), "rb") as fh:
            data = fh.read()
        # a .pov's first two lines carry the export's date and where the
        # scene came from (a file, or built)
        out[f] = data.split(b"\n", 2)[2] if f.endswith(".pov") else data
    return out


def test_the_scenes_left_out_are_the_known_ones():
    got = {}
    for path in SCENES:
        with open(path) as f:
            why = _unreachable(json.load(f))
        if why:
            got[os.path.splitext(os.path.basename(path))[0]] = why
    assert got == LEFT_OUT
    assert set(got.values()) <= set(UNREACHABLE)
    assert len(SCENES) - len(got) >= 28


@pytest.mark.parametrize("path", SCENES, ids=lambda p: os.path.basename(p)[:-5])
def test_builder_renders_as_the_file(path, ctx, tmp_path):
    with open(path) as f:
        doc = json.load(f)
    if _unreachable(doc):
        pytest.skip(UNREACHABLE[_unreachable(doc)])
    base = os.path.dirname(path)
    ms = doc.get("march", {}).get("multiple_scattering")
    if ms:
        # the grid's cost does not shrink with the picture: a coarse grid,
        # for the file and the builder alike
        doc["march"]["multiple_scattering"] = {"res": 6, "paths": 2}
        loaded = Scene(doc, base_dir=base, name=path, context=ctx)
    else:
        loaded = Scene.load(path, context=ctx)
    built = build(doc, base, ctx)
    assert built.image_size == loaded.image_size
    assert built.image_view == loaded.image_view
    assert built.volume_names == loaded.volume_names
    for integ in ("exact", "path"):
        a = wisp.render(loaded, width=20, height=12, spp=1, integrator=integ)
        b = wisp.render(built, width=20, height=12, spp=1, integrator=integ)
        assert np.array_equal(a, b), (integ, float(np.abs(a - b).max()))
        if integ == "exact":
            # not a black frame matching trivially
            assert float(a.max()) > 0.05
    if not _exports_new_parts(doc, os.path.basename(path)[:-5]):
        return
    pa, pb = _pov(loaded, str(tmp_path / "a")), _pov(built, str(tmp_path / "b"))
    assert pa.keys() == pb.keys()
    for k in pa:
        assert pa[k] == pb[k], k


def _committed_error(fn):
    with pytest.raises(wisp.WispError) as e:
        fn()
    return str(e.value)


BAD = [
    ("set_march", {"table_res": 1}, "wisp_scene_set_march: table_res: 1 is below the minimum 2"),
    ("set_march", {"termination": 1.0}, "wisp_scene_set_march: termination: 1 must be less than 1"),
    ("set_march", {"step": -0.1}, "wisp_scene_set_march: step: -0.1 must be greater than 0"),
    ("set_march", {"noise_target": 1.5}, "wisp_scene_set_march: noise_target: 1.5 must be less than 1"),
    ("set_march", {"max_bounces": 0}, "wisp_scene_set_march: max_bounces: 0 is below the minimum 1"),
    ("set_march", {"cache": 5000}, "wisp_scene_set_march: cache: 5000 is above the maximum 4096"),
    ("set_march", {"multiple_scattering": {"res": 1}},
     "wisp_scene_set_march: multiple_scattering.res: 1 is below the minimum 2"),
    ("set_march", {"multiple_scattering": {"paths": 0}},
     "wisp_scene_set_march: multiple_scattering.paths: 0 is below the minimum 1"),
    ("set_march", {"pov37": {"samples": 0}},
     "wisp_scene_set_march: pov37.samples: 0 is below the minimum 1"),
    ("set_march", {"pov37": {"aa_level": 17}},
     "wisp_scene_set_march: pov37.aa_level: 17 is above the maximum 16"),
    ("set_march", {"pov37": {"aa_threshold": -1}},
     "wisp_scene_set_march: pov37.aa_threshold: -1 is below the minimum 0"),
    ("add_solid", {"type": "sphere", "radius": 0},
     "wisp_scene_add_solid: radius: 0 must be greater than 0"),
    ("add_solid", {"type": "box", "min": [0, 0, 0], "max": [1, 0, 1]},
     "wisp_scene_add_solid: max: [1, 0, 1] is not above min [0, 0, 0] on y"),
    ("add_solid", {"type": "cylinder", "base": [1, 1, 1], "cap": [1, 1, 1]},
     "wisp_scene_add_solid: cap: is the same point as base; a cylinder needs a length"),
    ("add_solid", {"type": "plane", "normal": [0, 0, 0]},
     "wisp_scene_add_solid: normal: is the zero vector; a direction needs a length"),
    ("add_solid", {"type": "disc", "material": {"color": [1, -1, 1]}},
     "wisp_scene_add_solid: color[1]: -1 is negative; colours must be >= 0"),
    ("add_solid", {"type": "plane", "material": {"color": {"texture": "checker", "size": 0}}},
     "wisp_scene_add_solid: checker_size: 0 must be greater than 0 (metres per square)"),
    ("add_solid", {"type": "plane", "material": {"phong_size": 0}},
     "wisp_scene_add_solid: phong_size: 0 must be greater than 0"),
    ("add_solid", {"type": "plane", "material": {"diffuse": -0.5}},
     "wisp_scene_add_solid: diffuse: -0.5 is below the minimum 0"),
    ("set_sky", {"terms": 17}, "wisp_scene_set_sky: terms: 17 is above the maximum 16"),
    ("set_sky", {"coverage": 1.5}, "wisp_scene_set_sky: coverage: 1.5 is above the maximum 1"),
    ("set_sky", {"frequency": 0}, "wisp_scene_set_sky: frequency: 0 must be greater than 0"),
    ("set_sky", {"cloud": [-1, 1, 1]}, "wisp_scene_set_sky: cloud[0]: -1 is negative"),
    ("set_sky", {"scale": 0}, "wisp_scene_set_sky_scale: scale: 0 must be greater than 0"),
    ("set_view", {"exposure": 33}, "wisp_scene_set_view: exposure: 33 is above the maximum 32 (EV)"),
    ("set_view", {"view": 2}, "wisp_scene_set_view: view: 2 is not standard (0) or filmic (1)"),
]


def _call(s, name, keys):
    keys = dict(keys)
    if name == "add_solid":
        return s.add_solid(keys.pop("type"), **keys)
    return getattr(s, name)(**keys)


def _picture(s):
    return wisp.render(s, width=12, height=8, spp=1)


@pytest.mark.parametrize("name,keys,message", BAD, ids=[b[2].split(":")[0] + ":" +
                                                        b[2].split(":")[1].strip() for b in BAD])
def test_a_bad_value_fails_and_changes_nothing(name, keys, message, ctx):
    # a scene whose every part the bad call would change if it went through
    def base():
        s = Scene.create(context=ctx)
        s.set_camera((0.5, -4, 1.5), (0, 0, 0.2), fov=40)
        s.add_solid("plane", offset=-0.5, material={"color": [0.6, 0.5, 0.4]})
        s.set_sky({"coverage": 0.4})
        s.set_march(step=0.05, shadows="rays")  # no shadow table to compute
        s.add_volume(wisp.Volume("uniform", context=ctx, bounds=((-1, -1, -0.5), (1, 1, 0.8))),
                     "u", {"scattering": 2})
        return s

    s = base()
    with pytest.raises(wisp.WispError) as e:
        if name == "set_sky" and "scale" in keys:
            # the texture as the base's; only the scale is bad
            s.set_sky(coverage=0.4, scale=keys["scale"])
        else:
            _call(s, name, keys)
    assert message in str(e.value)
    ref = base()
    s.commit()
    ref.commit()
    assert np.array_equal(_picture(s), _picture(ref))
    assert s.image_view == ref.image_view


def test_every_new_setter_fails_after_commit(ctx):
    s = Scene.create(context=ctx).commit()
    for fn in (lambda: s.set_march(), lambda: s.add_solid("plane"), lambda: s.set_sky(),
               lambda: s.set_sky(coverage=0.5), lambda: s.set_sky_light(True),
               lambda: s.set_view(1.0)):
        assert "the scene is committed" in _committed_error(fn)


def test_background_keeps_the_sky(ctx):
    """set_background after set_sky changes the colour below the horizon
    and keeps the dome: the picture of set_sky after set_background."""
    def scene(sky_first):
        s = Scene.create(context=ctx)
        s.set_camera((0, -4, 0.2), (0, 0, 1.5), fov=70)
        calls = [lambda: s.set_sky(coverage=0.6), lambda: s.set_background([0.3, 0.2, 0.1], 0)]
        for c in calls if sky_first else calls[::-1]:
            c()
        return s.commit()
    a, b = wisp.render(scene(True), 16, 10), wisp.render(scene(False), 16, 10)
    assert np.array_equal(a, b)
    # the dome is there: the top rows are not the plain colour
    assert float(np.abs(a[0] - np.array([0.3, 0.2, 0.1], np.float32)).max()) > 0.1
    with pytest.raises(wisp.WispError) as e:
        Scene.create(context=ctx).set_background([0, -1, 0], 0)
    assert "wisp_scene_set_background: color[1]: -1 is negative; colours must be >= 0" in str(e.value)


def test_set_march_replaces_every_setting(ctx):
    """set_march with no keys is the defaults: the same picture as a scene
    file without "march", though set_integrator asked for path before."""
    doc = {"camera": {"position": [0.5, -4, 1], "look_at": [0, 0, 0.2], "fov": 35},
           "image": {"width": 12, "height": 8},
           "volumes": [{"model": "uniform", "bounds": {"min": [-1, -1, -1], "max": [1, 1, 1]}}]}
    f = Scene(doc, context=ctx)
    s = Scene.create(context=ctx)
    s.set_image(12, 8)
    s.set_camera((0.5, -4, 1), (0, 0, 0.2), fov=35)
    s.set_integrator("path")
    s.set_march()
    s.add_volume(wisp.Volume("uniform", context=ctx, bounds=((-1, -1, -1), (1, 1, 1))))
    s.commit()
    assert np.array_equal(wisp.render(f), wisp.render(s))
