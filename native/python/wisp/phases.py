"""The phase-function table (wisp_phase_*), as Python objects, and the
moments of each phase that other renderers need.

k(alpha) follows POV-Ray (no 1/(4 pi): isotropic k = 1); alpha is the cosine
of the scattering angle, +1 looking into the light.  The table is the single
declaration of every phase and its parameters: the Blender panel reads it,
nothing here retypes a name or a default."""

import ctypes
from collections import namedtuple

from . import _lib
from .params import ParamInfo

Phase = namedtuple("Phase", "name title help pov_type params")
Phase.__doc__ = """One row of the phase table: name (the scene file's "type"), title,
help, POV-Ray's scattering type (0: none, the export uses Henyey-Greenstein
with the same mean cosine) and the parameter table (ParamInfo rows)."""


def phases():
    """Every phase function the library knows, in the table's order."""
    lib = _lib.lib()
    out = []
    for i in range(lib.wisp_phase_count()):
        info = _lib.PhaseInfo_t()
        info.size = ctypes.sizeof(info)
        lib.wisp_phase_get_info(i, ctypes.byref(info))
        rows = []
        for j in range(info.param_count):
            p = _lib.ParamInfo_t()
            p.size = ctypes.sizeof(p)
            lib.wisp_phase_param_info(i, j, ctypes.byref(p))
            rows.append(ParamInfo(_lib.pystr(p.name), "float", p.default_value, p.min_value,
                                  p.max_value, _lib.pystr(p.unit) or "",
                                  _lib.pystr(p.help) or ""))
        out.append(Phase(_lib.pystr(info.name), _lib.pystr(info.title) or "",
                         _lib.pystr(info.help) or "", int(info.pov_type), tuple(rows)))
    return out


def _index(name):
    for i, ph in enumerate(phases()):
        if ph.name == name:
            return i, ph
    raise ValueError("unknown phase function %r (known: %s)"
                     % (name, ", ".join(p.name for p in phases())))


def _values(ph, params):
    params = dict(params or {})
    unknown = set(params) - {p.name for p in ph.params}
    if unknown:
        raise ValueError("phase %s has no parameter %s" % (ph.name, ", ".join(sorted(unknown))))
    return [float(params.get(p.name, p.default)) for p in ph.params]


def phase_eval(name, alpha, params=None):
    """k(alpha) of the phase called name, parameters {name: value} (missing
    ones take the table's default).  Raises WispError for a parameter out of
    its range or alpha outside [-1, 1]."""
    i, ph = _index(name)
    v = _values(ph, params)
    arr = (ctypes.c_double * max(1, len(v)))(*v)
    k = ctypes.c_double()
    _lib.lib().wisp_phase_eval(i, arr if v else None, len(v), float(alpha), ctypes.byref(k))
    return k.value


def phase_mean_cosine(name, params=None, n=2048):
    """The mean cosine <alpha> = int alpha k dalpha / int k dalpha of the
    phase (Henyey-Greenstein's g; what Cycles' and POV-Ray's single-lobe
    anisotropy can carry of any other phase).  Composite Simpson through
    wisp_phase_eval with n intervals (even) on each half, alpha = +-(1 - s^4)
    for s in [0, 1]: the substitution crowds the nodes towards alpha = +-1,
    where a sharp lobe of eccentricity g is (1 - |g|)^2 / (2 |g|) wide."""
    i, ph = _index(name)
    v = _values(ph, params)
    arr = (ctypes.c_double * max(1, len(v)))(*v)
    lib = _lib.lib()
    k = ctypes.c_double()
    n += n % 2
    num = den = 0.0
    for sign in (1.0, -1.0):
        for j in range(n + 1):
            s = j / n
            a = sign * (1.0 - s ** 4)
            lib.wisp_phase_eval(i, arr if v else None, len(v), a, ctypes.byref(k))
            w = (1 if j in (0, n) else 4 if j % 2 else 2) * 4.0 * s ** 3  # |dalpha/ds|
            num += w * a * k.value
            den += w * k.value
    return num / den
