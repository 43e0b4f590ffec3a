"""The wisp panel in Properties > Data (Volume objects): the model and its
density and edge parameters from the library's tables, or why the library
did not load, with sub-panels that fold: shape (macro shapes and bounds),
noise, motion (time and wind), optics and bake (resolutions, the last
bake's time, Render preview)."""

import bpy

from . import binding, cluster, material, presets, props, scene_dict


class WISP_UL_shapes(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        layout.label(text="%s %d" % (item.type.capitalize(), index), icon="META_BALL")


# The model parameters by sub-panel: the noise and the motion rows by name
# (the noise rows are the models' shared ones, density_util.h); every other
# parameter shapes the density and its edges and sits in the main panel.
NOISE_PARAMS = ("seed", "basis", "frequency", "octaves", "lacunarity", "gain", "power",
                "turbulence_scale", "veins", "vein_frequency", "vein_amplitude", "noise_scale",
                "detail_scale")
MOTION_PARAMS = ("wind_x", "wind_y", "wind_z", "evolve", "rise_speed", "swirl")


def param_groups(names):
    """names (a model's parameters, in table order) split into the
    panel's groups: {"edges": [...], "noise": [...], "motion": [...]};
    every name lands in exactly one."""
    groups = {"edges": [], "noise": [], "motion": []}
    for n in names:
        groups["noise" if n in NOISE_PARAMS else "motion" if n in MOTION_PARAMS else "edges"].append(n)
    return groups


def preview_note(p):
    """For a volume far larger than its voxels show (a cloud layer over
    kilometres), the note that the viewport's grid is a reduced preview:
    the voxel size it has and what bakes at full detail; "" otherwise."""
    size = max(p.bounds_max[a] - p.bounds_min[a] for a in range(3))
    voxel = size / max(1, p.preview_res)
    if voxel < 10.0:
        return ""
    return "Viewport: a reduced preview, %.0f m voxels; Bake sequence bakes at %d" % (
        voxel, p.final_res)


def _wisp_volume(context):
    ob = context.object
    if ob is None or ob.type != "VOLUME" or not binding.available() or not ob.wisp.enabled:
        return None
    return ob


def _draw_params(layout, p, group_name):
    group = props.model_params(p)
    if group is None:
        return
    col = layout.column(align=True)
    for name in param_groups(type(group).wisp_params)[group_name]:
        col.prop(group, name)


class WISP_PT_volume(bpy.types.Panel):
    """The main panel: the library's state, the model, and the parameters
    that shape the density and its edges; the rest fold into sub-panels
    below it, as Blender's own Properties editors do."""
    bl_label = "wisp"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "data"

    @classmethod
    def poll(cls, context):
        ob = context.object
        return ob is not None and ob.type == "VOLUME"

    def draw_header_preset(self, context):
        if _wisp_volume(context) is not None:
            presets.draw_header(self, context)

    def draw(self, context):
        layout = self.layout
        if not binding.available():
            box = layout.box()
            box.alert = True
            box.label(text="wisp library not loaded:", icon="ERROR")
            for line in _wrap(binding.error, 60):
                box.label(text=line)
            box.label(text="Set WISP_LIBRARY to a built libwisp.so and restart Blender.")
            return
        ob = context.object
        p = ob.wisp
        if not p.enabled:
            layout.label(text="Not a wisp volume: use Add > Volume > wisp Cloud / Steam.")
            return
        layout.prop(p, "model")
        note = preview_note(p)
        if note:
            layout.label(text=note, icon="INFO")
        _draw_params(layout, p, "edges")
        if p.bake_error:
            err = layout.box()
            err.alert = True
            for line in _wrap(p.bake_error, 60):
                err.label(text=line, icon="ERROR")


class _WispSubPanel:
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "data"
    bl_parent_id = "WISP_PT_volume"

    @classmethod
    def poll(cls, context):
        return _wisp_volume(context) is not None


class WISP_PT_shape(_WispSubPanel, bpy.types.Panel):
    bl_label = "Shape"

    def draw(self, context):
        p = context.object.wisp
        box = self.layout
        row = box.row()
        row.template_list("WISP_UL_shapes", "", p, "shapes", p, "active_shape", rows=3)
        c = row.column(align=True)
        c.operator("wisp.shape_add", icon="ADD", text="")
        c.operator("wisp.shape_remove", icon="REMOVE", text="")
        if 0 <= p.active_shape < len(p.shapes):
            s = p.shapes[p.active_shape]
            box.prop(s, "type")
            for name in props.shape_fields(props.shape_kind(s.type)):
                box.prop(s, name)
        box.prop(p, "use_child_empties")
        box.prop(p, "bounds_min")
        box.prop(p, "bounds_max")
        box.prop(p, "bounds_shape")


class WISP_PT_noise(_WispSubPanel, bpy.types.Panel):
    bl_label = "Noise"

    def draw(self, context):
        _draw_params(self.layout, context.object.wisp, "noise")


class WISP_PT_motion(_WispSubPanel, bpy.types.Panel):
    bl_label = "Motion"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        p = context.object.wisp
        self.layout.prop(p, "time")
        self.layout.prop(p, "use_scene_time")
        _draw_params(self.layout, p, "motion")


class WISP_PT_optics(_WispSubPanel, bpy.types.Panel):
    bl_label = "Optics"

    def draw(self, context):
        p = context.object.wisp
        box = self.layout
        box.prop(p, "absorption")
        box.prop(p, "scattering_color")
        box.prop(p, "scattering")
        box.prop(p, "emission_color")
        box.prop(p, "emission")
        box.prop(p, "phase")
        group = getattr(p, props.phase_group_name(p.phase), None)
        if group is not None:
            for name in type(group).wisp_params:
                box.prop(group, name)
        box.label(text="Cycles anisotropy: %.3f" % material.anisotropy(p))


class WISP_PT_bake(_WispSubPanel, bpy.types.Panel):
    bl_label = "Bake"

    def draw(self, context):
        ob = context.object
        p = ob.wisp
        box = self.layout
        box.prop(p, "live_preview")
        box.prop(p, "preview_res")
        box.prop(p, "final_res")
        box.prop(p, "use_sequence")
        row = box.row()
        row.operator("wisp.rebake")
        row.operator("wisp.bake_sequence")
        cluster.draw(box, ob)
        st = context.scene.wisp_settings
        box.prop(st, "preview_light")
        if st.preview_light == "path":
            row = box.row(align=True)
            row.prop(st, "preview_samples")
            row.prop(st, "preview_seed")
            b = scene_dict.cycles_bounces(context.scene)
            box.label(text="%d bounces (Cycles' Volume bounces %d + 1)" % (b + 1, b))
        box.operator("wisp.render_preview")
        box.label(text="Last bake: %.0f ms" % p.bake_ms)
        box.prop(context.scene.wisp_settings, "cache_dir")


class WISP_PT_render(bpy.types.Panel):
    """Properties > Render > wisp: how Render preview (wisp) lights the
    scene (docs/blender.md, Light)."""
    bl_label = "wisp preview"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        st = context.scene.wisp_settings
        layout.prop(st, "preview_light")
        if st.preview_light == "path":
            row = layout.row(align=True)
            row.prop(st, "preview_samples")
            row.prop(st, "preview_seed")
            b = scene_dict.cycles_bounces(context.scene)
            layout.label(text="%d bounces (Cycles' Volume bounces %d + 1)" % (b + 1, b))
        layout.operator("wisp.render_preview")


def _wrap(text, n):
    words, lines, cur = text.split(), [], ""
    for w in words:
        if len(cur) + len(w) + 1 > n and cur:
            lines.append(cur)
            cur = w
        else:
            cur = (cur + " " + w).strip()
    if cur:
        lines.append(cur)
    return lines or [""]


def menu_add(self, context):
    from . import cloud_types
    self.layout.separator()
    cloud_types.menu_add(self, context)  # wisp Cloud (a submenu of types), wisp Cloud Layer
    self.layout.operator("wisp.add_steam", text="wisp Steam", icon="OUTLINER_OB_VOLUME")


classes = (WISP_UL_shapes, WISP_PT_volume, WISP_PT_shape, WISP_PT_noise, WISP_PT_motion,
           WISP_PT_optics, WISP_PT_bake, WISP_PT_render)
