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


# The names of a scene file's choices, in the order of their C values.
_INTEGRATORS = ("exact", "pov37", "path")
_SHADOWS = ("rays", "none", "table")
_VIEWS = ("standard", "filmic")
_FORMS = ("periodic", "peachey")
_SOLIDS = ("plane", "sphere", "box", "cylinder", "disc")
_SOLID_KEYS = {"plane": ("normal", "offset"), "sphere": ("center", "radius"),
               "box": ("min", "max"), "cylinder": ("base", "cap", "radius"),
               "disc": ("center", "normal", "radius")}
_VECTORS = ("normal", "center", "min", "max", "base", "cap")
_EMISSION_MODES = ("blackbody", "color")
_EMISSION_KEYS = {"blackbody": ("temperature", "intensity", "tint"),
                  "color": ("color", "strength")}


def _choice(what, value, names):
    """A choice's C value from its name (or the value itself, an int)."""
    if isinstance(value, str):
        if value not in names:
            raise ValueError("%s %r is not one of %s" % (what, value, ", ".join(names)))
        return names.index(value)
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError("%s %r is not one of %s" % (what, value, ", ".join(names)))
    return value


def _color(c):
    """A colour as the scene file writes it: one number (grey) or [r, g, b]."""
    c = [c, c, c] if isinstance(c, (int, float)) else c
    return _lib.D3(*[float(x) for x in c])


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

    def set_volume_emission(self, name, volume, grid=None, mode="blackbody", **keys):
        """Gives the grid volume called name an emission grid, a scene
        file's "emission_grid" (fire): volume, a "grid" model Volume with
        its bounds in that volume's own frame (this scene then owns it, as
        add_volume's), placed by the scene as the volume is; grid, the
        grid's name in its .vdb (for messages and the POV-Ray export); mode
        "blackbody" with temperature (kelvin per unit of the grid),
        intensity and tint, or "color" with color and strength (each colour
        a number or [r, g, b]); keys not given take Principled Volume's
        defaults."""
        e = _lib.EmissionDesc_t()
        _lib.lib().wisp_emission_desc_default(ctypes.byref(e))
        e.mode = _choice("emission mode", mode, _EMISSION_MODES)
        own = _EMISSION_KEYS[_EMISSION_MODES[e.mode]]
        for k, v in keys.items():
            if k not in own:
                raise ValueError("emission: %r is not a key of the %s mode (its keys: %s)"
                                 % (k, _EMISSION_MODES[e.mode], ", ".join(own)))
            setattr(e, k, _color(v) if k in ("tint", "color") else float(v))
        name_b = None if grid is None else grid.encode("utf-8")
        e.grid = name_b
        _lib.lib().wisp_scene_set_volume_emission(self, _lib.cstr(name), volume, ctypes.byref(e))
        volume._give_to(self)

    def set_background(self, color, ambient=(0.1, 0.1, 0.1)):
        """The background colour (below the horizon when there is a sky;
        the sky stays) and the ambient light: each a number (grey) or
        [r, g, b], as a scene file writes them."""
        _lib.lib().wisp_scene_set_background(self, _color(color), _color(ambient))

    def set_image(self, width, height, spp=1):
        if int(width) < 0 or int(height) < 0:
            raise ValueError(f"set_image: {width} x {height} pixels: a size is not negative")
        _lib.lib().wisp_scene_set_image(self, int(width), int(height), int(spp))

    def set_integrator(self, integrator):
        _lib.lib().wisp_scene_set_integrator(self, _choice("integrator", integrator, _INTEGRATORS))

    def set_view(self, exposure=0.0, view="standard"):
        """The PNG output's exposure (EV) and view ("standard" or
        "filmic"): a scene file's image.exposure and image.view."""
        v = _choice("view", view, _VIEWS)
        _lib.lib().wisp_scene_set_view(self, float(exposure), v)

    def set_march(self, **keys):
        """Replaces every march setting: the keys of a scene file's "march"
        (docs/scene-format.md), with its values ("auto" steps, "auto" or
        "off" cache, multiple_scattering true, false or {"res", "paths"},
        pov37 a dict); keys not given take their defaults."""
        d = _lib.MarchDesc_t()
        _lib.lib().wisp_march_desc_default(ctypes.byref(d))
        keys = dict(keys)
        if "integrator" in keys:
            d.integrator = _choice("integrator", keys.pop("integrator"), _INTEGRATORS)
        if "shadows" in keys:
            d.shadows = _choice("shadows", keys.pop("shadows"), _SHADOWS)
        for k in ("step", "shadow_step"):
            if k in keys:
                v = keys.pop(k)
                setattr(d, k, 0.0 if v == "auto" else float(v))
        if "cache" in keys:
            v = keys.pop("cache")
            d.cache = {"auto": 0, "off": -1}[v] if isinstance(v, str) else int(v)
        for k in ("jitter", "skip"):
            if k in keys:
                setattr(d, k, 1 if keys.pop(k) else 0)
        for k in ("table_res", "max_bounces", "seed"):
            if k in keys:
                setattr(d, k, int(keys.pop(k)))
        for k in ("termination", "noise_target"):
            if k in keys:
                setattr(d, k, float(keys.pop(k)))
        if "multiple_scattering" in keys:
            ms = keys.pop("multiple_scattering")
            if isinstance(ms, dict):
                ms = dict(ms)
                d.multiple_scattering_res = int(ms.pop("res", -1))
                if "paths" in ms:
                    d.multiple_scattering_paths = int(ms.pop("paths"))
                if ms:
                    raise ValueError("march.multiple_scattering: unknown keys %s"
                                     % ", ".join(sorted(ms)))
            else:
                d.multiple_scattering_res = -1 if ms else 0
        if "pov37" in keys:
            p = dict(keys.pop("pov37"))
            for k in ("intervals", "samples", "aa_level"):
                if k in p:
                    setattr(d.pov37, k, int(p.pop(k)))
            if "aa_threshold" in p:
                d.pov37.aa_threshold = float(p.pop("aa_threshold"))
            if "multiple_scattering" in p:
                d.pov37.multiple_scattering = 1 if p.pop("multiple_scattering") else 0
            if p:
                raise ValueError("march.pov37: unknown keys %s" % ", ".join(sorted(p)))
        if keys:
            raise ValueError("march: unknown keys %s" % ", ".join(sorted(keys)))
        _lib.lib().wisp_scene_set_march(self, ctypes.byref(d))

    def add_solid(self, type, material=None, **keys):
        """Appends a solid: the keys of a scene file's solid (type "plane"
        with normal, offset; "sphere" with center, radius; "box" with min,
        max; "cylinder" with base, cap, radius; "disc" with center, normal,
        radius) and its material dict (color: a number, [r, g, b] or
        {"texture": "checker", "color1", "color2", "size"}; ambient,
        diffuse, phong, phong_size)."""
        d = _lib.SolidDesc_t()
        _lib.lib().wisp_solid_desc_default(ctypes.byref(d))
        d.type = _choice("solid type", type, _SOLIDS)
        allowed = _SOLID_KEYS[_SOLIDS[d.type]]
        for k, v in keys.items():
            if k not in allowed:
                raise ValueError("a %s solid has no key %r (its keys: %s)"
                                 % (_SOLIDS[d.type], k, ", ".join(allowed)))
            setattr(d, k, _lib.D3(*[float(x) for x in v]) if k in _VECTORS else float(v))
        m = dict(material or {})
        if "color" in m:
            c = m.pop("color")
            if isinstance(c, dict):
                c = dict(c)
                _choice("color.texture", c.pop("texture", None), ("checker",))
                d.checker = 1
                for k in ("color1", "color2"):
                    if k in c:
                        setattr(d, k, _color(c.pop(k)))
                if "size" in c:
                    d.checker_size = float(c.pop("size"))
                if c:
                    raise ValueError("material.color: unknown keys %s" % ", ".join(sorted(c)))
            else:
                d.color = _color(c)
        for k in ("ambient", "diffuse", "phong", "phong_size"):
            if k in m:
                setattr(d, k, float(m.pop(k)))
        if m:
            raise ValueError("material: unknown keys %s" % ", ".join(sorted(m)))
        _lib.lib().wisp_scene_add_solid(self, ctypes.byref(d))

    def set_sky(self, desc=None, **keys):
        """The background's sky dome: the keys of a scene file's
        background.sky (texture "gardner", seed, coverage, sharpness,
        frequency, terms, sky, cloud, form "periodic" or "peachey", and
        scale), as a dict desc or as keywords; neither: no sky (the plain
        background colour)."""
        keys = dict(desc or {}, **keys)
        if not keys:
            _lib.lib().wisp_scene_set_sky(self, None)
            return
        g = _lib.GardnerDesc_t()
        _lib.lib().wisp_gardner_desc_default(ctypes.byref(g))
        _choice("sky.texture", keys.pop("texture", "gardner"), ("gardner",))
        if "form" in keys:
            g.form = _choice("sky.form", keys.pop("form"), _FORMS)
        for k in ("seed", "terms"):
            if k in keys:
                setattr(g, k, int(keys.pop(k)))
        for k in ("coverage", "sharpness", "frequency"):
            if k in keys:
                setattr(g, k, float(keys.pop(k)))
        for k in ("sky", "cloud"):
            if k in keys:
                setattr(g, k, (ctypes.c_float * 3)(*_color(keys.pop(k))))
        scale = keys.pop("scale", None)
        if keys:
            raise ValueError("sky: unknown keys %s" % ", ".join(sorted(keys)))
        _lib.lib().wisp_scene_set_sky(self, ctypes.byref(g))
        if scale is not None:
            _lib.lib().wisp_scene_set_sky_scale(self, float(scale))

    def set_sky_light(self, on):
        """Whether the background lights the volumes (a scene file's
        sky_light)."""
        _lib.lib().wisp_scene_set_sky_light(self, 1 if on else 0)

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
