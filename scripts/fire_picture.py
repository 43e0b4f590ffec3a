"""scripts/fire_picture.py: the picture of a Mantaflow fire frame that
docs/models.md shows, rendered by wisp, by Cycles and by POV-Ray side by
side (docs/images/mantaflow_fire_side.png).

    WISP_LIBRARY=build/native/libwisp.so PYTHONHOME=/usr \\
        blender -b --factory-startup --python-exit-code 1 --python scripts/fire_picture.py \\
        -- [OUT.png]

Bakes a Mantaflow smoke and fire domain (resolution 48, 20 frames, the
replay cache in a temporary folder), gives the domain wisp's grid settings
(density with flame as a blackbody emission grid) and the matching
Principled Volume (the add-on's Match material), then renders frame 20 at
320x240 three times: wisp's Render preview (the exact integrator, single
scattering), Cycles (volume bounces 0, 64 samples) and POV-Ray 3.7 of the
add-on's export (16-bit linear PNG; media method 3 at 30 samples,
where its default 10 under-samples the sun's path through the
smoke).  All three are linear; the picture
shows them through the sRGB curve, left to right."""
import os
import subprocess
import sys
import tempfile

import bpy
import mathutils
import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.append(os.path.join(ROOT, "blender_addon"))
sys.path.append(os.path.join(ROOT, "povray"))
import addon_utils  # noqa: E402

addon_utils.enable("wisp_clouds", default_set=True)
from wisp_clouds import export_pov  # noqa: E402
from pngread import read_png  # noqa: E402
from crosscheck import write_png8  # noqa: E402

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
OUT = argv[0] if argv else os.path.join(ROOT, "docs", "images", "mantaflow_fire_side.png")
W, H, FRAME = 320, 240, 16
tmp = tempfile.mkdtemp(prefix="wisp_fire_")

for ob in list(bpy.data.objects):
    bpy.data.objects.remove(ob)
sc = bpy.context.scene
sc.wisp_settings.cache_dir = os.path.join(tmp, "wisp_cache")
bpy.ops.mesh.primitive_cube_add(size=2.0, location=(0.0, 0.0, 1.5))
dom = bpy.context.object
dom.name = "fire"
dom.scale = (1.0, 1.0, 1.5)
ds = dom.modifiers.new("Fluid", "FLUID")
ds.fluid_type = "DOMAIN"
d = ds.domain_settings
d.domain_type = "GAS"
d.resolution_max = 48
d.cache_directory = os.path.join(tmp, "manta")
d.cache_type = "REPLAY"
d.cache_data_format = "OPENVDB"
d.cache_frame_start, d.cache_frame_end = 1, FRAME
d.use_noise = False
bpy.ops.mesh.primitive_uv_sphere_add(radius=0.22, location=(0.0, 0.0, 0.35))
fl = bpy.context.object
f = fl.modifiers.new("Fluid", "FLUID")
f.fluid_type = "FLOW"
f.flow_settings.flow_type = "BOTH"
f.flow_settings.flow_behavior = "INFLOW"
fl.hide_render = True
for fr in range(1, FRAME + 1):
    sc.frame_set(fr)

g = dom.wisp_grid
g.enabled = True
g.density = 5.0
g.emission_grid = "flame"
g.temperature = 2500.0
dom.wisp.absorption = 0.6
dom.wisp.scattering_color = (0.9, 0.9, 0.9)
dom.wisp.scattering = 0.4
bpy.context.view_layer.objects.active = dom
bpy.ops.wisp.grid_material()

cam = bpy.data.objects.new("cam", bpy.data.cameras.new("cam"))
sc.collection.objects.link(cam)
cam.location = (0.4, -5.2, 1.4)
cam.rotation_euler = (mathutils.Vector((0.0, 0.0, 1.2)) - cam.location).to_track_quat(
    "-Z", "Y").to_euler()
cam.data.sensor_fit = "HORIZONTAL"
sc.camera = cam
sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
sc.collection.objects.link(sun)
sun.rotation_euler = (0.7, 0.2, 0.5)
sun.data.energy = 0.8 * 4.0 * np.pi
sc.world = sc.world or bpy.data.worlds.new("World")
sc.world.use_nodes = True
bg = sc.world.node_tree.nodes["Background"]
bg.inputs["Color"].default_value = (0.015, 0.02, 0.035, 1.0)
bg.inputs["Strength"].default_value = 1.0

r = sc.render
r.engine = "CYCLES"
r.resolution_x, r.resolution_y, r.resolution_percentage = W, H, 100
r.image_settings.file_format = "OPEN_EXR"
r.image_settings.color_depth = "32"
sc.view_settings.view_transform = "Standard"
cy = sc.cycles
cy.device = "CPU"
cy.samples = 64
cy.use_denoising = False
cy.use_adaptive_sampling = False
cy.max_bounces = 1
cy.volume_bounces = 0
sc.wisp_settings.preview_light = "single"
sc.frame_set(FRAME)

r.filepath = os.path.join(tmp, "cycles.exr")
bpy.ops.render.render(write_still=True)
img = bpy.data.images.load(r.filepath)
cyc = np.array(img.pixels[:], np.float64).reshape(H, W, 4)[::-1, :, :3]

bpy.ops.wisp.render_preview(percentage=100)
pv = bpy.data.images["wisp preview"]
wsp = np.array(pv.pixels[:], np.float64).reshape(H, W, 4)[::-1, :, :3]

# the add-on's export, with POV-Ray's media sampling raised from its default
# 10 samples (too few for the light's path through thick smoke to match the
# exact integrator's shadows) to 30
from wisp_clouds import binding, scene_dict  # noqa: E402
w = binding.require()
doc = scene_dict.scene_dict(sc, bpy.context.evaluated_depsgraph_get())
doc["march"] = {"pov37": {"intervals": 1, "samples": 30}}
pov = os.path.join(tmp, "fire.pov")
with w.Context() as ctx:
    w.export_pov(w.Scene(doc, context=ctx, name="fire", base_dir=tmp), pov, res=64)
png = os.path.join(tmp, "fire_pov.png")
subprocess.run(["povray", "+I" + pov, "+O" + png, "+W%d" % W, "+H%d" % H, "-D", "-V", "+FN16",
                "File_Gamma=1.0", "+Q9"], cwd=tmp, check=True, capture_output=True)
_w, _h, rows = read_png(png)
povi = np.array([[p[:3] for p in row] for row in rows], np.float64)

gap = np.full((H, 4, 3), 1.0)
side = np.concatenate([wsp, gap, cyc, gap, povi], axis=1)
write_png8(OUT, [[tuple(px) for px in row] for row in np.clip(side, 0.0, 1.0)])
flame = cyc[..., 0] > 0.1
for name, im in (("wisp", wsp), ("Cycles", cyc), ("POV-Ray", povi)):
    print("%s: mean %s, flame region mean %s" % (name, im.reshape(-1, 3).mean(0),
                                                 im[flame].mean(0) if flame.any() else "-"))
print("MAE wisp-Cycles %.4f, wisp-POV-Ray %.4f; wrote %s" % (
    np.abs(wsp - cyc).mean(), np.abs(wsp - povi).mean(), OUT))
sys.stdout.flush()
os._exit(0)  # Blender 3.4 does not quit cleanly after Mantaflow (tests/blender/test_sim_volumes.py)
