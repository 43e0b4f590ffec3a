"""Writing a baked (nz, ny, nx) float32 array as a .vdb "density" grid.

Order (BLENDER.md): Blender's `openvdb` module (4.4+), then `pyopenvdb`
(3.5-4.3 builds, Debian's python3-openvdb), then the library's own writer
(wisp_grid_write_vdb), else a clear message.  Every path writes a temporary
beside the target and renames it, so Blender never reads a half file.  The
transform puts voxel (i,j,k)'s centre at bounds min + (i + 1/2) h, as
io_vdb.cpp does, so all three writers place the grid identically; then
shifted by offset voxels, where the running Blender is measured to draw
.vdb voxels away from where OpenVDB puts them (the Blender layer passes
compat.vdb_voxel_offset()), so that Blender shows the cloud inside its
bounds (tests/blender/test_voxel_placement.py)."""

import os

from .. import binding

_module = None
_module_name = None


def _find_module():
    global _module, _module_name
    if _module_name is not None:
        return _module
    for name in ("openvdb", "pyopenvdb"):
        try:
            _module = __import__(name)
            _module_name = name
            return _module
        except Exception:  # ImportError, or a module built for another Python
            continue
    _module_name = ""
    return None


def writer_name():
    """Which writer write() uses: "openvdb", "pyopenvdb", "libwisp" or ""."""
    if _find_module() is not None:
        return _module_name
    if binding.available() and binding.wisp.has_openvdb():
        return "libwisp"
    return ""


def _tmp(path):
    return "%s.tmp%d.vdb" % (path[:-4] if path.endswith(".vdb") else path, os.getpid())


def _with_module(vdb, path, array, bounds):
    mn, mx = bounds
    nz, ny, nx = array.shape
    h = [(mx[0] - mn[0]) / nx, (mx[1] - mn[1]) / ny, (mx[2] - mn[2]) / nz]
    g = vdb.FloatGrid(0.0)
    # copyFromArray maps a[i, j, k] to voxel (x, y, z), so our x-fastest
    # (nz, ny, nx) buffer is transposed; and it reads the raw buffer with the
    # view's shape, ignoring strides (checked with python3-openvdb 10), so
    # the transposed view must be made contiguous: one copy.
    import numpy as np
    g.copyFromArray(np.ascontiguousarray(array.transpose(2, 1, 0)), tolerance=0.0)
    g.name = "density"
    g.gridClass = vdb.GridClass.FOG_VOLUME
    m = [[h[0], 0, 0, 0], [0, h[1], 0, 0], [0, 0, h[2], 0],
         [mn[0] + 0.5 * h[0], mn[1] + 0.5 * h[1], mn[2] + 0.5 * h[2], 1]]
    g.transform = vdb.createLinearTransform(m)
    tmp = _tmp(path)
    try:
        vdb.write(tmp, grids=[g])
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def placed(array, bounds, off):
    """The bounds to write array (nz, ny, nx) with, so that a Blender that
    draws voxels off voxels away draws it over bounds."""
    if off == 0.0:
        return bounds
    mn, mx = bounds
    n = (array.shape[2], array.shape[1], array.shape[0])
    d = [off * (mx[i] - mn[i]) / n[i] for i in range(3)]
    return (tuple(mn[i] + d[i] for i in range(3)), tuple(mx[i] + d[i] for i in range(3)))


def write(path, array, bounds, offset=0.0):
    """Writes array (nz, ny, nx) over bounds ((min), (max)) to path, placed
    for a Blender that draws voxels offset voxels away (placed())."""
    bounds = placed(array, bounds, offset)
    vdb = _find_module()
    if vdb is not None:
        return _with_module(vdb, path, array, bounds)
    if binding.available() and binding.wisp.has_openvdb():
        w = binding.wisp
        g = w.Grid.from_array(array, bounds=bounds)
        g.write_vdb(path)  # atomic in the library
        g.close()
        return None
    raise RuntimeError("cannot write .vdb: no 'openvdb' or 'pyopenvdb' Python module in this "
                       "Blender (Debian: apt install python3-openvdb) and libwisp was built "
                       "without OpenVDB (install libopenvdb-dev and libboost-dev, rebuild)")
