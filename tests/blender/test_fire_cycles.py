"""Fire against Cycles: a smoke grid with a flame grid, as Blender's
Principled Volume renders it with the flame as its Temperature Attribute
(Blackbody Intensity 1, Temperature T), and wisp's render of the same .vdb
with "emission_grid" (the same blackbody settings).

The data is made here with Debian's python3-openvdb: a ball of smoke, a hotter core of flame below its middle and
reaching out of the smoke's block at the bottom, so the flame is seen both
through smoke and bare.  The smoke only absorbs (Principled Volume's Color
and Absorption Color black give extinction = density), so the picture is
emission and extinction alone, with no light-unit mapping in it; Cycles'
volume bounces are 0.  Blender draws a .vdb's voxels
compat.vdb_voxel_offset() voxels off OpenVDB's placement; the wisp scene's
bounds move the same way (the flame grid follows, as "emission_grid"
follows its volume's bounds).

The bound: MAE <= 0.01 over the flame region (pixels where Cycles' mean
of two seeds has red above 0.05), and Cycles' own noise there (the MAE
between its two seeds) under a third of it, or the check would mean
nothing.  The flame shows: its region holds at least 100 pixels and is
red-orange in both."""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import mathutils  # noqa: E402
import numpy as np  # noqa: E402

import wisp_blender_test as T  # noqa: E402

T.setup()
from wisp_clouds import compat  # noqa: E402

if bpy.app.version[:2] != (3, 4):
    # wisp's blackbody colours are Blender 3.4's (emitter.h); measured in
    # 5.3.1 at 16 samples: Cycles' own two-seed noise 0.0125 (above the
    # bound's third) and the flame's mean red 4% above wisp's, which this
    # comparison cannot tell from a change in Cycles' blackbody
    print("SKIP: the fire comparison is against Blender 3.4's Cycles (this is %s)"
          % bpy.app.version_string)
    sys.exit(0)

H = 0.05
N = 24
KELVIN = 3200.0
DENSITY = 4.0
W, HGT = 160, 120

i = np.arange(N, dtype=np.float32)
X, Y, Z = np.meshgrid(i, i, i, indexing="ij")
c = (N - 1) / 2.0
r = np.sqrt((X - c) ** 2 + (Y - c) ** 2 + ((Z - c) * 0.8) ** 2) / (N / 2)
smoke = np.clip(1.0 - r, 0, None) * 0.8
rf = np.sqrt((X - c) ** 2 + (Y - c) ** 2 + (Z - c + 4) ** 2) / (N / 3.5)
flame = np.clip(1.0 - rf, 0, None)
path = os.path.join(T.TMP, "fire.vdb")
# The .vdb is written by Debian's python3-openvdb in a process of its own:
# the Python running this script (Blender's, or PyPI's bpy) need not have
# OpenVDB's binding.
np.save(os.path.join(T.TMP, "smoke.npy"), smoke.astype(np.float32))
np.save(os.path.join(T.TMP, "flame.npy"), flame.astype(np.float32))
WRITER = """
import sys, numpy as np, pyopenvdb as vdb
tmp, path, h = sys.argv[1], sys.argv[2], float(sys.argv[3])
grids = []
for name, origin in (("density", (0, 0, 0)), ("flame", (0, 0, -4))):
    g = vdb.FloatGrid(0.0)
    g.name = name
    g.gridClass = vdb.GridClass.FOG_VOLUME
    g.transform = vdb.createLinearTransform(voxelSize=h)
    g.copyFromArray(np.load(tmp + "/" + ("smoke" if name == "density" else name) + ".npy"),
                    ijk=origin, tolerance=0)
    grids.append(g)
vdb.write(path, grids=grids)
"""
env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
res = subprocess.run(["/usr/bin/python3", "-c", WRITER, T.TMP, path, repr(H)],
                     capture_output=True, text=True, env=env)
T.check(res.returncode == 0 and os.path.exists(path),
        "Debian's python3-openvdb writes the fire .vdb (%s)" % res.stderr.strip()[-300:])

# ---- Cycles -----------------------------------------------------------------
sc = bpy.context.scene
vol = bpy.data.volumes.new("fire")
vol.filepath = path
ob = bpy.data.objects.new("fire", vol)
sc.collection.objects.link(ob)
vol.grids.load()
T.check(vol.grids.is_loaded, "the fire grids load (%s)" % vol.grids.error_message)
filepath_before = vol.filepath

mat = bpy.data.materials.new("fire")
mat.use_nodes = True
nt = mat.node_tree
nt.nodes.clear()
out = nt.nodes.new("ShaderNodeOutputMaterial")
pv = nt.nodes.new("ShaderNodeVolumePrincipled")
pv.inputs["Color"].default_value = (0.0, 0.0, 0.0, 1.0)
pv.inputs["Absorption Color"].default_value = (0.0, 0.0, 0.0, 1.0)
pv.inputs["Density"].default_value = DENSITY
pv.inputs["Blackbody Intensity"].default_value = 1.0
pv.inputs["Temperature"].default_value = KELVIN
pv.inputs["Emission Strength"].default_value = 0.0
pv.inputs["Density Attribute"].default_value = "density"
pv.inputs["Temperature Attribute"].default_value = "flame"
nt.links.new(pv.outputs["Volume"], out.inputs["Volume"])
vol.materials.append(mat)

loc = mathutils.Vector((0.6, -2.6, 0.55))
target = mathutils.Vector((0.6, 0.6, 0.45))
fov = 38.0
cam = bpy.data.objects.new("cam", bpy.data.cameras.new("cam"))
sc.collection.objects.link(cam)
cam.location = loc
cam.rotation_euler = (target - loc).to_track_quat("-Z", "Y").to_euler()
cam.data.sensor_fit = "HORIZONTAL"
cam.data.angle = np.radians(fov)
sc.camera = cam
if sc.world is None:
    sc.world = bpy.data.worlds.new("World")
wt = compat.world_node_tree(sc.world)
if wt is not None:
    wt.nodes["Background"].inputs["Strength"].default_value = 0.0
else:
    sc.world.color = (0.0, 0.0, 0.0)
rs = sc.render
rs.resolution_x, rs.resolution_y, rs.resolution_percentage = W, HGT, 100
rs.image_settings.file_format = "OPEN_EXR"
rs.image_settings.color_depth = "32"
sc.view_settings.view_transform = "Standard"
cy = sc.cycles
cy.samples = 16
cy.use_adaptive_sampling = False
cy.max_bounces = 0
cy.volume_bounces = 0
cy.pixel_filter_type = "BOX"
cy.filter_width = 1.0
cy.volume_step_rate = 1.0


def cycles(seed):
    cy.seed = seed
    p = os.path.join(T.TMP, "cycles_fire_%d.exr" % seed)
    rs.filepath = p
    bpy.ops.render.render(write_still=True)
    return T.load_pixels(p)[::-1, :, :3].astype(np.float64)


c1, c2 = cycles(1), cycles(2)
T.check(vol.filepath == filepath_before, "the Volume's filepath is unchanged")

# ---- wisp ------------------------------------------------------------------
shift = -compat.vdb_voxel_offset() * H  # where this Blender draws the voxels
lo = [-H / 2 + shift] * 3
hi = [(N - 0.5) * H + shift] * 3
scene = {
    "image": {"width": W, "height": HGT},
    "camera": {"position": list(loc), "look_at": list(target), "fov": fov},
    "background": [0, 0, 0],
    "volumes": [{"name": "fire", "model": "grid", "file": path,
                 "bounds": {"min": lo, "max": hi},
                 "params": {"density": DENSITY},
                 "optics": {"absorption": [1, 1, 1], "scattering": [0, 0, 0]},
                 "emission_grid": {"grid": "flame", "temperature": KELVIN, "intensity": 1.0}}],
    "march": {"step": H / 8},
}
sp = os.path.join(T.TMP, "fire.json")
with open(sp, "w") as f:
    json.dump(scene, f)
wout = os.path.join(T.TMP, "wisp_fire.pfm")
cli = os.environ.get("WISP_CLI", "wisp")
res = subprocess.run([cli, "render", sp, "-o", wout, "--quiet", "--spp", "4"],
                     capture_output=True, text=True)
T.check(res.returncode == 0, "wisp renders the fire scene (%s)" % res.stderr.strip())
raw = open(wout, "rb").read().split(b"\n", 3)
ww, hh = map(int, raw[1].split())
w = np.frombuffer(raw[3][:ww * hh * 12], dtype="<f4").reshape(hh, ww, 3)[::-1].astype(np.float64)

cm = 0.5 * (c1 + c2)
print("max Cycles %s wisp %s" % (cm.reshape(-1, 3).max(0), w.reshape(-1, 3).max(0)))
np.save(os.path.join(T.TMP, "fire_cycles.npy"), cm)
np.save(os.path.join(T.TMP, "fire_wisp.npy"), w)
flame_px = cm[:, :, 0] > 0.05
n = int(flame_px.sum())
noise = np.abs(c1 - c2)[flame_px].mean()
mae = np.abs(w - cm)[flame_px].mean()
print("fire: %d flame pixels; Cycles noise MAE %.4f; wisp vs Cycles MAE %.4f; "
      "mean Cycles %s wisp %s" % (n, noise, mae, cm[flame_px].mean(0), w[flame_px].mean(0)))
T.check(n >= 100, "the flame shows: %d pixels with red above 0.05" % n)
T.check(noise < 0.01 / 3, "Cycles' own noise %.4f is under a third of the bound" % noise)
T.check(mae <= 0.01, "wisp's fire within MAE 0.01 of Cycles' on the flame (%.4f)" % mae)
for what, img in (("Cycles", cm), ("wisp", w)):
    m = img[flame_px].mean(0)
    T.check(m[0] > 2 * m[2], "%s's flame is red-orange (%s)" % (what, m))
print("passed", T.passed)
