"""Dense grids, baking, df3 and .vdb files (wisp.h, Grids)."""

import ctypes

import numpy as np

from . import _lib, _progress
from ._handle import Handle
from .context import default_context

_FP = ctypes.POINTER(ctypes.c_float)


def _dims(res):
    """res: an int (a cube) or (nx, ny, nz)."""
    if np.isscalar(res):
        n = int(res)
        return n, n, n
    nx, ny, nz = (int(v) for v in res)
    return nx, ny, nz


class _View:
    """Exposes library-owned floats to numpy; numpy keeps this object (and
    so the owning handle) alive as the array's base."""

    def __init__(self, owner, ptr, shape):
        self._owner = owner
        self.__array_interface__ = {
            "shape": tuple(shape), "typestr": "<f4", "version": 3,
            "data": (ctypes.cast(ptr, ctypes.c_void_p).value or 0, False),
        }


class Grid(Handle):
    """A library-owned dense float grid, x fastest; ``array`` views it as
    (nz, ny, nx) float32 without copying."""

    _destroy_name = "wisp_grid_destroy"

    def __init__(self, nx=None, ny=None, nz=None, context=None, _ptr=None):
        ctx = context or default_context()
        if _ptr is None:
            _ptr = _lib.GRID_P()
            _lib.lib().wisp_grid_create(ctx, int(nx), int(ny), int(nz), ctypes.byref(_ptr))
        super().__init__(_ptr, ctx)

    @classmethod
    def from_array(cls, array, bounds=None, context=None):
        """A grid holding a copy of a (nz, ny, nx) array; bounds (min, max)."""
        a = np.asarray(array, dtype=np.float32)
        if a.ndim != 3:
            raise ValueError("grid: need a 3-D (nz, ny, nx) array, got shape %s" % (a.shape,))
        nz, ny, nx = a.shape
        g = cls(nx, ny, nz, context=context)
        g.array[...] = a
        if bounds is not None:
            g.bounds = bounds
        return g

    @property
    def dims(self):
        """(nx, ny, nz)."""
        d = (ctypes.c_size_t * 3)()
        _lib.lib().wisp_grid_dims(self, d)
        return tuple(d)

    @property
    def shape(self):
        nx, ny, nz = self.dims
        return nz, ny, nx

    @property
    def bounds(self):
        mn, mx = _lib.D3(), _lib.D3()
        _lib.lib().wisp_grid_bounds(self, mn, mx)
        return tuple(mn), tuple(mx)

    @bounds.setter
    def bounds(self, b):
        _lib.lib().wisp_grid_set_bounds(self, _lib.D3(*b[0]), _lib.D3(*b[1]))

    @property
    def transform(self):
        """The 4x4 matrix (rows) placing the bounds in the world: the
        identity unless a .vdb's transform rotates, shears or mirrors, or
        the grid is a bake of a transformed volume."""
        m = (ctypes.c_double * 16)()
        _lib.lib().wisp_grid_get_transform(self, m)
        return tuple(tuple(m[4 * r:4 * r + 4]) for r in range(4))

    @transform.setter
    def transform(self, matrix):
        flat = [float(x) for row in matrix for x in row] if matrix is not None else None
        _lib.lib().wisp_grid_set_transform(
            self, (ctypes.c_double * 16)(*flat) if flat is not None else None)

    @property
    def array(self):
        """A writable (nz, ny, nx) float32 view of the grid's own memory."""
        return np.asarray(_View(self, _lib.lib().wisp_grid_data(self), self.shape))

    def write_df3(self, path, bits=16, scale=0.0, pad=0):
        o = _lib.Df3Options_t()
        _lib.lib().wisp_df3_options_default(ctypes.byref(o))
        o.bits, o.scale, o.pad = int(bits), float(scale), int(pad)
        _lib.lib().wisp_grid_write_df3(self, _lib.cstr(path), ctypes.byref(o))

    def write_vdb(self, path):
        """One float grid "density", fog volume class, transform from the
        bounds; WispError UNSUPPORTED when built without OpenVDB."""
        _lib.lib().wisp_grid_write_vdb(self, _lib.cstr(path))

    @classmethod
    def read_df3(cls, path, context=None):
        ctx = context or default_context()
        p = _lib.GRID_P()
        _lib.lib().wisp_grid_read_df3(ctx, _lib.cstr(path), ctypes.byref(p))
        return cls(context=ctx, _ptr=p)

    @classmethod
    def read_vdb(cls, path, grid="density", level_set_to_fog=False, context=None):
        """The float grid named grid (never another), sampled as OpenVDB
        samples it when given to a Volume; level_set_to_fog converts a level
        set with OpenVDB's sdfToFogVolume (else a level set is refused)."""
        ctx = context or default_context()
        p = _lib.GRID_P()
        o = _lib.VdbReadOptions_t(ctypes.sizeof(_lib.VdbReadOptions_t), _lib.cstr(grid),
                                  1 if level_set_to_fog else 0)
        _lib.lib().wisp_grid_read_vdb_grid(ctx, _lib.cstr(path), ctypes.byref(o), ctypes.byref(p))
        return cls(context=ctx, _ptr=p)


def vdb_grids(path, context=None):
    """Every grid of a .vdb as OpenVDB describes it: a list of dicts (name,
    value_type, grid_class, active_voxels, empty, index_min/max, world_min/
    max, voxel_size, transform, affine, axis_aligned, matrix 4x4 row-major
    for column vectors, background)."""
    ctx = context or default_context()
    n = ctypes.c_size_t()
    _lib.lib().wisp_vdb_list_grids(ctx, _lib.cstr(path), None, 0, ctypes.byref(n))
    recs = (_lib.VdbGridInfo_t * max(1, n.value))()
    recs[0].size = ctypes.sizeof(_lib.VdbGridInfo_t)
    _lib.lib().wisp_vdb_list_grids(ctx, _lib.cstr(path), recs, n.value, ctypes.byref(n))
    out = []
    for r in recs[:n.value]:
        out.append({
            "name": r.name.decode("utf-8", "replace"),
            "value_type": r.value_type.decode(), "grid_class": r.grid_class.decode(),
            "active_voxels": r.active_voxels, "empty": bool(r.empty),
            "index_min": tuple(r.index_min), "index_max": tuple(r.index_max),
            "world_min": tuple(r.world_min), "world_max": tuple(r.world_max),
            "voxel_size": tuple(r.voxel_size), "transform": r.transform.decode(),
            "affine": bool(r.affine), "axis_aligned": bool(r.axis_aligned),
            "matrix": [list(r.matrix[4 * i:4 * i + 4]) for i in range(4)],
            "background": r.background})
    return out


def byte_size(nx, ny, nz):
    """Bytes nx*ny*nz floats need, 0 on overflow."""
    return _lib.lib().wisp_grid_byte_size(int(nx), int(ny), int(nz))


def grid_dims(bounds_min, bounds_max, res):
    """(nx, ny, nz) the library bakes bounds_min..bounds_max at for res
    voxels along the longest side (wisp_grid_dims_for_res: the others in
    proportion, halves rounded up, at least 1).  ValueError for res outside
    1..65535 or bounds that are not finite."""
    n = (ctypes.c_size_t * 3)()
    s = _lib.lib().wisp_grid_dims_for_res(_lib.D3(*[float(v) for v in bounds_min]),
                                         _lib.D3(*[float(v) for v in bounds_max]), int(res), n)
    if s != 0:
        raise ValueError("grid_dims: res %r must be 1..65535 and the bounds finite" % (res,))
    return int(n[0]), int(n[1]), int(n[2])


def safe_name(name, limit=60):
    """name as it may appear in a file name (wisp_safe_name: ASCII letters,
    digits, '-' and '_' kept, every other UTF-8 byte '_'), at most limit
    bytes; "" when nothing is left."""
    buf = ctypes.create_string_buffer(int(limit) + 1)
    n = _lib.lib().wisp_safe_name(str(name).encode("utf-8"), buf, len(buf))
    return buf.raw[:n].decode("ascii")


def has_openvdb():
    return bool(_lib.lib().wisp_has_openvdb())


def _alloc_limit():
    """As the library's wisp_alloc_limit(): 3/4 of physical memory, or
    WISP_MAX_ALLOC bytes if set and smaller (numpy allocates lazily, so a
    too-large array would only fail, or be killed, while being filled)."""
    import os
    try:
        limit = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") * 3 // 4
    except (ValueError, OSError):
        limit = 1 << 40
    env = os.environ.get("WISP_MAX_ALLOC")
    if env and env.isdigit():
        limit = min(limit, int(env))
    return limit


def bake(volume, res, t=0.0, progress=None, out=None):
    """Samples the committed volume at every voxel centre of an nx*ny*nz grid
    over its bounds: a float32 array of shape (nz, ny, nx), filled in place
    by the library (wisp_bake_into).  out: an existing C-contiguous float32
    array of that shape to fill instead of a new one.  progress(done) may
    return False to cancel (WispError CANCELLED); an exception it raises
    cancels the bake and is re-raised here."""
    nx, ny, nz = _dims(res)
    if out is None:
        nbytes = byte_size(nx, ny, nz)
        limit = _alloc_limit()
        if (nbytes == 0 and nx * ny * nz != 0) or nbytes > limit:
            raise _lib.WispError(_lib.OUT_OF_MEMORY,
                                 "bake: %d x %d x %d floats (%d bytes) exceed the allocation "
                                 "limit of %d bytes" % (nx, ny, nz, nx * ny * nz * 4, limit))
        try:
            out = np.empty((nz, ny, nx), np.float32)
        except MemoryError:
            raise _lib.WispError(_lib.OUT_OF_MEMORY, "bake: cannot allocate %d x %d x %d floats"
                                 % (nx, ny, nz)) from None
    else:
        if (out.dtype != np.float32 or out.shape != (nz, ny, nx)
                or not out.flags.c_contiguous or not out.flags.writeable):
            raise ValueError("bake: out must be a writable C-contiguous float32 array of shape "
                             "%s, got %s %s" % ((nz, ny, nx), out.dtype, out.shape))
    ptr = out.ctypes.data_as(_FP)
    lib = _lib.lib()
    _progress.run(progress, lambda cb: lib.wisp_bake_into(volume, nx, ny, nz, float(t), cb,
                                                          None, ptr))
    return out


def bake_grid(volume, res, t=0.0, progress=None):
    """As bake() but into a library-owned Grid (wisp_bake), with bounds set."""
    nx, ny, nz = _dims(res)
    p = _lib.GRID_P()
    lib = _lib.lib()
    _progress.run(progress, lambda cb: lib.wisp_bake(volume, nx, ny, nz, float(t), cb, None,
                                                     ctypes.byref(p)))
    return Grid(context=volume.context, _ptr=p)


def voxel_centres(bounds, res):
    """World coordinates of the voxel centres of a grid over bounds:
    arrays x, y, z of shape (nz, ny, nx), centre = min + (i + 1/2) h."""
    nx, ny, nz = _dims(res)
    (x0, y0, z0), (x1, y1, z1) = bounds
    xs = x0 + (np.arange(nx) + 0.5) * ((x1 - x0) / nx)
    ys = y0 + (np.arange(ny) + 0.5) * ((y1 - y0) / ny)
    zs = z0 + (np.arange(nz) + 0.5) * ((z1 - z0) / nz)
    z, y, x = np.meshgrid(zs, ys, xs, indexing="ij")
    return x, y, z
