"""Blender half of the Slurm tier's add-on test (run by test_slurm.py inside
headless Blender, with the test cluster's SLURM_CONF): "Bake on cluster
(Slurm)" writes the scene and job files into a folder, submits them to the
test cluster, and once every frame is done the Volume plays the finished
.vdb sequence; each frame is byte-identical to `wisp bake` of the scene file
it wrote.  Without sbatch on PATH it writes the job files and says how to
submit them."""
import os
import subprocess
import sys
import time

SOURCE = os.environ["WISP_SOURCE_DIR"]
sys.path.insert(0, os.path.join(SOURCE, "tests", "blender"))
import bpy  # noqa: E402

import wisp_blender_test as T  # noqa: E402

T.setup()
T.check(bpy.ops.wisp.add_cloud() == {"FINISHED"}, "add a cloud")
ob = bpy.context.active_object
ob.wisp.preview_res = 8
sc = bpy.context.scene
folder = os.path.join(T.TMP, "shared")
r = bpy.ops.wisp.bake_cluster(directory=folder, frame_start=1, frame_end=3, resolution=24, bricks=2)
T.check(r == {"FINISHED"}, "bpy.ops.wisp.bake_cluster")
jobs = os.path.join(folder, "jobs")
T.check(all(os.path.isfile(os.path.join(jobs, f)) for f in ("bake.sh", "merge.sh", "farm.conf", "jobs.txt")),
        "job files written and submitted (jobs.txt)")
T.check(ob["wisp_cluster_status"].startswith("submitted: bake"), ob["wisp_cluster_status"])
deadline = time.time() + 180
while time.time() < deadline and not ob.get("wisp_cluster_loaded"):
    bpy.ops.wisp.cluster_refresh()
    time.sleep(0.5)
T.check(ob.get("wisp_cluster_loaded"), "every frame done: %s" % ob.get("wisp_cluster_status"))
T.check("frames: 3 done" in ob["wisp_cluster_status"], "status from wisp farm: %s" % ob["wisp_cluster_status"])
vol = ob.data
T.check(vol.is_sequence and vol.frame_start == 1 and vol.frame_duration == 3, "the Volume plays the sequence")
sc.frame_set(3)
ev = ob.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
T.check(ev.grids.is_loaded and "density" in [g.name for g in ev.grids],
        "frame 3's grid is loaded (%s)" % ev.grids.error_message)
T.check(os.path.basename(ev.grids.frame_filepath) == "wisp_Cloud_0003.vdb",
        "frame 3 shows the third file (%s)" % ev.grids.frame_filepath)
scene_path = os.path.join(folder, "wisp_Cloud.json")
ref = os.path.join(T.TMP, "ref_####.vdb")
res = open(os.path.join(jobs, "farm.conf")).read().split("GRID_VAL='")[1].split("'")[0]
fps = sc.render.fps / sc.render.fps_base
p = subprocess.run([os.environ["WISP_CLI"], "bake", scene_path, "--res", res, "--frames", "1-3", "--fps", repr(fps),
                    "-o", ref, "--quiet"], capture_output=True, text=True)
T.check(p.returncode == 0, "wisp bake of the same scene file: %s" % p.stderr)
for f in (1, 2, 3):
    a = open(os.path.join(folder, "vdb", "wisp_Cloud_%04d.vdb" % f), "rb").read()
    b = open(os.path.join(T.TMP, "ref_%04d.vdb" % f), "rb").read()
    T.check(a == b, "frame %d byte-identical to wisp bake --frames" % f)

# No sbatch on this machine: the job files, and how to submit them.
path = os.environ["PATH"]
os.environ["PATH"] = "/nonexistent"
try:
    folder2 = os.path.join(T.TMP, "shared2")
    r = bpy.ops.wisp.bake_cluster(directory=folder2, frame_start=1, frame_end=2, resolution=8)
finally:
    os.environ["PATH"] = path
T.check(r == {"FINISHED"}, "without sbatch the operator still writes the job files")
T.check(os.path.isfile(os.path.join(folder2, "jobs", "bake.sh")) and
        not os.path.exists(os.path.join(folder2, "jobs", "jobs.txt")), "job files written, nothing submitted")
T.check("sbatch" in ob["wisp_cluster_status"] and "bash" in ob["wisp_cluster_status"],
        "says how to submit: %s" % ob["wisp_cluster_status"])
print("wisp: %d checks passed" % T.passed)
