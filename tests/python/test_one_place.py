"""Grid sizing and name cleaning are the library's (wisp_grid_dims_for_res,
wisp_safe_name): the binding returns what the C functions compute, and the
add-on's bpy-free core returns the same, so no face retypes them."""
import os
import sys

import pytest

import wisp

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_grid_dims_closed_form():
    # floor(res * side / longest + 0.5), at least 1: 10 * 0.5 / 2 = 2.5 rounds up to 3
    # (Python's round() would give 2), 10 * 0.01 / 2 = 0.05 gives 0, raised to 1.
    assert wisp.grid_dims((0, 0, 0), (2, 1, 0.5), 10) == (10, 5, 3)
    assert wisp.grid_dims((-1, -1, 0), (1, 1, 0.01), 10) == (10, 10, 1)
    assert wisp.grid_dims((0, 0, 0), (1, 1, 1), 64) == (64, 64, 64)
    for bad in (0, -3, 70000):
        with pytest.raises(ValueError):
            wisp.grid_dims((0, 0, 0), (1, 1, 1), bad)
    with pytest.raises(ValueError):
        wisp.grid_dims((0, 0, float("nan")), (1, 1, 1), 8)


def test_safe_name():
    assert wisp.safe_name("Cloud.001") == "Cloud_001"
    assert wisp.safe_name("a-b_c 9") == "a-b_c_9"
    assert wisp.safe_name("é") == "__"  # one '_' per UTF-8 byte, as the export writes
    assert wisp.safe_name("") == ""
    assert wisp.safe_name("abcdef", 4) == "abcd"


def _core():
    """The add-on's bpy-free core (blender_addon/wisp_clouds/core/), which
    a plain Python imports."""
    addons = os.path.join(ROOT, "blender_addon")
    if addons not in sys.path:
        sys.path.append(addons)
    from wisp_clouds.core import names, volumes
    return names, volumes


def test_addon_asks_the_library():
    names, volumes = _core()
    assert volumes.dims_for((0, 0, 0), (2, 1, 0.5), 10) == wisp.grid_dims((0, 0, 0), (2, 1, 0.5), 10)
    assert names.safe_name("My Cloud.002") == "My_Cloud_002"
    assert names.safe_name("...") == "___"
    assert names.safe_name("") == "volume"


def test_builder_scene_renders_as_its_scene_file():
    # The peer is the JSON reader: the same camera, lights, background,
    # volume and optics through the builder give the same pixels
    # (tolerance 0).
    doc = {"camera": {"position": [0, -4, 0.5], "look_at": [0, 0, 0], "fov": 40},
           "image": {"width": 16, "height": 12},
           "background": [0.2, 0.3, 0.5], "ambient": [0.05, 0.05, 0.05],
           "lights": [{"type": "directional", "direction": [1, 1, -1.5], "color": [1, 1, 1]}],
           "volumes": [{"name": "c", "model": "cloud", "params": {"seed": 3},
                        "shape": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.7}],
                        "bounds": {"min": [-1, -1, -1], "max": [1, 1, 1]},
                        "optics": {"absorption": [0.1, 0.1, 0.1], "scattering": [1.5, 1.5, 1.5],
                                   "phase": {"type": "hg", "g": 0.5}}}]}
    want = wisp.render(wisp.Scene(doc))
    s = wisp.Scene.create()
    s.set_camera((0, -4, 0.5), (0, 0, 0), fov=40)
    s.set_image(16, 12)
    s.set_background((0.2, 0.3, 0.5), (0.05, 0.05, 0.05))
    s.set_lights([{"type": "directional", "direction": (1, 1, -1.5), "color": (1, 1, 1)}])
    v = wisp.Volume("cloud", params={"seed": 3}, bounds=((-1, -1, -1), (1, 1, 1)),
                    primitives=[{"type": "sphere", "center": (0, 0, 0), "radius": 0.7}])
    s.add_volume(v, "c", {"absorption": 0.1, "scattering": 1.5, "phase": {"type": "hg", "g": 0.5}})
    with pytest.raises(wisp.WispError):
        wisp.render(s)  # not committed
    got = wisp.render(s.commit())
    assert want.shape == got.shape == (12, 16, 3)
    assert want.max() > 0.3
    assert (want == got).all()
    assert s.volume_names == ["c"]
    # the scene owns the volume now; the Python view keeps it usable
    assert v.density(0, 0, 0) > 0


def test_addon_volume_without_a_scene():
    _names, volumes = _core()
    d = {"name": "x", "model": "cloud", "params": {"seed": 5},
         "bounds": {"min": [-1, -1, -1], "max": [1, 1, 1], "shape": "box"},
         "shape": [{"type": "blob", "center": [0, 0, 0], "radius": 0.8, "strength": 1.0}],
         "optics": {}}
    v = volumes.make_volume(wisp, wisp.default_context(), d)
    ref = wisp.Scene({"volumes": [{k: d[k] for k in ("name", "model", "params", "bounds", "shape")}]})
    a, b = wisp.bake(v, 12), wisp.bake(ref.volume(0), 12)
    assert a.max() > 0 and (a == b).all()
