"""Grid sizing and name cleaning are the library's (wisp_grid_dims_for_res,
wisp_safe_name): the binding returns what the C functions compute, and the
add-on's spec.py (bpy-free) returns the same, so no face retypes them."""
import importlib.util
import os
import sys

import pytest

import wisp

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_grid_dims_closed_form():
    # floor(res * side / longest + 0.5), at least 1: 10 * 0.5 / 2 = 2.5 rounds up to 3
    # (Python's round() would give 2), 10 * 0.01 / 2 = 0.05 gives 0, raised to 1.
    assert wisp.grid_dims((0, 0, 0), (2, 1, 0.5), 10) == (10, 5, 3)
    assert wisp.grid_dims((-1, -1, 0), (1, 1, 0.01), 10) == (10, 10, 1)
    assert wisp.grid_dims((0, 0, 0), (1, 1, 1), 64) == (64, 64, 64)
    for bad in (0, -3, 70000):
        with pytest.raises(ValueError):
            wisp.grid_dims((0, 0, 0), (1, 1, 1), bad)
    with pytest.raises(ValueError):
        wisp.grid_dims((0, 0, float("nan")), (1, 1, 1), 8)


def test_safe_name():
    assert wisp.safe_name("Cloud.001") == "Cloud_001"
    assert wisp.safe_name("a-b_c 9") == "a-b_c_9"
    assert wisp.safe_name("é") == "__"  # one '_' per UTF-8 byte, as the export writes
    assert wisp.safe_name("") == ""
    assert wisp.safe_name("abcdef", 4) == "abcd"


def _spec():
    """blender_addon/wisp_clouds/spec.py with a stand-in for the bpy-bound
    props module it imports (only its binding use is under test)."""
    pkg = os.path.join(ROOT, "blender_addon", "wisp_clouds")
    if "wisp_clouds" not in sys.modules:
        spec = importlib.util.spec_from_file_location("wisp_clouds", os.path.join(pkg, "binding.py"),
                                                      submodule_search_locations=[pkg])
        m = importlib.util.module_from_spec(spec)
        m.__path__ = [pkg]
        sys.modules["wisp_clouds"] = m
    import types
    sys.modules.setdefault("wisp_clouds.props", types.ModuleType("wisp_clouds.props"))
    from wisp_clouds import spec
    return spec


def test_addon_asks_the_library():
    spec = _spec()
    assert spec.dims_for((0, 0, 0), (2, 1, 0.5), 10) == wisp.grid_dims((0, 0, 0), (2, 1, 0.5), 10)
    assert spec._safe_name("My Cloud.002") == "My_Cloud_002"
    assert spec._safe_name("...") == "___"
    assert spec._safe_name("") == "volume"
