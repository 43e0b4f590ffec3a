"""File > Export > wisp POV-Ray (.pov): the scene's wisp volumes, active
camera and lights, built into a library scene by the core's builder
(core/build.py), through the library's exporter (wisp_export_pov), one df3
per volume beside the .pov; for a frame range one .pov per frame and
per-frame df3 names (<stem>_<volume>_<frame>.df3).  Optionally runs povray
and loads the picture into an Image."""

import os
import shutil
import subprocess

import bpy
from bpy.props import BoolProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ExportHelper

from . import binding, scene_dict
from .core import build


def export(context, filepath, res=0, animation=False, frame_start=None, frame_end=None,
           notes=None):
    """Writes the .pov file(s); returns the list of .pov paths.  notes, a
    list, gets what the library's scene builder could not take (then the
    scene reader read that frame's description: core.build.library_scene)."""
    w = binding.require()
    sc = context.scene
    obs = scene_dict.wisp_objects(sc)
    if res <= 0:
        res = max([ob.wisp.final_res for ob in obs] or [64])
    frames = [None]
    if animation:
        a = sc.frame_start if frame_start is None else frame_start
        b = sc.frame_end if frame_end is None else frame_end
        frames = list(range(a, b + 1))
    frame_was = sc.frame_current
    stem = filepath[:-4] if filepath.lower().endswith(".pov") else filepath
    out = []
    try:
        for f in frames:
            if f is not None:
                sc.frame_set(f)
            dg = context.evaluated_depsgraph_get()
            doc = scene_dict.scene_dict(sc, dg)
            path = stem + (".pov" if f is None else "_%04d.pov" % f)
            with w.Context() as ctx:
                scene, note = build.library_scene(w, ctx, doc)
                if note and notes is not None and note not in notes:
                    notes.append(note)
                w.export_pov(scene, path, res=res, time=scene_dict.scene_time(sc, dg),
                             frame=-1 if f is None else f)
            out.append(path)
    finally:
        if animation:
            sc.frame_set(frame_was)
    return out


def run_povray(pov_path, width, height):
    """Renders pov_path with povray into a PNG beside it; returns its path."""
    exe = shutil.which("povray")
    if exe is None:
        raise RuntimeError("povray is not installed (Debian: apt install povray)")
    png = pov_path[:-4] + ".png"
    cmd = [exe, "+I" + pov_path, "+O" + png, "+W%d" % width, "+H%d" % height, "-D", "+FN",
           "-V", "+WT2"]
    r = subprocess.run(cmd, cwd=os.path.dirname(pov_path) or ".", capture_output=True,
                       text=True, timeout=600)
    if r.returncode != 0 or not os.path.exists(png):
        tail = (r.stderr or r.stdout).strip().splitlines()[-5:]
        raise RuntimeError("povray failed (%d): %s" % (r.returncode, " | ".join(tail)))
    return png


def load_image(png, name="wisp POV-Ray"):
    img = bpy.data.images.get(name)
    if img is not None:
        bpy.data.images.remove(img)
    img = bpy.data.images.load(png, check_existing=False)
    img.name = name
    return img


class WISP_OT_export_pov(bpy.types.Operator, ExportHelper):
    """Export the wisp volumes, active camera and lights to POV-Ray (.pov +
    .df3)"""
    bl_idname = "wisp.export_pov"
    bl_label = "Export wisp POV-Ray"
    bl_options = {"PRESET"}

    filename_ext = ".pov"
    filter_glob: StringProperty(default="*.pov", options={"HIDDEN"})
    resolution: IntProperty(name="Resolution", default=0, min=0, max=1024,
                            description="df3 voxels along each volume's longest side (0: the "
                                        "objects' final resolution)")
    animation: BoolProperty(name="Frame range", default=False,
                            description="one .pov and df3 set per frame of the scene's range")
    run_povray: BoolProperty(name="Render with POV-Ray", default=False,
                             description="run povray on the (first) .pov and load the result "
                                         "as the Image 'wisp POV-Ray'")

    def execute(self, context):
        if not binding.available():
            self.report({"ERROR"}, "wisp library not loaded: " + binding.error)
            return {"CANCELLED"}
        errors = (RuntimeError, ValueError, OSError, subprocess.SubprocessError,
                  binding.wisp.WispError)
        try:
            built = []
            paths = export(context, self.filepath, self.resolution, self.animation, notes=built)
            msg = "wisp: wrote %s" % (paths[0] if len(paths) == 1 else "%d .pov files"
                                      % len(paths))
            if self.run_povray:
                wd, ht = scene_dict.image_size(context.scene)
                load_image(run_povray(paths[0], wd, ht))
                msg += " and rendered it with POV-Ray"
            self.report({"INFO"}, msg)
            lim = scene_dict.limitations(context.scene, context.evaluated_depsgraph_get())
            note = "; ".join(n for n in [lim] + built if n)
            if note:
                self.report({"WARNING"}, "wisp: " + note)
            return {"FINISHED"}
        except errors as e:
            self.report({"ERROR"}, "wisp: POV-Ray export: %s" % e)
            return {"CANCELLED"}


def menu_func(self, context):
    self.layout.operator(WISP_OT_export_pov.bl_idname, text="wisp POV-Ray (.pov)")


classes = (WISP_OT_export_pov,)
