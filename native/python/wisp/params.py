"""The models' parameter tables (wisp_model_*), as Python objects.

These tables are the single declaration of every parameter: the Blender
panel, the JSON reader and the CLI read them; nothing here retypes a default."""

import ctypes
from collections import namedtuple

from . import _lib

FLOAT, INT, BOOL, ENUM = 0, 1, 2, 3
_TYPE_NAMES = {FLOAT: "float", INT: "int", BOOL: "bool", ENUM: "enum"}

ParamInfo = namedtuple("ParamInfo", "name type default min max unit help choices",
                       defaults=((),))
ParamInfo.__doc__ = """One row of a model's table; type is "float", "int", "bool" or "enum"
(an integer 0..max, each value named by choices, a tuple of names)."""

Model = namedtuple("Model", "name help params flags", defaults=(frozenset(),))
Model.__doc__ = """A model: name, help, parameter table and what it takes (flags, a subset
of {"primitives", "grid", "cacheable"}: wisp_model_flags)."""

_FLAG_NAMES = {1: "primitives", 2: "grid", 4: "cacheable", 8: "map"}


def model_names():
    lib = _lib.lib()
    return [_lib.pystr(lib.wisp_model_name(i)) for i in range(lib.wisp_model_count())]


def params(model):
    """The parameter table of model ("uniform", "gas", "cloud", "grid")."""
    lib = _lib.lib()
    n = ctypes.c_size_t()
    lib.wisp_model_param_count(_lib.cstr(model), ctypes.byref(n))
    out = []
    info = _lib.ParamInfo_t()
    info.size = ctypes.sizeof(info)
    for i in range(n.value):
        lib.wisp_model_param_info(_lib.cstr(model), i, ctypes.byref(info))
        choices = []
        while info.type == ENUM:
            c = lib.wisp_model_param_choice(_lib.cstr(model), i, len(choices))
            if not c:
                break
            choices.append(_lib.pystr(c))
        out.append(ParamInfo(_lib.pystr(info.name), _TYPE_NAMES.get(info.type, "float"),
                             info.default_value, info.min_value, info.max_value,
                             _lib.pystr(info.unit) or "", _lib.pystr(info.help) or "",
                             tuple(choices)))
    return tuple(out)


def models():
    """Every model with its help text and parameter table."""
    lib = _lib.lib()
    out = []
    for i in range(lib.wisp_model_count()):
        name = _lib.pystr(lib.wisp_model_name(i))
        bits = lib.wisp_model_flags(i)
        flags = frozenset(n for b, n in _FLAG_NAMES.items() if bits & b)
        out.append(Model(name, _lib.pystr(lib.wisp_model_help(i)) or "", params(name), flags))
    return out
