"""The multiple-scattering light grid exported for POV-Ray
(march.pov37.multiple_scattering, docs/povray.md "Multiple scattering").

- The export writes J on the grid's own nodes: one df3 when J is grey
  (msgrid_hg: a grey sun), three (r, g, b) under a coloured sky light
  (msgrid_sky), each of the grid's node counts (res 16 along the longest
  side of a 3 x 2 x 2 box: 16 x 11 x 11), and one emitting media per df3;
  without the option, no such file and no second media.
- What the export carries is wisp's full look, up to what it says it loses:
  wisp's pov37 integrator renders the export as POV-Ray does
  (test_crosscheck.py, msgrid_*: MAE <= 0.002), so with POV-Ray's sampling
  made fine (intervals 40, where POV-Ray's method-3 bias is small) its mean
  over the cloud is the path integrator's within 5%, the bound the
  approximation is held to against path (docs/rendering.md 2.4) under the
  sun (msgrid_hg: measured 1.030, J turned towards the camera; 1.07 when
  J was written the same in every direction); and without the grid it is
  a fraction of it (single scattering, measured 0.22).  Under the sky the
  sky's own single scattering is lost (POV-Ray has no light that lights
  media alone): the mean is then the path integrator's less the sky's
  single scattering (from wisp `exact` with and without sky_light), within
  5% (measured 1.035).
- A volume name whose grid df3 would overwrite another volume's df3 is bad
  input: exit 2, nothing written.
"""
import json
import os

import numpy as np
import pytest

from povtest import SCENES, load_scene, wisp, workdir, write_scene


def read_pfm(path):
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        a = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4").reshape(h, w, 3)
    return a[::-1].astype(np.float64)


def render(folder, name, doc, *args):
    scene = write_scene(folder, name + ".json", doc)
    out = os.path.join(folder, name + ".pfm")
    wisp("render", scene, "-o", out, "--quiet", *args)
    return read_pfm(out)


@pytest.mark.parametrize("name,channels", [("msgrid_hg", 1), ("msgrid_sky", 3)])
def test_export_writes_the_grid(name, channels):
    work = workdir(name + "-files")
    wisp("export-pov", os.path.join(SCENES, name + ".json"), "-o", os.path.join(work, "x.pov"), "--res", "24")
    ms = sorted(f for f in os.listdir(work) if "_ms" in f)
    tags = [""] if channels == 1 else ["_r", "_g", "_b"]
    assert ms == sorted("x_cumulus_ms%s.df3" % t for t in tags), ms
    from povtest import df3_read
    for f in ms:
        dims, bits, vals = df3_read(os.path.join(work, f))
        assert dims == (16, 11, 11) and bits == 16, (f, dims, bits)
        assert max(vals) == 65535, f  # the scale is J's maximum
    with open(os.path.join(work, "x.pov")) as f:
        pov = f.read()
    assert pov.count("media {") == 1 + channels
    for f in ms:
        assert '"%s"' % f in pov
    # off: the scene's single-scattering export
    doc = load_scene(name + ".json")
    doc["march"]["pov37"]["multiple_scattering"] = False
    off = workdir(name + "-off")
    wisp("export-pov", write_scene(off, "s.json", doc), "-o", os.path.join(off, "x.pov"), "--res", "24")
    assert not [f for f in os.listdir(off) if "_ms" in f]
    with open(os.path.join(off, "x.pov")) as f:
        assert f.read().count("media {") == 1


@pytest.mark.parametrize("name", ["msgrid_hg", "msgrid_sky"])
def test_export_carries_the_full_look(name):
    work = workdir(name + "-look")
    doc = load_scene(name + ".json")
    doc["march"]["pov37"].update({"intervals": 40})
    doc["march"]["shadows"] = "rays"
    pov_ms = render(work, "pov_ms", doc, "--integrator", "pov37")
    single = json.loads(json.dumps(doc))
    single["march"]["pov37"]["multiple_scattering"] = False
    pov_single = render(work, "pov_single", single, "--integrator", "pov37")
    path = render(work, "path", doc, "--integrator", "path", "--spp", "128")
    inside = np.abs(pov_ms - pov_single).mean(axis=2) > 1e-3
    assert inside.sum() > 500, inside.sum()
    ref = path[inside].mean()
    lost = 0.0
    if doc.get("sky_light"):
        # the sky's single scattering: exact, single scattering, with and
        # without the sky lighting the cloud
        ss = json.loads(json.dumps(doc))
        ss["march"]["multiple_scattering"] = False
        with_sky = render(work, "ss_sky", ss, "--integrator", "exact")
        ss["sky_light"] = False
        without = render(work, "ss_nosky", ss, "--integrator", "exact")
        lost = (with_sky - without)[inside].mean()
    r = pov_ms[inside].mean() / (ref - lost)
    r_single = pov_single[inside].mean() / (ref - lost)
    print("%s: pov37 with the grid / (path - the sky's single scattering %.4f) = %.4f; without the grid %.4f"
          % (name, lost, r, r_single))
    assert abs(r - 1) <= 0.05
    assert r_single < 0.6


def test_export_refuses_a_grid_name_that_overwrites_a_df3():
    """Volumes "a" and "a_ms": a's grid file x_a_ms.df3 would be a_ms's
    density df3.  Exit 2 naming the volume, and nothing written (an old
    .pov stays as it was)."""
    work = workdir("msgrid-clash")
    doc = load_scene("msgrid_hg.json")
    v = doc["volumes"][0]
    a = json.loads(json.dumps(v))
    a["name"] = "a"
    b = json.loads(json.dumps(v))
    b["name"] = "a_ms"
    doc["volumes"] = [a, b]
    pov = os.path.join(work, "x.pov")
    with open(pov, "w") as f:
        f.write("old")
    p = wisp("export-pov", write_scene(work, "s.json", doc), "-o", pov, "--res", "16", check=False)
    assert p.returncode == 2, p.stderr
    assert "volume a's multiple-scattering df3 x_a_ms.df3" in p.stderr, p.stderr
    assert sorted(os.listdir(work)) == ["s.json", "x.pov"], os.listdir(work)
    with open(pov) as f:
        assert f.read() == "old"


def test_export_refuses_the_grid_of_a_transformed_volume():
    """The light grid is solved on world-aligned nodes, but POV-Ray would
    read it in the container's transformed frame: exit 2 naming the
    volume, nothing written."""
    work = workdir("msgrid-transform")
    doc = load_scene("msgrid_hg.json")
    doc["volumes"][0]["transform"] = {"rotate": [0, 0, 30]}
    name = doc["volumes"][0].get("name", "volume")
    pov = os.path.join(work, "x.pov")
    p = wisp("export-pov", write_scene(work, "s.json", doc), "-o", pov, "--res", "16", check=False)
    assert p.returncode == 2, p.stderr
    assert "has a transform" in p.stderr and "pov37.multiple_scattering" in p.stderr, p.stderr
    assert sorted(os.listdir(work)) == ["s.json"], os.listdir(work)
