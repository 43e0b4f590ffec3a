"""wisp Clouds: procedural clouds and steam (Perry 2007 after Ebert et al.)
as live-baked Volume objects, VDB sequences and POV-Ray export, over the
wisp C library through its ctypes binding.  Only relative imports; the
binding is found by binding.py (vendored copy, or the source tree).

Two layers: core/ (bpy-free: the scene conversion, the volume
descriptions and the library calls, from plain data) and the Blender layer
beside it (property groups, panels, operators, handlers, the material),
which reads bpy into plain data for the core and writes results back."""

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

# The Blender layer is imported by register(), not here: importing the
# package (and so its bpy-free core, wisp_clouds.core) needs no bpy.


def _classes():
    from . import cloud_types, cluster, export_pov, ops, panel, presets
    return (ops.classes + cluster.classes + export_pov.classes + presets.classes +
            panel.classes + cloud_types.classes)


def register():
    # Never fails because of the library: without it the property groups
    # carry no model parameters and the panel shows binding.error.
    import bpy
    from . import bake, cloud_types, export_pov, foreign, handlers, material, panel, presets, props
    props.register()
    props.on_grid_change = bake.request
    props.on_optics_change = material.setup
    foreign.register()
    presets.register()
    for cls in _classes():
        bpy.utils.register_class(cls)
    cloud_types.register()
    bpy.types.VIEW3D_MT_volume_add.append(panel.menu_add)
    bpy.types.TOPBAR_MT_file_export.append(export_pov.menu_func)
    handlers.register()


def unregister():
    import bpy
    from . import bake, cloud_types, export_pov, foreign, handlers, panel, props
    handlers.unregister()
    bake.shutdown()
    bpy.types.TOPBAR_MT_file_export.remove(export_pov.menu_func)
    bpy.types.VIEW3D_MT_volume_add.remove(panel.menu_add)
    cloud_types.unregister()
    for cls in reversed(_classes()):
        bpy.utils.unregister_class(cls)
    foreign.unregister()
    props.on_grid_change = props.on_optics_change = None
    props.unregister()
