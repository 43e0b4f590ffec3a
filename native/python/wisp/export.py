"""POV-Ray export (wisp.h layer 7)."""

import ctypes

from . import _lib, _progress


def export_pov(scene, path, res=None, bits=None, time=None, frame=None, width=None,
               height=None, progress=None):
    """Writes path (.pov) and one df3 per volume beside it, named
    <stem>_<volume>[_<frame>].df3.  Unset options keep
    wisp_pov_options_default()'s values (frame -1: no number)."""
    lib = _lib.lib()
    o = _lib.PovOptions_t()
    lib.wisp_pov_options_default(ctypes.byref(o))
    for k, v in (("width", width), ("height", height)):
        if v is not None and int(v) < 0:
            raise ValueError("export_pov: %s %d is negative (0 keeps the scene's)" % (k, int(v)))
    for k, v in (("res", res), ("bits", bits), ("time", time), ("frame", frame),
                 ("width", width), ("height", height)):
        if v is not None:
            setattr(o, k, v)
    _progress.run(progress, lambda cb: lib.wisp_export_pov(scene, _lib.cstr(path),
                                                           ctypes.byref(o), cb, None))
