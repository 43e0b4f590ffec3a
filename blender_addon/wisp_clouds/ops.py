"""Operators: add cloud/steam, shapes, re-bake, Bake sequence, Render preview.

Every operator turns a library failure (WispError, or the binding not being
loaded) into self.report({'ERROR'}, ...) and {'CANCELLED'}: never a crash."""

import os
import threading
import time

import bpy
from bpy.props import IntProperty, StringProperty

from . import bake, binding, cache, foreign, material, scene_dict
from .core import build, names

_ERRORS = (RuntimeError, ValueError, OSError)


def _errors():
    w = binding.wisp
    return _ERRORS + ((w.WispError,) if w is not None else ())


def _need_library(op):
    if not binding.available():
        op.report({"ERROR"}, "wisp library not loaded: " + binding.error)
        return False
    return True


def _new_volume_object(context, name, model):
    vol = bpy.data.volumes.new(name)
    ob = bpy.data.objects.new(name, vol)
    context.collection.objects.link(ob)
    ob.location = context.scene.cursor.location
    for o in context.view_layer.objects:
        o.select_set(False)
    ob.select_set(True)
    context.view_layer.objects.active = ob
    p = ob.wisp
    bake.suspended = True  # one bake at the end, not one per assignment
    try:
        p.model = model
        p.enabled = True
    finally:
        bake.suspended = False
    return ob


def _add_finish(op, context, ob):
    material.setup(ob)
    vol = ob.data
    vol.display.density = 1.0
    err = bake.request(ob, scene=context.scene)
    if err:
        op.report({"ERROR"}, "wisp: " + err)
        return {"CANCELLED"}
    return {"FINISHED"}


class WISP_OT_add_cloud(bpy.types.Operator):
    """Add a wisp cloud: a Volume whose density is Ebert's cloud model
    (macro shape of blobs + noise), re-baked live as you edit it"""
    bl_idname = "wisp.add_cloud"
    bl_label = "wisp Cloud"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        if not _need_library(self):
            return {"CANCELLED"}
        try:
            ob = _new_volume_object(context, "wisp Cloud", "cloud")
            p = ob.wisp
            bake.suspended = True
            try:
                p.bounds_min, p.bounds_max = (-2.5, -1.8, -1.2), (2.5, 1.8, 1.8)
                # A cumulus-like heap: three blobs on a flat ellipsoid base.
                for t, c, r, radii in (("blob", (0.0, 0.0, 0.2), 1.2, None),
                                       ("blob", (-1.1, 0.2, 0.0), 0.9, None),
                                       ("blob", (1.1, -0.1, 0.0), 1.0, None),
                                       ("ellipsoid", (0.0, 0.0, -0.3), 0, (2.0, 1.2, 0.5))):
                    s = p.shapes.add()
                    s.type, s.center = t, c
                    if radii:
                        s.radii = radii
                    else:
                        s.radius = r
            finally:
                bake.suspended = False
            return _add_finish(self, context, ob)
        except _errors() as e:
            self.report({"ERROR"}, "wisp: %s" % e)
            return {"CANCELLED"}


class WISP_OT_add_steam(bpy.types.Operator):
    """Add wisp steam: a Volume whose density is Ebert's gas model (rising,
    dissipating turbulence), re-baked live as you edit it"""
    bl_idname = "wisp.add_steam"
    bl_label = "wisp Steam"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        if not _need_library(self):
            return {"CANCELLED"}
        try:
            ob = _new_volume_object(context, "wisp Steam", "gas")
            p = ob.wisp
            bake.suspended = True
            try:
                p.bounds_min, p.bounds_max = (-0.5, -0.5, 0.0), (0.5, 0.5, 2.0)
                p.absorption = 0.1
                p.phase = "isotropic"
                p.use_scene_time = True
            finally:
                bake.suspended = False
            return _add_finish(self, context, ob)
        except _errors() as e:
            self.report({"ERROR"}, "wisp: %s" % e)
            return {"CANCELLED"}


def _active_wisp(context):
    ob = context.active_object
    return ob if ob is not None and ob.type == "VOLUME" and ob.wisp.enabled else None


class WISP_OT_shape_add(bpy.types.Operator):
    """Add a macro-shape blob at the volume's centre"""
    bl_idname = "wisp.shape_add"
    bl_label = "Add shape"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return _active_wisp(context) is not None

    def execute(self, context):
        ob = _active_wisp(context)
        p = ob.wisp
        s = p.shapes.add()
        s.center = [(a + b) / 2 for a, b in zip(p.bounds_min, p.bounds_max)]
        p.active_shape = len(p.shapes) - 1
        bake.request(ob)
        return {"FINISHED"}


class WISP_OT_shape_remove(bpy.types.Operator):
    """Remove the active macro shape"""
    bl_idname = "wisp.shape_remove"
    bl_label = "Remove shape"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        ob = _active_wisp(context)
        return ob is not None and len(ob.wisp.shapes) > 0

    def execute(self, context):
        ob = _active_wisp(context)
        p = ob.wisp
        p.shapes.remove(min(p.active_shape, len(p.shapes) - 1))
        p.active_shape = max(0, min(p.active_shape, len(p.shapes) - 1))
        bake.request(ob)
        return {"FINISHED"}


class WISP_OT_rebake(bpy.types.Operator):
    """Re-bake the preview grid and refresh the material"""
    bl_idname = "wisp.rebake"
    bl_label = "Re-bake preview"

    @classmethod
    def poll(cls, context):
        return _active_wisp(context) is not None

    def execute(self, context):
        ob = _active_wisp(context)
        material.setup(ob)
        err = bake.request(ob)
        if err:
            self.report({"ERROR"}, "wisp: " + err)
            return {"CANCELLED"}
        return {"FINISHED"}


def sequence_paths(context, ob, start, end):
    stem = names.safe_name(ob.name)
    d = os.path.join(cache.cache_dir(context.scene), stem + "_seq")
    os.makedirs(d, exist_ok=True)
    return [os.path.join(d, "%s_%04d.vdb" % (stem, f)) for f in range(start, end + 1)]


def point_at_sequence(ob, paths, start):
    vol = ob.data
    if not foreign.owns_file(vol, bpy.context.scene):
        raise RuntimeError("%s reads %s, a file wisp did not write: wisp never repoints it"
                           % (ob.name, vol.filepath))
    ob.wisp.use_sequence = True
    vol.filepath = paths[0]
    vol["wisp_file"] = paths[0]
    vol.is_sequence = len(paths) > 1
    if vol.is_sequence:
        vol.frame_start = start
        vol.frame_duration = len(paths)
        vol.frame_offset = 0
        vol.sequence_mode = "CLIP"
    vol.grids.load()


class WISP_OT_bake_sequence(bpy.types.Operator):
    """Bake the active wisp volume at final resolution for every frame of the
    range into a numbered .vdb sequence, and play it (Esc cancels)"""
    bl_idname = "wisp.bake_sequence"
    bl_label = "Bake sequence"

    frame_start: IntProperty(name="Start", default=-1, description="-1: the scene's start")
    frame_end: IntProperty(name="End", default=-1, description="-1: the scene's end")
    resolution: IntProperty(name="Resolution", default=0, min=0,
                            description="voxels along the longest side (0: the object's final "
                                        "resolution)")

    @classmethod
    def poll(cls, context):
        return _active_wisp(context) is not None

    def _setup(self, context):
        sc = context.scene
        self.ob = _active_wisp(context)
        self.start = self.frame_start if self.frame_start >= 0 else sc.frame_start
        self.end = self.frame_end if self.frame_end >= 0 else sc.frame_end
        if self.end < self.start:
            raise ValueError("frame range %d..%d is empty" % (self.start, self.end))
        self.res = self.resolution or self.ob.wisp.final_res
        self.paths = sequence_paths(context, self.ob, self.start, self.end)
        self.frame_was = sc.frame_current
        self.cancel = False
        self.t0 = time.perf_counter()

    def _job(self, context, f):
        sc = context.scene
        sc.frame_set(f)
        ev = self.ob.evaluated_get(context.evaluated_depsgraph_get())
        return bake.snapshot(self.ob, ev.wisp, sc, self.res)

    def _finish(self, context):
        context.scene.frame_set(self.frame_was)
        point_at_sequence(self.ob, self.paths, self.start)
        n = len(self.paths)
        secs = time.perf_counter() - self.t0
        self.ob.wisp.bake_ms = secs * 1000.0 / n
        self.report({"INFO"}, "wisp: baked %d frames in %.2f s" % (n, secs))

    def execute(self, context):
        """Synchronous (background mode, scripts)."""
        if not _need_library(self):
            return {"CANCELLED"}
        bake.suspended = True
        try:
            self._setup(context)
            for i, f in enumerate(range(self.start, self.end + 1)):
                bake.bake_to_file(self._job(context, f), self.paths[i])
            self._finish(context)
            return {"FINISHED"}
        except _errors() as e:
            context.scene.frame_set(getattr(self, "frame_was", context.scene.frame_current))
            self.ob.wisp.bake_error = str(e)
            self.report({"ERROR"}, "wisp: bake sequence: %s" % e)
            return {"CANCELLED"}
        finally:
            bake.suspended = False

    # Interactive: one frame at a time on a thread, the UI stays live.
    def invoke(self, context, event):
        if bpy.app.background:
            return self.execute(context)
        if not _need_library(self):
            return {"CANCELLED"}
        try:
            self._setup(context)
        except _errors() as e:
            self.report({"ERROR"}, "wisp: %s" % e)
            return {"CANCELLED"}
        bake.suspended = True
        self.i = 0
        self.thread = None
        self.error = None
        wm = context.window_manager
        wm.progress_begin(0, len(self.paths))
        self.timer = wm.event_timer_add(0.05, window=context.window)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def _start_frame(self, context):
        job = self._job(context, self.start + self.i)
        path = self.paths[self.i]

        def run():
            try:
                bake.bake_to_file(job, path, progress=lambda d: not self.cancel)
            except Exception as e:
                self.error = e
        self.thread = threading.Thread(target=run, daemon=True)
        self.thread.start()

    def _end(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self.timer)
        wm.progress_end()
        context.workspace.status_text_set(None)
        bake.suspended = False

    def modal(self, context, event):
        if event.type == "ESC":
            self.cancel = True
        if event.type != "TIMER":
            return {"RUNNING_MODAL"}
        if self.thread is not None and self.thread.is_alive():
            return {"RUNNING_MODAL"}
        if self.error is not None or self.cancel:
            self._end(context)
            context.scene.frame_set(self.frame_was)
            if self.cancel:
                self.report({"WARNING"}, "wisp: bake sequence cancelled at frame %d"
                            % (self.start + self.i))
            else:
                self.report({"ERROR"}, "wisp: bake sequence: %s" % self.error)
            return {"CANCELLED"}
        if self.thread is not None:
            self.i += 1
            context.window_manager.progress_update(self.i)
        if self.i >= len(self.paths):
            self._end(context)
            self._finish(context)
            return {"FINISHED"}
        context.workspace.status_text_set("wisp: baking frame %d of %d (Esc cancels)"
                                          % (self.i + 1, len(self.paths)))
        try:
            self._start_frame(context)
        except _errors() as e:
            self.error = e
        return {"RUNNING_MODAL"}


class WISP_OT_render_preview(bpy.types.Operator):
    """Render the active camera's view of the wisp volumes with wisp's own
    renderer into the Image "wisp preview", lit by the scene's Sun lamps and
    world as Cycles lights them (Render > wisp preview sets the light)"""
    bl_idname = "wisp.render_preview"
    bl_label = "Render preview (wisp)"

    percentage: IntProperty(name="Size %", default=50, min=1, max=100,
                            description="of the scene's render resolution")
    spp: IntProperty(name="Samples", default=1, min=1, max=64,
                     description="samples per pixel of the exact integrator (antialiasing); "
                                 "the path tracer takes the scene's Path samples")
    filepath: StringProperty(name="Also save", subtype="FILE_PATH", default="",
                             description="also write the render here: .exr linear (what "
                                         "Blender reads), .png through the scene's exposure and "
                                         "view transform (Filmic/AgX: wisp's filmic curve)")

    def execute(self, context):
        if not _need_library(self):
            return {"CANCELLED"}
        w = binding.wisp
        sc = context.scene
        try:
            fw, fh = scene_dict.image_size(sc)
            width = max(1, fw * self.percentage // 100)
            height = max(1, fh * self.percentage // 100)
            dg = context.evaluated_depsgraph_get()
            doc = scene_dict.scene_dict(sc, dg, width, height, self.spp, sky_light=True)
            t0 = time.perf_counter()
            with w.Context() as ctx:
                scene, built_note = build.library_scene(w, ctx, doc)
                im = w.render_image(scene, time=scene_dict.scene_time(sc, dg))
                rgba = _to_blender_pixels(im.array)
                if self.filepath:
                    _save(im, bpy.path.abspath(self.filepath), doc["image"])
            image = bpy.data.images.get("wisp preview")
            if image is not None and (image.size[0] != width or image.size[1] != height):
                bpy.data.images.remove(image)
                image = None
            if image is None:
                image = bpy.data.images.new("wisp preview", width, height, alpha=True,
                                            float_buffer=True)
            # Linear float pixels: Blender's view transform shows them as it
            # shows a Cycles render.
            image.pixels.foreach_set(rgba)
            image.update()
            self.report({"INFO"}, "wisp: rendered %dx%d (%s) in %.2f s"
                        % (width, height, sc.wisp_settings.preview_light,
                           time.perf_counter() - t0))
            note = "; ".join(n for n in (scene_dict.limitations(sc, dg), built_note) if n)
            if note:
                self.report({"WARNING"}, "wisp: " + note)
            return {"FINISHED"}
        except _errors() as e:
            self.report({"ERROR"}, "wisp: render preview: %s" % e)
            return {"CANCELLED"}


def _save(im, path, image_dict):
    """Writes the render to path by its extension (.exr float linear; else
    PNG with the scene's exposure and view)."""
    if path.lower().endswith(".exr"):
        im.write_exr(path, bits=32)
    else:
        im.write_png(path, exposure=image_dict.get("exposure", 0.0),
                     view=image_dict.get("view", "standard"))


def _to_blender_pixels(img):
    """(h, w, 3) rows top to bottom -> Blender's flat RGBA, bottom row first."""
    import numpy as np
    h, w_, _ = img.shape
    out = np.ones((h, w_, 4), np.float32)
    out[:, :, :3] = img[::-1]
    return out.ravel()


classes = (WISP_OT_add_cloud, WISP_OT_add_steam, WISP_OT_shape_add, WISP_OT_shape_remove,
           WISP_OT_rebake, WISP_OT_bake_sequence, WISP_OT_render_preview)
