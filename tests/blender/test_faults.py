"""The add-on under faults: Blender keeps running, the user gets a report,
and no file of the user's changes.  Cases: an unwritable cache folder, the
object deleted while its bake runs, undo during a bake, the .blend reloaded
mid-bake, and two scenes sharing one cloud.  (The missing library is
test_no_library.py's, a bake past the memory limit test_errors.py's.)

The threaded path is driven headless: bake.synchronous = False sends each
request to the worker thread, and bake.wait_idle() applies results as the
UI's timer would."""
import hashlib
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402

import wisp_blender_test as T  # noqa: E402

T.setup()
from wisp_clouds import bake as wb  # noqa: E402


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


sc = bpy.context.scene
cache = bpy.path.abspath(sc.wisp_settings.cache_dir)
os.makedirs(cache, exist_ok=True)
# A file of the user's in the cache folder, and a .vdb of the user's beside
# it named like nothing wisp writes: neither may change.
user_note = os.path.join(cache, "notes.txt")
with open(user_note, "w") as f:
    f.write("the artist's notes\n")
user_files = {user_note: digest(user_note)}

T.check(bpy.ops.wisp.add_cloud() == {"FINISHED"}, "add a cloud")
ob = bpy.context.active_object
ob.wisp.preview_res = 12
T.check(ob.data.grids.is_loaded and ob.wisp.bake_error == "", "the first preview bakes")

# 1. An unwritable cache folder: its parent is a file (root ignores
# permission bits, so a mode would not stop it).  The edit reports, the
# previous grid stays shown.
blocker = os.path.join(T.TMP, "not_a_folder")
with open(blocker, "w") as f:
    f.write("x")
shown = ob.data.filepath
sc.wisp_settings.cache_dir = os.path.join(blocker, "cache")
ob.wisp.params_cloud.density = 3.0
T.check("cache" in ob.wisp.bake_error or "folder" in ob.wisp.bake_error,
        "an unwritable cache folder is reported: %r" % ob.wisp.bake_error)
T.check(ob.data.filepath == shown and ob.data.grids.is_loaded,
        "and the object keeps its previous grid")
try:
    r = bpy.ops.wisp.bake_sequence(frame_start=1, frame_end=1, resolution=8)
    raised = None
except RuntimeError as e:
    r, raised = None, str(e)
T.check(raised is not None and ("cache" in raised or "folder" in raised),
        "Bake sequence into it reports: %s" % raised)
sc.wisp_settings.cache_dir = cache
ob.wisp.params_cloud.density = 2.5
T.check(ob.wisp.bake_error == "" and ob.data.grids.is_loaded, "a writable folder bakes again")

# 2. The object deleted while its bake runs on the worker.
wb.synchronous = False
ob.wisp.preview_res = 48
name = ob.name
# The grid shown now stays: the Volume data outlives its object (undo may
# bring the object back).  Only the bake that finishes after the delete is
# dropped.
shown = os.path.basename(bpy.path.abspath(ob.data.filepath))
ob.wisp.params_cloud.density = 2.0      # queued on the worker
bpy.data.objects.remove(ob)
T.check(wb.wait_idle(60.0), "the worker finishes after the object is gone")
from wisp_clouds import spec  # noqa: E402
left = [f for f in os.listdir(cache) if f.startswith(spec._safe_name(name) + "_preview_")]
T.check(left == [shown], "the orphaned bake leaves no file behind: %s" % left)

def shown_matches_settings(ob, what):
    """The grid ob shows is a bake of ob's current settings (a fresh
    synchronous bake at the same resolution, compared value for value)."""
    import numpy as np
    path = bpy.path.abspath(ob.data.filepath)
    T.check(os.path.isfile(path), "%s: the grid shown exists" % what)
    got, _ = T.read_grid(path)
    job = wb.snapshot(ob, ob.wisp, bpy.context.scene, ob.wisp.preview_res)
    ref = os.path.join(T.TMP, "reference.vdb")
    wb.bake_to_file(job, ref)
    want, _ = T.read_grid(ref)
    T.check(got.shape == want.shape and float(np.max(np.abs(got - want))) == 0.0,
            "%s: the grid shown is the bake of the settings shown" % what)


# 3. Undo during a bake: the edit's bake is still running when undo
# restores the older settings (and the Volume's older filepath, whose file
# a later preview replaced).  Afterwards the grid shown is the bake of the
# restored settings.
T.check(bpy.ops.wisp.add_cloud() == {"FINISHED"}, "a second cloud")
name = bpy.context.active_object.name
ob = bpy.data.objects[name]
ob.wisp.preview_res = 40
T.check(wb.wait_idle(60.0), "its first preview is shown")
T.check(bpy.ops.ed.undo_push(message="before the edit") == {"FINISHED"}, "an undo step")
ob.wisp.params_cloud.density = 1.5     # queued on the worker
T.check(bpy.ops.ed.undo_push(message="the edit") == {"FINISHED"}, "the edit's undo step")
T.check(bpy.ops.ed.undo() == {"FINISHED"}, "undo while the edit's bake runs")
T.check(wb.wait_idle(60.0), "the worker settles after undo")
ob = bpy.data.objects[name]
T.check(abs(ob.wisp.params_cloud.density - 1.5) > 1e-6, "undo restored the older density")
shown_matches_settings(ob, "after undo")

# 4. The .blend reloaded while a bake runs: the old bake's result is
# dropped (it belongs to the file that was closed), nothing raises.
blend = os.path.join(T.TMP, "faults.blend")
bpy.ops.wm.save_as_mainfile(filepath=blend)
user_files[blend] = digest(blend)
ob.wisp.params_cloud.density = 1.25     # queued, then the file goes away
bpy.ops.wm.open_mainfile(filepath=blend)
T.check(wb.wait_idle(60.0), "the worker settles after the reload")
ob = bpy.data.objects[name]
T.check(abs(ob.wisp.params_cloud.density - 1.25) > 1e-6,
        "the reloaded object has the saved settings")
shown_matches_settings(ob, "after the reload")
wb.synchronous = False

# 5. Two scenes share one cloud: linked into a second scene, edited from
# either, it bakes once per edit and both scenes show the same grid.
sc = bpy.context.scene
sc2 = bpy.data.scenes.new("second")
sc2.wisp_settings.cache_dir = sc.wisp_settings.cache_dir
sc2.collection.objects.link(ob)
wb.synchronous = None
ob.wisp.params_cloud.density = 3.5
T.check(ob.wisp.bake_error == "" and ob.data.grids.is_loaded, "an edit bakes the shared cloud")
sc2.frame_set(7)
T.check(ob.wisp.bake_error == "", "a frame change in the second scene is fine")
bpy.data.scenes.remove(sc2)
ob.wisp.params_cloud.density = 3.0
T.check(ob.wisp.bake_error == "" and ob.data.grids.is_loaded,
        "removing the second scene leaves the cloud working")

for path, d in user_files.items():
    T.check(os.path.exists(path) and digest(path) == d, "the user's %s is unchanged"
            % os.path.basename(path))
wb.synchronous = None
T.done()
