"""Presets of a wisp volume's look through Blender's own preset system: a
preset menu in the wisp panel's header saves the active object's model,
its parameters, its optics and its phase into a Python file under the
user's scripts/presets/wisp_clouds/ (what Blender's preset menus do for its
own settings), and loads one back.  The values saved come from the same
tables the panel draws, so a new model parameter is saved without an edit
here."""

import bpy
from bl_operators.presets import AddPresetBase

from . import props

PRESET_SUBDIR = "wisp_clouds"
# The wisp settings of the look (not the bake's resolutions or cache).
_OPTICS = ("absorption", "scattering_color", "scattering", "emission_color", "emission", "phase")


def preset_values():
    """The data paths a preset stores, relative to `p = ob.wisp`."""
    out = ["p.model"] + ["p.%s" % n for n in _OPTICS]
    for cls in props._model_classes:
        out += ["p.%s.%s" % (props.model_group_name(cls.wisp_model), n) for n in cls.wisp_params]
    for cls in props._phase_classes:
        out += ["p.%s.%s" % (props.phase_group_name(cls.wisp_phase), n) for n in cls.wisp_params]
    return out


class WISP_MT_presets(bpy.types.Menu):
    bl_label = "wisp presets"
    preset_subdir = PRESET_SUBDIR
    preset_operator = "script.execute_preset"
    draw = bpy.types.Menu.draw_preset


class WISP_OT_preset_add(AddPresetBase, bpy.types.Operator):
    """Save the active wisp volume's model, parameters and optics as a
    preset (or remove one)"""
    bl_idname = "wisp.preset_add"
    bl_label = "Add wisp preset"
    preset_menu = "WISP_MT_presets"
    preset_subdir = PRESET_SUBDIR
    preset_defines = ["p = bpy.context.object.wisp"]
    preset_values = []  # filled in by register(), from the tables

    @classmethod
    def poll(cls, context):
        ob = context.object
        return ob is not None and ob.type == "VOLUME" and ob.wisp.enabled


def draw_header(self, context):
    """The preset menu and its + and - buttons, as Blender's panels show them."""
    row = self.layout.row(align=True)
    row.menu("WISP_MT_presets", text=WISP_MT_presets.bl_label)
    row.operator("wisp.preset_add", text="", icon="ADD")
    row.operator("wisp.preset_add", text="", icon="REMOVE").remove_active = True


classes = (WISP_MT_presets, WISP_OT_preset_add)


def register():
    WISP_OT_preset_add.preset_values = preset_values()
