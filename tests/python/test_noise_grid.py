"""Noise.grid (wisp_noise_eval_grid) against the batch call at the same
points, bit for bit: the grid's points are origin + i step per axis in
float32, built here with numpy the same way."""

import numpy as np
import pytest

import wisp


def grid_points(origin, step, shape):
    nx, ny, nz = shape
    o = np.asarray(origin, np.float32)
    s = np.broadcast_to(np.asarray(step, np.float32), (3,))
    # float32 throughout: one multiply and one add per coordinate, as the C side
    xs = o[0] + np.arange(nx, dtype=np.float32) * s[0]
    ys = o[1] + np.arange(ny, dtype=np.float32) * s[1]
    zs = o[2] + np.arange(nz, dtype=np.float32) * s[2]
    z, y, x = np.meshgrid(zs, ys, xs, indexing="ij")
    return x.ravel(), y.ravel(), z.ravel()


@pytest.mark.parametrize("basis,fractal", [
    ("improved", "none"), ("improved", "fbm"), ("improved", "turbulence"),
    ("improved", "fbm_rotated"), ("lattice", "fbm"), ("worley_f1", "turbulence"),
])
def test_grid_equals_batch(basis, fractal):
    n = wisp.Noise(basis=basis, fractal=fractal, seed=11, octaves=5.5, lacunarity=2.0, gain=0.5)
    origin, step, shape = (-3.2, 0.75, 12.5), (0.07, -0.11, 0.31), (70, 6, 4)
    g = n.grid(origin, step, shape)
    assert g.shape == (4, 6, 70) and g.dtype == np.float32
    x, y, z = grid_points(origin, step, shape)
    b = n(x, y, z).reshape(4, 6, 70)
    assert np.array_equal(g.view(np.uint32), b.view(np.uint32))


def test_grid_scalar_step_and_empty():
    n = wisp.Noise(fractal="fbm", seed=3)
    g = n.grid((1.0, 2.0, 3.0), 0.5, (9, 2, 3))
    x, y, z = grid_points((1.0, 2.0, 3.0), 0.5, (9, 2, 3))
    assert np.array_equal(g.ravel().view(np.uint32), n(x, y, z).view(np.uint32))
    assert n.grid((0, 0, 0), 1.0, (0, 4, 4)).shape == (4, 4, 0)
    with pytest.raises(ValueError):
        n.grid((0, 0, 0), 1.0, (-1, 2, 2))
