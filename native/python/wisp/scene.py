"""Scenes (wisp.h layer 4): built piece by piece (Scene.create and its
setters, wisp.h's builder calls), or read from a JSON file or text.

A scene dict is exactly the JSON document of docs/scene-format.md; the
binding serialises it with json.dumps and hands it to wisp_scene_parse, so
there is one reader and one set of messages (they name the JSON path).  The
builder needs no JSON: each setter is one library call, whose checks and
messages are the library's."""

import ctypes
import json
import os

from . import _lib
from ._handle import Handle
from .context import default_context
from .volume import Volume


class Scene(Handle):
    """Scene(dict_or_json_text, base_dir=None, name=None) or Scene.load(path)."""

    _destroy_name = "wisp_scene_destroy"

    def __init__(self, doc=None, base_dir=None, name=None, context=None, _ptr=None):
        ctx = context or default_context()
        if _ptr is None:
            text = doc if isinstance(doc, str) else json.dumps(doc)
            _ptr = _lib.SCENE_P()
            _lib.lib().wisp_scene_parse(ctx, text.encode("utf-8"), _lib.cstr(base_dir),
                                        _lib.cstr(name), ctypes.byref(_ptr))
        super().__init__(_ptr, ctx)

    @classmethod
    def create(cls, context=None):
        """An empty scene at the scene file's defaults (the default sun, no
        volumes), to fill with the set_* calls and add_volume, then
        commit() before rendering."""
        ctx = context or default_context()
        p = _lib.SCENE_P()
        _lib.lib().wisp_scene_create(ctx, ctypes.byref(p))
        return cls(context=ctx, _ptr=p)

    def set_camera(self, position, look_at, up=(0, 0, 1), fov=None, width=None,
                   orthographic=False):
        """fov (degrees, horizontal) for a perspective camera, width
        (metres) for an orthographic one; unset keeps the default."""
        c = _lib.CameraDesc_t()
        _lib.lib().wisp_camera_desc_default(ctypes.byref(c))
        c.orthographic = 1 if orthographic else 0
        c.position, c.look_at, c.up = (_lib.D3(*[float(x) for x in v])
                                       for v in (position, look_at, up))
        if fov is not None:
            c.fov = float(fov)
        if width is not None:
            c.width = float(width)
        _lib.lib().wisp_scene_set_camera(self, ctypes.byref(c))

    def set_lights(self, lights):
        """Replaces the lights: dicts with the scene file's keys ("type":
        "directional" with direction, color, angle; "point" with position,
        color, fade_distance, fade_power)."""
        lights = list(lights)
        arr = (_lib.LightDesc_t * max(len(lights), 1))()
        for i, d in enumerate(lights):
            L = arr[i]
            _lib.lib().wisp_light_desc_default(ctypes.byref(L))
            kind = d.get("type", "directional")
            if kind not in ("directional", "point"):
                raise ValueError("light type %r is not directional or point" % (kind,))
            L.point = 1 if kind == "point" else 0
            for k in ("direction", "position", "color"):
                if k in d:
                    setattr(L, k, _lib.D3(*[float(x) for x in d[k]]))
            for k in ("fade_distance", "fade_power", "angle"):
                if k in d:
                    setattr(L, k, float(d[k]))
            unknown = set(d) - {"type", "direction", "position", "color", "fade_distance",
                                "fade_power", "angle"}
            if unknown:
                raise ValueError("light: unknown keys %s" % ", ".join(sorted(unknown)))
        _lib.lib().wisp_scene_set_lights(self, arr, len(lights))

    def add_volume(self, volume, name=None, optics=None):
        """Appends volume (a Volume this scene then owns: the Python object
        becomes a borrowed view that keeps the scene alive).  optics: a dict
        with the scene file's keys: absorption, scattering, emission (each a
        number or [r, g, b]), extinction, phase (a name or {"type": name,
        params...}), self_shadow (bool) and shadow ("density", "bounds",
        "none")."""
        from .phases import _index, _values
        o = _lib.OpticsDesc_t()
        _lib.lib().wisp_optics_desc_default(ctypes.byref(o))
        optics = dict(optics or {})
        for k in ("absorption", "scattering", "emission"):
            if k in optics:
                v = optics.pop(k)
                v = [v, v, v] if isinstance(v, (int, float)) else v
                setattr(o, k, _lib.D3(*[float(x) for x in v]))
        if "extinction" in optics:
            o.extinction = float(optics.pop("extinction"))
        if "phase" in optics:
            ph = optics.pop("phase")
            ph = {"type": ph} if isinstance(ph, str) else dict(ph)
            i, row = _index(ph.pop("type"))
            o.phase = i
            for j, v in enumerate(_values(row, ph)):
                o.phase_params[j] = v
        if "self_shadow" in optics:
            o.self_shadow = 1 if optics.pop("self_shadow") else 0
        if "shadow" in optics:
            o.shadow = {"density": 0, "bounds": 1, "none": 2}[optics.pop("shadow")]
        if optics:
            raise ValueError("optics: unknown keys %s" % ", ".join(sorted(optics)))
        _lib.lib().wisp_scene_add_volume(self, _lib.cstr(name), volume, ctypes.byref(o))
        volume._give_to(self)

    def set_background(self, color, ambient=(0.1, 0.1, 0.1)):
        _lib.lib().wisp_scene_set_background(self, _lib.D3(*[float(x) for x in color]),
                                             _lib.D3(*[float(x) for x in ambient]))

    def set_image(self, width, height, spp=1):
        _lib.lib().wisp_scene_set_image(self, int(width), int(height), int(spp))

    def set_integrator(self, integrator):
        names = {"exact": 0, "pov37": 1, "path": 2}
        i = names[integrator] if isinstance(integrator, str) else int(integrator)
        _lib.lib().wisp_scene_set_integrator(self, i)

    def commit(self):
        """Ends the building: the scene may now be rendered and exported,
        and no longer changed."""
        _lib.lib().wisp_scene_commit(self)
        return self

    @classmethod
    def load(cls, path, context=None):
        ctx = context or default_context()
        p = _lib.SCENE_P()
        _lib.lib().wisp_scene_load(ctx, _lib.cstr(os.fspath(path)), ctypes.byref(p))
        return cls(context=ctx, _ptr=p)

    def __len__(self):
        return _lib.lib().wisp_scene_volume_count(self)

    def volume_name(self, i):
        return _lib.pystr(_lib.lib().wisp_scene_volume_name(self, int(i)))

    @property
    def volume_names(self):
        return [self.volume_name(i) for i in range(len(self))]

    def find(self, name):
        """Index of the volume called name (WispError if none)."""
        i = ctypes.c_size_t()
        _lib.lib().wisp_scene_find_volume(self, _lib.cstr(name), ctypes.byref(i))
        return i.value

    def volume(self, key):
        """A scene's volume by index or name: a borrowed Volume that keeps
        the scene alive and is never destroyed on its own."""
        i = self.find(key) if isinstance(key, str) else int(key)
        if not 0 <= i < len(self):
            raise IndexError("scene has %d volumes, not %d" % (len(self), i))
        p = _lib.lib().wisp_scene_volume(self, i)
        return Volume(None, _borrowed=(p, self._context, self))

    @property
    def image_size(self):
        w, h = ctypes.c_size_t(), ctypes.c_size_t()
        _lib.lib().wisp_scene_image_size(self, ctypes.byref(w), ctypes.byref(h))
        return w.value, h.value

    @property
    def image_view(self):
        """(exposure EV, view name) the scene's "image" asks PNG output for."""
        e, v = ctypes.c_double(), ctypes.c_int()
        _lib.lib().wisp_scene_image_view(self, ctypes.byref(e), ctypes.byref(v))
        return e.value, {0: "standard", 1: "filmic", 2: "linear"}[v.value]
