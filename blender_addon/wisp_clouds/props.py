"""Property groups: Object.wisp and Scene.wisp_settings.

The model parameters, and the phase functions with their parameters, are
built FROM the library's tables at register time (name, default, min, max,
help as tooltip): nothing here retypes a default.  Blender's IntProperty
is 32-bit, so an int parameter's range is clamped to what it can hold
(seeds above 2^31-1 are unreachable from the panel, not wrong).  Every property is animatable; `update=`
callbacks fire on direct edits only (BLENDER.md), the frame_change_post
handler covers keyframed values."""

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty,
                       FloatVectorProperty, IntProperty, PointerProperty, StringProperty)
from bpy.types import PropertyGroup

from . import binding

INT32_MAX = 2 ** 31 - 1
# Models an artist picks in the panel (the "grid" model needs data, not knobs).
PANEL_MODELS = ("cloud", "gas", "uniform", "cloud_layer")


# What an edit sets going, filled in by the package's register() (bake.request
# for what changes the grid, material.setup for the optics), so that the
# property groups import neither: the modules that act on an edit import
# this one, never the other way round.
on_grid_change = None
on_optics_change = None


def _changed(self, context):
    ob = self.id_data
    if isinstance(ob, bpy.types.Object) and on_grid_change is not None:
        on_grid_change(ob)


def _optics_changed(self, context):
    """Optics do not change the grid, only the material."""
    ob = self.id_data
    if isinstance(ob, bpy.types.Object) and ob.type == "VOLUME" and ob.wisp.enabled and \
            on_optics_change is not None:
        on_optics_change(ob)


def _label(name):
    return name.replace("_", " ").capitalize()


def _table_property(p):
    desc = p.help + (" [%s]" % p.unit if p.unit else "")
    if p.type == "bool":
        return BoolProperty(name=_label(p.name), description=desc, default=bool(p.default),
                            update=_changed)
    if p.type == "enum":
        # A menu of the row's names; the items' numbers are the values, so
        # the stored integer is the parameter's.
        items = [(c, c, "", i) for i, c in enumerate(p.choices)]
        return EnumProperty(name=_label(p.name), description=desc, items=items,
                            default=p.choices[int(p.default)], update=_changed)
    if p.type == "int":
        lo = int(max(p.min, -INT32_MAX - 1))
        hi = int(min(p.max, INT32_MAX))
        return IntProperty(name=_label(p.name), description=desc, default=int(p.default),
                           min=lo, max=hi, update=_changed)
    soft_max = p.max if p.max < 1e5 else max(10.0, p.default * 10.0)
    return FloatProperty(name=_label(p.name), description=desc, default=p.default, min=p.min,
                         max=p.max, soft_min=p.min, soft_max=soft_max, update=_changed)


def model_group_name(model):
    return "params_" + model


_model_classes = []


def _build_model_classes():
    """One PropertyGroup class per model, annotations from its table."""
    _model_classes.clear()
    if not binding.available():
        return
    for model in binding.wisp.models():
        if model.name not in PANEL_MODELS:
            continue
        ann = {p.name: _table_property(p) for p in model.params}
        cls = type("WISP_PG_params_%s" % model.name, (PropertyGroup,),
                   {"__annotations__": ann, "__doc__": model.help})
        cls.wisp_model = model.name
        cls.wisp_params = tuple(p.name for p in model.params)
        _model_classes.append(cls)


_shape_kinds = []


def shape_kinds():
    """The library's primitive table (wisp.primitive_kinds(), read once),
    [] without the library."""
    if not _shape_kinds and binding.available():
        _shape_kinds.extend(binding.wisp.primitive_kinds())
    return _shape_kinds


def shape_kind(name):
    """The row of primitive kind name, or None."""
    for k in shape_kinds():
        if k.name == name:
            return k
    return None


def shape_fields(kind):
    """The WISP_PG_shape properties that edit kind's keys, in the row's
    order: a key is the property of its name, except that a box's corners
    (min, max) are edited as a centre and half extents, which an object's
    transform moves and scales as it does every other kind's."""
    out = []
    for key in kind.keys if kind else ():
        names = ("center", "radii") if key.name in ("min", "max") else (key.name,)
        out += [n for n in names if n not in out]
    return out


class WISP_PG_shape(PropertyGroup):
    """One macro-shape primitive in the object's local space (metres); one
    property per field of wisp_primitive.  type: an EnumProperty added at
    register time from the library's primitive table."""
    center: FloatVectorProperty(name="Centre", size=3, subtype="TRANSLATION", update=_changed)
    radius: FloatProperty(name="Radius", default=1.0, min=1e-4, soft_max=20, unit="LENGTH",
                          update=_changed)
    radii: FloatVectorProperty(name="Radii", size=3, default=(1.0, 1.0, 0.6), min=1e-4,
                               subtype="XYZ", unit="LENGTH", update=_changed)
    strength: FloatProperty(name="Strength", default=1.0, min=0.0, soft_max=4, update=_changed)
    rounding: FloatProperty(name="Rounding", default=0.0, min=0.0, unit="LENGTH",
                            update=_changed)


def phase_group_name(phase):
    return "phase_" + phase


_phase_classes = []


def _phase_bound(index, values, name, value, inward):
    """value if the library accepts it for parameter name, else value moved
    inward by 1e-3 of the range: an open bound (g's -1 and 1) is itself
    outside the range (wisp.h), and the table says so only by refusing it."""
    w = binding.wisp
    try:
        w.phase_eval(w.phases()[index].name, 0.0, dict(values, **{name: value}))
        return value
    except w.WispError:
        return value + inward


def _build_phase_classes():
    """One PropertyGroup class per phase function, from the library's phase
    table (name, default, range, help): the panel's phase menu and fields."""
    _phase_classes.clear()
    if not binding.available():
        return
    for i, ph in enumerate(binding.wisp.phases()):
        defaults = {p.name: p.default for p in ph.params}
        ann = {}
        for p in ph.params:
            span = 1e-3 * (p.max - p.min)
            lo = _phase_bound(i, defaults, p.name, p.min, span)
            hi = _phase_bound(i, defaults, p.name, p.max, -span)
            desc = p.help + (" [%s]" % p.unit if p.unit else "")
            ann[p.name] = FloatProperty(name=_label(p.name), description=desc, default=p.default,
                                        min=lo, max=hi, update=_optics_changed)
        cls = type("WISP_PG_phase_%s" % ph.name, (PropertyGroup,),
                   {"__annotations__": ann, "__doc__": ph.help})
        cls.wisp_phase = ph.name
        cls.wisp_title = ph.title
        cls.wisp_params = tuple(p.name for p in ph.params)
        _phase_classes.append(cls)


class WISP_PG_object(PropertyGroup):
    """Object.wisp: what makes a Volume object a wisp volume."""
    enabled: BoolProperty(name="wisp volume", default=False)
    # model: an EnumProperty added at register time from the library's models.
    bounds_min: FloatVectorProperty(name="Bounds min", size=3, default=(-2.0, -2.0, -1.0),
                                    subtype="TRANSLATION", update=_changed,
                                    description="local-space corner of the density's box")
    bounds_max: FloatVectorProperty(name="Bounds max", size=3, default=(2.0, 2.0, 1.5),
                                    subtype="TRANSLATION", update=_changed)
    bounds_shape: EnumProperty(name="Bounds shape", items=[("box", "Box", ""),
                                                           ("sphere", "Sphere", "")],
                               default="box", update=_changed)
    shapes: CollectionProperty(type=WISP_PG_shape)
    active_shape: IntProperty(name="Active shape", default=0, min=0)
    use_child_empties: BoolProperty(
        name="Child empties as shapes", default=False, update=_changed,
        description="also use child empties as blobs: position, and scale times display size "
                    "as radii")
    # Optics (ARCHITECTURE.md): sigma_t = d (A + S), sigma_s = d S, epsilon = d E.
    # absorption and scattering (the scale): FloatProperties added at
    # register time with the library's artist defaults (wisp.optics()).
    scattering_color: FloatVectorProperty(name="Scattering", size=3, subtype="COLOR",
                                          default=(1.0, 1.0, 1.0), min=0.0, soft_max=1.0,
                                          update=_optics_changed)
    emission_color: FloatVectorProperty(name="Emission", size=3, subtype="COLOR",
                                        default=(1.0, 0.6, 0.3), min=0.0, soft_max=1.0,
                                        update=_optics_changed)
    emission: FloatProperty(name="Emission strength", default=0.0, min=0.0, soft_max=10.0,
                            update=_optics_changed, description="E = colour x strength, per unit density")
    # phase: an EnumProperty and one PointerProperty per phase (its
    # parameters) added at register time from the library's phase table.
    time: FloatProperty(name="Time", default=0.0, update=_changed, unit="TIME_ABSOLUTE",
                        description="wisp time in seconds passed to the density (keyframe it)")
    use_scene_time: BoolProperty(name="Follow scene time", default=False, update=_changed,
                                 description="time = wisp time + frame / fps")
    preview_res: IntProperty(name="Preview resolution", default=64, min=4, max=512,
                             update=_changed,
                             description="voxels along the longest side for the live preview")
    final_res: IntProperty(name="Final resolution", default=128, min=4, max=2048,
                           description="voxels along the longest side for Bake sequence and "
                                       "export")
    live_preview: BoolProperty(name="Live preview", default=True, update=_changed)
    # Status, written by the add-on (not meant to be edited).
    bake_ms: FloatProperty(name="Last bake (ms)", default=0.0, options={"SKIP_SAVE"})
    bake_error: StringProperty(name="Last error", default="", options={"SKIP_SAVE"})
    use_sequence: BoolProperty(name="Play baked sequence", default=False,
                               description="the Volume plays the baked .vdb sequence; the "
                                           "live preview is off until this is unticked",
                               update=_changed)


LIGHT_MODES = [
    ("single", "Single scattering (thesis)",
     "the exact integrator, single scattering only: the thesis's renderer"),
    ("multiple", "Multiple scattering (fast)",
     "the exact integrator with its multiple-scattering light grid (within a few per cent "
     "of the path tracer on clouds)"),
    ("path", "Path traced (reference)",
     "wisp's unbiased volumetric path tracer, the reference Cycles agrees with; bounces from "
     "Cycles' Volume bounces"),
]


class WISP_PG_scene(PropertyGroup):
    """Scene.wisp_settings."""
    cache_dir: StringProperty(name="Cache folder", subtype="DIR_PATH", default="",
                              description="where .vdb files go (empty: beside the .blend in "
                                          "wisp_cache/, or the temporary folder if unsaved)")
    preview_light: EnumProperty(name="Light", items=LIGHT_MODES, default="multiple",
                                description="how Render preview (wisp) computes the light")
    preview_samples: IntProperty(name="Path samples", default=64, min=1, max=65536,
                                 description="samples per pixel of the path-traced preview")
    preview_seed: IntProperty(name="Seed", default=0, min=0,
                              description="random seed of the path-traced preview")


_static = (WISP_PG_shape, WISP_PG_object, WISP_PG_scene)


def register():
    _build_model_classes()
    for cls in _model_classes:
        bpy.utils.register_class(cls)
        WISP_PG_object.__annotations__[model_group_name(cls.wisp_model)] = PointerProperty(
            type=cls)
    names = [c.wisp_model for c in _model_classes] or ["cloud"]
    helps = {c.wisp_model: (c.__doc__ or "") for c in _model_classes}
    WISP_PG_object.__annotations__["model"] = EnumProperty(
        name="Model", items=[(n, n.capitalize(), helps.get(n, "")) for n in names],
        default="cloud" if "cloud" in names else names[0], update=_changed)
    _build_phase_classes()
    for cls in _phase_classes:
        bpy.utils.register_class(cls)
        WISP_PG_object.__annotations__[phase_group_name(cls.wisp_phase)] = PointerProperty(
            type=cls)
    phases = [(c.wisp_phase, c.wisp_title, c.__doc__ or "") for c in _phase_classes] or \
        [("isotropic", "Isotropic", "")]
    names = [p[0] for p in phases]
    artist = binding.wisp.default_phase(artist=True) if binding.available() else names[0]
    WISP_PG_object.__annotations__["phase"] = EnumProperty(
        name="Phase", items=phases, default=artist if artist in names else names[0],
        update=_optics_changed)
    # The optics' starting values: the library's artist defaults.
    # Without the library nothing renders: 0 then.
    rows = {o.name: o.artist_default for o in binding.wisp.optics()} if binding.available() else {}
    WISP_PG_object.__annotations__["absorption"] = FloatProperty(
        name="Absorption", default=rows.get("absorption", 0.0), min=0.0, soft_max=5.0,
        update=_optics_changed, description="A, per unit density")
    WISP_PG_object.__annotations__["scattering"] = FloatProperty(
        name="Scattering scale", default=rows.get("scattering", 0.0), min=0.0, soft_max=10.0,
        update=_optics_changed, description="S = colour x scale, per unit density")
    kinds = [(k.name, k.title, k.help) for k in shape_kinds()] or [("blob", "Blob", "")]
    WISP_PG_shape.__annotations__["type"] = EnumProperty(
        name="Type", items=kinds, default="blob" if any(k[0] == "blob" for k in kinds) else kinds[0][0],
        update=_changed)
    for cls in _static:
        bpy.utils.register_class(cls)
    bpy.types.Object.wisp = PointerProperty(type=WISP_PG_object)
    bpy.types.Scene.wisp_settings = PointerProperty(type=WISP_PG_scene)


def unregister():
    del bpy.types.Scene.wisp_settings
    del bpy.types.Object.wisp
    for cls in reversed(_static):
        bpy.utils.unregister_class(cls)
    for cls in reversed(_model_classes):
        WISP_PG_object.__annotations__.pop(model_group_name(cls.wisp_model), None)
        bpy.utils.unregister_class(cls)
    WISP_PG_object.__annotations__.pop("model", None)
    WISP_PG_shape.__annotations__.pop("type", None)
    _model_classes.clear()
    for cls in reversed(_phase_classes):
        WISP_PG_object.__annotations__.pop(phase_group_name(cls.wisp_phase), None)
        bpy.utils.unregister_class(cls)
    WISP_PG_object.__annotations__.pop("phase", None)
    _phase_classes.clear()


def migrate(props):
    """Carries settings of files saved by older versions of the add-on into
    today's properties: such files hold HG's g as Object.wisp.g, which no
    registered property reads any more (the value stays in the file as an ID
    property of the group); today it is Object.wisp.phase_hg.g.  True if
    anything moved."""
    old = props.get("g")
    group = getattr(props, phase_group_name("hg"), None)
    if old is None or group is None or not hasattr(group, "g"):
        return False
    group.g = float(old)
    del props["g"]
    return True


def phase_params(props):
    """{name: value} of props.phase's parameters (its table-built group)."""
    group = getattr(props, phase_group_name(props.phase), None)
    if group is None:
        return {}
    return {name: float(getattr(group, name)) for name in type(group).wisp_params}


def model_params(props):
    """The PropertyGroup holding props.model's parameters, or None."""
    return getattr(props, model_group_name(props.model), None)
