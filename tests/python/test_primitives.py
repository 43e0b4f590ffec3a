"""The primitive table seen from Python: the kinds and keys the scene
format documents (docs/scene-format.md), and a Volume built from a row's
keys reads the same densities, bit for bit, as the scene reader's volume
built from the same keys."""
import numpy as np
import pytest

import wisp


def test_the_table_lists_the_documented_kinds_and_keys():
    got = {k.name: [key.name for key in k.keys] for k in wisp.primitive_kinds()}
    assert got == {"sphere": ["center", "radius"], "ellipsoid": ["center", "radii"],
                   "box": ["min", "max", "rounding"], "blob": ["center", "radius", "strength"]}
    radius = wisp.primitive_kind("sphere").keys[1]
    assert (radius.components, radius.default, radius.min, radius.min_exclusive) == (1, 1.0, 0.0, True)
    assert [k.index for k in wisp.primitive_kinds()] == [0, 1, 2, 3]


def test_models_say_which_take_primitives_and_grids():
    flags = {m.name: m.flags for m in wisp.models()}
    assert {n for n, f in flags.items() if "primitives" in f} == {"cloud"}
    assert {n for n, f in flags.items() if "grid" in f} == {"grid"}


@pytest.mark.parametrize("kind", ["sphere", "ellipsoid", "box", "blob"])
def test_a_volume_from_a_rows_keys_reads_as_the_scene_reader_builds_it(kind):
    row = wisp.primitive_kind(kind)
    # Each key off its default, so the reader and the binding must agree on
    # what every key fills.
    prim = {"type": kind}
    for k in row.keys:
        if k.components == 3:
            prim[k.name] = [0.1, -0.2, 0.05] if k.name in ("center", "min") else [0.8, 0.7, 0.6]
            if k.name == "min":
                prim[k.name] = [-0.6, -0.5, -0.4]
        else:
            prim[k.name] = {"radius": 0.75, "rounding": 0.1, "strength": 1.3}[k.name]
    bounds = {"min": [-1, -1, -1], "max": [1, 1, 1]}
    doc = {"volumes": [{"name": "v", "model": "cloud", "params": {"seed": 5},
                        "bounds": bounds, "shape": [prim]}]}
    from_json = wisp.Scene(doc).volume("v")
    direct = wisp.Volume("cloud", params={"seed": 5}, bounds=(bounds["min"], bounds["max"]),
                         primitives=[prim])
    g = np.linspace(-0.9, 0.9, 7, dtype=np.float32)
    x, y, z = [a.ravel() for a in np.meshgrid(g, g, g, indexing="ij")]
    a, b = from_json.density(x, y, z), direct.density(x, y, z)
    assert np.any(a > 0), "the primitive should give density somewhere on the lattice"
    assert np.array_equal(a, b)


def test_a_key_out_of_its_rows_range_is_refused_by_name():
    with pytest.raises(wisp.WispError, match="radius"):
        wisp.Volume("cloud", primitives=[{"type": "sphere", "radius": 0.0}])
    with pytest.raises(ValueError, match="unknown keys radii"):
        wisp.Volume("cloud", primitives=[{"type": "sphere", "radii": [1, 1, 1]}])
