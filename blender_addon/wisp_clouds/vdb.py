"""The .vdb writer (core/vdb.py) placed for the running Blender: its
voxel offset (compat.vdb_voxel_offset) read here, the writing in the
core."""

from . import compat
from .core import vdb as _core


def writer_name():
    """Which writer write() uses: "openvdb", "pyopenvdb", "libwisp" or ""."""
    return _core.writer_name()


def placed(array, bounds):
    """The bounds to write array (nz, ny, nx) with, so that this Blender
    draws it over bounds."""
    return _core.placed(array, bounds, compat.vdb_voxel_offset())


def write(path, array, bounds):
    """Writes array (nz, ny, nx) over bounds to path, placed for this
    Blender."""
    return _core.write(path, array, bounds, compat.vdb_voxel_offset())
