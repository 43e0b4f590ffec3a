"""frame_change_post: keyframed wisp values and wisp time re-bake.

`update=` callbacks do not fire when an fcurve changes a value on a frame
change (BLENDER.md), so this handler reads each wisp object's *evaluated*
copy from the handler's depsgraph (the original shows stale values during
animation renders) and re-bakes the objects whose settings are animated or
follow scene time.  Objects playing a baked sequence are left alone."""

import bpy
from bpy.app.handlers import persistent

from . import bake, compat


def _animated(ob):
    ad = ob.animation_data
    if ad is None:
        return False
    for fc in compat.action_fcurves(ad):
        if fc.data_path.startswith("wisp."):
            return True
    return any(d.data_path.startswith("wisp.") for d in ad.drivers)


@persistent
def on_frame_change(scene, depsgraph=None):
    for ob in scene.objects:
        p = getattr(ob, "wisp", None)
        if p is None or not p.enabled or ob.type != "VOLUME" or p.use_sequence:
            continue
        if not (p.use_scene_time or _animated(ob)):
            continue
        ev = ob.evaluated_get(depsgraph) if depsgraph is not None else ob
        try:
            bake.request(ob, ev.wisp, scene)
        except Exception as e:  # a handler must never raise into Blender
            print("wisp: frame change re-bake of %s failed: %s" % (ob.name, e))


@persistent
def on_depsgraph_update(scene, depsgraph):
    """Moving or scaling a child empty re-bakes its wisp parent when the
    parent uses child empties as shapes (no wisp property changed, so no
    update= callback fires)."""
    parents = set()
    for u in depsgraph.updates:
        ob = u.id.original if isinstance(u.id, bpy.types.Object) else None
        if ob is None or ob.type != "EMPTY" or not u.is_updated_transform:
            continue
        par = ob.parent
        if par is not None and par.type == "VOLUME" and par.wisp.enabled and \
                par.wisp.use_child_empties:
            parents.add(par.name)
    for name in parents:
        try:
            bake.request(bpy.data.objects[name], scene=scene)
        except Exception as e:
            print("wisp: re-bake of %s after moving a shape failed: %s" % (name, e))


@persistent
def on_render_init(*_args):
    """While a render runs, frame changes bake synchronously so that every
    rendered frame sees its own grid (the worker would finish too late)."""
    bake.synchronous = True


@persistent
def on_render_end(*_args):
    bake.synchronous = None


@persistent
def on_load_pre(*_args):
    """A bake still running belongs to the file being closed: its result is
    dropped, never shown on the next file's object of the same name."""
    bake.forget_all()


@persistent
def on_undo(*_args):
    """Undo and redo restore each Volume's filepath with the settings, but
    the preview file it names may have been replaced since (and a bake of
    the undone settings may still be running): every live preview is baked
    again from the restored settings, superseding what runs."""
    for ob in bpy.data.objects:
        p = getattr(ob, "wisp", None)
        if p is None or not p.enabled or ob.type != "VOLUME" or p.use_sequence:
            continue
        try:
            bake.request(ob)
        except Exception as e:  # a handler must never raise into Blender
            print("wisp: re-baking %s after undo failed: %s" % (ob.name, e))


_NAMED_HANDLERS = (("render_init", on_render_init), ("render_complete", on_render_end),
                    ("render_cancel", on_render_end), ("load_pre", on_load_pre),
                    ("undo_post", on_undo), ("redo_post", on_undo))


@persistent
def on_load(_dummy=None):
    """A reopened .blend gets its older settings carried over
    (props.migrate), and its previews re-baked where the files are gone (a
    temporary cache folder, another machine)."""
    import os
    from . import props
    for ob in bpy.data.objects:
        p = getattr(ob, "wisp", None)
        if p is None or not p.enabled or ob.type != "VOLUME":
            continue
        try:
            props.migrate(p)
        except Exception as e:
            print("wisp: reading %s's older settings failed: %s" % (ob.name, e))
        if p.use_sequence:
            continue
        path = bpy.path.abspath(ob.data.filepath) if ob.data.filepath else ""
        if not path or not os.path.exists(path):
            try:
                bake.request(ob)
            except Exception as e:
                print("wisp: re-baking %s after load failed: %s" % (ob.name, e))


def register():
    if on_frame_change not in bpy.app.handlers.frame_change_post:
        bpy.app.handlers.frame_change_post.append(on_frame_change)
    if on_load not in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.append(on_load)
    if on_depsgraph_update not in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.append(on_depsgraph_update)
    for name, fn in _NAMED_HANDLERS:
        hl = getattr(bpy.app.handlers, name)
        if fn not in hl:
            hl.append(fn)


def unregister():
    if on_frame_change in bpy.app.handlers.frame_change_post:
        bpy.app.handlers.frame_change_post.remove(on_frame_change)
    if on_load in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.remove(on_load)
    if on_depsgraph_update in bpy.app.handlers.depsgraph_update_post:
        bpy.app.handlers.depsgraph_update_post.remove(on_depsgraph_update)
    for name, fn in _NAMED_HANDLERS:
        hl = getattr(bpy.app.handlers, name)
        if fn in hl:
            hl.remove(fn)
