"""The primitive table (wisp_primitive_kind_*), as Python objects: every
macro-shape kind the library knows, its keys, their defaults and ranges.
The table is the single declaration of the kinds: Volume, the Blender panel
and the scene reader read it, nothing here retypes a name or a key."""

import ctypes
from collections import namedtuple

from . import _lib

PrimitiveKey = namedtuple("PrimitiveKey", "name components default min max min_exclusive unit help")
PrimitiveKey.__doc__ = """One key of a kind: the scene file's key and the wisp_primitive field it
fills; components 1 (a number) or 3 (an [x, y, z]); default and range per
component (min_exclusive: min itself is refused)."""

PrimitiveKind = namedtuple("PrimitiveKind", "name title help keys index")
PrimitiveKind.__doc__ = """One row of the primitive table: name (the scene file's "type"), title,
help, its keys (PrimitiveKey rows) and index (wisp_primitive.type)."""


def primitive_kinds():
    """Every primitive kind, in the table's order."""
    lib = _lib.lib()
    out = []
    for i in range(lib.wisp_primitive_kind_count()):
        info = _lib.PrimitiveKindInfo_t()
        info.size = ctypes.sizeof(info)
        lib.wisp_primitive_kind_get_info(i, ctypes.byref(info))
        keys = []
        for j in range(info.key_count):
            k = _lib.PrimitiveKeyInfo_t()
            k.size = ctypes.sizeof(k)
            lib.wisp_primitive_get_key(i, j, ctypes.byref(k))
            keys.append(PrimitiveKey(_lib.pystr(k.name), int(k.components), k.default_value,
                                     k.min_value, k.max_value, bool(k.min_exclusive),
                                     _lib.pystr(k.unit) or "", _lib.pystr(k.help) or ""))
        out.append(PrimitiveKind(_lib.pystr(info.name), _lib.pystr(info.title) or "",
                                 _lib.pystr(info.help) or "", tuple(keys), i))
    return out


def primitive_kind(name):
    """The kind called name; ValueError naming the known kinds otherwise."""
    kinds = primitive_kinds()
    for k in kinds:
        if k.name == name:
            return k
    raise ValueError("primitive type %r is not one of %s" % (name, ", ".join(k.name for k in kinds)))
