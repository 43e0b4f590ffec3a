"""Loads libwisp once and declares every C signature once.

Search order (first hit wins, the library is then kept for the process):
1. the path given to :func:`load` (before any other use of the package),
2. the ``WISP_LIBRARY`` environment variable,
3. ``libwisp.so`` copied beside this package (the Blender add-on zip, a wheel),
4. the system loader (``libwisp.so.<major>`` installed by ``cmake --install``).

Every function returning ``wisp_status`` gets an errcheck hook that raises
:class:`WispError` with the message the library left on the context.  The
context is found from the call's arguments: the binding passes its wrapper
objects (which carry ``_as_parameter_`` and ``_wisp_ctx``) straight to ctypes,
and errcheck receives those original arguments.
"""

import ctypes
import ctypes.util
import os
import threading
from ctypes import (CFUNCTYPE, POINTER, Structure, c_bool, c_char, c_char_p, c_double, c_float,
                    c_int, c_size_t, c_uint32, c_uint64, c_void_p)

from ._version import __version__

# ---------------------------------------------------------------------------
# Status codes (pinned in wisp.h)

OK = 0
INVALID_ARGUMENT = 1
OUT_OF_MEMORY = 2
IO = 3
PARSE = 4
CANCELLED = 5
UNSUPPORTED = 6
INTERNAL = 7

STATUS_NAMES = {
    OK: "OK", INVALID_ARGUMENT: "INVALID_ARGUMENT", OUT_OF_MEMORY: "OUT_OF_MEMORY", IO: "IO",
    PARSE: "PARSE", CANCELLED: "CANCELLED", UNSUPPORTED: "UNSUPPORTED", INTERNAL: "INTERNAL",
}


class WispError(Exception):
    """A failed libwisp call: ``status`` is the wisp_status code, ``message``
    the library's detailed text (wisp_context_last_error)."""

    def __init__(self, status, message):
        self.status = int(status)
        self.message = message or ""
        name = STATUS_NAMES.get(self.status, str(self.status))
        super().__init__("%s: %s" % (name, self.message) if self.message else name)

    @property
    def cancelled(self):
        return self.status == CANCELLED


class LibraryNotFound(OSError):
    """libwisp could not be loaded; the message lists every place tried."""


# ---------------------------------------------------------------------------
# Opaque handle types and the structs of wisp.h (field for field)

class _Opaque(Structure):
    _fields_ = []


class Context_t(_Opaque): pass
class Noise_t(_Opaque): pass
class Volume_t(_Opaque): pass
class Grid_t(_Opaque): pass
class Scene_t(_Opaque): pass
class Image_t(_Opaque): pass


CTX_P, NOISE_P, VOLUME_P, GRID_P, SCENE_P, IMAGE_P = (
    POINTER(Context_t), POINTER(Noise_t), POINTER(Volume_t), POINTER(Grid_t), POINTER(Scene_t),
    POINTER(Image_t))

PROGRESS_FN = CFUNCTYPE(c_bool, c_void_p, c_double)
LOG_FN = CFUNCTYPE(None, c_void_p, c_int, c_char_p)


class NoiseDesc_t(Structure):
    _fields_ = [("size", c_size_t), ("basis", c_int), ("fractal", c_int), ("seed", c_uint32), ("octaves", c_float),
                ("lacunarity", c_float), ("gain", c_float)]


class GardnerDesc_t(Structure):
    _fields_ = [("size", c_size_t), ("seed", c_uint32), ("terms", c_int), ("frequency", c_float),
                ("coverage", c_float), ("sharpness", c_float), ("sky", c_float * 3),
                ("cloud", c_float * 3), ("form", c_int)]


class ParamInfo_t(Structure):
    _fields_ = [("size", c_size_t), ("name", c_char_p), ("type", c_int),
                ("default_value", c_double), ("min_value", c_double), ("max_value", c_double),
                ("unit", c_char_p), ("help", c_char_p)]


class PhaseInfo_t(Structure):
    _fields_ = [("size", c_size_t), ("name", c_char_p), ("title", c_char_p), ("help", c_char_p),
                ("pov_type", c_int), ("param_count", c_size_t)]


class PrimitiveKindInfo_t(Structure):
    _fields_ = [("size", c_size_t), ("name", c_char_p), ("title", c_char_p), ("help", c_char_p),
                ("key_count", c_size_t)]


class PrimitiveKeyInfo_t(Structure):
    _fields_ = [("size", c_size_t), ("name", c_char_p), ("components", c_size_t),
                ("default_value", c_double), ("min_value", c_double), ("max_value", c_double),
                ("min_exclusive", c_int), ("unit", c_char_p), ("help", c_char_p)]


class OpticsInfo_t(Structure):
    _fields_ = [("size", c_size_t), ("name", c_char_p), ("default_value", c_double),
                ("artist_default", c_double), ("min_value", c_double), ("max_value", c_double),
                ("unit", c_char_p), ("help", c_char_p)]


class Primitive_t(Structure):
    _fields_ = [("size", c_size_t), ("type", c_int), ("center", c_double * 3), ("radius", c_double),
                ("radii", c_double * 3), ("min", c_double * 3), ("max", c_double * 3),
                ("rounding", c_double), ("strength", c_double)]


class CloudTypeInfo_t(Structure):
    _fields_ = [("size", c_size_t), ("name", c_char_p), ("help", c_char_p), ("default_size", c_double * 3),
                ("billow", c_double)]


class Df3Options_t(Structure):
    _fields_ = [("size", c_size_t), ("bits", c_int), ("scale", c_double), ("pad", c_int)]


class VdbReadOptions_t(Structure):
    _fields_ = [("size", c_size_t), ("grid", c_char_p), ("level_set_to_fog", c_int)]


class VdbGridInfo_t(Structure):
    _fields_ = [("size", c_size_t), ("name", c_char * 128), ("value_type", c_char * 32), ("grid_class", c_char * 32),
                ("active_voxels", c_uint64), ("empty", c_int), ("index_min", c_int * 3),
                ("index_max", c_int * 3), ("world_min", c_double * 3), ("world_max", c_double * 3),
                ("voxel_size", c_double * 3), ("transform", c_char * 40), ("affine", c_int),
                ("axis_aligned", c_int), ("matrix", c_double * 16), ("background", c_double)]


class RenderOptions_t(Structure):
    _fields_ = [("size", c_size_t), ("width", c_size_t), ("height", c_size_t), ("spp", c_int),
                ("integrator", c_int),
                ("time", c_double)]


class RenderStats_t(Structure):
    _fields_ = [("size", c_size_t), ("camera_rays", c_uint64), ("shadow_rays", c_uint64),
                ("density_samples", c_uint64), ("seconds", c_double)]


class CameraDesc_t(Structure):
    _fields_ = [("size", c_size_t), ("orthographic", c_int), ("position", c_double * 3),
                ("look_at", c_double * 3), ("up", c_double * 3), ("fov", c_double),
                ("width", c_double)]


class LightDesc_t(Structure):
    _fields_ = [("size", c_size_t), ("point", c_int), ("direction", c_double * 3),
                ("position", c_double * 3), ("color", c_double * 3), ("fade_distance", c_double),
                ("fade_power", c_double), ("angle", c_double)]


class OpticsDesc_t(Structure):
    _fields_ = [("size", c_size_t), ("absorption", c_double * 3), ("scattering", c_double * 3),
                ("emission", c_double * 3), ("extinction", c_double), ("phase", c_size_t),
                ("phase_params", c_double * 4), ("self_shadow", c_int), ("shadow", c_int)]


class EmissionDesc_t(Structure):
    _fields_ = [("size", c_size_t), ("mode", c_int), ("grid", c_char_p),
                ("temperature", c_double), ("intensity", c_double), ("tint", c_double * 3),
                ("color", c_double * 3), ("strength", c_double)]


class MarchPov37_t(Structure):
    _fields_ = [("intervals", c_int), ("samples", c_int), ("aa_level", c_int),
                ("aa_threshold", c_double), ("multiple_scattering", c_int)]


class MarchDesc_t(Structure):
    _fields_ = [("size", c_size_t), ("integrator", c_int), ("max_bounces", c_int),
                ("seed", c_uint32), ("multiple_scattering_res", c_int),
                ("multiple_scattering_paths", c_int), ("noise_target", c_double),
                ("step", c_double), ("shadow_step", c_double), ("shadows", c_int),
                ("table_res", c_int), ("termination", c_double), ("jitter", c_int),
                ("skip", c_int), ("cache", c_int), ("pov37", MarchPov37_t)]


class SolidDesc_t(Structure):
    _fields_ = [("size", c_size_t), ("type", c_int), ("normal", c_double * 3),
                ("offset", c_double), ("center", c_double * 3), ("radius", c_double),
                ("min", c_double * 3), ("max", c_double * 3), ("base", c_double * 3),
                ("cap", c_double * 3), ("checker", c_int), ("color", c_double * 3),
                ("color1", c_double * 3), ("color2", c_double * 3), ("checker_size", c_double),
                ("ambient", c_double), ("diffuse", c_double), ("phong", c_double),
                ("phong_size", c_double)]


class PovOptions_t(Structure):
    _fields_ = [("size", c_size_t), ("res", c_int), ("bits", c_int), ("time", c_double),
                ("frame", c_int),
                ("width", c_size_t), ("height", c_size_t)]


D3 = c_double * 3
ST = "wisp_status"  # marks status-returning functions: c_int plus errcheck

# name: (restype, argtypes).  One table, applied once at load.
_SIGNATURES = {
    "wisp_status_string": (c_char_p, [c_int]),
    "wisp_version_number": (c_uint32, []),
    "wisp_version_string": (c_char_p, []),
    "wisp_context_create": (ST, [POINTER(CTX_P)]),
    "wisp_context_destroy": (None, [CTX_P]),
    "wisp_context_set_threads": (ST, [CTX_P, c_int]),
    "wisp_context_threads": (c_int, [CTX_P]),
    "wisp_context_set_log": (None, [CTX_P, LOG_FN, c_void_p]),
    "wisp_context_last_error": (c_char_p, [CTX_P]),
    "wisp_noise_desc_default": (None, [POINTER(NoiseDesc_t)]),
    "wisp_noise_create": (ST, [CTX_P, POINTER(NoiseDesc_t), POINTER(NOISE_P)]),
    "wisp_noise_destroy": (None, [NOISE_P]),
    "wisp_noise_eval": (c_float, [NOISE_P, c_float, c_float, c_float]),
    "wisp_noise_eval_batch": (None, [NOISE_P, c_size_t, POINTER(c_float), POINTER(c_float),
                                     POINTER(c_float), POINTER(c_float)]),
    "wisp_noise_eval_grid": (ST, [NOISE_P, POINTER(c_float), POINTER(c_float), c_size_t, c_size_t,
                                  c_size_t, POINTER(c_float)]),
    "wisp_texture_checker": (None, [c_float, c_float, c_float, POINTER(c_float),
                                    POINTER(c_float), POINTER(c_float)]),
    "wisp_gardner_desc_default": (None, [POINTER(GardnerDesc_t)]),
    "wisp_texture_gardner": (None, [POINTER(GardnerDesc_t), c_float, c_float, POINTER(c_float)]),
    "wisp_model_count": (c_size_t, []),
    "wisp_model_name": (c_char_p, [c_size_t]),
    "wisp_model_help": (c_char_p, [c_size_t]),
    "wisp_model_flags": (ctypes.c_uint, [c_size_t]),
    "wisp_model_param_choice": (c_char_p, [c_char_p, c_size_t, c_size_t]),
    "wisp_optics_count": (c_size_t, []),
    "wisp_optics_get_info": (ST, [c_size_t, POINTER(OpticsInfo_t)]),
    "wisp_optics_default_phase": (c_char_p, [c_int]),
    "wisp_primitive_kind_count": (c_size_t, []),
    "wisp_primitive_kind_get_info": (ST, [c_size_t, POINTER(PrimitiveKindInfo_t)]),
    "wisp_primitive_get_key": (ST, [c_size_t, c_size_t, POINTER(PrimitiveKeyInfo_t)]),
    "wisp_model_param_count": (ST, [c_char_p, POINTER(c_size_t)]),
    "wisp_model_param_info": (ST, [c_char_p, c_size_t, POINTER(ParamInfo_t)]),
    "wisp_phase_count": (c_size_t, []),
    "wisp_phase_get_info": (ST, [c_size_t, POINTER(PhaseInfo_t)]),
    "wisp_phase_param_info": (ST, [c_size_t, c_size_t, POINTER(ParamInfo_t)]),
    "wisp_phase_eval": (ST, [c_size_t, POINTER(c_double), c_size_t, c_double,
                             POINTER(c_double)]),
    "wisp_volume_create": (ST, [CTX_P, c_char_p, POINTER(VOLUME_P)]),
    "wisp_volume_destroy": (None, [VOLUME_P]),
    "wisp_volume_model": (c_char_p, [VOLUME_P]),
    "wisp_volume_set_param": (ST, [VOLUME_P, c_char_p, c_double]),
    "wisp_volume_get_param": (ST, [VOLUME_P, c_char_p, POINTER(c_double)]),
    "wisp_volume_set_bounds": (ST, [VOLUME_P, D3, D3, c_int]),
    "wisp_volume_get_bounds": (None, [VOLUME_P, D3, D3]),
    "wisp_volume_set_transform": (ST, [VOLUME_P, POINTER(c_double)]),
    "wisp_volume_get_transform": (None, [VOLUME_P, POINTER(c_double)]),
    "wisp_volume_get_world_bounds": (None, [VOLUME_P, D3, D3]),
    "wisp_volume_add_primitive": (ST, [VOLUME_P, POINTER(Primitive_t)]),
    "wisp_cloud_type_count": (c_size_t, []),
    "wisp_cloud_type_get_info": (ST, [c_size_t, POINTER(CloudTypeInfo_t)]),
    "wisp_cloud_generate": (ST, [c_char_p, c_uint32, POINTER(c_double * 3), POINTER(c_double * 3),
                                 POINTER(Primitive_t), c_size_t, POINTER(c_size_t)]),
    "wisp_cloud_type_params": (ST, [c_char_p, POINTER(c_double * 3), POINTER(c_double),
                                    POINTER(c_double), POINTER(c_double)]),
    "wisp_cloud_type_base": (c_double, [c_double, c_double, c_double]),
    "wisp_volume_primitive_count": (c_size_t, [VOLUME_P]),
    "wisp_volume_set_grid": (ST, [VOLUME_P, c_size_t, c_size_t, c_size_t, POINTER(c_float)]),
    "wisp_volume_load_df3": (ST, [VOLUME_P, c_char_p]),
    "wisp_volume_commit": (ST, [VOLUME_P]),
    "wisp_volume_density": (c_float, [VOLUME_P, c_double, c_double, c_double, c_double]),
    "wisp_volume_density_batch": (None, [VOLUME_P, c_size_t, POINTER(c_float), POINTER(c_float),
                                         POINTER(c_float), c_float, POINTER(c_float)]),
    "wisp_grid_create": (ST, [CTX_P, c_size_t, c_size_t, c_size_t, POINTER(GRID_P)]),
    "wisp_grid_destroy": (None, [GRID_P]),
    "wisp_grid_dims": (None, [GRID_P, c_size_t * 3]),
    "wisp_grid_bounds": (None, [GRID_P, D3, D3]),
    "wisp_grid_get_transform": (None, [GRID_P, POINTER(c_double)]),
    "wisp_grid_set_transform": (ST, [GRID_P, POINTER(c_double)]),
    "wisp_grid_set_bounds": (None, [GRID_P, D3, D3]),
    "wisp_grid_data": (POINTER(c_float), [GRID_P]),
    "wisp_grid_data_const": (POINTER(c_float), [GRID_P]),
    "wisp_grid_byte_size": (c_size_t, [c_size_t, c_size_t, c_size_t]),
    "wisp_bake": (ST, [VOLUME_P, c_size_t, c_size_t, c_size_t, c_double, PROGRESS_FN, c_void_p,
                       POINTER(GRID_P)]),
    "wisp_bake_into": (ST, [VOLUME_P, c_size_t, c_size_t, c_size_t, c_double, PROGRESS_FN,
                            c_void_p, POINTER(c_float)]),
    "wisp_df3_options_default": (None, [POINTER(Df3Options_t)]),
    "wisp_grid_write_df3": (ST, [GRID_P, c_char_p, POINTER(Df3Options_t)]),
    "wisp_grid_read_df3": (ST, [CTX_P, c_char_p, POINTER(GRID_P)]),
    "wisp_grid_write_vdb": (ST, [GRID_P, c_char_p]),
    "wisp_grid_read_vdb": (ST, [CTX_P, c_char_p, POINTER(GRID_P)]),
    "wisp_grid_read_vdb_grid": (ST, [CTX_P, c_char_p, POINTER(VdbReadOptions_t), POINTER(GRID_P)]),
    "wisp_vdb_list_grids": (ST, [CTX_P, c_char_p, POINTER(VdbGridInfo_t), c_size_t,
                                 POINTER(c_size_t)]),
    "wisp_volume_set_grid_from": (ST, [VOLUME_P, GRID_P]),
    "wisp_has_openvdb": (c_bool, []),
    "wisp_scene_load": (ST, [CTX_P, c_char_p, POINTER(SCENE_P)]),
    "wisp_scene_parse": (ST, [CTX_P, c_char_p, c_char_p, c_char_p, POINTER(SCENE_P)]),
    "wisp_scene_destroy": (None, [SCENE_P]),
    "wisp_camera_desc_default": (None, [POINTER(CameraDesc_t)]),
    "wisp_light_desc_default": (None, [POINTER(LightDesc_t)]),
    "wisp_optics_desc_default": (None, [POINTER(OpticsDesc_t)]),
    "wisp_scene_create": (ST, [CTX_P, POINTER(SCENE_P)]),
    "wisp_scene_set_camera": (ST, [SCENE_P, POINTER(CameraDesc_t)]),
    "wisp_scene_set_lights": (ST, [SCENE_P, POINTER(LightDesc_t), c_size_t]),
    "wisp_scene_add_volume": (ST, [SCENE_P, c_char_p, VOLUME_P, POINTER(OpticsDesc_t)]),
    "wisp_emission_desc_default": (None, [POINTER(EmissionDesc_t)]),
    "wisp_scene_set_volume_emission": (ST, [SCENE_P, c_char_p, VOLUME_P, POINTER(EmissionDesc_t)]),
    "wisp_scene_set_background": (ST, [SCENE_P, D3, D3]),
    "wisp_scene_set_image": (ST, [SCENE_P, c_size_t, c_size_t, c_int]),
    "wisp_scene_set_integrator": (ST, [SCENE_P, c_int]),
    "wisp_scene_set_view": (ST, [SCENE_P, c_double, c_int]),
    "wisp_march_desc_default": (None, [POINTER(MarchDesc_t)]),
    "wisp_scene_set_march": (ST, [SCENE_P, POINTER(MarchDesc_t)]),
    "wisp_solid_desc_default": (None, [POINTER(SolidDesc_t)]),
    "wisp_scene_add_solid": (ST, [SCENE_P, POINTER(SolidDesc_t)]),
    "wisp_scene_set_sky": (ST, [SCENE_P, POINTER(GardnerDesc_t)]),
    "wisp_scene_set_sky_scale": (ST, [SCENE_P, c_double]),
    "wisp_scene_set_sky_light": (ST, [SCENE_P, c_int]),
    "wisp_scene_commit": (ST, [SCENE_P]),
    "wisp_grid_dims_for_res": (c_int, [D3, D3, c_int, c_size_t * 3]),
    "wisp_safe_name": (c_size_t, [c_char_p, c_char_p, c_size_t]),
    "wisp_scene_volume_count": (c_size_t, [SCENE_P]),
    "wisp_scene_volume": (VOLUME_P, [SCENE_P, c_size_t]),
    "wisp_scene_volume_name": (c_char_p, [SCENE_P, c_size_t]),
    "wisp_scene_find_volume": (ST, [SCENE_P, c_char_p, POINTER(c_size_t)]),
    "wisp_scene_image_size": (None, [SCENE_P, POINTER(c_size_t), POINTER(c_size_t)]),
    "wisp_render_options_default": (None, [POINTER(RenderOptions_t)]),
    "wisp_render": (ST, [SCENE_P, POINTER(RenderOptions_t), PROGRESS_FN, c_void_p,
                         POINTER(IMAGE_P)]),
    "wisp_render_with_stats": (ST, [SCENE_P, POINTER(RenderOptions_t), PROGRESS_FN, c_void_p,
                                    POINTER(IMAGE_P), POINTER(RenderStats_t)]),
    "wisp_image_create": (ST, [CTX_P, c_size_t, c_size_t, POINTER(IMAGE_P)]),
    "wisp_image_destroy": (None, [IMAGE_P]),
    "wisp_image_width": (c_size_t, [IMAGE_P]),
    "wisp_image_height": (c_size_t, [IMAGE_P]),
    "wisp_image_pixels": (POINTER(c_float), [IMAGE_P]),
    "wisp_image_pixels_const": (POINTER(c_float), [IMAGE_P]),
    "wisp_image_write_png": (ST, [IMAGE_P, c_char_p, c_int, c_bool]),
    "wisp_image_write_pfm": (ST, [IMAGE_P, c_char_p]),
    "wisp_image_read_png": (ST, [CTX_P, c_char_p, c_bool, POINTER(IMAGE_P)]),
    "wisp_image_read_pfm": (ST, [CTX_P, c_char_p, POINTER(IMAGE_P)]),
    "wisp_image_write_exr": (ST, [IMAGE_P, c_char_p, c_int]),
    "wisp_image_read_exr": (ST, [CTX_P, c_char_p, POINTER(IMAGE_P)]),
    "wisp_image_write_png_view": (ST, [IMAGE_P, c_char_p, c_int, c_double, c_int]),
    "wisp_view_apply": (c_float, [c_int, c_double, c_float]),
    "wisp_scene_image_view": (None, [SCENE_P, POINTER(c_double), POINTER(c_int)]),
    "wisp_pov_options_default": (None, [POINTER(PovOptions_t)]),
    "wisp_export_pov": (ST, [SCENE_P, c_char_p, POINTER(PovOptions_t), PROGRESS_FN, c_void_p]),
}

# Optional: added to wisp.h by one engineer and may be absent from an older
# library; everything else must exist or loading fails.
_OPTIONAL = {"wisp_render_with_stats", "wisp_image_read_pfm", "wisp_image_write_exr",
             "wisp_image_read_exr", "wisp_image_write_png_view", "wisp_view_apply",
             "wisp_scene_image_view"}


def _context_of(args):
    """The raw context pointer a call's message lives on, from its arguments."""
    for a in args:
        c = getattr(a, "_wisp_ctx", None)
        if c is not None:
            return c() if callable(c) else c
        if isinstance(a, CTX_P):
            return a
    return None


def _errcheck(result, func, args):
    if result == OK:
        return result
    msg = ""
    ctx = _context_of(args)
    if ctx:
        raw = _lib.wisp_context_last_error(ctx)
        msg = raw.decode("utf-8", "replace") if raw else ""
    if not msg:
        raw = _lib.wisp_status_string(result)
        msg = raw.decode() if raw else ""
    raise WispError(result, msg)


_lib = None
_lib_path = None
_lock = threading.Lock()


def _candidates(path):
    here = os.path.dirname(os.path.abspath(__file__))
    out = []
    if path:
        out.append(("argument", path))
    env = os.environ.get("WISP_LIBRARY")
    if env:
        out.append(("WISP_LIBRARY", env))
    out.append(("beside the package", os.path.join(here, "libwisp.so")))
    found = ctypes.util.find_library("wisp")
    out.append(("system loader", found or "libwisp.so.0"))
    return out


class _Missing:
    """Stands in for a function the loaded library does not export: calling
    it raises, naming the function, instead of failing the whole load."""

    def __init__(self, lib_name, name):
        self.lib_name, self.name = lib_name, name

    def __call__(self, *args):
        raise LibraryNotFound("%s does not export %s (a library older than this binding?)"
                              % (self.lib_name, self.name))


missing = []  # names of declared functions the loaded library lacks


def _declare(lib):
    for name, (res, argt) in _SIGNATURES.items():
        try:
            fn = getattr(lib, name)
        except AttributeError:
            if name not in _OPTIONAL:
                missing.append(name)
            setattr(lib, name, _Missing(lib._name, name))
            continue
        fn.restype = c_int if res == ST else res
        fn.argtypes = argt
        if res == ST:
            fn.errcheck = _errcheck


def _version_tuple(s):
    return tuple(int(x) for x in s.split(".")[:3])


def load(path=None):
    """Loads libwisp (once per process) and returns the ctypes library.

    A second call returns the library already loaded; giving a different
    path then raises, because a process cannot hold two libwisp copies
    through this binding."""
    global _lib, _lib_path
    with _lock:
        if _lib is not None:
            if path and os.path.realpath(path) != os.path.realpath(_lib_path):
                raise LibraryNotFound("libwisp is already loaded from %s; cannot load %s"
                                      % (_lib_path, path))
            return _lib
        tried = []
        for origin, cand in _candidates(path):
            if os.sep in cand and not os.path.exists(cand):
                tried.append("%s (%s): no such file" % (cand, origin))
                if origin in ("argument", "WISP_LIBRARY"):
                    break  # an explicit choice that fails must not fall back silently
                continue
            try:
                lib = ctypes.CDLL(cand)
            except OSError as e:
                tried.append("%s (%s): %s" % (cand, origin, e))
                if origin in ("argument", "WISP_LIBRARY"):
                    break
                continue
            _declare(lib)
            got = lib.wisp_version_number()
            want = _version_tuple(__version__)
            got_t = (got // 10000, got // 100 % 100, got % 100)
            # Same major (ABI, SOVERSION) and at least the binding's minor.
            if got_t[0] != want[0] or got_t[1] < want[1]:
                raise LibraryNotFound("%s is libwisp %d.%d.%d; this binding %s needs %d.%d or "
                                      "a later minor" % (cand, got_t[0], got_t[1], got_t[2],
                                                         __version__, want[0], want[1]))
            _lib, _lib_path = lib, cand
            return lib
        raise LibraryNotFound("cannot load libwisp; tried: " + "; ".join(tried))


def lib():
    """The loaded library, loading it by the search order on first use."""
    return _lib if _lib is not None else load()


def library_path():
    """Where the loaded library came from (None before loading)."""
    return _lib_path


def has(name):
    """Whether the loaded library exports an optional function."""
    return not isinstance(getattr(lib(), name, None), _Missing)


def cstr(s):
    if s is None:
        return None
    return os.fsencode(s) if isinstance(s, os.PathLike) else str(s).encode("utf-8")


def pystr(b):
    return b.decode("utf-8", "replace") if b is not None else None
