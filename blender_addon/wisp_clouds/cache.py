"""The folder wisp's .vdb files go to: the scene's wisp cache folder, else
wisp_cache/ beside the saved .blend, else in Blender's temporary folder."""

import os
import tempfile

import bpy


def cache_dir(scene):
    s = getattr(scene, "wisp_settings", None)
    d = bpy.path.abspath(s.cache_dir) if s is not None and s.cache_dir else ""
    if not d:
        if bpy.data.filepath:
            d = bpy.path.abspath("//wisp_cache")
        else:
            d = os.path.join(bpy.app.tempdir or tempfile.gettempdir(), "wisp_cache")
    try:
        os.makedirs(d, exist_ok=True)
    except OSError as e:
        raise RuntimeError("the cache folder %s cannot be used: %s (set another in the "
                           "wisp panel's cache folder)" % (d, e.strerror or e)) from None
    return d
