"""wisp: procedural clouds and gas (Perry 2007 after Ebert et al.), a ctypes
binding of libwisp.  Never imports bpy; numpy in and out.

    import wisp
    vol = wisp.Volume("cloud", params={"seed": 7})
    a = wisp.bake(vol, 64)            # float32 (64, 64, 64), z slowest
    img = wisp.render(wisp.Scene({...}), width=160, height=120)

The library is found by wisp.load(path), else $WISP_LIBRARY, else the
libwisp.so beside this package, else the system loader (see _lib.py).
"""

from ._version import __version__
from ._lib import WispError, LibraryNotFound, load, library_path
from ._lib import (OK, INVALID_ARGUMENT, OUT_OF_MEMORY, IO, PARSE, CANCELLED, UNSUPPORTED,
                   INTERNAL)
from .context import Context, default_context
from .params import ParamInfo, Model, models, model_names, params
from .phases import Phase, phases, phase_eval, phase_mean_cosine
from .noise import Noise, checker, gardner
from .optics import OpticsInfo, optics, default_phase
from .primitives import PrimitiveKey, PrimitiveKind, primitive_kinds, primitive_kind
from .volume import Volume
from .grid import (Grid, bake, bake_grid, byte_size, grid_dims, has_openvdb, safe_name,
                   vdb_grids, voxel_centres)
from .scene import Scene
from .render import Image, render, render_image, view_apply
from .export import export_pov
from .cloud_types import (CloudType, cloud_types, cloud_generate, cloud_type_params,
                          cloud_type_base)


def version():
    """The loaded library's version string."""
    from . import _lib
    return _lib.pystr(_lib.lib().wisp_version_string())


def version_number():
    from . import _lib
    return _lib.lib().wisp_version_number()


__all__ = [
    "CloudType", "cloud_types", "cloud_generate", "cloud_type_params", "cloud_type_base",
    "__version__", "WispError", "LibraryNotFound", "load", "library_path", "version",
    "version_number", "Context", "default_context", "ParamInfo", "Model", "models",
    "model_names", "params", "Phase", "phases", "phase_eval",
    "phase_mean_cosine", "OpticsInfo", "optics", "default_phase", "PrimitiveKey", "PrimitiveKind", "primitive_kinds", "primitive_kind",
    "Noise", "checker", "gardner", "Volume", "Grid", "bake",
    "bake_grid", "byte_size", "has_openvdb", "vdb_grids", "voxel_centres", "Scene", "Image", "render",
    "render_image", "view_apply", "export_pov", "OK", "INVALID_ARGUMENT", "OUT_OF_MEMORY", "IO",
    "PARSE", "CANCELLED", "UNSUPPORTED", "INTERNAL",
]
