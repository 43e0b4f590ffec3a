"""The example scenes (examples/*.json): each parses and renders at 64x36
with one sample per pixel, and each thesis figure shows what it is meant to
show, measured on the linear (PFM) image:

- 2.1: two tile colours, nothing in between (a checker, not a gradient);
- 2.2: both sky blue and cloud white fill the frame;
- 3.1 vs 3.2 left: softened edges dim the outline of the cube's silhouette;
- 3.2 right vs left: the gas is thinner high up, as it dissipates rising;
- 3.3: steam above the cup is brighter than the room behind it;
- 3.4: the bounds shadow is darker and covers more pixels fully than the
  density shadow, which exists but is partial (soft);
- 4.1: two clouds with sky between them;
- 4.2 vs 4.3: internal shading darkens the cloud's lower part;
- default: the cumulus is brighter than the sky, and casts a shadow.

Each tolerance is stated where it is used, with the value the committed
scenes give (measured when the scenes were tuned) so that a margin is
visible."""
import json
import os
import subprocess

import numpy as np
import pytest

WISP = os.environ.get("WISP_BIN")
SOURCE_DIR = os.environ.get(
    "WISP_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
EXAMPLES = os.path.join(SOURCE_DIR, "examples")
W, H = 64, 36
LUMA = np.array([0.2126, 0.7152, 0.0722])  # Rec. 709 luminance of linear RGB


def read_pfm(path):
    """Rows top to bottom, (H, W, 3) float32; PFM stores them bottom up."""
    data = open(path, "rb").read()
    magic, dims, scale, rest = data.split(b"\n", 3)
    assert magic == b"PF", path
    w, h = map(int, dims.split())
    a = np.frombuffer(rest[:w * h * 12], dtype="<f4" if float(scale) < 0 else ">f4")
    return a.reshape(h, w, 3)[::-1].astype(np.float64)


def render(tmp_path, scene, name=None):
    """Renders an example (a file name in examples/, or a scene dict written to
    tmp_path) at W x H, 1 spp, and returns the linear image."""
    if isinstance(scene, dict):
        path = tmp_path / ((name or "scene") + ".json")
        path.write_text(json.dumps(scene))
    else:
        path = os.path.join(EXAMPLES, scene)
    out = tmp_path / ((name or os.path.basename(str(path))) + ".pfm")
    if not WISP:
        pytest.skip("WISP_BIN is not set")
    r = subprocess.run([WISP, "render", str(path), "-o", str(out), "--width", str(W),
                        "--height", str(H), "--spp", "1", "--quiet"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    img = read_pfm(out)
    assert img.shape == (H, W, 3)
    assert np.all(np.isfinite(img)) and img.min() >= 0
    return img


def load(name):
    with open(os.path.join(EXAMPLES, name)) as f:
        return json.load(f)


def lum(img):
    return img @ LUMA


SCENES = sorted(f for f in os.listdir(EXAMPLES) if f.endswith(".json"))


def test_every_thesis_figure_has_a_scene():
    want = ["fig2_1_checker", "fig2_2_gardner_sky", "fig3_1_gas_cube", "fig3_2_soft_edges",
            "fig3_2_dissipating", "fig3_3_cocoa_steam", "fig3_4_shadow_bounds",
            "fig3_4_shadow_density", "fig4_1_two_clouds", "fig4_2_no_internal_shading",
            "fig4_3_internal_shading", "default"]
    # beyond the thesis: the light of the path and multiple-scattering work
    beyond = ["minimal.json", "cumulus_backlit.json", "cumulus_low_sun.json"]
    # and the cloud types' and the cloud layer's gallery (docs/gallery.md)
    beyond += [s for s in SCENES if s.startswith("cloud_")]
    assert sorted(w + ".json" for w in want) == sorted(s for s in SCENES if s not in beyond)


@pytest.mark.parametrize("scene", SCENES)
def test_renders_and_is_not_blank(tmp_path, scene):
    img = lum(render(tmp_path, scene))
    # Every example shows something: a spread of at least 0.05 in linear
    # luminance between its darkest and brightest pixels.
    assert img.max() - img.min() > 0.05, scene


def test_checker_has_two_tile_colours(tmp_path):
    y = lum(render(tmp_path, "fig2_1_checker.json"))
    lo, hi = np.percentile(y, 10), np.percentile(y, 90)
    # Two clusters far apart (measured 0.08 and 0.52: the tiles' albedos times
    # the same light), each holding a good share of the pixels, and at 1 spp
    # nearly every pixel sits on one of them (only edge-straddling pixels do
    # not exist at 1 spp: each pixel samples one point).
    assert hi - lo > 0.3
    near_lo = np.abs(y - lo) < 0.05
    near_hi = np.abs(y - hi) < 0.05
    assert near_lo.mean() > 0.3 and near_hi.mean() > 0.3
    assert (near_lo | near_hi).mean() > 0.95


def test_gardner_sky_has_sky_and_cloud(tmp_path):
    img = render(tmp_path, "fig2_2_gardner_sky.json")
    r, b = img[..., 0], img[..., 2]
    blue = (b - r) > 0.35          # the sky colour (0.22, 0.42, 0.8): b - r = 0.58
    white = (r > 0.75) & ((b - r) < 0.1)  # the cloud colour (0.97, 0.97, 1)
    assert blue.mean() > 0.15 and white.mean() > 0.15


def outline_band(mask):
    """The pixels of mask with a neighbour (4-connected) outside it."""
    inner = mask.copy()
    inner[1:] &= mask[:-1]
    inner[:-1] &= mask[1:]
    inner[:, 1:] &= mask[:, :-1]
    inner[:, :-1] &= mask[:, 1:]
    return mask & ~inner


def test_soft_edges_soften_the_cube(tmp_path):
    # Figure 3.1 against itself with only figure 3.2's edge_falloff added:
    # along the outline of the cube's silhouette (where camera rays only
    # graze the box, close to its faces) the softened gas adds far less
    # light, while the middle of the cube keeps much of its light.  Measured
    # ratios: outline 0.006, middle 0.49.
    hard = load("fig3_1_gas_cube.json")
    soft = load("fig3_1_gas_cube.json")
    soft["volumes"][0]["params"]["edge_falloff"] = \
        load("fig3_2_soft_edges.json")["volumes"][0]["params"]["edge_falloff"]
    empty = dict(hard, volumes=[])
    bg = lum(render(tmp_path, empty, "empty"))
    a = lum(render(tmp_path, hard, "hard")) - bg
    b = lum(render(tmp_path, soft, "soft")) - bg
    box = a > 0.02
    band = outline_band(box)
    assert box.sum() > 100 and band.sum() > 20
    outline = b[band].sum() / a[band].sum()
    middle = b[box & ~band].sum() / a[box & ~band].sum()
    print("outline ratio %.3f, middle ratio %.3f" % (outline, middle))
    assert outline < 0.35 and outline < 0.6 * middle, (outline, middle)


def gas_rows(img, bg):
    """Per image row, the light the gas adds over the background."""
    return np.clip(lum(img) - bg, 0, None).sum(axis=1)


def test_dissipating_gas_thins_as_it_rises(tmp_path):
    soft = render(tmp_path, "fig3_2_soft_edges.json")
    diss = render(tmp_path, "fig3_2_dissipating.json")
    bg = lum(soft)[0, 0]
    a, b = gas_rows(soft, bg), gas_rows(diss, bg)
    rows = np.nonzero(a > 0.05 * a.max())[0]
    top, bottom = rows[: len(rows) // 3], rows[-(len(rows) // 3):]
    # Top third of the gas: rise_dissipation 0.95 removes most of the density
    # (exp ramp: >= 57% lost above 2/3 of the height); the bottom third keeps
    # most of it (<= 24% lost below 1/3 of the height).
    assert b[top].sum() < 0.75 * a[top].sum()
    assert b[bottom].sum() > 0.75 * a[bottom].sum()
    assert b[top].sum() / a[top].sum() < b[bottom].sum() / a[bottom].sum() - 0.1


def test_cocoa_steam_shows_above_the_cup(tmp_path):
    scene = load("fig3_3_cocoa_steam.json")
    with_steam = lum(render(tmp_path, scene, "steam"))
    scene["volumes"][0]["params"]["density"] = 0
    without = lum(render(tmp_path, scene, "nosteam"))
    added = with_steam - without
    # The steam adds light above the cup (upper half of the frame, where the
    # steam column is), at least 0.05 in linear luminance somewhere.
    assert added[: H // 2].max() > 0.05
    # In front of the dark room (background 0.025) the steam only adds light;
    # on the table it may darken (its shadow, and it hides the lit cloth).
    room = without < 0.03
    assert room.sum() > 50 and added[room].min() > -0.01


def shadow_of(tmp_path, name):
    """(darkening by the steam's shadow, lit luminance) of a 3.4 figure: the
    figure against the same scene with the steam casting no shadow."""
    scene = load(name + ".json")
    img = lum(render(tmp_path, scene, name + "_with"))
    scene["volumes"][0]["shadow"] = "none"
    ref = lum(render(tmp_path, scene, name + "_none"))
    return ref - img, ref


def test_bounds_shadow_is_darker_and_harder_than_density_shadow(tmp_path):
    db, ref = shadow_of(tmp_path, "fig3_4_shadow_bounds")
    dd, _ = shadow_of(tmp_path, "fig3_4_shadow_density")
    frac_b, frac_d = db / np.maximum(ref, 1e-6), dd / np.maximum(ref, 1e-6)
    # The bounds shadow blocks the light completely: its core loses the
    # whole diffuse term, > 50% of the lit value on the table (the table's
    # ambient 0.35 x 0.2 against diffuse 0.7 x 1.45 x cos).
    assert frac_b.max() > 0.5
    # The density shadow exists ...
    assert dd.max() > 0.01
    # ... but is partial: it darkens less, in total and at its darkest.
    assert dd.sum() < 0.6 * db.sum()
    assert frac_d.max() < frac_b.max()
    # Hard: most pixels the bounds shadow touches are fully dark (within 80%
    # of its deepest); the density shadow's pixels are mostly partial.
    in_b = frac_b > 0.02
    in_d = frac_d > 0.02
    full_b = (frac_b[in_b] > 0.8 * frac_b.max()).mean()
    full_d = (frac_d[in_d] > 0.8 * frac_b.max()).mean() if in_d.any() else 0.0
    assert full_b > 0.5 and full_d < 0.2, (full_b, full_d)


def test_two_clouds_with_sky_between(tmp_path):
    scene = load("fig4_1_two_clouds.json")
    img = lum(render(tmp_path, scene, "two"))
    scene["volumes"] = []
    sky = lum(render(tmp_path, scene, "sky"))
    cloud = (img - sky) > 0.1
    cols = cloud.any(axis=0)
    # Cloud pixels in the left and the right third, none in a band of
    # columns between them.
    assert cols[: W // 3].any() and cols[-(W // 3):].any()
    runs = np.nonzero(cols)[0]
    gaps = np.diff(runs)
    assert gaps.max() >= 4, "no clear sky between the clouds"


def cloud_lower_half(img, sky):
    mask = (img - sky) > 0.05
    rows = np.nonzero(mask.any(axis=1))[0]
    lower = np.zeros_like(mask)
    lower[(rows[0] + rows[-1]) // 2 + 1: rows[-1] + 1] = True
    return mask & lower


def test_internal_shading_darkens_the_base(tmp_path):
    flat = lum(render(tmp_path, "fig4_2_no_internal_shading.json"))
    shaded = lum(render(tmp_path, "fig4_3_internal_shading.json"))
    sky = flat[0, 0]
    m = cloud_lower_half(flat, sky)
    assert m.sum() > 20
    # Without internal shading the whole cloud is lit as its surface; with
    # it, the lower half loses at least 30% of its brightness.
    assert shaded[m].mean() < 0.7 * flat[m].mean(), (shaded[m].mean(), flat[m].mean())


def test_default_cumulus_over_its_shadow(tmp_path):
    scene = load("default.json")
    assert scene["image"]["width"] == 640 and scene["image"]["height"] == 360
    assert [v["name"] for v in scene["volumes"]] == ["cumulus"]
    img = lum(render(tmp_path, scene, "default"))
    empty = dict(scene, volumes=[])
    sky = lum(render(tmp_path, empty, "empty"))
    cloud = (img - sky) > 0.1
    # The cloud covers a good part of the frame (measured ~12%) and is
    # brighter than the sky it hides: its sunlit part outshines the
    # brightest Gardner cloud (luminance 0.84 at most) by 20%.
    assert 0.05 < cloud.mean() < 0.3
    sky_max = sky[: H // 2].max()
    assert np.percentile(img[cloud], 90) > 1.2 * sky_max
    # Its shadow on the ground: some ground pixels lose over half their light.
    ground = sky < sky[-1].max() + 1e-6
    ground[: H // 2] = False
    assert ((sky - img)[ground] > 0.5 * sky[ground]).any()


def cloud_mask(tmp_path, scene, name):
    """The cloud's pixels: where the render differs from the same scene
    without its volumes by more than 0.02 in luminance."""
    img = lum(render(tmp_path, scene, name))
    sky = lum(render(tmp_path, dict(scene, volumes=[]), name + "_empty"))
    return img, np.abs(img - sky) > 0.02


def test_low_sun_lights_one_flank_and_multiple_scattering_the_rest(tmp_path):
    scene = load("cumulus_low_sun.json")
    img, m = cloud_mask(tmp_path, scene, "low")
    assert m.sum() > 150  # measured 274 of 2304
    cols = np.where(m.any(axis=0))[0]
    mid = (cols.min() + cols.max()) // 2
    left, right = img[:, :mid][m[:, :mid]].mean(), img[:, mid:][m[:, mid:]].mean()
    # the sun is on the right: the sunlit flank outshines the shaded one
    # (measured 2.91 against 1.57)
    assert right > 1.4 * left, (right, left)
    # at 90 degrees from the sun the droplets' phase sends little light
    # once: most of the cloud's light has scattered many times (single
    # scattering alone gives 0.048 of it)
    single = lum(render(tmp_path, dict(scene, march={"integrator": "exact"}), "low_single"))
    assert single[m].mean() < 0.3 * img[m].mean(), (single[m].mean(), img[m].mean())


def test_back_lit_cumulus_glows_towards_the_sun(tmp_path):
    img, m = cloud_mask(tmp_path, load("cumulus_backlit.json"), "back")
    assert m.sum() > 150  # measured 299
    rows = np.where(m.any(axis=1))[0]
    mid = (rows.min() + rows.max()) // 2
    top, base = img[:mid][m[:mid]].mean(), img[mid:][m[mid:]].mean()
    # the sun stands behind and above the cloud: its upper part, seen
    # nearest the sun's direction, glows by forward scattering, its base
    # is in its own shade (measured 99.6 against 7.5)
    assert top > 3 * base, (top, base)
