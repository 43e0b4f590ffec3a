"""The add-on's bpy-free core under a plain Python: its conversions from
plain data, checked against their closed forms (the arithmetic is exact
or one rounding, so the bounds are 1e-12 relative unless stated), and its
builder-made scenes against the library's JSON reader as the peer: the
same description rendered and exported through both gives the same bits."""
import math
import os
import sys

import wisp_clouds.core.bake as cbake  # noqa: E402
from wisp_clouds.core import build, cloud_types, material, names, scene, volumes  # noqa: E402

import pytest  # noqa: E402

from wisp_clouds import binding  # noqa: E402

w = binding.wisp
TOL = 1e-12


def close(a, b, tol=TOL):
    a, b = list(a), list(b)
    return len(a) == len(b) and all(abs(x - y) <= tol * max(1.0, abs(y)) for x, y in zip(a, b))


def test_no_bpy():
    assert "bpy" not in sys.modules and "mathutils" not in sys.modules
    assert binding.available(), binding.error


# ---- camera ------------------------------------------------------------

CAM = dict(position=(0, -5, 1), look_at=(0, -4, 1), up=(0, 0, 1))


def test_camera_fov_from_sensor_fit():
    a = 2 * math.atan(0.5)  # tan(angle / 2) = 0.5
    d = scene.camera(lens_type="PERSP", angle=a, ortho_scale=1, sensor_fit="HORIZONTAL",
                     width=200, height=100, **CAM)
    assert d["type"] == "perspective" and abs(d["fov"] - math.degrees(a)) <= TOL
    assert abs(d["fov"] - 53.13010235415598) < 1e-9
    # the height fitted: tan(fov/2) = tan(angle/2) x aspect = 0.5 x 2 = 1, fov 90
    d = scene.camera(lens_type="PERSP", angle=a, ortho_scale=1, sensor_fit="VERTICAL",
                     width=200, height=100, **CAM)
    assert abs(d["fov"] - 90.0) <= 1e-12 * 90
    # AUTO fits the longer side: the width of a landscape, the height of a portrait
    land = scene.camera(lens_type="PERSP", angle=a, ortho_scale=1, sensor_fit="AUTO",
                        width=200, height=100, **CAM)
    port = scene.camera(lens_type="PERSP", angle=a, ortho_scale=1, sensor_fit="AUTO",
                        width=100, height=200, **CAM)
    assert abs(land["fov"] - math.degrees(a)) <= TOL
    assert abs(port["fov"] - math.degrees(2 * math.atan(0.25))) <= 1e-12 * 30
    assert d["position"] == [0.0, -5.0, 1.0] and d["look_at"] == [0.0, -4.0, 1.0]


def test_camera_ortho_width():
    kw = dict(lens_type="ORTHO", angle=1.0, ortho_scale=4.0, **CAM)
    assert scene.camera(sensor_fit="HORIZONTAL", width=200, height=100, **kw)["width"] == 4.0
    assert scene.camera(sensor_fit="VERTICAL", width=200, height=100, **kw)["width"] == 8.0
    d = scene.camera(sensor_fit="AUTO", width=100, height=200, **kw)
    assert d["type"] == "orthographic" and d["width"] == 2.0


# ---- lights, world, view ------------------------------------------------

def test_sun_four_pi_and_strength():
    d = scene.sun((0, 0, -1), (1.0, 0.5, 0.25), 4 * math.pi, 0.1)
    # strength 4 pi over Cycles' 1/(4 pi) phase normalisation: the colour itself
    assert d["type"] == "directional" and close(d["color"], (1.0, 0.5, 0.25))
    assert abs(d["angle"] - 0.1 * 180 / math.pi) <= TOL and d["direction"] == [0.0, 0.0, -1.0]
    d = scene.sun((0, 0, -1), (1, 1, 1), 5.0, 0.0)
    assert close(d["color"], [5.0 / (4 * math.pi)] * 3)


def test_point_light():
    d = scene.point((1, 2, 3), (1.0, 0.5, 0.0), 1000.0)
    # P / (8 pi) / (4 pi): Cycles' P / (4 pi d^2) far away under POV-Ray's
    # fade 2 / (1 + d^2)
    k = 1000.0 / (32 * math.pi ** 2)
    assert abs(k - 3.1662869888230554) < 1e-12
    assert d["type"] == "point" and close(d["color"], (k, k / 2, 0.0))
    assert d["position"] == [1.0, 2.0, 3.0]
    assert d["fade_distance"] == 1.0 and d["fade_power"] == 2.0


def test_world_and_view():
    assert close(scene.world_color((0.2, 0.3, 0.5), 1.5), (0.3, 0.45, 0.75))
    assert scene.world_color(None) == [0.05, 0.05, 0.05]
    assert scene.view("Filmic", 0.5) == (0.5, "filmic")
    assert scene.view("AgX", -1) == (-1.0, "filmic")
    assert scene.view("Standard", 0) == (0.0, "standard")


def test_image_size_with_percentage():
    assert scene.image_size(1920, 1080, 50) == (960, 540)
    assert scene.image_size(101, 33, 50) == (50, 16)  # Blender truncates
    assert scene.image_size(3, 3, 10) == (1, 1)  # never below one pixel


def test_march_from_the_preview_settings():
    assert scene.march("single", 4) == ({"integrator": "exact"}, 4)
    assert scene.march("multiple", 2) == ({"integrator": "exact", "multiple_scattering": True}, 2)
    # wisp counts the single-scattering event as bounce 1, Cycles does not
    assert scene.march("path", 4, samples=96, seed=7, bounces=20) == \
        ({"integrator": "path", "max_bounces": 21, "seed": 7}, 96)
    assert scene.cycles_bounces(20, 30) == 20 and scene.cycles_bounces(20, 8) == 8
    assert scene.cycles_bounces() == 64


def test_limitations():
    assert scene.limitations([("sun", "SUN")], False, [("a", 0.0)]) == ""
    s = scene.limitations([("bulb", "POINT"), ("spot", "SPOT")], True,
                          [("a", 0.0), ("b", 1.0)])
    assert "bulb approximates" in s and "spot ignored" in s and "node link" in s
    assert "a's time 0 s" in s


# ---- names, grid sizing, volumes ----------------------------------------

def test_names():
    assert names.safe_name("My Cloud.002") == "My_Cloud_002"
    assert names.safe_name("") == "volume"
    assert names.safe_name("a" * 100) == "a" * 60
    assert names.preview_prefix("wisp Cloud") == "wisp_Cloud_preview_"


def test_grid_sizing_is_the_library_s():
    # floor(res x side / longest + 1/2), at least 1: 10 x 0.5 / 2 = 2.5 -> 3
    assert volumes.dims_for((0, 0, 0), (2, 1, 0.5), 10) == (10, 5, 3)
    assert volumes.dims_for((0, 0, 0), (2, 1, 0.5), 0) == (1, 1, 1)
    assert volumes.dims_for((0, 0, 0), (2, 1, 0.5), 10) == w.grid_dims((0, 0, 0), (2, 1, 0.5), 10)


def _shape(t, **kw):
    f = {"type": t, "center": (0, 0, 0), "radius": 1.0, "radii": (1, 1, 1), "strength": 1.0,
         "rounding": 0.0}
    f.update(kw)
    return f


def test_shapes_from_the_primitive_table():
    s = volumes.shapes([_shape("box", center=(1, 2, 3), radii=(0.5, 1, 2), rounding=0.1),
                        _shape("blob", radius=0.7, strength=2.0), _shape("nosuchkind")],
                       [((1, 0, 0), (2, 2, 2), 0.5), ((0, 1, 0), (1, 2, 3), 1.0)])
    assert s[0] == {"type": "box", "min": [0.5, 1.0, 1.0], "max": [1.5, 3.0, 5.0], "rounding": 0.1}
    assert s[1] == {"type": "blob", "center": [0.0, 0.0, 0.0], "radius": 0.7, "strength": 2.0}
    assert s[2] == {"type": "blob", "center": [1.0, 0.0, 0.0], "radius": 1.0, "strength": 1.0}
    assert s[3] == {"type": "ellipsoid", "center": [0.0, 1.0, 0.0], "radii": [1.0, 2.0, 3.0]}
    assert len(s) == 4  # the unknown kind is dropped


def test_optics():
    o = volumes.optics(0.05, (1.0, 0.5, 0.25), 2.0, (1, 1, 1), 0.0, "hg", {"g": 0.3})
    assert o == {"absorption": 0.05, "scattering": [2.0, 1.0, 0.5],
                 "phase": {"type": "hg", "g": 0.3}}
    o = volumes.optics(0.0, (1, 1, 1), 1.0, (1.0, 0.5, 0.0), 3.0, "isotropic", {})
    assert o["emission"] == [3.0, 1.5, 0.0]


def _m(scale=(1, 1, 1), loc=(0, 0, 0)):
    return [[scale[0], 0, 0, loc[0]], [0, scale[1], 0, loc[1]], [0, 0, scale[2], loc[2]],
            [0, 0, 0, 1]]


def test_world_placement():
    sh = [{"type": "blob", "center": [1.0, 0.0, 0.0], "radius": 1.0, "strength": 1.0},
          {"type": "ellipsoid", "center": [0.0, 0.0, 0.0], "radii": [1.0, 1.0, 1.0]}]
    d = volumes.volume("My Cloud", "cloud", {"seed": 3}, (-1, -1, -1), (1, 1, 1), "box", sh, {},
                       _m((2, 2, 2), (1, 2, 3)))
    assert d["name"] == "My_Cloud" and "transform" not in d
    assert d["bounds"] == {"min": [-1.0, 0.0, 1.0], "max": [3.0, 4.0, 5.0], "shape": "box"}
    assert d["shape"][0]["center"] == [3.0, 2.0, 3.0] and d["shape"][0]["radius"] == 2.0
    # non-uniform scale: radii by their axis, a radius by the mean scale
    d = volumes.volume("c", "cloud", {}, (-1, -1, -1), (1, 1, 1), "box", sh, {}, _m((1, 2, 3)))
    assert d["shape"][1]["radii"] == [1.0, 2.0, 3.0] and d["shape"][0]["radius"] == 2.0
    # a mirror in x: x flips, nothing else (bounds reordered)
    d = volumes.volume("c", "cloud", {}, (0, 0, 0), (1, 2, 3), "box", sh, {}, _m((-1, 1, 1)))
    assert d["bounds"]["min"] == [-1.0, 0.0, 0.0] and d["bounds"]["max"] == [0.0, 2.0, 3.0]
    assert d["shape"][0]["center"] == [-1.0, 0.0, 0.0]
    # a rotation is carried as the transform, the description stays local
    c, s = math.cos(0.3), math.sin(0.3)
    rot = [[c, -s, 0, 1], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    d = volumes.volume("c", "cloud", {}, (-1, -1, -1), (1, 1, 1), "box", sh, {}, rot)
    assert d["transform"] == {"matrix": rot} and d["bounds"]["min"] == [-1.0, -1.0, -1.0]
    # local space: no placement at all
    d = volumes.volume("c", "cloud", {}, (-1, -1, -1), (1, 1, 1), "sphere", sh, {}, None)
    assert d["bounds"]["shape"] == "sphere" and d["shape"] == sh


def test_wisp_time():
    assert volumes.wisp_time(0.5) == 0.5
    assert volumes.wisp_time(0.5, True, 48, 24.0) == 2.5


def test_cloud_type_layout():
    t = cloud_types.types()[0]
    lay = cloud_types.layout(t.name, 3, 0.01)
    p = lay["params"]
    lo = [min(c[a] - r[a] for c, r in lay["shapes"]) for a in range(3)]
    hi = [max(c[a] + r[a] for c, r in lay["shapes"]) for a in range(3)]
    lo[2] = max(lo[2], 0.0)
    for a in range(3):  # the reader's rule: grown by the displacement plus 5 %
        m = p["displacement"] + 0.05 * (hi[a] - lo[a])
        assert abs(lay["bounds_min"][a] - (lo[a] - m)) <= TOL
        assert abs(lay["bounds_max"][a] - (hi[a] + m)) <= TOL
    assert len(lay["shapes"]) == len(w.cloud_generate(t.name, seed=3, size=tuple(
        v * 0.01 for v in t.default_size), center=(0, 0, 0)))
    assert cloud_types.layout("nosuchtype", 1, 1) is None


def test_principled_volume_from_the_optics():
    A, col, scale = 0.1, (1.0, 0.5, 0.25), 2.0
    k, C, Ca, e, ecol = material.principled(A, col, scale, (1.0, 0.5, 0.0), 4.0)
    S = [c * scale for c in col]
    assert abs(k - 2.1) <= TOL and close(C, [s / 2.1 for s in S])
    assert close(Ca, (0.0, (10 / 11) ** 2, (15 / 16) ** 2))
    # Cycles' sigma_t per unit density, C + (1 - C)(1 - sqrt(Ca)), is wisp's (A + S) / k
    for c, ca, s in zip(C, Ca, S):
        assert abs(c + (1 - c) * (1 - math.sqrt(ca)) - (A + s) / k) <= TOL
    assert e == 4.0 and ecol == (1.0, 0.5, 0.0)
    assert material.principled(0.0, (0, 0, 0), 1.0, (1, 1, 1), 0.0)[0] == 0.0
    # the library's quadrature of k(alpha): 5e-9 off HG's g measured, bound 1e-7
    assert abs(material.anisotropy("hg", {"g": 0.3}) - 0.3) <= 1e-7
    assert material.anisotropy("isotropic", {}) == 0.0


# ---- the builder against the JSON reader ---------------------------------

def _description(sky_light=False, mode="single", rotated=False):
    vol = volumes.volume(
        "cloud.1", "cloud", {"seed": 5.0}, (-1.2, -1, -0.8), (1.2, 1, 1), "box",
        volumes.shapes([_shape("blob", center=(0, 0, 0.1), radius=0.8),
                        _shape("ellipsoid", center=(0.3, 0, -0.2), radii=(0.9, 0.6, 0.4))]),
        volumes.optics(0.05, (1, 0.9, 0.8), 1.5, (1, 1, 1), 0.0, "hg", {"g": 0.3}),
        [[0.96, -0.28, 0, 0.1], [0.28, 0.96, 0, 0], [0, 0, 1, 0.2], [0, 0, 0, 1]] if rotated
        else _m((1.5, 1.5, 1.5), (0.1, 0.0, 0.2)))
    cam = scene.camera((0, -7, 1), (0, -6, 0.9), (0, 0, 1), "PERSP", 0.69, 1, "AUTO", 24, 16)
    lights = [scene.sun((0.3, 0.4, -0.8), (1, 1, 1), 5.0, 0.05),
              scene.point((2, -3, 2), (1, 0.8, 0.6), 500.0)]
    return scene.description(cam, (24, 16), 1, scene.world_color((0.2, 0.3, 0.5), 1.0), [vol],
                             lights, sky_light,
                             scene.march(mode, 1, samples=4, bounces=3) if sky_light else None,
                             scene.view("Standard", 0.0) if sky_light else None)


def _cloud_pixels(a):
    """Pixels whose red differs from the background's 0.2 by more than
    0.02: where the volume is (the pictures compared must show it)."""
    return int((abs(a[:, :, 0] - 0.2) > 0.02).sum())


def _pair(d):
    built = build.scene(w, w.default_context(), d)
    parsed = w.Scene(d)
    return built, parsed


@pytest.mark.parametrize("rotated", [False, True])
def test_built_scene_renders_as_parsed(rotated):
    d = _description(rotated=rotated)
    built, parsed = _pair(d)
    a, b = w.render(parsed), w.render(built)
    assert a.shape == (16, 24, 3) and _cloud_pixels(a) > 20
    assert (a == b).all(), "largest difference %g" % abs(a - b).max()


@pytest.mark.parametrize("mode", ["single", "multiple", "path"])
def test_built_preview_renders_as_parsed(mode):
    d = _description(sky_light=True, mode=mode)
    if mode == "multiple":  # a coarse light grid keeps it fast (the add-on's true is res 40)
        d["march"]["multiple_scattering"] = {"res": 8, "paths": 4}
    assert build.missing(d) == []
    built, parsed = _pair(d)
    a, b = w.render(parsed), w.render(built)
    assert _cloud_pixels(a) > 20 and (a == b).all(), "largest difference %g" % abs(a - b).max()


def test_built_scene_exports_as_parsed(tmp_path):
    d = _description()
    built, parsed = _pair(d)
    os.makedirs(tmp_path / "a")
    os.makedirs(tmp_path / "b")
    w.export_pov(parsed, str(tmp_path / "a" / "s.pov"), res=12)
    w.export_pov(built, str(tmp_path / "b" / "s.pov"), res=12)
    fa = sorted(os.listdir(tmp_path / "a"))
    assert fa == sorted(os.listdir(tmp_path / "b")) and "s.pov" in fa and len(fa) >= 2
    for f in fa:
        assert open(tmp_path / "a" / f, "rb").read() == open(tmp_path / "b" / f, "rb").read(), f


def _fire_vdb(path):
    """A smoke ball with a flame in its lower half, off its corner (so its
    bounds differ from the smoke's), written by Debian's python3-openvdb."""
    import numpy as np
    vdb = pytest.importorskip("pyopenvdb")
    n, m = 10, 5
    i, j, k = np.meshgrid(*[np.arange(n, dtype=np.float32)] * 3, indexing="ij")
    smoke = np.clip(1 - np.sqrt((i - 4.5) ** 2 + (j - 4.5) ** 2 + (k - 4.5) ** 2) / 4.5, 0, None)
    i, j, k = np.meshgrid(*[np.arange(m, dtype=np.float32)] * 3, indexing="ij")
    flame = np.clip(1.2 - np.sqrt((i - 2) ** 2 + (j - 2) ** 2 + (k - 1.5) ** 2) / 2.5, 0, None)
    grids = []
    for name, a, ijk in (("density", smoke, (0, 0, 0)), ("flame", flame, (2, 3, 1))):
        g = vdb.FloatGrid(0.0)
        g.name = name
        g.gridClass = vdb.GridClass.FOG_VOLUME
        g.transform = vdb.createLinearTransform(voxelSize=0.12)
        g.copyFromArray(a.astype(np.float32), ijk=ijk, tolerance=0.0)
        grids.append(g)
    vdb.write(str(path), grids=grids)


@pytest.mark.parametrize("mode,rotated", [("blackbody", False), ("color", True)])
def test_built_fire_renders_and_exports_as_parsed(mode, rotated, tmp_path):
    # a fire (a grid volume with an emission grid) goes through the builder
    # too: missing() names nothing and the pixels and exported files are
    # the reader's, bit for bit
    if not w.has_openvdb():
        pytest.skip("libwisp built without OpenVDB")
    _fire_vdb(tmp_path / "fire.vdb")
    c, sn = math.cos(0.4), math.sin(0.4)
    m = ([[c, -sn, 0, 0.2], [sn, c, 0, -0.1], [0, 0, 1, 0.3], [0, 0, 0, 1]] if rotated else
         [[1.5, 0, 0, -0.6], [0, 1.2, 0, -0.5], [0, 0, 1.3, 0.1], [0, 0, 0, 1]])
    eg = volumes.emission_grid("flame", mode, temperature=1400.0, intensity=0.7,
                               color=(1.0, 0.4, 0.1), strength=3.0)
    d = _description()
    opt = {"absorption": [0.5, 0.5, 0.5], "scattering": [0.4, 0.4, 0.4]}
    d["volumes"] = [volumes.grid_volume("fire", str(tmp_path / "fire.vdb"), "density", 1.0, opt,
                                        m, emission=eg)]
    assert "emission_grid" in d["volumes"][0] and ("transform" in d["volumes"][0]) == rotated
    assert build.missing(d) == []
    built, parsed = _pair(d)
    a, b = w.render(parsed), w.render(built)
    assert (a == b).all(), "largest difference %g" % abs(a - b).max()
    d0 = dict(d, volumes=[{k: x for k, x in d["volumes"][0].items() if k != "emission_grid"}])
    glow = a - w.render(w.Scene(d0))
    assert glow[..., 0].max() > 0.02 and glow[..., 0].max() > glow[..., 2].max(), glow.max()
    note = build.library_scene(w, w.default_context(), d)[1]
    assert note == ""
    os.makedirs(tmp_path / "a")
    os.makedirs(tmp_path / "b")
    w.export_pov(parsed, str(tmp_path / "a" / "s.pov"), res=10)
    w.export_pov(built, str(tmp_path / "b" / "s.pov"), res=10)
    fa = sorted(os.listdir(tmp_path / "a"))
    assert fa == sorted(os.listdir(tmp_path / "b")) and "s_fire_emission.df3" in fa, fa
    for f in fa:
        ta = open(tmp_path / "a" / f, "rb").read()
        tb = open(tmp_path / "b" / f, "rb").read()
        if f.endswith(".pov"):  # the first two lines: the date and the source
            ta, tb = ta.split(b"\n", 2)[2], tb.split(b"\n", 2)[2]
        assert ta == tb, f


def test_bad_value_is_the_library_s_message():
    d = _description()
    d["camera"]["fov"] = 200.0
    with pytest.raises(w.WispError, match="fov"):
        build.scene(w, w.default_context(), d)


def test_bake_to_file(tmp_path):
    if not (w.has_openvdb()):
        pytest.skip("libwisp built without OpenVDB")
    d = _description()["volumes"][0]
    local = volumes.volume("c", d["model"], d["params"], d["bounds"]["min"], d["bounds"]["max"],
                           "box", d["shape"], {}, None)
    j = cbake.job(local, 16, 0.0)
    assert j["dims"] == volumes.dims_for(local["bounds"]["min"], local["bounds"]["max"], 16)
    path = str(tmp_path / "c.vdb")
    cbake.bake_to_file(j, path, offset=0.0)
    g = w.Grid.read_vdb(path)
    ref = w.bake(w.Scene({"volumes": [dict(local, optics={})]}).volume(0), j["dims"])
    got = g.array
    # the .vdb keeps the active voxels (the grid's box over them): compare there
    nz, ny, nx = got.shape
    assert ref.max() > 0.1 and got.max() == ref.max()
    assert got.sum() == pytest.approx(ref.sum(), rel=1e-6)


@pytest.mark.parametrize("rotated", [False, True])
def test_grid_volume_from_a_vdb(tmp_path, rotated):
    # the user's own .vdb (as foreign.py reads one): its grid's active box,
    # moved by Blender's voxel offset, placed by the object's matrix; the
    # builder's volume renders as the reader's
    if not w.has_openvdb():
        pytest.skip("libwisp built without OpenVDB")
    import numpy as np
    z, y, x = np.mgrid[0:8, 0:10, 0:12].astype(np.float32)
    a = np.clip(1.0 - ((x - 5.5) ** 2 / 25 + (y - 4.5) ** 2 / 16 + (z - 3.5) ** 2 / 9), 0, None)
    g = w.Grid.from_array(a.astype(np.float32), bounds=((-1.2, -1.0, -0.8), (1.2, 1.0, 0.8)))
    path = str(tmp_path / "user.vdb")
    g.write_vdb(path)
    c, s = math.cos(0.4), math.sin(0.4)
    m = [[c, -s, 0, 0.2], [s, c, 0, 0], [0, 0, 1, 0.1], [0, 0, 0, 1]] if rotated \
        else _m((1.5, 1.5, 1.5), (0.2, 0.0, 0.1))
    opt = volumes.optics(0.05, (1, 1, 1), 1.0, (1, 1, 1), 0.0, "isotropic", {})
    d = volumes.grid_volume("My Grid", path, "density", 4.0, opt, m, voxel_offset=-0.5)
    info, _ = volumes.grid_info(path, "density")
    h = info["voxel_size"]
    assert abs(h[0] - 0.2) <= 1e-9 and d["name"] == "My_Grid" and d["file"] == path
    lo = [info["world_min"][i] + 0.5 * h[i] for i in range(3)]  # Blender's half voxel
    if rotated:
        assert d["transform"] == {"matrix": volumes.matrix(m)} and close(d["bounds"]["min"], lo)
    else:
        assert close(d["bounds"]["min"], [m[i][3] + 1.5 * lo[i] for i in range(3)])
    desc = _description()
    desc["volumes"] = [d]
    built, parsed = _pair(desc)
    ra, rb = w.render(parsed), w.render(built)
    assert _cloud_pixels(ra) > 20 and (ra == rb).all(), "largest difference %g" % abs(ra - rb).max()
    with pytest.raises(RuntimeError, match="no grid named 'flame'"):
        volumes.grid_volume("g", path, "flame", 1.0, opt, m)
    with pytest.raises(RuntimeError, match="does not exist"):
        volumes.grid_volume("g", str(tmp_path / "none.vdb"), "density", 1.0, opt, m)
