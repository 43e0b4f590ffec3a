"""An enum parameter (the noise basis) is a name in a scene file and the
same volume as its integer, which files written before keep using: the
densities of {"basis": "worley_f1"} and {"basis": 3} are equal bit for bit,
and the table's names are the noise API's basis names."""
import numpy as np
import pytest

import wisp


def test_basis_is_an_enum_named_as_the_noise_bases():
    for model in ("gas", "cloud"):
        basis = next(p for p in wisp.params(model) if p.name == "basis")
        assert basis.type == "enum"
        assert list(basis.choices) == sorted(wisp.noise.BASES, key=wisp.noise.BASES.get)


@pytest.mark.parametrize("model", ["gas", "cloud"])
def test_a_name_reads_as_its_integer(model):
    def density(basis):
        doc = {"volumes": [{"name": "v", "model": model, "params": {"basis": basis, "seed": 4}}]}
        v = wisp.Scene(doc).volume("v")
        g = np.linspace(-0.8, 0.8, 9, dtype=np.float32)
        x, y, z = [a.ravel() for a in np.meshgrid(g, g, g, indexing="ij")]
        return v.density(x, y, z)
    by_name, by_int, other = density("worley_f1"), density(3), density("lattice")
    assert np.any(by_name > 0)
    assert np.array_equal(by_name, by_int)
    assert not np.array_equal(by_name, other)


def test_an_unknown_name_is_refused_naming_the_choices():
    doc = {"volumes": [{"name": "v", "model": "gas", "params": {"basis": "simplex"}}]}
    with pytest.raises(wisp.WispError, match=r"volumes\[0\]\.params\.basis: unknown value \"simplex\".*worley_f2f1"):
        wisp.Scene(doc)
