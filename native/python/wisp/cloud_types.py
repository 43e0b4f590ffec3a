"""Cloud types: the library's cloud-shape generator (docs/models.md,
"Generated cloud types").

    wisp.cloud_types()                    # [CloudType(name, help, default_size, billow), ...]
    prims = wisp.cloud_generate("cumulus_congestus", seed=4)
    vol = wisp.Volume("cloud", primitives=prims, params=wisp.cloud_type_params(
        "cumulus_congestus", seed=4), bounds=...)

cloud_generate returns the primitives as the dicts Volume takes; the cloud
stands on its base plane z = center[2]. cloud_type_params gives the
parameters a scene file sets for a generated shape (its noise seed and
scale); the "base" cut depends on the bounds, see cloud_type_base."""

from collections import namedtuple
import ctypes
from ctypes import byref, c_double, c_size_t

from . import _lib

CloudType = namedtuple("CloudType", "name help default_size billow")


def cloud_types():
    """Every cloud type, in the library's order."""
    lib = _lib.lib()
    out = []
    for i in range(lib.wisp_cloud_type_count()):
        info = _lib.CloudTypeInfo_t()
        info.size = ctypes.sizeof(info)
        lib.wisp_cloud_type_get_info(i, byref(info))
        out.append(CloudType(_lib.pystr(info.name), _lib.pystr(info.help),
                             tuple(info.default_size), info.billow))
    return out


def _type(name):
    for t in cloud_types():
        if t.name == name:
            return t
    raise ValueError("unknown cloud type %r (types: %s)"
                     % (name, ", ".join(t.name for t in cloud_types())))


def cloud_generate(type, seed=0, size=None, center=(0.0, 0.0, 0.0)):
    """The primitives of a cloud of `type` for `seed` (0 .. 2**32 - 1) in the
    envelope size = (w, d, h) metres (default the type's), standing on its
    base plane at center; a list of {"type": "ellipsoid", "center", "radii"}
    dicts. Raises ValueError for an unknown type or a size not > 0."""
    t = _type(type)
    size = tuple(float(v) for v in (size if size is not None else t.default_size))
    if len(size) != 3 or not all(v > 0 for v in size):
        raise ValueError("cloud size must be three numbers > 0, got %r" % (size,))
    if not 0 <= int(seed) <= 0xFFFFFFFF:
        raise ValueError("cloud seed must be 0 .. 4294967295, got %r" % (seed,))
    lib = _lib.lib()
    sz = (c_double * 3)(*size)
    ce = (c_double * 3)(*[float(v) for v in center])
    n = c_size_t(0)
    lib.wisp_cloud_generate(t.name.encode(), int(seed), byref(sz), byref(ce), None, 0, byref(n))
    buf = (_lib.Primitive_t * max(1, n.value))()
    lib.wisp_cloud_generate(t.name.encode(), int(seed), byref(sz), byref(ce), buf, n.value,
                            byref(n))
    return [{"type": "ellipsoid", "center": tuple(p.center), "radii": tuple(p.radii)}
            for p in buf[:n.value]]


def cloud_type_params(type, seed=0, size=None):
    """The parameters a scene sets for a generated shape that its "params"
    do not name (docs/models.md): the noise seed, and frequency,
    displacement and density from the type's billow size, as the library's
    wisp_cloud_type_params gives them. Raises ValueError for an unknown type
    or a size not > 0."""
    t = _type(type)
    size = tuple(float(v) for v in (size if size is not None else t.default_size))
    if len(size) != 3 or not all(v > 0 for v in size):
        raise ValueError("cloud size must be three numbers > 0, got %r" % (size,))
    freq, disp, dens = c_double(), c_double(), c_double()
    _lib.lib().wisp_cloud_type_params(t.name.encode(), byref((c_double * 3)(*size)), byref(freq),
                                      byref(disp), byref(dens))
    return {"seed": int(seed), "frequency": freq.value, "displacement": disp.value,
            "density": dens.value}


def cloud_type_base(base_z, bounds_min, bounds_max):
    """The cloud model's "base" for a base plane at base_z in these bounds:
    its fraction of the bounds' height (0 when outside them: no cut), as
    the library's wisp_cloud_type_base gives it."""
    return _lib.lib().wisp_cloud_type_base(float(base_z), float(bounds_min[2]),
                                           float(bounds_max[2]))
