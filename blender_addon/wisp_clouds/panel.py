"""The wisp panel in Properties > Data (Volume objects): model
parameters from the library's tables, macro shapes, optics, resolutions,
time, and the last bake's time and error; or why the library did not load."""

import bpy

from . import binding, cluster, material, props, scene_dict


class WISP_UL_shapes(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        layout.label(text="%s %d" % (item.type.capitalize(), index), icon="META_BALL")


class WISP_PT_volume(bpy.types.Panel):
    bl_label = "wisp"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "data"

    @classmethod
    def poll(cls, context):
        ob = context.object
        return ob is not None and ob.type == "VOLUME"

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
        group = props.model_params(p)
        col = layout.column(align=True)
        if group is not None:
            for name in type(group).wisp_params:
                col.prop(group, name)
        layout.prop(p, "time")
        layout.prop(p, "use_scene_time")

        box = layout.box()
        box.label(text="Macro shape")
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

        box = layout.box()
        box.label(text="Optics")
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

        box = layout.box()
        box.label(text="Bake")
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
        if p.bake_error:
            err = box.box()
            err.alert = True
            for line in _wrap(p.bake_error, 60):
                err.label(text=line, icon="ERROR")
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


classes = (WISP_UL_shapes, WISP_PT_volume, WISP_PT_render)
