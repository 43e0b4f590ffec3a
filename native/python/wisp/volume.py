"""Density volumes (wisp.h layer 3): model + parameters + bounds + shapes."""

import ctypes

import numpy as np

from . import _lib
from ._handle import Handle
from .context import default_context
from .primitives import primitive_kind

BOUNDS_SHAPES = {"box": 0, "sphere": 1}
_FP = ctypes.POINTER(ctypes.c_float)


def _primitive(p):
    """A wisp_primitive from a dict such as {"type": "sphere", "center":
    [0, 0, 0], "radius": 1}: the keys of its kind's row in the primitive
    table (primitive_kinds()), as in a scene file; missing keys take the
    row's default."""
    s = _lib.Primitive_t()
    s.size = ctypes.sizeof(s)
    kind = primitive_kind(p.get("type", "sphere"))
    s.type = kind.index
    names = {k.name for k in kind.keys}
    unknown = set(p) - names - {"type"}
    if unknown:
        raise ValueError("primitive %s: unknown keys %s (its keys: %s)"
                         % (kind.name, ", ".join(sorted(unknown)), ", ".join(sorted(names))))
    for k in kind.keys:
        v = p.get(k.name, [k.default] * k.components if k.components > 1 else k.default)
        if k.components > 1:
            setattr(s, k.name, _lib.D3(*[float(x) for x in v]))
        else:
            setattr(s, k.name, float(v))
    return s


class Volume(Handle):
    """Volume("cloud", params={"seed": 3}, bounds=((-1,-1,-1), (1,1,1)),
    primitives=[{"type": "sphere", "center": (0,0,0), "radius": 0.8}],
    transform={"rotate": (0, 0, 30)}) (a dict of set_transform's keywords,
    or a 4x4 matrix).

    commit=True (the default) commits at once; pass commit=False to keep
    setting and call commit() yourself.  After commit it is immutable and
    density() may be called from many threads."""

    _destroy_name = "wisp_volume_destroy"

    def __init__(self, model, params=None, bounds=None, bounds_shape="box", primitives=(),
                 grid=None, df3=None, context=None, commit=True, transform=None, _borrowed=None):
        if _borrowed is not None:  # a scene's volume: not ours to destroy
            ptr, ctx, parent = _borrowed
            super().__init__(ptr, ctx, owned=False, parent=parent)
            return
        ctx = context or default_context()
        ptr = _lib.VOLUME_P()
        _lib.lib().wisp_volume_create(ctx, _lib.cstr(model), ctypes.byref(ptr))
        super().__init__(ptr, ctx)
        for k, v in (params or {}).items():
            self.set_param(k, v)
        if bounds is not None:
            self.set_bounds(bounds[0], bounds[1], bounds_shape)
        for p in primitives:
            self.add_primitive(p)
        if grid is not None:
            self.set_grid(grid)
        if df3 is not None:
            _lib.lib().wisp_volume_load_df3(self, _lib.cstr(df3))
        if isinstance(transform, dict):
            self.set_transform(**transform)
        elif transform is not None:
            self.set_transform(transform)
        if commit:
            self.commit()

    @property
    def model(self):
        return _lib.pystr(_lib.lib().wisp_volume_model(self))

    def set_param(self, name, value):
        _lib.lib().wisp_volume_set_param(self, _lib.cstr(name), float(value))

    def get_param(self, name):
        v = ctypes.c_double()
        _lib.lib().wisp_volume_get_param(self, _lib.cstr(name), ctypes.byref(v))
        return v.value

    def params(self):
        """{name: value} over the model's table."""
        from .params import params
        return {p.name: self.get_param(p.name) for p in params(self.model)}

    def set_bounds(self, mn, mx, shape="box"):
        sh = BOUNDS_SHAPES[shape] if isinstance(shape, str) else int(shape)
        _lib.lib().wisp_volume_set_bounds(self, _lib.D3(*mn), _lib.D3(*mx), sh)

    @property
    def bounds(self):
        mn, mx = _lib.D3(), _lib.D3()
        _lib.lib().wisp_volume_get_bounds(self, mn, mx)
        return tuple(mn), tuple(mx)

    def set_transform(self, matrix=None, translate=None, rotate=None, scale=None):
        """Places the volume's own frame in the world: matrix (4x4 rows or
        16 numbers, world = matrix local, last row 0 0 0 1), or translate,
        rotate (degrees, XYZ Euler as Blender's) and scale (a number or
        three), composed T R S; nothing clears it."""
        import math
        if matrix is not None:
            if translate is not None or rotate is not None or scale is not None:
                raise ValueError("give a matrix or translate/rotate/scale, not both")
            flat = [float(x) for row in matrix for x in (row if hasattr(row, "__len__") else [row])]
        else:
            t = list(translate or (0.0, 0.0, 0.0))
            s = [float(scale)] * 3 if isinstance(scale, (int, float)) else list(scale or (1, 1, 1))
            m = [[s[0], 0, 0], [0, s[1], 0], [0, 0, s[2]]]
            for axis, deg in enumerate(rotate or (0.0, 0.0, 0.0)):
                c, sn = math.cos(math.radians(deg)), math.sin(math.radians(deg))
                i, j = (axis + 1) % 3, (axis + 2) % 3
                r = [[1.0 if a == b else 0.0 for b in range(3)] for a in range(3)]
                r[i][i], r[i][j], r[j][i], r[j][j] = c, -sn, sn, c
                m = [[sum(r[a][k] * m[k][b] for k in range(3)) for b in range(3)] for a in range(3)]
            flat = m[0] + [t[0]] + m[1] + [t[1]] + m[2] + [t[2]] + [0.0, 0.0, 0.0, 1.0]
        if len(flat) != 16:
            raise ValueError("a 4x4 matrix has 16 numbers, not %d" % len(flat))
        _lib.lib().wisp_volume_set_transform(self, (ctypes.c_double * 16)(*flat))

    @property
    def transform(self):
        """The 4x4 matrix (rows) placing the volume in the world."""
        m = (ctypes.c_double * 16)()
        _lib.lib().wisp_volume_get_transform(self, m)
        return tuple(tuple(m[4 * r:4 * r + 4]) for r in range(4))

    @property
    def world_bounds(self):
        """The world box around the transformed bounds."""
        mn, mx = _lib.D3(), _lib.D3()
        _lib.lib().wisp_volume_get_world_bounds(self, mn, mx)
        return tuple(mn), tuple(mx)

    def add_primitive(self, prim):
        _lib.lib().wisp_volume_add_primitive(self, ctypes.byref(_primitive(prim)))

    @property
    def primitive_count(self):
        return _lib.lib().wisp_volume_primitive_count(self)

    def set_grid(self, array):
        """A (nz, ny, nx) array (x fastest), copied by the library and read
        as POV-Ray reads a df3; or a Grid, copied with its own sampling (a
        Grid read from a .vdb samples as OpenVDB does).  Bounds are not
        taken from a Grid: set them (grid.bounds gives a .vdb's own)."""
        from .grid import Grid
        if isinstance(array, Grid):
            _lib.lib().wisp_volume_set_grid_from(self, array)
            return
        a = np.ascontiguousarray(array, dtype=np.float32)
        if a.ndim != 3:
            raise ValueError("grid: need a 3-D (nz, ny, nx) array, got shape %s" % (a.shape,))
        nz, ny, nx = a.shape
        _lib.lib().wisp_volume_set_grid(self, nx, ny, nz, a.ctypes.data_as(_FP))

    def commit(self):
        _lib.lib().wisp_volume_commit(self)
        return self

    def density(self, x, y=None, z=None, t=0.0):
        """density(x, y, z, t) for scalars (float); density(points, t=...)
        for an (..., 3) array, or three arrays: float32 array (batch call)."""
        lib = _lib.lib()
        if y is None and z is None:
            p = np.asarray(x, dtype=np.float32)
            shape = p.shape[:-1]
            p = p.reshape(-1, 3)
            xs, ys, zs = (np.ascontiguousarray(p[:, i]) for i in range(3))
        elif np.isscalar(x) and np.isscalar(y) and np.isscalar(z):
            return float(lib.wisp_volume_density(self, x, y, z, t))
        else:
            b = np.broadcast_arrays(np.asarray(x, np.float32), np.asarray(y, np.float32),
                                    np.asarray(z, np.float32))
            shape = b[0].shape
            xs, ys, zs = (np.ascontiguousarray(a).ravel() for a in b)
        out = np.empty(xs.size, np.float32)
        lib.wisp_volume_density_batch(self, xs.size, xs.ctypes.data_as(_FP),
                                      ys.ctypes.data_as(_FP), zs.ctypes.data_as(_FP),
                                      float(t), out.ctypes.data_as(_FP))
        return out.reshape(shape)
