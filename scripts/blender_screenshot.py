"""Takes the screenshot of the wisp panel that docs/blender.md shows.

Runs inside a *windowed* Blender (headless `blender -b` draws no panels), which
scripts/blender_screenshot.sh starts under Xvfb with Mesa's software OpenGL:

    WISP_LIBRARY=build/native/libwisp.so blender --factory-startup \
        --enable-event-simulate --window-geometry 0 0 1400 1960 \
        --python scripts/blender_screenshot.py -- OUT.png [--shading rendered|solid] \
        [--settle SECONDS]

It enables the add-on from blender_addon/, adds a wisp Cloud with
bpy.ops.wisp.add_cloud, lights it, lays the screen out as a 3D viewport beside
a tall Properties editor on the Data tab (where the wisp panel lives), waits for
the threaded live bake to land in the Volume and for the viewport render to
settle, saves the whole window with bpy.ops.screen.screenshot and quits.  The
shell script crops it.  The areas' window coordinates go to OUT.json so the
crop does not guess."""

import json
import os
import sys
import time

import addon_utils
import bpy
import mathutils

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
out = os.path.abspath(argv[0] if argv and not argv[0].startswith("--") else "shot.png")
shading = argv[argv.index("--shading") + 1] if "--shading" in argv else "rendered"
settle = float(argv[argv.index("--settle") + 1]) if "--settle" in argv else 90.0
PROPS_WIDTH = 440     # pixels: wide enough that no panel label is cut off
OUTLINER_HEIGHT = 60  # pixels: the outliner is not the subject
VIEWPORT_HEIGHT = 860  # pixels: the rest of the left column is a Shader Editor


def log(*a):
    print("blender_screenshot:", *a, flush=True)


def fail(msg):
    log("ERROR:", msg)
    sys.stdout.flush()
    os._exit(1)  # from a timer, sys.exit would only end the timer


src = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.append(os.path.join(src, "blender_addon"))
bpy.context.preferences.view.show_splash = False
addon_utils.enable("wisp_clouds", default_set=True)
if addon_utils.check("wisp_clouds") != (True, True):
    fail("the wisp_clouds add-on did not enable from %s/blender_addon" % src)
from wisp_clouds import binding, panel  # noqa: E402  (importable once enabled)

if not binding.available():
    fail("the wisp library did not load: %s" % binding.error)

# The Volume's own Data-tab panels come first and are open on a new object;
# an artist working on the cloud collapses them.  Re-register them closed by
# default (and the wisp panel after them, so the order stays Blender's).
closed = [getattr(bpy.types, n) for n in (
    "DATA_PT_volume_file", "DATA_PT_volume_grids", "DATA_PT_volume_render",
    "DATA_PT_volume_viewport_display", "DATA_PT_custom_props_volume")]
child = bpy.types.DATA_PT_volume_viewport_display_slicing
for cls in [panel.WISP_PT_volume, child] + closed:
    bpy.utils.unregister_class(cls)
for cls in closed:
    cls.bl_options = set(getattr(cls, "bl_options", set())) | {"DEFAULT_CLOSED"}
for cls in closed + [child, panel.WISP_PT_volume]:
    bpy.utils.register_class(cls)

# The scene: the cloud, a sun and a sky, as bench/blender_gallery.py has it.
for ob in list(bpy.data.objects):
    bpy.data.objects.remove(ob)
sc = bpy.context.scene
bpy.ops.wisp.add_cloud()
cloud = bpy.context.active_object
cloud.wisp.params_cloud.seed = 11
cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
sc.collection.objects.link(cam)
cam.location = (2.0, -11.0, 1.5)
cam.rotation_euler = (mathutils.Vector((0, 0, 0.2)) - cam.location).to_track_quat(
    "-Z", "Y").to_euler()
sc.camera = cam
sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
sc.collection.objects.link(sun)
sun.location = (3, -3, 5)
sun.rotation_euler = (0.75, 0.0, -0.5)  # from above, behind the viewer's left
sun.data.energy = 8.0
sc.world = sc.world or bpy.data.worlds.new("World")
sc.world.use_nodes = True
bg = sc.world.node_tree.nodes["Background"]
bg.inputs["Color"].default_value = (0.25, 0.4, 0.75, 1)
bg.inputs["Strength"].default_value = 1.0
sc.render.engine = "CYCLES"
sc.cycles.preview_samples = 32
sc.cycles.use_preview_denoising = False
for o in bpy.context.view_layer.objects:
    o.select_set(o == cloud)
bpy.context.view_layer.objects.active = cloud


def areas(win):
    return {a.type: a for a in win.screen.areas}


def move_edge(win, x, y, delta):
    """Drags the area edge through window point (x, y) by delta pixels
    (right/up positive)."""
    with bpy.context.temp_override(window=win, screen=win.screen):
        bpy.ops.screen.area_move(x=x, y=y, delta=delta)


def park_pointer(win):
    """Puts the pointer on the edge between the viewport and the Properties
    editor: over no region, so screen.area_move's poll (no active region)
    passes."""
    p = areas(win)["PROPERTIES"]
    win.event_simulate("MOUSEMOVE", "NOTHING", x=p.x - 1, y=p.y + p.height // 3)


def pointer_away(win):
    """Moves the pointer onto the Shader Editor's empty canvas, so no button
    in the Properties editor is left highlighted or shows a tooltip."""
    n = areas(win)["NODE_EDITOR"]
    win.event_simulate("MOUSEMOVE", "NOTHING", x=n.x + n.width - 40, y=n.y + 40)


def layout(win):
    """A tall Properties editor on the right; on the left the 3D viewport
    above a Shader Editor with the cloud's material (the timeline's place)."""
    a = areas(win)
    props = a["PROPERTIES"]
    move_edge(win, props.x - 1, props.y + props.height // 3, props.width - PROPS_WIDTH)
    a = areas(win)
    outl = a["OUTLINER"]
    move_edge(win, outl.x + outl.width // 2, outl.y - 1, outl.height - OUTLINER_HEIGHT)
    a = areas(win)
    t, v = a["DOPESHEET_EDITOR"], a["VIEW_3D"]
    move_edge(win, t.x + t.width // 2, t.y + t.height, v.height - VIEWPORT_HEIGHT)
    a = areas(win)
    a["PROPERTIES"].spaces.active.context = "DATA"
    bottom = a["DOPESHEET_EDITOR"]
    bottom.type = "NODE_EDITOR"
    bottom.spaces.active.tree_type = "ShaderNodeTree"
    v3d = a["VIEW_3D"].spaces.active
    v3d.shading.type = "RENDERED" if shading == "rendered" else "SOLID"
    r3d = v3d.region_3d
    r3d.view_perspective = "PERSP"
    r3d.view_location = (0.0, 0.0, 0.25)
    r3d.view_rotation = mathutils.Euler((1.30, 0.0, 0.30)).to_quaternion()
    r3d.view_distance = 6.5
    v3d.lens = 50


def frame_nodes(win):
    for ar in win.screen.areas:
        if ar.type == "NODE_EDITOR":
            reg = next(r for r in ar.regions if r.type == "WINDOW")
            with bpy.context.temp_override(window=win, area=ar, region=reg):
                bpy.ops.node.view_all()


def redraw(win):
    for ar in win.screen.areas:
        ar.tag_redraw()


# One step per timer call; each returns the delay to the next.
state = {"t0": time.time(), "step": 0, "baked_at": None}


def tick():
    try:
        win = bpy.context.window_manager.windows[0]
        step = state["step"]
        if step == 0:
            park_pointer(win)  # the event is handled before the next call
        elif step == 1:
            layout(win)
        elif step == 2:
            pointer_away(win)
        elif step == 3:
            frame_nodes(win)  # once the new editor has its size
        elif state["baked_at"] is None:
            # The live bake runs on the add-on's worker; the add-on's timer
            # loads the file.  Done when the Volume has its grid.
            if cloud.wisp.bake_error:
                fail("the bake failed: " + cloud.wisp.bake_error)
            vol = cloud.data
            if cloud.wisp.bake_ms > 0 and vol.grids.is_loaded and len(vol.grids) > 0:
                state["baked_at"] = time.time()
                frame_nodes(win)
                log("bake landed after %.1f s (%.0f ms bake)" % (
                    time.time() - state["t0"], cloud.wisp.bake_ms))
            elif time.time() - state["t0"] > 300:
                fail("no baked grid after 300 s")
            redraw(win)
            return 0.5
        elif time.time() - state["baked_at"] < settle:
            redraw(win)  # let the viewport render accumulate its samples
            return 1.0
        else:
            a = areas(win)
            geo = {t: {"x": a[t].x, "y": a[t].y, "w": a[t].width, "h": a[t].height}
                   for t in ("VIEW_3D", "PROPERTIES", "NODE_EDITOR")}
            geo["window"] = {"w": win.width, "h": win.height}
            with bpy.context.temp_override(window=win, area=a["VIEW_3D"]):
                bpy.ops.screen.screenshot(filepath=out)
            with open(os.path.splitext(out)[0] + ".json", "w") as f:
                json.dump(geo, f)
            log("wrote", out, json.dumps(geo))
            bpy.ops.wm.quit_blender()
            return None
        state["step"] += 1
        return 0.5
    except Exception as e:  # a timer that raises is just dropped: stop loudly
        import traceback
        traceback.print_exc()
        fail(str(e))


bpy.app.timers.register(tick, first_interval=2.0)
