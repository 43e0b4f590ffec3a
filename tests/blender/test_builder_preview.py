"""Render preview and the POV-Ray export build their library scene through
the scene builder (the add-on's core/build.py), no scene JSON: the peer is
what the add-on did before, the same scene description read by the
library's JSON reader (wisp.Scene(description)).  Same bits: the preview's
pixels in every light mode and every exported file are identical, tolerance 0.  Then a
fire: a Volume object reading a .vdb made with Debian's python3-openvdb,
its flame grid the emission grid, previews through the builder too (no
note of the reader), bit for bit as the reader's picture."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402

import wisp_blender_test as T  # noqa: E402

T.setup()
from wisp_clouds import binding, scene_dict  # noqa: E402
from wisp_clouds.core import build  # noqa: E402

w = binding.wisp
T.check(bpy.ops.wisp.add_cloud() == {"FINISHED"}, "add a cloud")
ob = bpy.context.active_object
ob.wisp.preview_res = 16
ob.wisp.final_res = 16
ob.scale = (1.2, 1.2, 1.2)
cam, sun = T.add_camera_and_sun()
pt = bpy.data.objects.new("bulb", bpy.data.lights.new("bulb", "POINT"))
pt.location = (2.0, -4.0, 3.0)
pt.data.energy = 300.0
bpy.context.scene.collection.objects.link(pt)
sc = bpy.context.scene
sc.render.resolution_x, sc.render.resolution_y, sc.render.resolution_percentage = 32, 20, 100
st = sc.wisp_settings
st.preview_samples, st.preview_seed = 4, 3
sc.cycles.volume_bounces = sc.cycles.max_bounces = 4


def reader_pixels(doc, dg):
    """The preview as the add-on rendered it before: the description
    through the JSON reader, in Blender's pixel order."""
    with w.Context() as ctx:
        s = w.Scene(doc, context=ctx, name="blender scene")
        a = w.render(s, time=scene_dict.scene_time(sc, dg)).copy()
    out = np.ones(a.shape[:2] + (4,), np.float32)
    out[:, :, :3] = a[::-1]
    return out.ravel()


ran = []
for mode in ("single", "multiple", "path"):
    st.preview_light = mode
    dg = bpy.context.evaluated_depsgraph_get()
    doc = scene_dict.scene_dict(sc, dg, 32, 20, 1, sky_light=True)
    gaps = build.missing(doc)
    T.check(gaps == [], "%s: the builder takes the whole description (%s)" % (mode, gaps))
    T.check(bpy.ops.wisp.render_preview(percentage=100) == {"FINISHED"}, "Render preview, %s"
            % mode)
    px = np.empty(32 * 20 * 4, np.float32)
    bpy.data.images["wisp preview"].pixels.foreach_get(px)
    want = reader_pixels(doc, dg)
    T.check(want.reshape(20, 32, 4)[:, :, :3].std() > 0.01, "%s: the reader's picture shows "
            "the cloud (std %.3f)" % (mode, want.reshape(20, 32, 4)[:, :, :3].std()))
    T.check((px == want).all(), "%s: the builder's preview is the reader's, bit for bit "
            "(largest difference %g)" % (mode, np.abs(px - want).max()))
    ran.append(mode)
T.check(ran == ["single", "multiple", "path"], "every light mode compared: %s" % ran)

# The export: every file the builder's scene writes is the reader's.
dg = bpy.context.evaluated_depsgraph_get()
doc = scene_dict.scene_dict(sc, dg)
a, b = os.path.join(T.TMP, "reader"), os.path.join(T.TMP, "builder")
os.makedirs(a)
os.makedirs(b)
with w.Context() as ctx:
    w.export_pov(w.Scene(doc, context=ctx, name="blender scene", base_dir=a),
                 os.path.join(a, "s.pov"), res=16, time=scene_dict.scene_time(sc, dg))
T.check(bpy.ops.wisp.export_pov(filepath=os.path.join(b, "s.pov"), resolution=16) == {"FINISHED"},
        "export through the builder")
fa, fb = sorted(os.listdir(a)), sorted(os.listdir(b))
T.check(fa == fb and len(fa) == 2, "the same files: %s" % fb)
for f in fa:
    T.check(open(os.path.join(a, f), "rb").read() == open(os.path.join(b, f), "rb").read(),
            "%s: identical bytes" % f)

# A fire: the user's .vdb with a flame grid, previewed through the builder.
WRITER = """
import sys, numpy as np, pyopenvdb as vdb
n = 14
i = np.arange(n, dtype=np.float32)
X, Y, Z = np.meshgrid(i, i, i, indexing="ij")
c = (n - 1) / 2.0
smoke = np.clip(1 - np.sqrt((X - c) ** 2 + (Y - c) ** 2 + (Z - c) ** 2) / (n / 2), 0, None)
m = 7
j = np.arange(m, dtype=np.float32)
X, Y, Z = np.meshgrid(j, j, j, indexing="ij")
flame = np.clip(1.2 - np.sqrt((X - 3) ** 2 + (Y - 3) ** 2 + (Z - 2) ** 2) / 3, 0, None)
grids = []
for name, a, ijk in (("density", 0.8 * smoke, (-7, -7, 0)), ("flame", flame, (-3, -4, 1))):
    g = vdb.FloatGrid(0.0)
    g.name = name
    g.gridClass = vdb.GridClass.FOG_VOLUME
    g.transform = vdb.createLinearTransform(voxelSize=0.08)
    g.copyFromArray(a.astype(np.float32), ijk=ijk, tolerance=0)
    grids.append(g)
vdb.write(sys.argv[1], grids=grids)
"""
vpath = os.path.join(T.TMP, "fire.vdb")
env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
res = subprocess.run(["/usr/bin/python3", "-c", WRITER, vpath], capture_output=True, text=True,
                     env=env)
T.check(res.returncode == 0, "Debian's python3-openvdb writes the fire's .vdb (%s)"
        % res.stderr.strip()[-300:])
ob.hide_render = True
vol = bpy.data.volumes.new("user_fire")
vol.filepath = vpath
uob = bpy.data.objects.new("user_fire", vol)
uob.rotation_euler = (0.0, 0.0, 0.5)  # a turned fire: the flame is placed as the smoke is
uob.scale = (3.0, 3.0, 3.0)
sc.collection.objects.link(uob)
vol.grids.load()
uob.wisp_grid.enabled = True
uob.wisp_grid.emission_grid = "flame"
uob.wisp_grid.temperature = 3000.0
uob.wisp_grid.density = 1.5
uob.wisp.scattering = 0.0  # sooty smoke that only absorbs: the flame's own light
uob.wisp.absorption = 1.0
st.preview_light = "single"
dg = bpy.context.evaluated_depsgraph_get()
doc = scene_dict.scene_dict(sc, dg, 32, 20, 1, sky_light=True)
T.check([v["name"] for v in doc["volumes"] if "emission_grid" in v] == ["user_fire"],
        "the fire's flame is an emission grid: %s" % [v["name"] for v in doc["volumes"]])
T.check(build.missing(doc) == [], "the builder takes the fire (%s)" % build.missing(doc))
with w.Context() as ctx:
    T.check(build.library_scene(w, ctx, doc)[1] == "", "no note: the fire is not read by the reader")
T.check(bpy.ops.wisp.render_preview(percentage=100) == {"FINISHED"}, "Render preview, fire")
px = np.empty(32 * 20 * 4, np.float32)
bpy.data.images["wisp preview"].pixels.foreach_get(px)
want = reader_pixels(doc, dg)
rgb = want.reshape(20, 32, 4)[:, :, :3]
T.check((rgb[..., 0] - rgb[..., 2]).max() > 0.3, "the reader's fire glows orange (red - blue "
        "%.3f)" % (rgb[..., 0] - rgb[..., 2]).max())
T.check((px == want).all(), "fire: the builder's preview is the reader's, bit for bit "
        "(largest difference %g)" % np.abs(px - want).max())
T.done()
