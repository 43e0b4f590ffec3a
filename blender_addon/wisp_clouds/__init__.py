"""wisp Clouds: procedural clouds and steam (Perry 2007 after Ebert et al.)
as live-baked Volume objects, VDB sequences and POV-Ray export, over the
wisp C library through its ctypes binding.  Only relative imports; the
binding is found by binding.py (vendored copy, or the source tree)."""

bl_info = {
    "name": "wisp Clouds",
    "author": "wisp developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Add > Volume > wisp Cloud (types) / wisp Cloud Layer / wisp Steam; "
                "Properties > Data > wisp",
    "description": "Procedural clouds and steam with live VDB preview, bake sequences and "
                   "POV-Ray export",
    "doc_url": "",
    "category": "Add Mesh",
}

import bpy

from . import props, bake, handlers, ops, panel, export_pov, cluster, foreign  # binding loads via props
from . import cloud_types, presets

_classes = (ops.classes + cluster.classes + export_pov.classes + presets.classes + panel.classes +
            cloud_types.classes)


def register():
    # Never fails because of the library: without it the property groups
    # carry no model parameters and the panel shows binding.error.
    props.register()
    foreign.register()
    presets.register()
    for cls in _classes:
        bpy.utils.register_class(cls)
    cloud_types.register()
    bpy.types.VIEW3D_MT_volume_add.append(panel.menu_add)
    bpy.types.TOPBAR_MT_file_export.append(export_pov.menu_func)
    handlers.register()


def unregister():
    handlers.unregister()
    bake.shutdown()
    bpy.types.TOPBAR_MT_file_export.remove(export_pov.menu_func)
    bpy.types.VIEW3D_MT_volume_add.remove(panel.menu_add)
    cloud_types.unregister()
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
    foreign.unregister()
    props.unregister()
