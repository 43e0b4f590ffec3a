"""A fire built with the scene builder (Scene.create, add_volume and
set_volume_emission, never the library's reader) renders bit for bit as
the scene file that states it: a smoke and a flame grid of one .vdb made
with Debian's python3-openvdb, the volume's bounds stretched and moved
from the grid's own (so that the flame's bounds are mapped as the reader
maps them) and turned by a transform, in the blackbody and the colour
mode, with the exact and the path integrator, and the same POV-Ray text
and df3 bytes.  The peer is the scene reader; the tolerance is 0, because
both hand the renderer the same numbers.  Then the call's bad values fail
with the library's message naming the call and the field."""
import math
import os

import numpy as np
import pytest

import wisp
from wisp.scene import Scene

vdb = pytest.importorskip("pyopenvdb")
pytestmark = pytest.mark.skipif(not wisp.has_openvdb(), reason="built without OpenVDB")

N, H = 12, 0.1
BOUNDS = {"min": [-0.7, -0.6, -0.1], "max": [0.7, 0.6, 1.3]}
C, S = math.cos(0.3), math.sin(0.3)
TRANSFORM = {"matrix": [[C, -S, 0, 0.1], [S, C, 0, 0], [0, 0, 1, 0.05], [0, 0, 0, 1]]}
MODES = {
    "blackbody": {"grid": "flame", "mode": "blackbody", "temperature": 1500.0, "intensity": 0.8,
                  "tint": [1.0, 0.9, 0.8]},
    "color": {"grid": "flame", "mode": "color", "color": [1.0, 0.45, 0.1], "strength": 2.5},
}


def write_fire(path):
    """A smoke ball and a flame in its lower half: the flame's grid is
    smaller than the smoke's and sits off its corner, so its bounds differ."""
    i, j, k = np.meshgrid(*[np.arange(N, dtype=np.float32)] * 3, indexing="ij")
    c = (N - 1) / 2
    r = np.sqrt((i - c) ** 2 + (j - c) ** 2 + (k - c) ** 2) / c
    smoke = np.clip(1.0 - r, 0, None).astype(np.float32)
    m = N // 2
    fi, fj, fk = np.meshgrid(*[np.arange(m, dtype=np.float32)] * 3, indexing="ij")
    fr = np.sqrt((fi - m / 2) ** 2 + (fj - m / 2) ** 2 + (fk - m / 3) ** 2) / (m / 2)
    flame = np.clip(1.2 - fr, 0, None).astype(np.float32)
    grids = []
    for name, a, ijk in (("density", smoke, (0, 0, 0)), ("flame", flame, (3, 3, 1))):
        g = vdb.FloatGrid(0.0)
        g.name = name
        g.gridClass = vdb.GridClass.FOG_VOLUME
        g.transform = vdb.createLinearTransform(voxelSize=H)
        g.copyFromArray(a, ijk=ijk, tolerance=0.0)
        grids.append(g)
    vdb.write(str(path), grids=grids)


def doc(emission_grid, integrator):
    return {
        "image": {"width": 24, "height": 16, "spp": 1},
        "camera": {"position": [0.4, -3.5, 0.8], "look_at": [0, 0, 0.6], "fov": 35},
        "background": [0.02, 0.02, 0.03], "ambient": [0.02, 0.02, 0.02],
        "march": {"integrator": integrator},
        "volumes": [{"name": "fire", "model": "grid", "file": "fire.vdb", "bounds": BOUNDS,
                     "transform": TRANSFORM,
                     "optics": {"absorption": [0.6, 0.6, 0.6], "scattering": [0.5, 0.5, 0.5]},
                     "emission_grid": emission_grid}]}


def _placed(ctx, path, grid, bounds, transform):
    """(the grid's own bounds, a grid volume of it): placed by transform
    after the file's own placement and committed, or, transform None,
    left for set_volume_emission to place and commit."""
    g = wisp.Grid.read_vdb(path, grid, context=ctx)
    try:
        m = None
        if transform is not None:
            own = g.transform
            m = [[sum(transform[i][k] * own[k][j] for k in range(4)) for j in range(4)]
                 for i in range(4)]
        return g.bounds, wisp.Volume("grid", bounds=bounds, grid=g, transform=m,
                                     context=ctx, commit=m is not None)
    finally:
        g.close()


def build(d, path, ctx):
    """The scene d states, with the builder calls alone."""
    s = Scene.create(context=ctx)
    s.set_image(24, 16, 1)
    c = d["camera"]
    s.set_camera(c["position"], c["look_at"], fov=c["fov"])
    s.set_background(d["background"], d["ambient"])
    s.set_integrator(d["march"]["integrator"])
    v = d["volumes"][0]
    M = v["transform"]["matrix"]
    (gmin, gmax), smoke = _placed(ctx, path, "density", (v["bounds"]["min"], v["bounds"]["max"]),
                                  M)
    mn, mx = smoke.bounds  # as the volume keeps them (in float)
    s.add_volume(smoke, v["name"], v["optics"])
    # the flame's own bounds, moved and stretched as the volume's bounds
    # move and stretch the smoke grid's (docs/scene-format.md)
    e = dict(v["emission_grid"])
    g = wisp.Grid.read_vdb(path, e["grid"], context=ctx)
    emin, emax = g.bounds
    g.close()
    k = [(mx[a] - mn[a]) / (gmax[a] - gmin[a]) for a in range(3)]
    fb = ([mn[a] + (emin[a] - gmin[a]) * k[a] for a in range(3)],
          [mn[a] + (emax[a] - gmin[a]) * k[a] for a in range(3)])
    _, flame = _placed(ctx, path, e["grid"], fb, None)
    s.set_volume_emission(v["name"], flame, **e)
    return s.commit()


def _pov(scene, folder):
    os.makedirs(folder)
    wisp.export_pov(scene, os.path.join(folder, "scene.pov"), res=12, width=20, height=12)
    out = {}
    for f in sorted(os.listdir(folder)):
        with open(os.path.join(folder, f), "rb") as fh:
            data = fh.read()
        # a .pov's first two lines carry the export's date and its source
        out[f] = data.split(b"\n", 2)[2] if f.endswith(".pov") else data
    return out


@pytest.mark.parametrize("mode", sorted(MODES))
def test_a_built_fire_renders_and_exports_as_the_file(mode, ctx, tmp_path):
    path = str(tmp_path / "fire.vdb")
    write_fire(path)
    for integ in ("exact", "path"):
        d = doc(MODES[mode], integ)
        loaded = Scene(d, base_dir=str(tmp_path), name="fire.json", context=ctx)
        built = build(d, path, ctx)
        a = wisp.render(loaded)
        b = wisp.render(built)
        assert np.array_equal(a, b), (mode, integ, float(np.abs(a - b).max()))
        # not a dark frame matching trivially: the flame glows, redder
        # than green, above the dim background
        assert float(a[..., 0].max()) > 0.05 and float(a[..., 0].max()) > float(a[..., 2].max())
        nofire = dict(d, volumes=[{k: x for k, x in d["volumes"][0].items()
                                   if k != "emission_grid"}])
        dark = wisp.render(Scene(nofire, base_dir=str(tmp_path), context=ctx))
        assert float((a - dark)[..., 0].max()) > 0.02
    pa, pb = _pov(loaded, str(tmp_path / "a")), _pov(built, str(tmp_path / "b"))
    assert sorted(pa) == sorted(pb) and any(f.endswith("_emission.df3") for f in pa), sorted(pa)
    for f in pa:
        assert pa[f] == pb[f], f


BAD = [
    ({"mode": "color", "strength": -1}, "wisp_scene_set_volume_emission: strength: -1 is below the minimum 0"),
    ({"intensity": 1.5}, "wisp_scene_set_volume_emission: intensity: 1.5 is above the maximum 1"),
    ({"temperature": 0}, "wisp_scene_set_volume_emission: temperature: 0 must be greater than 0"),
    ({"mode": "color", "color": [1, -2, 0]}, "wisp_scene_set_volume_emission: color[1]: -2 is negative"),
]


@pytest.mark.parametrize("keys,message", BAD, ids=[m.split(": ")[1] for _, m in BAD])
def test_bad_values_name_the_call_and_the_field(keys, message, ctx):
    s = Scene.create(context=ctx)
    s.add_volume(wisp.Volume("grid", grid=np.ones((2, 2, 2), np.float32),
                             bounds=((0, 0, 0), (1, 1, 1)), context=ctx), "smoke")
    flame = wisp.Volume("grid", grid=np.ones((2, 2, 2), np.float32),
                        bounds=((0, 0, 0), (1, 1, 1)), context=ctx, commit=False)
    with pytest.raises(wisp.WispError) as e:
        s.set_volume_emission("smoke", flame, grid="flame", **keys)
    assert message in str(e.value)
    # refused: still the caller's, uncommitted, and accepted once corrected
    flame.set_bounds((0, 0, 0), (1, 1, 1))
    s.set_volume_emission("smoke", flame, grid="flame")
    s.commit()


def test_a_key_of_the_other_mode_is_refused(ctx):
    s = Scene.create(context=ctx)
    with pytest.raises(ValueError, match="'strength' is not a key of the blackbody mode"):
        s.set_volume_emission("smoke", None, strength=2)
