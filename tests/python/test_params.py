"""Parameter tables as Python objects, equal to the CLI's `wisp params --json`."""
import json
import subprocess

import pytest

import wisp
from conftest import cli_path


def test_tables_are_well_formed():
    names = wisp.model_names()
    assert {"uniform", "gas", "cloud", "grid"} <= set(names)
    for m in wisp.models():
        assert m.help
        for p in m.params:
            assert p.type in ("float", "int", "bool", "enum")
            # an enum row names every value 0..max, and only those
            assert (len(p.choices) == p.max + 1 and p.min == 0) if p.type == "enum" else not p.choices
            assert p.min <= p.default <= p.max, p
            assert p.help, p


def test_defaults_are_what_a_new_volume_has(ctx):
    for m in ("gas", "cloud"):
        v = wisp.Volume(m, context=ctx, commit=False)
        assert v.params() == {p.name: p.default for p in wisp.params(m)}


def test_tables_match_the_cli():
    exe = cli_path()
    if not exe:
        pytest.skip("wisp CLI not built")
    r = subprocess.run([exe, "params", "--json"], capture_output=True, text=True, timeout=30)
    if r.returncode != 0:
        pytest.skip("wisp params --json not available: " + r.stderr.strip())
    doc = json.loads(r.stdout)
    cli = {m["name"]: m for m in doc["models"]}
    for m in wisp.models():
        assert m.name in cli
        rows = cli[m.name]["params"]
        assert [r["name"] for r in rows] == [p.name for p in m.params]
        for r_, p in zip(rows, m.params):
            assert (r_["type"], r_["default"], r_["min"], r_["max"], r_["unit"], r_["help"]) == \
                (p.type, p.default, p.min, p.max, p.unit, p.help)


def test_phase_table():
    """wisp.phases() reads the library's phase table: names, titles and
    parameter rows with their defaults inside their ranges."""
    ph = {p.name: p for p in wisp.phases()}
    assert {"isotropic", "hg", "dual_hg", "hg_draine"} <= set(ph)
    assert [r.name for r in ph["hg"].params] == ["g"]
    assert [r.name for r in ph["dual_hg"].params] == ["g", "g_back", "weight"]
    assert [r.name for r in ph["hg_draine"].params] == ["diameter"]
    for p in ph.values():
        assert p.title and p.help
        for r in p.params:
            assert r.min <= r.default <= r.max, (p.name, r)
    # isotropic is 1 everywhere (POV-Ray's normalisation, no 1/(4 pi))
    assert wisp.phase_eval("isotropic", 0.3) == pytest.approx(1.0, abs=1e-7)
    # HG at alpha = 1: (1 - g^2) / (1 - g)^3 = (1 + g) / (1 - g)^2
    assert wisp.phase_eval("hg", 1.0, {"g": 0.5}) == pytest.approx(1.5 / 0.25, rel=1e-6)
    with pytest.raises(wisp.WispError):
        wisp.phase_eval("hg", 0.0, {"g": 1.0})  # g's bounds are open
    with pytest.raises(ValueError):
        wisp.phase_eval("hg", 0.0, {"eccentricity": 0.5})


def test_phase_mean_cosine():
    """The quadrature of wisp_phase_eval against closed forms: HG's <alpha>
    is g, a dual lobe's is the weighted mean of its lobes' g, symmetric
    shapes have 0.  Bound 1e-5: float k(alpha) and n = 2048 Simpson
    intervals per half (measured worst 8.6e-7 at g = +-0.99)."""
    for g in (-0.99, -0.6, 0.0, 0.3, 0.85, 0.99):
        assert wisp.phase_mean_cosine("hg", {"g": g}) == pytest.approx(g, abs=1e-5)
    for g, gb, w in ((0.8, -0.3, 0.2), (0.95, -0.5, 0.5), (0.3, 0.1, 1.0)):
        m = wisp.phase_mean_cosine("dual_hg", {"g": g, "g_back": gb, "weight": w})
        assert m == pytest.approx((1 - w) * g + w * gb, abs=1e-5)
    for n in ("isotropic", "rayleigh"):
        assert abs(wisp.phase_mean_cosine(n)) < 1e-6
    # water droplets: strongly forward, more so for larger drops; the
    # quadrature converged (n = 2048 against 16384 within 2e-5)
    ms = [wisp.phase_mean_cosine("hg_draine", {"diameter": d}) for d in (2.0, 5.0, 20.0, 50.0)]
    assert all(0.7 < m < 0.95 for m in ms) and ms == sorted(ms)
    fine = wisp.phase_mean_cosine("hg_draine", {"diameter": 50.0}, n=16384)
    assert ms[-1] == pytest.approx(fine, abs=2e-5)
