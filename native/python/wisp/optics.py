"""The optics' defaults (wisp_optics_*): one row per key of a volume's
"optics", with the scene file's default and the Blender panel's artist
default, read by the faces instead of retyping them."""

import ctypes
from collections import namedtuple

from . import _lib

OpticsInfo = namedtuple("OpticsInfo", "name default artist_default min max unit help")
OpticsInfo.__doc__ = """One row: name (the key in "optics"), default (a scene file without
the key), artist_default (a new volume in the Blender panel), range, unit, help."""


def optics():
    """Every optics row, in the table's order."""
    lib = _lib.lib()
    out = []
    for i in range(lib.wisp_optics_count()):
        info = _lib.OpticsInfo_t()
        info.size = ctypes.sizeof(info)
        lib.wisp_optics_get_info(i, ctypes.byref(info))
        out.append(OpticsInfo(_lib.pystr(info.name), info.default_value, info.artist_default,
                              info.min_value, info.max_value, _lib.pystr(info.unit) or "",
                              _lib.pystr(info.help) or ""))
    return out


def default_phase(artist=False):
    """The phase a volume without "phase" gets ("isotropic"), or with
    artist=True the one the Blender panel starts with ("hg")."""
    return _lib.pystr(_lib.lib().wisp_optics_default_phase(1 if artist else 0))
