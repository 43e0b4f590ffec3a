"""The add-on's bpy-free core: what the add-on computes and asks of the
library, from plain Python data (numbers, tuples, lists, dicts) that the
Blender layer reads out of bpy objects.  Nothing here imports bpy,
mathutils or any module of the Blender layer, directly or through an
import chain (tests/addon_core/test_import_graph.py checks it), so it runs
and is tested under a plain Python.

    names      volume and file names (the library's name cleaning)
    volumes    a wisp volume's description: shapes, optics, placement,
               grid sizing, and the library volume made from it
    scene      the Blender scene's conversion: camera, lights, world,
               image size, colour view, the preview's light modes
    build      a scene description -> a committed wisp.Scene through the
               library's scene builder (no scene JSON)
    vdb        writing a baked array as a .vdb
    bake       baking a volume description into a .vdb file
    cloud_types  a generated cloud's layout (shapes, bounds, parameters)
    material   the optics as Cycles' Principled Volume inputs

The library binding is the package's binding module (bpy-free too)."""
