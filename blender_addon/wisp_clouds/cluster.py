"""Bake on cluster (Slurm): the Bake sequence of the active wisp volume as
Slurm jobs (docs/scale-out.md).  Writes the volume as a scene file into a
chosen folder on the shared file system, has `wisp farm slurm bake` write
the job files there and submit them with sbatch where it exists, follows
the job through `wisp farm slurm status` (a timer while Blender runs, or
the Refresh button), and when every frame is done points the Volume at the
finished .vdb sequence.  Without sbatch it writes the job files and says
how to submit or run them.

The cluster bakes one scene file for every frame at time frame / fps (the
scene's frame rate), which is what the add-on bakes when the volume follows
scene time with a time offset of 0; other keyframed parameters are not
followed (Bake sequence bakes those here)."""

import json
import os
import re
import shutil
import subprocess

import bpy
from bpy.props import IntProperty, StringProperty

from . import binding, spec


def wisp_command():
    """The `wisp` command: WISP_CLI, else beside the loaded library (a build
    tree: build/native/libwisp.so and build/wisp), else on PATH."""
    p = os.environ.get("WISP_CLI")
    if p and os.access(p, os.X_OK):
        return p
    lib = os.environ.get("WISP_LIBRARY") or os.path.join(binding.source or "", "libwisp.so")
    here = os.path.dirname(lib)
    for c in (os.path.join(here, "..", "wisp"), os.path.join(here, "wisp")):
        if os.path.isfile(c) and os.access(c, os.X_OK):
            return os.path.normpath(c)
    return shutil.which("wisp")


def _frames(ob, start):
    return [start + i for i in range(ob.get("wisp_cluster_count", 0))]


def frame_paths(ob):
    pattern = ob.get("wisp_cluster_pattern", "")
    start = ob.get("wisp_cluster_start", 0)
    m = re.search(r"#+", os.path.basename(pattern))
    if not m:
        return []
    width = len(m.group(0))
    head, tail = os.path.split(pattern)
    name = tail.replace(m.group(0), "%0*d", 1)
    return [os.path.join(head, name % (width, f)) for f in _frames(ob, start)]


def refresh(ob):
    """One status poll: stores the summary line on the object; when every
    frame is there, loads the sequence.  Returns True when done."""
    jobs = ob.get("wisp_cluster_dir")
    if not jobs:
        return True
    paths = frame_paths(ob)
    wisp = wisp_command()
    line = ""
    if wisp:
        r = subprocess.run([wisp, "farm", "slurm", "status", jobs], capture_output=True, text=True, timeout=60)
        lines = [l for l in r.stdout.splitlines() if l.startswith("frames:")]
        line = lines[-1] if lines else (r.stderr.strip() or "no status")
    done = bool(paths) and all(os.path.isfile(p) for p in paths)
    ob["wisp_cluster_status"] = line or ("%d of %d frames done" % (sum(os.path.isfile(p) for p in paths),
                                                                    len(paths)))
    if done and not ob.get("wisp_cluster_loaded"):
        from .ops import point_at_sequence
        point_at_sequence(ob, paths, ob["wisp_cluster_start"])
        ob["wisp_cluster_loaded"] = True
    return done


def _poll_timer(name):
    def tick():
        ob = bpy.data.objects.get(name)
        if ob is None:
            return None
        try:
            return None if refresh(ob) else 3.0
        except Exception as e:  # a status that cannot run: say so, stop polling
            ob["wisp_cluster_status"] = "status failed: %s" % e
            return None
    return tick


def _active(context):
    ob = context.active_object
    return ob if ob is not None and ob.type == "VOLUME" and ob.wisp.enabled else None


class WISP_OT_bake_cluster(bpy.types.Operator):
    """Bake the frame range on a Slurm cluster: writes the scene and job files
    into a shared folder and submits them with sbatch (or says how)"""
    bl_idname = "wisp.bake_cluster"
    bl_label = "Bake on cluster (Slurm)"

    directory: StringProperty(name="Shared folder", subtype="DIR_PATH",
                              description="a folder every cluster node sees: scene, job files, .vdb sequence")
    frame_start: IntProperty(name="Start", default=-1, description="-1: the scene's start")
    frame_end: IntProperty(name="End", default=-1, description="-1: the scene's end")
    resolution: IntProperty(name="Resolution", default=0, min=0,
                            description="voxels along the longest side (0: the object's final resolution)")
    bricks: IntProperty(name="Bricks", default=0, min=0,
                        description="bricks per frame (0: as wisp farm chooses for the memory per task)")

    @classmethod
    def poll(cls, context):
        return _active(context) is not None

    def invoke(self, context, event):
        if not self.directory:
            context.window_manager.fileselect_add(self)
            return {"RUNNING_MODAL"}
        return self.execute(context)

    def execute(self, context):
        ob, sc = _active(context), context.scene
        wisp = wisp_command()
        if not wisp:
            self.report({"ERROR"}, "wisp: the wisp command is not found (set WISP_CLI or put it on PATH)")
            return {"CANCELLED"}
        if not self.directory:
            self.report({"ERROR"}, "wisp: choose a shared folder")
            return {"CANCELLED"}
        folder = os.path.abspath(bpy.path.abspath(self.directory))
        start = self.frame_start if self.frame_start >= 0 else sc.frame_start
        end = self.frame_end if self.frame_end >= 0 else sc.frame_end
        if end < start:
            self.report({"ERROR"}, "wisp: frame range %d..%d is empty" % (start, end))
            return {"CANCELLED"}
        d = spec.volume_dict(ob)
        res = spec.dims_for(d["bounds"]["min"], d["bounds"]["max"], self.resolution or ob.wisp.final_res)
        os.makedirs(folder, exist_ok=True)
        scene_path = os.path.join(folder, spec._safe_name(ob.name) + ".json")
        with open(scene_path + ".tmp", "w") as f:
            json.dump({"volumes": [d]}, f, indent=1)
        os.replace(scene_path + ".tmp", scene_path)
        pattern = os.path.join(folder, "vdb", spec._safe_name(ob.name) + "_####.vdb")
        jobs = os.path.join(folder, "jobs")
        fps = sc.render.fps / sc.render.fps_base
        cmd = [wisp, "farm", "slurm", "bake", scene_path, "--res", "%d,%d,%d" % res, "--frames",
               "%d-%d" % (start, end), "--fps", repr(fps), "-o", pattern, "--dir", jobs]
        if self.bricks:
            cmd += ["--bricks", str(self.bricks)]
        submit = shutil.which("sbatch") is not None
        if not submit:
            cmd.append("--no-submit")
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        if r.returncode != 0:
            self.report({"ERROR"}, "wisp: " + (r.stderr.strip() or r.stdout.strip()))
            return {"CANCELLED"}
        ob["wisp_cluster_dir"] = jobs
        ob["wisp_cluster_pattern"] = pattern
        ob["wisp_cluster_start"] = start
        ob["wisp_cluster_count"] = end - start + 1
        ob["wisp_cluster_loaded"] = False
        if not submit:
            how = ("no sbatch here: submit from a Slurm machine with sbatch %s/bake.sh (then merge.sh "
                   "with --dependency=afterok), or run bash %s/bake.sh && bash %s/merge.sh" % (jobs, jobs, jobs))
            ob["wisp_cluster_status"] = "job files written; " + how
            self.report({"INFO"}, "wisp: job files in %s; %s" % (jobs, how))
            return {"FINISHED"}
        ids = re.findall(r"^(bake|merge) job (\d+)", r.stdout, re.M)
        ob["wisp_cluster_status"] = "submitted: " + ", ".join("%s %s" % i for i in ids)
        self.report({"INFO"}, "wisp: submitted %s" % ", ".join("%s job %s" % i for i in ids))
        if not bpy.app.background:
            bpy.app.timers.register(_poll_timer(ob.name), first_interval=2.0)
        return {"FINISHED"}


class WISP_OT_cluster_refresh(bpy.types.Operator):
    """Read the cluster job's progress; load the sequence when every frame is done"""
    bl_idname = "wisp.cluster_refresh"
    bl_label = "Refresh"

    @classmethod
    def poll(cls, context):
        ob = _active(context)
        return ob is not None and "wisp_cluster_dir" in ob

    def execute(self, context):
        ob = _active(context)
        done = refresh(ob)
        self.report({"INFO"}, "wisp: %s%s" % (ob.get("wisp_cluster_status", ""), " (loaded)" if done else ""))
        return {"FINISHED"}


def draw(layout, ob):
    """The panel's cluster rows, inside the Bake box."""
    row = layout.row()
    row.operator("wisp.bake_cluster")
    if "wisp_cluster_dir" in ob:
        row.operator("wisp.cluster_refresh", text="", icon="FILE_REFRESH")
        layout.label(text="Cluster: %s" % ob.get("wisp_cluster_status", ""))


classes = (WISP_OT_bake_cluster, WISP_OT_cluster_refresh)
