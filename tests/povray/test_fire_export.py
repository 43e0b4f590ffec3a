"""Fire exported to POV-Ray: a grid volume whose flame grid emits
("emission_grid", native/src/scene/emitter.h) becomes the smoke's media
plus an emitting media of its own (the flame grid's df3, padded and
shifted as every .vdb grid's is), the blackbody through a colour map of
the emission coefficient at 256 df3 values.  POV-Ray's render of the export
must match wisp's pov37 render as the grid scenes do (test_vdb_export.py:
MAE <= 0.002, 99% of pixels within 0.01).  The data is made here with
Debian's python3-openvdb: smoke in a ball, a hotter core of flame below
its middle, so the flame is both seen through smoke and bare at the
bottom; both modes (blackbody, colour)."""
import json
import os

import pytest

from povtest import crosscheck, read_png, workdir, wisp_bin

vdb = pytest.importorskip("pyopenvdb")
np = pytest.importorskip("numpy")

MAE, WITHIN, TOL = 0.002, 0.99, 0.01


def fire_vdb(path):
    n = 20
    i = np.arange(n, dtype=np.float32)
    X, Y, Z = np.meshgrid(i, i, i, indexing="ij")
    c = (n - 1) / 2.0
    r = np.sqrt((X - c) ** 2 + (Y - c) ** 2 + ((Z - c) * 0.8) ** 2) / (n / 2)
    smoke = np.clip(1.0 - r, 0, None) * 0.8
    rf = np.sqrt((X - c) ** 2 + (Y - c) ** 2 + (Z - c + 4) ** 2) / (n / 3.5)
    flame = np.clip(1.0 - rf, 0, None)
    grids = []
    for name, a, origin in (("density", smoke, (2, -3, 1)), ("flame", flame, (2, -3, -2))):
        g = vdb.FloatGrid(0.0)
        g.name = name
        g.gridClass = vdb.GridClass.FOG_VOLUME
        g.transform = vdb.createLinearTransform(voxelSize=0.06)
        g.copyFromArray(a.astype(np.float32), ijk=origin, tolerance=0)
        grids.append(g)
    vdb.write(str(path), grids=grids)


def scene(vdb_path, emission_grid):
    return {
        "image": {"width": 96, "height": 72},
        "camera": {"type": "perspective", "position": [0.9, -2.6, 0.7], "look_at": [0.68, 0.4, 0.5],
                   "fov": 40},
        "background": [0.02, 0.02, 0.05],
        "lights": [{"type": "directional", "direction": [0.5, 0.4, -1], "color": [0.6, 0.6, 0.6]}],
        "volumes": [{"name": "fire", "model": "grid", "file": str(vdb_path),
                     "params": {"density": 1.5},
                     "optics": {"absorption": 0.3, "scattering": [0.5, 0.5, 0.5]},
                     "emission_grid": emission_grid}],
    }


@pytest.mark.parametrize("mode", ["blackbody", "color"])
def test_fire_export_matches_pov37(mode):
    work = workdir("fire_export_" + mode)
    path = os.path.join(work, "fire.vdb")
    fire_vdb(path)
    eg = {"grid": "flame", "temperature": 3200} if mode == "blackbody" else \
        {"grid": "flame", "mode": "color", "color": [1.0, 0.45, 0.1], "strength": 5.0}
    sc = os.path.join(work, "fire_%s.json" % mode)
    with open(sc, "w") as f:
        json.dump(scene(path, eg), f)
    r = crosscheck.crosscheck(sc, work=os.path.join(work, "x"), wisp=wisp_bin(), res=48,
                              tolerance=TOL)
    summary = "%s: mae %.5f max %.4f within %.4f mirrored %.4f; files in %s" % (
        mode, r["mae"], r["max"], r["within"], r["mae_mirrored"], r["work"])
    print(summary)
    assert r["pov_warnings"] == [], summary
    assert r["mae"] <= MAE, summary
    assert r["within"] >= WITHIN, summary
    # the flame shows: in POV-Ray's picture the 20 reddest pixels (red
    # minus blue) are red-orange, red over twice blue and the brightest red
    # of the picture, where grey smoke and the blue background are not
    _, _, rows = read_png(r["pov_png"])
    px = np.array([p[:3] for row in rows for p in row], dtype=np.float64)
    top = px[np.argsort(px[:, 0] - px[:, 2])[-20:]]
    assert top[:, 0].mean() > 2 * top[:, 2].mean(), (top.mean(0), summary)
    assert top[:, 0].max() == px[:, 0].max(), summary
