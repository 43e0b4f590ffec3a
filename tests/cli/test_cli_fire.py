"""Fire: a volume's emission driven by a second grid of its .vdb
("emission_grid", native/src/scene/emitter.h), checked against closed forms.

A block of 8^3 voxels (h = 0.1 m) holds a flame grid of constant value c
and a density grid whose optics neither absorb nor scatter, so a pixel is
the emission coefficient integrated along its ray.  Along an axis through
the block OpenVDB's BoxSampler reads c between the outer voxel centres and
blends to the background (0) at half a voxel beyond them, reaching c/2 at
the bounds' faces: the integral is c (L - h/4), L = 0.8 m the bounds'
length.  Then
  colour mode:    pixel = colour x strength x c (L - h/4), per channel;
  blackbody mode: the colour has luminance 1 (Rec.709 weights), so the
                  pixel's luminance is sigma/pi 1e-6 T^4 times the
                  integral of g^4, the Stefan-Boltzmann law in Principled
                  Volume's units; over each ramp (h/2 long, g from c/2 to
                  c) the mean of (g/c)^4 is (1 - 1/32)/5/(1/2) = 0.3875,
                  so the integral is c^4 ((N - 1) h + 0.3875 h).
The exact integrator is exact for a piecewise-linear profile up to the
steps that straddle the kinks at the outer centres (under 1e-4 here);
the colour table is within 0.0025 of Cycles' colours (0.3% of the
luminance at the temperatures used), so the blackbody bound is 1%.  pov37
(POV-Ray's method 3) has its own quadrature error on the ramps (1.3%
here), so it is held to the same scene written without an emission grid:
the flame grid as a volume of its own whose optics emit the same colour,
which must be the same picture to float rounding.  The path integrator is
Monte Carlo: its bound is four times the difference of two seeds' block
means plus the 1%."""
import json
import math
import struct

import pytest

from conftest import run

vdb = pytest.importorskip("pyopenvdb")
np = pytest.importorskip("numpy")

H = 0.1
N = 8
L = N * H
SIGMA = 5.670373e-8 * 1e-6 / math.pi
G4 = (N - 1) * H + 0.3875 * H  # the integral of (g/c)^4 along the ray


@pytest.fixture(scope="module", autouse=True)
def needs_openvdb(tmp_path_factory):
    d = tmp_path_factory.mktemp("probe")
    (d / "probe.json").write_text(json.dumps({"volumes": [{"model": "uniform"}]}))
    r = run("bake", d / "probe.json", "--res", "1", "-o", d / "probe.vdb", "--quiet")
    if r.returncode == 1 and "without OpenVDB" in r.stderr:
        pytest.skip("built without OpenVDB")


def write_fire(path, flame_value=1.0, flame_name="flame", extra=()):
    grids = []
    for name, value in (("density", 1.0), (flame_name, flame_value)) + tuple(extra):
        g = vdb.FloatGrid(0.0)
        g.name = name
        g.gridClass = vdb.GridClass.FOG_VOLUME
        g.transform = vdb.createLinearTransform(voxelSize=H)
        g.copyFromArray(np.full((N, N, N), value, np.float32), ijk=(0, 0, 0), tolerance=0.0)
        grids.append(g)
    vdb.write(str(path), grids=grids)


def read_pfm(path):
    data = open(path, "rb").read()
    head = data.split(b"\n", 3)
    w, h = map(int, head[1].split())
    a = np.frombuffer(head[3][:w * h * 12], dtype="<f4").reshape(h, w, 3)
    return a[::-1].astype(np.float64)


def scene(emission_grid):
    # an orthographic camera looking along +y through the block's middle,
    # 1.6 m wide: the central 20x20 px see the inner voxels only
    c = (N - 1) * H / 2
    return {
        "image": {"width": 64, "height": 64},
        "camera": {"type": "orthographic", "position": [c, -3.0, c], "look_at": [c, 0.0, c],
                   "width": 1.6},
        "background": [0, 0, 0],
        "volumes": [{"model": "grid", "file": "fire.vdb",
                     "optics": {"absorption": [0, 0, 0], "scattering": [0, 0, 0]},
                     "emission_grid": emission_grid}]}


def render(tmp_path, sc, *args):
    (tmp_path / "fire.json").write_text(json.dumps(sc))
    out = tmp_path / "out.pfm"
    r = run("render", tmp_path / "fire.json", "-o", out, "--quiet", *args)
    assert r.returncode == 0, r.stderr
    return read_pfm(out)[22:42, 22:42].reshape(-1, 3)


LUM = np.array([0.2126, 0.7152, 0.0722])


def test_colour_mode_is_colour_times_strength_times_the_integral(tmp_path):
    write_fire(tmp_path / "fire.vdb", flame_value=0.5)
    px = render(tmp_path, scene({"grid": "flame", "mode": "color", "color": [1.0, 0.5, 0.25],
                                 "strength": 3.0}))
    want = np.array([1.0, 0.5, 0.25]) * 3.0 * 0.5 * (L - H / 4)
    assert np.abs(px / want - 1).max() < 2e-3, (px.mean(0), want)


@pytest.mark.parametrize("integrator", ["exact", "pov37", "path"])
def test_colour_mode_is_the_flame_grid_as_an_emitting_volume(tmp_path, integrator):
    write_fire(tmp_path / "fire.vdb", flame_value=0.5)
    args = ("--integrator", integrator, "--spp", "4", "--seed", "3")
    px = render(tmp_path, scene({"grid": "flame", "mode": "color", "color": [1.0, 0.5, 0.25],
                                 "strength": 3.0}), *args)
    sc = scene(None)
    del sc["volumes"][0]["emission_grid"]
    sc["volumes"].append({"name": "flame", "model": "grid", "file": "fire.vdb", "grid": "flame",
                          "optics": {"absorption": [0, 0, 0], "scattering": [0, 0, 0],
                                     "emission": [3.0, 1.5, 0.75]}, "shadow": "none",
                          "self_shadow": False})
    ref = render(tmp_path, sc, *args)
    assert np.abs(px - ref).max() <= 1e-6 * np.abs(ref).max(), (px.mean(0), ref.mean(0))


@pytest.mark.parametrize("kelvin", [1500.0, 3000.0])
def test_blackbody_luminance_is_stefan_boltzmann(tmp_path, kelvin):
    write_fire(tmp_path / "fire.vdb", flame_value=0.75)
    px = render(tmp_path, scene({"grid": "flame", "temperature": kelvin / 0.75}))
    want = SIGMA * kelvin ** 4 * G4
    lum = px @ LUM
    assert np.abs(lum / want - 1).max() < 0.01, (lum.mean(), want)
    # the colour of a flame at 1500 K is red-orange, at 3000 K yellow-white: red leads
    assert (px[:, 0] > px[:, 1]).all() and (px[:, 1] >= px[:, 2]).all()


def test_blackbody_path_integrator_within_its_noise(tmp_path):
    write_fire(tmp_path / "fire.vdb", flame_value=1.0)
    sc = scene({"grid": "flame", "temperature": 2000.0})
    want = SIGMA * 2000.0 ** 4 * G4
    a = (render(tmp_path, sc, "--integrator", "path", "--spp", "32", "--seed", "1") @ LUM).mean()
    b = (render(tmp_path, sc, "--integrator", "path", "--spp", "32", "--seed", "2") @ LUM).mean()
    noise = abs(a - b)
    assert noise < 0.05 * want, "the noise itself is too large to test against"
    assert abs(0.5 * (a + b) / want - 1) < 0.01 + 4 * noise / want, (a, b, want)


def test_intensity_mixes_towards_sigma(tmp_path):
    # mix(1, T^4, 0.5): half the Stefan-Boltzmann term plus half of sigma
    write_fire(tmp_path / "fire.vdb", flame_value=1.0)
    px = render(tmp_path, scene({"grid": "flame", "temperature": 2000.0, "intensity": 0.5}))
    want = SIGMA * (0.5 * L + 0.5 * 2000.0 ** 4 * G4)
    assert abs((px @ LUM).mean() / want - 1) < 0.01


def test_flame_outside_the_density_box_still_emits(tmp_path):
    # the emission grid has its own bounds: a flame grid shifted 4 voxels
    # past the density grid's block emits there too
    grids = []
    for name, origin in (("density", (0, 0, 0)), ("flame", (0, 0, 4))):
        g = vdb.FloatGrid(0.0)
        g.name = name
        g.transform = vdb.createLinearTransform(voxelSize=H)
        g.copyFromArray(np.full((N, N, N), 1.0, np.float32), ijk=origin, tolerance=0.0)
        grids.append(g)
    vdb.write(str(tmp_path / "fire.vdb"), grids=grids)
    sc = scene({"grid": "flame", "mode": "color", "color": [1, 1, 1]})
    sc["image"] = {"width": 64, "height": 64}
    (tmp_path / "fire.json").write_text(json.dumps(sc))
    r = run("render", tmp_path / "fire.json", "-o", tmp_path / "o.pfm", "--quiet")
    assert r.returncode == 0, r.stderr
    img = read_pfm(tmp_path / "o.pfm")[..., 0]
    # rows near the top of the picture (z 1.0 .. 1.1 m) lie above the density
    # block (z <= 0.75) and inside the flame block (z 0.35 .. 1.15)
    z = np.array([(N - 1) * H / 2 + 0.8 - (i + 0.5) * 1.6 / 64 for i in range(64)])
    rows = (z > 0.85) & (z < 1.05)
    assert np.abs(img[rows][:, 22:42] / (L - H / 4) - 1).max() < 2e-3


def test_empty_flame_grid_emits_nothing(tmp_path):
    # A simulation's first frames hold an empty flame grid: the frame renders
    # as its smoke alone (here no light and no scattering: black), not exit 2.
    g = vdb.FloatGrid(0.0)
    g.name = "density"
    g.gridClass = vdb.GridClass.FOG_VOLUME
    g.transform = vdb.createLinearTransform(voxelSize=H)
    g.copyFromArray(np.full((N, N, N), 1.0, np.float32), ijk=(0, 0, 0), tolerance=0.0)
    f = vdb.FloatGrid(0.0)
    f.name = "flame"
    f.gridClass = vdb.GridClass.FOG_VOLUME
    f.transform = vdb.createLinearTransform(voxelSize=H)
    vdb.write(str(tmp_path / "fire.vdb"), grids=[g, f])
    px = render(tmp_path, scene({"grid": "flame", "mode": "color", "color": [1, 0.5, 0.2],
                                 "strength": 3.0}))
    assert np.abs(px).max() == 0.0
    # and the same frame with a flame emits (the test can tell them apart)
    write_fire(tmp_path / "fire.vdb")
    px = render(tmp_path, scene({"grid": "flame", "mode": "color", "color": [1, 0.5, 0.2],
                                 "strength": 3.0}))
    assert px.mean() > 0.01
