"""The binding's cloud types against the CLI's `wisp shapes` (the same
library table and generator, so the same names, sizes and primitives, to
the 17 digits the CLI prints), and a generated Volume, given the look the
library's rule gives (cloud_type_params, cloud_type_base: the rule the
scene reader uses), bakes to the same bits as the scene file's
{"generate": ...}."""
import json
import subprocess

import numpy as np
import pytest

import wisp
from conftest import cli_path


def test_types_match_the_cli():
    out = json.loads(subprocess.run([cli_path(), "shapes", "--json"], check=True,
                                    capture_output=True, text=True).stdout)["types"]
    mine = wisp.cloud_types()
    assert [t.name for t in mine] == [t["name"] for t in out]
    for a, b in zip(mine, out):
        assert a.default_size == tuple(b["default_size"]) and a.billow == b["billow"]


@pytest.mark.parametrize("name", ["cumulus_humilis", "stratocumulus", "cumulonimbus"])
def test_primitives_match_the_cli(name):
    out = json.loads(subprocess.run([cli_path(), "shapes", name, "--seed", "5"], check=True,
                                    capture_output=True, text=True).stdout)
    mine = wisp.cloud_generate(name, seed=5)
    assert len(mine) == len(out) > 0
    for a, b in zip(mine, out):
        assert np.allclose(a["center"], b["center"], rtol=1e-15, atol=0)
        assert np.allclose(a["radii"], b["radii"], rtol=1e-15, atol=0)


def test_bad_arguments():
    with pytest.raises(ValueError, match="cumulus_tallus"):
        wisp.cloud_generate("cumulus_tallus")
    with pytest.raises(ValueError, match="size"):
        wisp.cloud_generate("altocumulus", size=(100, 0, 10))


def test_look_is_the_library_rule():
    """The closed form of docs/models.md (b = billow h; frequency 2 / b,
    displacement 0.3 b, density 30 / b), to 1e-12 relative, through the
    library's one rule; the base cut as the fraction of the bounds."""
    p = wisp.cloud_type_params("cumulus_humilis", seed=9)  # 400 m high, billow 0.6
    assert p["seed"] == 9
    assert p["frequency"] == pytest.approx(2.0 / 240.0, rel=1e-12)
    assert p["displacement"] == pytest.approx(72.0, rel=1e-12)
    assert p["density"] == pytest.approx(30.0 / 240.0, rel=1e-12)
    q = wisp.cloud_type_params("cumulonimbus", size=(500, 300, 2000))  # billow 0.1
    assert q["frequency"] == pytest.approx(2.0 / 200.0, rel=1e-12)
    with pytest.raises(ValueError, match="size"):
        wisp.cloud_type_params("altocumulus", size=(100, 100, 0))
    with pytest.raises(ValueError, match="cumulus_tallus"):
        wisp.cloud_type_params("cumulus_tallus")
    assert wisp.cloud_type_base(5.0, (0, 0, 0), (1, 1, 20)) == 0.25
    assert wisp.cloud_type_base(-1.0, (0, 0, 0), (1, 1, 20)) == 0.0
    assert wisp.cloud_type_base(1.0, (0, 0, 2), (1, 1, 2)) == 0.0


def test_volume_bakes_as_the_scene(ctx):
    name, seed = "cumulus_mediocris", 2
    scene = wisp.Scene({"volumes": [{"name": "c", "model": "cloud",
                                     "shape": {"generate": name, "seed": seed}}]}, context=ctx)
    sv = scene.volume("c")
    mn, mx = sv.bounds
    params = wisp.cloud_type_params(name, seed=seed)
    params["base"] = wisp.cloud_type_base(0.0, mn, mx)
    v = wisp.Volume("cloud", primitives=wisp.cloud_generate(name, seed=seed), params=params,
                    bounds=(mn, mx), context=ctx)
    a, b = wisp.bake(sv, 24), wisp.bake(v, 24)
    assert a.max() > 0 and np.array_equal(a, b)
