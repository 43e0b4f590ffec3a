"""Any Volume the user brought: a Volume object reading the user's own .vdb
(or .vdb sequence), or a Mantaflow smoke and fire domain (its OpenVDB
cache, <cache>/data/fluid_data_####.vdb).  Object.wisp_grid holds what wisp
needs to render it (the grid, the density scale, the emission grid and its
blackbody or colour settings); the optics are Object.wisp's (absorption,
scattering, phase), as for wisp's own volumes.  Such an object enters the
preview render and the POV-Ray export as a grid volume reading the user's
file of the current frame in place (a frame range exports one .pov per
frame, each reading that frame's file).

wisp never repoints, overwrites or deletes a file it did not write: these
objects are never baked, and owns_file() tells bake.py whether a Volume's
file is wisp's own before it points the Volume anywhere else.

Placement: Blender draws a Volume object's voxel (i, j, k) over
compat.vdb_voxel_offset() voxels off OpenVDB's box (the object's own
.vdb), and a Mantaflow domain's cell i over p0 + [i, i + 1] h in the
domain's scaled frame (metres from its lowest corner p0, the object's
scale applied; the cache's transform puts voxel centres at i h); the
volume's bounds move to match, in object space,
then the object's matrix applies: its location and scale on the bounds,
or, when it rotates or shears, as the volume's "transform" matrix (world =
M local, as Blender places the object's data)."""

import os

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, FloatVectorProperty, StringProperty
from bpy.types import PropertyGroup

from . import binding, cache, compat, material, spec
from .core import volumes


class WISP_PG_grid(PropertyGroup):
    """wisp's settings for a Volume the user brought (an imported .vdb or a
    Mantaflow domain)."""
    enabled: BoolProperty(name="Render with wisp", default=False,
                          description="include this object in wisp's Render preview and "
                                      "POV-Ray export, reading its own files in place")
    grid: StringProperty(name="Grid", default="density",
                         description="the float grid of the .vdb that is the density")
    density: FloatProperty(name="Density", default=1.0, min=0.0, soft_max=100.0,
                           description="extinction per metre for a grid value of 1 (Principled "
                                       "Volume's Density)")
    emission_grid: StringProperty(name="Emission grid", default="",
                                  description="a second float grid that emits (Mantaflow: flame); "
                                              "empty: none")
    emission_mode: EnumProperty(name="Emission", items=[
        ("blackbody", "Blackbody", "the grid read as a temperature, as Principled Volume's "
                                   "Temperature Attribute"),
        ("color", "Colour", "a colour times the grid")], default="blackbody")
    temperature: FloatProperty(name="Temperature", default=1000.0, min=1.0, soft_max=10000.0,
                               description="kelvin for a grid value of 1 (Principled Volume's "
                                           "Temperature)")
    intensity: FloatProperty(name="Blackbody intensity", default=1.0, min=0.0, max=1.0)
    tint: FloatVectorProperty(name="Blackbody tint", size=3, subtype="COLOR", min=0.0,
                              default=(1.0, 1.0, 1.0))
    emission_color: FloatVectorProperty(name="Emission colour", size=3, subtype="COLOR",
                                        min=0.0, default=(1.0, 0.45, 0.1))
    strength: FloatProperty(name="Emission strength", default=1.0, min=0.0, soft_max=100.0)


def fluid_domain(ob):
    """ob's Mantaflow gas domain settings, or None."""
    if ob is None or ob.type != "MESH":
        return None
    for m in ob.modifiers:
        if m.type == "FLUID" and m.fluid_type == "DOMAIN" and m.domain_settings.domain_type == "GAS":
            return m.domain_settings
    return None


def candidate(ob):
    """Whether ob is a Volume the user brought: a Volume object that is not
    one of wisp's own, or a Mantaflow gas domain."""
    if ob is None:
        return False
    if ob.type == "VOLUME":
        return not (getattr(ob, "wisp", None) is not None and ob.wisp.enabled)
    return fluid_domain(ob) is not None


def objects(scene):
    return [ob for ob in scene.objects
            if candidate(ob) and ob.wisp_grid.enabled and not ob.hide_render]


def frame_file(ob, scene):
    """The .vdb ob shows at the scene's current frame (absolute)."""
    ds = fluid_domain(ob)
    if ds is not None:
        if ds.cache_data_format != "OPENVDB":
            raise RuntimeError("%s: the domain's cache is %s; wisp reads OpenVDB caches (Cache > "
                               "Data File Format)" % (ob.name, ds.cache_data_format))
        f = min(max(scene.frame_current, ds.cache_frame_start), ds.cache_frame_end)
        return os.path.join(bpy.path.abspath(ds.cache_directory), "data", "fluid_data_%04d.vdb" % f)
    vol = ob.data
    path = ""
    grids = getattr(vol, "grids", None)
    if grids is not None and getattr(grids, "frame_filepath", ""):
        path = grids.frame_filepath
    return bpy.path.abspath(path or vol.filepath)


def sequence_pattern(path):
    """A frame file's sequence pattern: the last run of digits in its name
    as '#' (fluid_data_0007.vdb -> fluid_data_####.vdb), or path."""
    d, name = os.path.split(path)
    j = len(name)
    while j > 0 and not name[j - 1].isdigit():
        j -= 1
    i = j
    while i > 0 and name[i - 1].isdigit():
        i -= 1
    if i == j:
        return path
    return os.path.join(d, name[:i] + "#" * (j - i) + name[j:])


def owns_file(vol, scene):
    """Whether Volume datablock vol reads nothing or a file wisp wrote (in
    wisp's cache folder, or the last file wisp pointed it at): the only
    Volumes wisp may repoint."""
    if not vol.filepath:
        return True
    path = os.path.realpath(bpy.path.abspath(vol.filepath))
    if vol.get("wisp_file") and os.path.realpath(vol["wisp_file"]) == path:
        return True
    root = os.path.realpath(cache.cache_dir(scene))
    return path.startswith(root + os.sep)


def volume_dict(ob, scene):
    """ob as a grid volume description in world space reading its file of
    this frame in place (core.volumes.grid_volume), or None when its grid
    has no active voxels this frame."""
    p = ob.wisp_grid
    fluid = None
    if fluid_domain(ob) is not None:
        p0 = [min(v[a] for v in ob.bound_box) for a in range(3)]
        fluid = (p0, tuple(ob.matrix_world.to_scale()))
    emission = volumes.emission_grid(p.emission_grid, p.emission_mode, p.temperature,
                                     p.intensity, tuple(p.tint), tuple(p.emission_color),
                                     p.strength)
    return volumes.grid_volume(ob.name, frame_file(ob, scene), p.grid, p.density,
                               spec.optics_of(ob.wisp), spec.matrix_rows(ob.matrix_world),
                               compat.vdb_voxel_offset(), fluid, emission,
                               scene.frame_current)


def volume_dicts(scene):
    out = []
    for ob in objects(scene):
        d = volume_dict(ob, scene)
        if d is not None:
            out.append(d)
    return out


_MAT_NODE = "wisp grid Principled Volume"


def setup_material(ob):
    """Gives ob a Principled Volume that renders in Cycles what wisp
    renders: the density grid as Density Attribute times the density, and
    the emission grid as Temperature Attribute with the blackbody settings
    (or, in colour mode, an Attribute node into Emission Strength).  Makes
    a new material ("wisp <name>") rather than editing the user's."""
    p = ob.wisp_grid
    name = "wisp " + ob.name
    mat = bpy.data.materials.get(name) or bpy.data.materials.new(name)
    mat["wisp"] = True
    mats = ob.data.materials
    if mats:
        mats[0] = mat
    else:
        mats.append(mat)
    mat.use_nodes = True
    nt = mat.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    out.location = (300, 0)
    pv = nt.nodes.new("ShaderNodeVolumePrincipled")
    pv.name = _MAT_NODE
    nt.links.new(pv.outputs["Volume"], out.inputs["Volume"])
    k, C, Ca, _e, _ecol, g = material.coefficients(ob.wisp)
    pv.inputs["Density"].default_value = k * p.density
    pv.inputs["Density Attribute"].default_value = p.grid
    pv.inputs["Color"].default_value = (*C, 1.0)
    pv.inputs["Absorption Color"].default_value = (*Ca, 1.0)
    pv.inputs["Anisotropy"].default_value = g
    pv.inputs["Emission Strength"].default_value = 0.0
    pv.inputs["Blackbody Intensity"].default_value = 0.0
    if p.emission_grid and p.emission_mode == "blackbody":
        pv.inputs["Blackbody Intensity"].default_value = p.intensity
        pv.inputs["Temperature"].default_value = p.temperature
        pv.inputs["Temperature Attribute"].default_value = p.emission_grid
        pv.inputs["Blackbody Tint"].default_value = (*p.tint, 1.0)
    elif p.emission_grid:
        attr = nt.nodes.new("ShaderNodeAttribute")
        attr.attribute_name = p.emission_grid
        attr.location = (-500, -300)
        mul = nt.nodes.new("ShaderNodeMath")
        mul.operation = "MULTIPLY"
        mul.inputs[1].default_value = p.strength
        mul.location = (-250, -300)
        nt.links.new(attr.outputs["Fac"], mul.inputs[0])
        nt.links.new(mul.outputs["Value"], pv.inputs["Emission Strength"])
        pv.inputs["Emission Color"].default_value = (*p.emission_color, 1.0)
    return mat


class WISP_OT_grid_material(bpy.types.Operator):
    """Give this object a new Principled Volume material that renders its
    grids in Cycles as wisp renders them (the user's own material is kept
    in the file, unassigned)"""
    bl_idname = "wisp.grid_material"
    bl_label = "Match material"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return candidate(context.object) and context.object.wisp_grid.enabled

    def execute(self, context):
        setup_material(context.object)
        return {"FINISHED"}


class WISP_PT_grid(bpy.types.Panel):
    bl_label = "wisp (grid)"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "object"

    @classmethod
    def poll(cls, context):
        return candidate(context.object)

    def draw(self, context):
        layout = self.layout
        ob = context.object
        p = ob.wisp_grid
        layout.prop(p, "enabled")
        if not p.enabled:
            return
        try:
            path = frame_file(ob, context.scene)
            layout.label(text=os.path.basename(path), icon="FILE_VOLUME")
            if binding.available() and os.path.isfile(path):
                names = ", ".join(g["name"] for g in binding.wisp.vdb_grids(path)
                                  if g["value_type"] == "float")
                layout.label(text="float grids: " + names)
        except Exception as e:  # a missing cache: say so, do not fail drawing
            layout.label(text=str(e), icon="ERROR")
        layout.prop(p, "grid")
        layout.prop(p, "density")
        box = layout.box()
        box.prop(p, "emission_grid")
        if p.emission_grid:
            box.prop(p, "emission_mode")
            if p.emission_mode == "blackbody":
                box.prop(p, "temperature")
                box.prop(p, "intensity")
                box.prop(p, "tint")
            else:
                box.prop(p, "emission_color")
                box.prop(p, "strength")
        box = layout.box()
        box.label(text="Optics")
        box.prop(ob.wisp, "absorption")
        box.prop(ob.wisp, "scattering_color")
        box.prop(ob.wisp, "scattering")
        box.prop(ob.wisp, "phase")
        layout.operator("wisp.grid_material")
        layout.label(text="wisp reads these files in place and never changes them.")


classes = [WISP_PG_grid, WISP_OT_grid_material, WISP_PT_grid]


def register():
    for cls in classes:
        bpy.utils.register_class(cls)
    bpy.types.Object.wisp_grid = bpy.props.PointerProperty(type=WISP_PG_grid)


def unregister():
    del bpy.types.Object.wisp_grid
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
