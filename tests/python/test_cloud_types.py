"""The binding's cloud types against the CLI's `wisp shapes` (the same
library table and generator, so the same names, sizes and primitives, to
the 17 digits the CLI prints), and a generated Volume bakes to the same
bits as the scene file's {"generate": ...}."""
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
