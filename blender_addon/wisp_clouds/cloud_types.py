"""Cloud types in Blender: Add > Volume > wisp Cloud gets a submenu of the
library's cloud types (wisp.cloud_types(), docs/models.md "Generated cloud
types") and wisp Cloud Layer; a cloud made from a type keeps its type, seed
and scale in Object.wisp_gen, and the sub-panel "Cloud type" under the wisp
panel has the type drop-down, the seed with a Randomise button, and the
scale.  Changing any of them lays the cloud out again: the primitives come
from the library's generator (never retyped here), written into the
object's shape list as ellipsoids, with the bounds, the noise scale and the
base cut a scene file would give them."""

import random

import bpy
from bpy.props import EnumProperty, FloatProperty, IntProperty, PointerProperty, StringProperty
from bpy.types import PropertyGroup

from . import bake, binding
from .core import cloud_types as core

INT32_MAX = 2 ** 31 - 1


def _types():
    return core.types()


def _type_items(self, context):
    return [(t.name, t.name.replace("_", " ").capitalize(), t.help) for t in _types()] or \
        [("none", "None", "the library has no cloud types")]


def _regen_changed(self, context):
    ob = self.id_data
    if isinstance(ob, bpy.types.Object) and ob.type == "VOLUME" and self.type != "none":
        generate(ob)


class WISP_PG_cloud_gen(PropertyGroup):
    """The generator's settings of a cloud made from a type."""
    type: EnumProperty(name="Type", items=_type_items, update=_regen_changed,
                       description="cloud type: the layout of the macro shape")
    seed: IntProperty(name="Seed", default=1, min=0, max=INT32_MAX, update=_regen_changed,
                      description="another seed, another cloud of the same type")
    scale: FloatProperty(name="Scale", default=0.01, min=1e-4, soft_max=1.0, update=_regen_changed,
                         description="the type's real size times this (0.01: a 1200 m cumulus "
                                     "is 12 m in the scene)")
    generated: StringProperty(name="Generated", default="",
                              description="the type this object was last laid out as")


def generate(ob):
    """Lays ob out as its wisp_gen type, seed and scale (core.cloud_types);
    returns an error string or ""."""
    g = ob.wisp_gen
    lay = core.layout(g.type, g.seed, g.scale)
    if lay is None:
        return "unknown cloud type %r" % g.type
    p = ob.wisp
    bake.suspended = True
    try:
        p.shapes.clear()
        for center, radii in lay["shapes"]:
            s = p.shapes.add()
            s.type = "ellipsoid"
            s.center = center
            s.radii = radii
        grp = getattr(p, "params_cloud", None)
        if grp is not None:
            for k, v in lay["params"].items():
                setattr(grp, k, v)
        p.bounds_min, p.bounds_max = lay["bounds_min"], lay["bounds_max"]
        if grp is not None:  # from the bounds as stored (single precision)
            grp.base = core.base(tuple(p.bounds_min), tuple(p.bounds_max))
        g.generated = g.type
    finally:
        bake.suspended = False
    return bake.request(ob) or ""


class WISP_OT_add_cloud_type(bpy.types.Operator):
    """Add a wisp cloud of a type: its macro shape laid out by the library's
    generator from a seed, re-laid out when the type, seed or scale change"""
    bl_idname = "wisp.add_cloud_type"
    bl_label = "wisp Cloud of a type"
    bl_options = {"REGISTER", "UNDO"}

    type: StringProperty(name="Type", default="cumulus_mediocris")
    seed: IntProperty(name="Seed", default=1, min=0, max=INT32_MAX)

    def execute(self, context):
        from . import ops
        if not ops._need_library(self):
            return {"CANCELLED"}
        if not any(t.name == self.type for t in _types()):
            self.report({"ERROR"}, "wisp: unknown cloud type %r" % self.type)
            return {"CANCELLED"}
        try:
            ob = ops._new_volume_object(context, "wisp " + self.type.replace("_", " "), "cloud")
            bake.suspended = True
            try:
                ob.wisp_gen.type = self.type
                ob.wisp_gen.seed = self.seed
            finally:
                bake.suspended = False
            err = generate(ob)
            if err:
                self.report({"ERROR"}, "wisp: " + err)
                return {"CANCELLED"}
            return ops._add_finish(self, context, ob)
        except ops._errors() as e:
            self.report({"ERROR"}, "wisp: %s" % e)
            return {"CANCELLED"}


class WISP_OT_randomise_seed(bpy.types.Operator):
    """Give this cloud a new random seed: another cloud of the same type"""
    bl_idname = "wisp.randomise_seed"
    bl_label = "Randomise seed"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        ob = context.object
        return ob is not None and ob.type == "VOLUME" and ob.wisp.enabled and \
            ob.wisp_gen.generated != ""

    def execute(self, context):
        ob = context.object
        old = ob.wisp_gen.seed
        new = old
        while new == old:
            new = random.randint(0, INT32_MAX)
        ob.wisp_gen.seed = new  # lays the cloud out again (update)
        return {"FINISHED"}


class WISP_OT_add_cloud_layer(bpy.types.Operator):
    """Add a wisp cloud layer: a sky of clouds over 10 km x 10 km between
    1500 and 4000 m (the cloud_layer model: coverage, type, wind)"""
    bl_idname = "wisp.add_cloud_layer"
    bl_label = "wisp Cloud Layer"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        from . import ops
        if not ops._need_library(self):
            return {"CANCELLED"}
        try:
            ob = ops._new_volume_object(context, "wisp Cloud Layer", "cloud_layer")
            p = ob.wisp
            bake.suspended = True
            try:
                grp = getattr(p, "params_cloud_layer", None)
                base, top = (grp.base, grp.top) if grp is not None else (1500.0, 4000.0)
                p.bounds_min, p.bounds_max = (-5000.0, -5000.0, base), (5000.0, 5000.0, top)
            finally:
                bake.suspended = False
            return ops._add_finish(self, context, ob)
        except ops._errors() as e:
            self.report({"ERROR"}, "wisp: %s" % e)
            return {"CANCELLED"}


class VIEW3D_MT_wisp_cloud(bpy.types.Menu):
    """wisp Cloud: the default heap, or a cloud of a type"""
    bl_idname = "VIEW3D_MT_wisp_cloud"
    bl_label = "wisp Cloud"

    def draw(self, context):
        layout = self.layout
        layout.operator("wisp.add_cloud", text="Cumulus heap (default)", icon="OUTLINER_OB_VOLUME")
        layout.separator()
        for t in _types():
            op = layout.operator("wisp.add_cloud_type", text=t.name.replace("_", " ").capitalize(),
                                 icon="OUTLINER_OB_VOLUME")
            op.type = t.name


class WISP_PT_cloud_type(bpy.types.Panel):
    bl_label = "Cloud type"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "data"
    bl_parent_id = "WISP_PT_volume"

    @classmethod
    def poll(cls, context):
        ob = context.object
        return ob is not None and ob.type == "VOLUME" and ob.wisp.enabled and \
            ob.wisp.model == "cloud" and binding.available()

    def draw(self, context):
        layout = self.layout
        g = context.object.wisp_gen
        layout.prop(g, "type")
        row = layout.row(align=True)
        row.prop(g, "seed")
        row.operator("wisp.randomise_seed", text="", icon="FILE_REFRESH")
        layout.prop(g, "scale")
        if g.generated == "":
            layout.label(text="Pick a type to replace the shape list by a generated cloud.")


def menu_add(self, context):
    """Add > Volume: the cloud submenu and the layer (the steam stays in
    panel.menu_add)."""
    self.layout.menu("VIEW3D_MT_wisp_cloud", text="wisp Cloud", icon="OUTLINER_OB_VOLUME")
    self.layout.operator("wisp.add_cloud_layer", text="wisp Cloud Layer", icon="OUTLINER_OB_VOLUME")


classes = (WISP_PG_cloud_gen, WISP_OT_add_cloud_type, WISP_OT_randomise_seed,
           WISP_OT_add_cloud_layer, VIEW3D_MT_wisp_cloud, WISP_PT_cloud_type)


def register():
    bpy.types.Object.wisp_gen = PointerProperty(type=WISP_PG_cloud_gen)


def unregister():
    del bpy.types.Object.wisp_gen
