"""A volume's transform through the binding: Volume.set_transform composes
translate, rotate (XYZ Euler, degrees) and scale in Python, the scene
reader composes the same keys in C; the two must agree to double rounding
(1e-15 per entry), and bad transforms raise the library's message."""
import math

import pytest

import wisp


def test_python_and_scene_reader_compose_the_same_matrix(ctx):
    keys = {"translate": [0.3, -1.0, 2.0], "rotate": [25.0, -40.0, 70.0], "scale": [1.5, 0.5, 2.0]}
    v = wisp.Volume("uniform", context=ctx, transform=keys)
    s = wisp.Scene({"volumes": [{"model": "uniform", "transform": keys}]}, context=ctx)
    a, b = v.transform, s.volume(0).transform
    for r in range(4):
        for c in range(4):
            assert a[r][c] == pytest.approx(b[r][c], abs=1e-15), (r, c, a, b)
    # Blender's convention: rotate [0, 0, 90] takes local x to world y
    v2 = wisp.Volume("uniform", context=ctx, commit=False)
    v2.set_transform(rotate=[0, 0, 90])
    m = v2.transform
    assert (m[0][0], m[1][0]) == pytest.approx((0.0, 1.0), abs=1e-15)
    # the world box of [-1,1]^3 turned 45 degrees about z is sqrt(2) wide
    v3 = wisp.Volume("uniform", context=ctx, commit=False)
    v3.set_transform(rotate=[0, 0, 45])
    mn, mx = v3.world_bounds
    assert mx[0] == pytest.approx(math.sqrt(2), abs=1e-6)
    assert mx[2] == pytest.approx(1.0, abs=1e-6)


def test_bad_transforms_raise_the_library_message(ctx):
    v = wisp.Volume("uniform", context=ctx, commit=False)
    with pytest.raises(wisp.WispError) as e:
        v.set_transform(scale=[1, 0, 1])
    assert e.value.status == wisp.INVALID_ARGUMENT and "singular" in e.value.message
    with pytest.raises(wisp.WispError) as e:
        v.set_transform([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0.5, 1]])
    assert "last row" in e.value.message
    with pytest.raises(ValueError):
        v.set_transform([1, 0, 0])
    assert v.transform[0] == (1.0, 0.0, 0.0, 0.0)  # unchanged by the refusals


def test_bake_keeps_the_transform_and_a_turned_vdb_reads_back(ctx, tmp_path):
    """A bake of a turned volume carries the volume's matrix; written to
    .vdb and read back, the grid's frame and placement put every voxel
    centre where the volume's transform puts it (2e-7 m, float bounds)."""
    if not wisp.has_openvdb():
        pytest.skip("built without OpenVDB")
    v = wisp.Volume("uniform", context=ctx, bounds=((-0.5, -0.3, -0.2), (0.5, 0.3, 0.2)),
                    transform={"rotate": [0, 30, 60], "translate": [1, 0, 0]})
    g = wisp.bake_grid(v, 10)
    assert g.transform == v.transform
    path = str(tmp_path / "t.vdb")
    g.write_vdb(path)
    back = wisp.Grid.read_vdb(path)
    (mn, mx), m = back.bounds, back.transform
    h = [(mx[a] - mn[a]) / back.shape[2 - a] for a in range(3)]
    (omn, omx), om = g.bounds, v.transform
    oh = [(omx[a] - omn[a]) / g.shape[2 - a] for a in range(3)]

    def centre(bmn, hh, mat, i):
        p = [bmn[a] + (i[a] + 0.5) * hh[a] for a in range(3)]
        return [sum(mat[r][c] * p[c] for c in range(3)) + mat[r][3] for r in range(3)]
    for i in [(0, 0, 0), (9, 5, 3), (4, 2, 1)]:
        assert centre(mn, h, m, i) == pytest.approx(centre(omn, oh, om, i), abs=2e-7)
