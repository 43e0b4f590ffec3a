"""Rendering and images (wisp.h layers 5-6)."""

import ctypes

import numpy as np

from . import _lib, _progress
from ._handle import Handle
from .context import default_context
from .grid import _View

INTEGRATORS = {"scene": -1, "exact": 0, "pov37": 1, "path": 2}
VIEWS = {"standard": 0, "filmic": 1, "linear": 2}  # wisp_view


def view_apply(view, x, exposure=0.0):
    """The display value in [0, 1] the view ("standard", "filmic" or
    "linear") makes of the scene-linear value x after exposure EV."""
    return _lib.lib().wisp_view_apply(VIEWS[view], float(exposure), float(x))


class Image(Handle):
    """A library-owned linear RGB float image; ``array`` is an (h, w, 3)
    float32 view of its pixels, rows top to bottom."""

    _destroy_name = "wisp_image_destroy"

    def __init__(self, width=None, height=None, context=None, _ptr=None):
        ctx = context or default_context()
        if _ptr is None:
            _ptr = _lib.IMAGE_P()
            _lib.lib().wisp_image_create(ctx, int(width), int(height), ctypes.byref(_ptr))
        super().__init__(_ptr, ctx)

    @property
    def width(self):
        return _lib.lib().wisp_image_width(self)

    @property
    def height(self):
        return _lib.lib().wisp_image_height(self)

    @property
    def array(self):
        return np.asarray(_View(self, _lib.lib().wisp_image_pixels(self),
                                (self.height, self.width, 3)))

    def write_png(self, path, bits=8, linear=False, exposure=None, view=None):
        """sRGB PNG (linear: no curve); exposure (EV) and view ("standard",
        "filmic", "linear") go through wisp_image_write_png_view."""
        if exposure is None and view is None:
            _lib.lib().wisp_image_write_png(self, _lib.cstr(path), int(bits), bool(linear))
            return
        if linear and view not in (None, "linear"):
            raise ValueError("linear=True and view=%r contradict each other" % view)
        v = VIEWS["linear" if linear else (view or "standard")]
        _lib.lib().wisp_image_write_png_view(self, _lib.cstr(path), int(bits),
                                             float(exposure or 0.0), v)

    def write_pfm(self, path):
        _lib.lib().wisp_image_write_pfm(self, _lib.cstr(path))

    def write_exr(self, path, bits=16):
        """OpenEXR of the linear values: bits 16 half, 32 float."""
        _lib.lib().wisp_image_write_exr(self, _lib.cstr(path), int(bits))

    @classmethod
    def read_exr(cls, path, context=None):
        ctx = context or default_context()
        p = _lib.IMAGE_P()
        _lib.lib().wisp_image_read_exr(ctx, _lib.cstr(path), ctypes.byref(p))
        return cls(context=ctx, _ptr=p)

    @classmethod
    def read_png(cls, path, srgb=True, context=None):
        ctx = context or default_context()
        p = _lib.IMAGE_P()
        _lib.lib().wisp_image_read_png(ctx, _lib.cstr(path), bool(srgb), ctypes.byref(p))
        return cls(context=ctx, _ptr=p)

    @classmethod
    def read_pfm(cls, path, context=None):
        ctx = context or default_context()
        p = _lib.IMAGE_P()
        _lib.lib().wisp_image_read_pfm(ctx, _lib.cstr(path), ctypes.byref(p))
        return cls(context=ctx, _ptr=p)


def _options(width, height, spp, integrator, time):
    o = _lib.RenderOptions_t()
    _lib.lib().wisp_render_options_default(ctypes.byref(o))
    if width:
        o.width = int(width)
    if height:
        o.height = int(height)
    if spp:
        o.spp = int(spp)
    if integrator is not None:
        o.integrator = INTEGRATORS[integrator] if isinstance(integrator, str) else int(integrator)
    if time is not None:
        o.time = float(time)
    return o


def render_image(scene, width=0, height=0, spp=0, integrator=None, time=None, progress=None,
                 stats=False):
    """Renders scene into an Image (kept by the library, no copy).  With
    stats=True returns (image, dict of wisp_render_stats)."""
    lib = _lib.lib()
    o = _options(width, height, spp, integrator, time)
    p = _lib.IMAGE_P()
    if stats and _lib.has("wisp_render_with_stats"):
        st = _lib.RenderStats_t()
        st.size = ctypes.sizeof(st)
        _progress.run(progress, lambda cb: lib.wisp_render_with_stats(
            scene, ctypes.byref(o), cb, None, ctypes.byref(p), ctypes.byref(st)))
        img = Image(context=scene.context, _ptr=p)
        return img, {k: getattr(st, k) for k, _ in _lib.RenderStats_t._fields_ if k != "size"}
    _progress.run(progress, lambda cb: lib.wisp_render(scene, ctypes.byref(o), cb, None,
                                                       ctypes.byref(p)))
    img = Image(context=scene.context, _ptr=p)
    return (img, None) if stats else img


def render(scene, width=0, height=0, spp=0, integrator=None, time=None, progress=None):
    """Renders scene: an (h, w, 3) float32 linear RGB array (a view of the
    library's image, which the array keeps alive)."""
    return render_image(scene, width, height, spp, integrator, time, progress).array
