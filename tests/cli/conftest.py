"""Helpers for the CLI tier: the wisp command (WISP_BIN), its library
(WISP_LIB, for reading the parameter tables through the C API itself) and
the source tree (WISP_SOURCE_DIR)."""
import ctypes
import json
import os
import subprocess

import pytest

WISP = os.environ.get("WISP_BIN")
LIB = os.environ.get("WISP_LIB")
SOURCE_DIR = os.environ.get(
    "WISP_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BAD_DIR = os.path.join(SOURCE_DIR, "tests", "data", "bad")


def run(*args, env=None, timeout=120):
    e = dict(os.environ)
    if env:
        e.update(env)
    return subprocess.run([WISP, *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, env=e)


def write_scene(path, scene):
    path.write_text(scene if isinstance(scene, str) else json.dumps(scene))
    return path


def info(path):
    r = run("info", path, "--json")
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def df3_values(path):
    """(dims, integer values, bytes per voxel) of a df3, read independently."""
    data = open(path, "rb").read()
    nx, ny, nz = (int.from_bytes(data[i:i + 2], "big") for i in (0, 2, 4))
    n = nx * ny * nz
    width = (len(data) - 6) // n
    assert 6 + width * n == len(data)
    vals = [int.from_bytes(data[6 + i * width:6 + (i + 1) * width], "big") for i in range(n)]
    return (nx, ny, nz), vals, width


class ParamInfo(ctypes.Structure):
    _fields_ = [("size", ctypes.c_size_t), ("name", ctypes.c_char_p), ("type", ctypes.c_int),
                ("default_value", ctypes.c_double), ("min_value", ctypes.c_double),
                ("max_value", ctypes.c_double), ("unit", ctypes.c_char_p),
                ("help", ctypes.c_char_p)]


def library():
    if not LIB:
        pytest.skip("WISP_LIB is not set")
    lib = ctypes.CDLL(LIB)
    lib.wisp_model_count.restype = ctypes.c_size_t
    lib.wisp_model_name.restype = ctypes.c_char_p
    lib.wisp_model_name.argtypes = [ctypes.c_size_t]
    lib.wisp_model_help.restype = ctypes.c_char_p
    lib.wisp_model_help.argtypes = [ctypes.c_size_t]
    lib.wisp_model_param_count.argtypes = [ctypes.c_char_p, ctypes.POINTER(ctypes.c_size_t)]
    lib.wisp_model_param_info.argtypes = [ctypes.c_char_p, ctypes.c_size_t, ctypes.POINTER(ParamInfo)]
    lib.wisp_model_param_choice.restype = ctypes.c_char_p
    lib.wisp_model_param_choice.argtypes = [ctypes.c_char_p, ctypes.c_size_t, ctypes.c_size_t]
    lib.wisp_version_string.restype = ctypes.c_char_p
    return lib


def model_tables():
    """{model: (help, [ParamInfo as dict])} straight from the library."""
    lib = library()
    out = {}
    for i in range(lib.wisp_model_count()):
        name = lib.wisp_model_name(i)
        n = ctypes.c_size_t()
        assert lib.wisp_model_param_count(name, ctypes.byref(n)) == 0
        rows = []
        for k in range(n.value):
            p = ParamInfo()
            p.size = ctypes.sizeof(p)
            assert lib.wisp_model_param_info(name, k, ctypes.byref(p)) == 0
            rows.append({"name": p.name.decode(), "type": ["float", "int", "bool", "enum"][p.type],
                         "default": p.default_value, "min": p.min_value, "max": p.max_value,
                         "unit": p.unit.decode(), "help": p.help.decode()})
            if p.type == 3:  # WISP_PARAM_ENUM: the names of its values
                choices = []
                while lib.wisp_model_param_choice(name, k, len(choices)):
                    choices.append(lib.wisp_model_param_choice(name, k, len(choices)).decode())
                rows[-1]["choices"] = choices
        out[name.decode()] = (lib.wisp_model_help(i).decode(), rows)
    return out


@pytest.fixture(autouse=True)
def _need_binary():
    if not WISP:
        pytest.skip("WISP_BIN is not set")
