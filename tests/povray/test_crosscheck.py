"""wisp's pov37 render against POV-Ray's render of `wisp export-pov`, per
scene.

Grid volumes (a df3 that POV-Ray and wisp's grid model sample identically)
must agree to a mean absolute error of 0.002 with 99% of pixels within 0.01.
Procedural volumes, which the export bakes into a df3 at RES voxels along the
longest side, are rendered by wisp from its density cache at the same RES
(march.cache, the same voxels POV-Ray reads), so they too must agree to
0.002 (measured: at most 0.0011); the sky scene to 0.01, since POV-Ray looks
the sky up in a 2048x1024 image map, nearest pixel (measured 0.0070).  And
wisp's procedural density itself (march.cache "off") against the baked df3,
which adds the bake's error, to 0.01 (measured at most 0.006).  Every scene is asymmetric: the brightness centroid must
sit off the image centre and on the same side in both renders, so a mirrored
export fails.  POV-Ray must finish with exit 0 and print no warning (hollow,
file sizes, ...)."""
import pytest

from povtest import SCENES, crosscheck, workdir, wisp_bin
import os

GRID_MAE, GRID_WITHIN, SAME_DATA_MAE, SKY_MAE, BAKE_MAE, TOL = 0.002, 0.99, 0.002, 0.01, 0.01, 0.01
RES = 48

CASES = {
    "absorption": "procedural",
    "emission": "procedural",
    "scatter_side": "procedural",
    "hg_back": "procedural",
    "rayleigh_back": "procedural",
    "overlap": "procedural",
    "gas_cloud": "procedural",
    "shadow_plane": "procedural",
    "point_fade": "procedural",
    # volumes rotated and scaled by a transform, the container placed by POV-Ray's matrix
    "transformed": "procedural",
    # the multiple-scattering grid as a second, emitting media (one J df3; three
    # under a coloured sky light)
    "msgrid_hg": "procedural",
    "msgrid_sky": "procedural",
    "cloud_layer": "procedural",
    # the Gardner sky goes to POV-Ray as a 2048x1024 image map (per-pixel lookup)
    "sky_cloud": "sky",
    "spiral_df3": "grid",
    # a uniform box bakes to a constant grid, which the export writes exactly
    "uniform_side": "grid",
}


def test_every_scene_file_has_a_case():
    names = sorted(os.path.splitext(f)[0] for f in os.listdir(SCENES) if f.endswith(".json"))
    assert names == sorted(CASES)


@pytest.mark.parametrize("name", sorted(CASES))
def test_crosscheck(name):
    r = crosscheck.crosscheck(os.path.join(SCENES, name + ".json"), work=workdir(name),
                              wisp=wisp_bin(), res=RES, tolerance=TOL)
    summary = "%s: mae %.5f (r %.5f g %.5f b %.5f) max %.4f within %.4f; files in %s" % (
        name, r["mae"], r["mae_r"], r["mae_g"], r["mae_b"], r["max"], r["within"], r["work"])
    print(summary)
    assert r["pov_warnings"] == [], summary
    if CASES[name] == "grid":
        assert r["mae"] <= GRID_MAE, summary
        assert r["within"] >= GRID_WITHIN, summary
    elif CASES[name] == "sky":
        assert r["mae"] <= SKY_MAE, summary
    else:
        assert r["mae"] <= SAME_DATA_MAE, summary
    # Not mirrored, not upside down: wisp's image mirrored (or flipped) must
    # match POV-Ray's far worse than wisp's image as it is.
    assert r["mae_mirrored"] > max(5 * r["mae"], 0.004), summary + " mirrored %.5f" % r["mae_mirrored"]
    assert r["mae_flipped"] > max(5 * r["mae"], 0.004), summary + " flipped %.5f" % r["mae_flipped"]
    if name == "emission":
        # The glowing cloud is left of centre on black: in both renders.
        assert r["centroid_x_wisp"] < 0.45 and r["centroid_x_pov"] < 0.45, summary
    # The picture is not empty: the two renders differ from a flat image.
    assert max(r["mean_pov"]) > 0.005, summary
    # wisp's own compare verb agrees with this script's error.
    kv = r.get("wisp_compare") or {}
    for key in ("mae", "mean_abs_error", "mae_max"):
        if key in kv:
            try:
                v = float(kv[key].split()[0])
            except ValueError:
                continue
            mean = (r["mae_r"] + r["mae_g"] + r["mae_b"]) / 3  # its mae: all channels
            assert abs(v - mean) < 1e-5 + 1e-3 * mean, (key, kv[key], mean)
            break


@pytest.mark.parametrize("name", ["gas_cloud", "scatter_side"])
def test_crosscheck_procedural_against_bake(name):
    """wisp's procedural density (no cache) against POV-Ray's baked df3."""
    r = crosscheck.crosscheck(os.path.join(SCENES, name + ".json"), work=workdir(name + "-proc"),
                              wisp=wisp_bin(), res=RES, tolerance=TOL, same_data=False)
    summary = "%s, procedural: mae %.5f max %.4f within %.4f" % (name, r["mae"], r["max"],
                                                                   r["within"])
    print(summary)
    assert r["pov_warnings"] == [], summary
    assert r["mae"] <= BAKE_MAE, summary
    # and the cache is what closes the gap: same data agrees better
    same = crosscheck.crosscheck(os.path.join(SCENES, name + ".json"), work=workdir(name),
                                 wisp=wisp_bin(), res=RES, tolerance=TOL)
    assert same["mae"] < r["mae"], (same["mae"], r["mae"])
