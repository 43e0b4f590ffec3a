"""The optics table is what a scene file's volume gets: a volume without
"optics" renders byte for byte as one whose optics spell out every row's
default and the default phase, and changing one of them changes the
picture (so the comparison can fail)."""
import numpy as np

import wisp


def _render(optics):
    vol = {"name": "v", "model": "uniform", "params": {"density": 1.2},
           "bounds": {"min": [-1, -1, -1], "max": [1, 1, 1]}}
    if optics is not None:
        vol["optics"] = optics
    doc = {"image": {"width": 24, "height": 16, "spp": 1}, "volumes": [vol],
           "march": {"jitter": False}}
    return np.array(wisp.render(wisp.Scene(doc)))


def test_a_volume_without_optics_gets_the_tables_defaults():
    rows = {o.name: o.default for o in wisp.optics()}
    assert set(rows) == {"absorption", "scattering", "emission", "extinction"}
    assert wisp.default_phase() == "isotropic" and wisp.default_phase(artist=True) == "hg"
    spelled = dict(rows, phase={"type": wisp.default_phase()})
    plain = _render(None)
    assert plain.max() > 0
    assert np.array_equal(plain, _render(spelled))
    assert not np.array_equal(plain, _render(dict(spelled, absorption=rows["absorption"] * 4)))
