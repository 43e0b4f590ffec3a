"""Baking a volume description into a .vdb file: the library bakes
(wisp_bake, the library's threads, the GIL released by ctypes), the core's
vdb writer writes.  Runs in any thread: a job is plain data."""

import time as _time

from .. import binding
from . import vdb
from .volumes import dims_for, make_volume


def job(volume, res, time):
    """A bake job: the volume description (in its object's local space),
    the grid's dimensions for res voxels along the longest side, its
    bounds, and the density's time."""
    mn, mx = volume["bounds"]["min"], volume["bounds"]["max"]
    return {"volume": volume, "dims": dims_for(mn, mx, res), "bounds": (mn, mx),
            "time": time}


def bake_to_file(j, path, offset=0.0, progress=None):
    """Bakes job j and writes path (placed for a Blender drawing voxels
    offset voxels away, vdb.placed); returns the seconds taken.  Raises
    WispError or RuntimeError; progress(fraction) -> False cancels."""
    w = binding.require()
    t0 = _time.perf_counter()
    with w.Context() as ctx:
        vol = make_volume(w, ctx, j["volume"])
        a = w.bake(vol, j["dims"], t=j["time"], progress=progress)
        vdb.write(path, a, j["bounds"], offset)
        vol.close()
    return _time.perf_counter() - t0
