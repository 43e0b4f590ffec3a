"""Seeded noise (wisp.h layer 1)."""

import ctypes

import numpy as np

from . import _lib
from ._handle import Handle
from .context import default_context

BASES = {"improved": 0, "perlin1985": 1, "lattice": 2, "worley_f1": 3, "worley_f2f1": 4}
FRACTALS = {"none": 0, "fbm": 1, "turbulence": 2, "fbm_rotated": 3, "turbulence_rotated": 4}


def _enum(table, v):
    if isinstance(v, str):
        try:
            return table[v]
        except KeyError:
            raise ValueError("%r is not one of %s" % (v, ", ".join(table))) from None
    return int(v)


class Noise(Handle):
    """Noise(basis="improved", fractal="fbm", seed=1, octaves=6, ...).

    Unset fields keep wisp_noise_desc_default()'s values."""

    _destroy_name = "wisp_noise_destroy"

    def __init__(self, context=None, basis=None, fractal=None, seed=None, octaves=None,
                 lacunarity=None, gain=None):
        ctx = context or default_context()
        lib = _lib.lib()
        d = _lib.NoiseDesc_t()
        lib.wisp_noise_desc_default(ctypes.byref(d))
        if basis is not None:
            d.basis = _enum(BASES, basis)
        if fractal is not None:
            d.fractal = _enum(FRACTALS, fractal)
        for k, v in (("seed", seed), ("octaves", octaves), ("lacunarity", lacunarity),
                     ("gain", gain)):
            if v is not None:
                setattr(d, k, v)
        ptr = _lib.NOISE_P()
        lib.wisp_noise_create(ctx, ctypes.byref(d), ctypes.byref(ptr))
        super().__init__(ptr, ctx)

    def __call__(self, x, y=None, z=None):
        """noise(x, y, z) for scalars; noise(points) for an (n, 3) array or
        noise(xs, ys, zs) for arrays: a float32 array (batch call)."""
        lib = _lib.lib()
        if y is None and z is None:
            p = np.ascontiguousarray(np.asarray(x, dtype=np.float32).reshape(-1, 3).T)
            xs, ys, zs = p[0].copy(), p[1].copy(), p[2].copy()
        elif np.isscalar(x) and np.isscalar(y) and np.isscalar(z):
            return float(lib.wisp_noise_eval(self, x, y, z))
        else:
            xs, ys, zs = (np.ascontiguousarray(a, dtype=np.float32).ravel() for a in (x, y, z))
        out = np.empty(xs.size, np.float32)
        fp = ctypes.POINTER(ctypes.c_float)
        lib.wisp_noise_eval_batch(self, xs.size, xs.ctypes.data_as(fp), ys.ctypes.data_as(fp),
                                  zs.ctypes.data_as(fp), out.ctypes.data_as(fp))
        return out

    def grid(self, origin, step, shape):
        """The noise on a box of points: shape (nx, ny, nz) points from origin
        at step (a number or one per axis), point (i, j, k) at origin + i step
        per axis in float32.  Returns a float32 array of shape (nz, ny, nx),
        bit-identical to calling the noise on those points
        (wisp_noise_eval_grid)."""
        lib = _lib.lib()
        o = (ctypes.c_float * 3)(*[float(v) for v in origin])
        st = np.broadcast_to(np.asarray(step, dtype=np.float64), (3,))
        s = (ctypes.c_float * 3)(*[float(v) for v in st])
        nx, ny, nz = (int(v) for v in shape)
        if min(nx, ny, nz) < 0:
            raise ValueError("grid: shape %r has a negative size" % (tuple(shape),))
        out = np.empty((nz, ny, nx), np.float32)
        fp = ctypes.POINTER(ctypes.c_float)
        lib.wisp_noise_eval_grid(self, o, s, nx, ny, nz, out.ctypes.data_as(fp))
        return out


def checker(s, t, n, c1, c2):
    """Figure 2.1 checker colour at (s, t)."""
    lib = _lib.lib()
    f3 = ctypes.c_float * 3
    out = f3()
    lib.wisp_texture_checker(s, t, n, f3(*c1), f3(*c2), out)
    return tuple(out)


def gardner(s, t, **fields):
    """Figure 2.2 Gardner sine-sum cloud colour at (s, t); keyword fields
    override wisp_gardner_desc_default() (seed, terms, frequency, coverage,
    sharpness, sky, cloud, form: 0 periodic, 1 Peachey's untiled form)."""
    lib = _lib.lib()
    d = _lib.GardnerDesc_t()
    lib.wisp_gardner_desc_default(ctypes.byref(d))
    for k, v in fields.items():
        if k in ("sky", "cloud"):
            setattr(d, k, (ctypes.c_float * 3)(*v))
        elif k in dict(d._fields_):
            setattr(d, k, v)
        else:
            raise TypeError("gardner: unknown field %r" % k)
    out = (ctypes.c_float * 3)()
    lib.wisp_texture_gardner(ctypes.byref(d), s, t, out)
    return tuple(out)
