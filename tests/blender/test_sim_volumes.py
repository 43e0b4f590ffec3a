"""The add-on on Volumes the user brought: a Mantaflow smoke and fire
domain baked here, and a Volume object reading the user's own .vdb.

Mantaflow: a 2 m domain at resolution 32 with a sphere emitting smoke and
fire, baked for 8 frames by stepping the frames (the replay cache writes
<cache>/data/fluid_data_####.vdb: 2-3 s).  Its wisp (grid) panel renders
density with flame as a blackbody emission grid; "Match material" gives
Cycles the same Principled Volume.  For frames 4, 6 and 8, Cycles (volume
bounces 0) and wisp's Render preview (single scattering) render the domain
at 160x120 under a sun: the centroid of each picture's luminance above the
background (the plume) must lie within 1 pixel of Cycles' on both axes,
Cycles' own two-seed spread under a third of that.  A domain scaled
(1.25, 1, 0.8) and moved, unrotated, is checked the same way at frame 8.
A rotated and scaled domain needs volume transforms (the scene format's
"transform" key): it runs when the library reads that key, and is skipped
with that reason when it does not.

POV-Ray: the export of frame 8's scene (the domain's smoke and its flame
as an emitting media) rendered by POV-Ray matches wisp's pov37 render,
MAE <= 0.002 (povray/crosscheck.py, as the povray tier).

The user's .vdb: a Volume object reading a fire .vdb made with Debian's
python3-openvdb renders in Render preview (its flame shows) and exports.

wisp never changes a file it did not write: every cache file's bytes, the
Volume's filepath and the domain's cache folder setting are the same
afterwards, and a re-bake forced on the user's Volume (its wisp volume
switched on from Python) is refused without repointing it."""
import hashlib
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
from wisp_clouds import bake, binding, export_pov, scene_dict  # noqa: E402

sys.path.insert(0, os.path.join(T.SOURCE, "povray"))
import crosscheck  # noqa: E402

W, H = 160, 120
CYCLES_SPP = 32
sc = bpy.context.scene
sc.render.resolution_x, sc.render.resolution_y, sc.render.resolution_percentage = W, H, 100
sc.render.image_settings.file_format = "OPEN_EXR"
sc.render.image_settings.color_depth = "32"
sc.view_settings.view_transform = "Standard"
cy = sc.cycles
cy.use_adaptive_sampling = False
cy.samples = CYCLES_SPP
cy.max_bounces = 1
cy.volume_bounces = 0
cy.pixel_filter_type = "BOX"
cy.filter_width = 1.0
sc.wisp_settings.preview_light = "single"


def digest(folder):
    out = {}
    for root, _dirs, files in os.walk(folder):
        for f in files:
            p = os.path.join(root, f)
            out[p] = hashlib.sha256(open(p, "rb").read()).hexdigest()
    return out


def cycles(seed, tag):
    cy.seed = seed
    p = os.path.join(T.TMP, "cycles_%s_%d.exr" % (tag, seed))
    sc.render.filepath = p
    bpy.ops.render.render(write_still=True)
    return T.load_pixels(p)[::-1, :, :3].astype(np.float64)


def preview():
    res = bpy.ops.wisp.render_preview(percentage=100)
    T.check(res == {"FINISHED"}, "Render preview")
    img = bpy.data.images["wisp preview"]
    px = np.empty(W * H * 4, np.float32)
    img.pixels.foreach_get(px)
    return px.reshape(H, W, 4)[::-1, :, :3].astype(np.float64)


def centroid(img, bg):
    lum = np.clip((img - bg) @ np.array([0.2126, 0.7152, 0.0722]), 0, None)
    ys, xs = np.mgrid[0:H, 0:W]
    t = lum.sum()
    return np.array([(lum * xs).sum() / t, (lum * ys).sum() / t])


# ---- a Mantaflow domain -----------------------------------------------------
def make_domain(name, cache, location=(0.0, 0.0, 1.0), scale=(1.0, 1.0, 1.0), rotation=(0, 0, 0)):
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=location)
    dom = bpy.context.object
    dom.name = name
    dom.scale = scale
    dom.rotation_euler = rotation
    m = dom.modifiers.new("Fluid", "FLUID")
    m.fluid_type = "DOMAIN"
    ds = m.domain_settings
    ds.domain_type = "GAS"
    ds.resolution_max = 32
    ds.cache_directory = cache
    ds.cache_type = "REPLAY"
    ds.cache_data_format = "OPENVDB"
    ds.cache_frame_start, ds.cache_frame_end = 1, 8
    flow_at = dom.matrix_world @ mathutils.Vector((0.0, 0.0, -0.6))
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.25, location=flow_at)
    fl = bpy.context.object
    fl.name = name + "_flow"
    f = fl.modifiers.new("Fluid", "FLUID")
    f.fluid_type = "FLOW"
    f.flow_settings.flow_type = "BOTH"
    f.flow_settings.flow_behavior = "INFLOW"
    fl.hide_render = True
    for fr in range(1, 9):
        sc.frame_set(fr)
    if not os.path.exists(os.path.join(cache, "data", "fluid_data_0008.vdb")) and \
            not bpy.app.binary_path:
        # measured with PyPI's bpy 5.3.1: its Mantaflow scripts fail
        # ("'LevelsetGrid' object has no attribute 'setConst'") and bake nothing
        print("SKIP: Mantaflow bakes nothing in Blender as a Python module (bpy %s); this test "
              "runs in Blender itself" % bpy.app.version_string)
        sys.stdout.flush()
        os._exit(0)
    T.check(os.path.exists(os.path.join(cache, "data", "fluid_data_0008.vdb")),
            "%s: Mantaflow wrote its OpenVDB cache" % name)
    g = dom.wisp_grid
    g.enabled = True
    g.density = 4.0
    g.emission_grid = "flame"
    g.temperature = 1800.0
    dom.wisp.absorption = 0.2
    dom.wisp.scattering_color = (1.0, 1.0, 1.0)
    dom.wisp.scattering = 0.8
    T.check(bpy.ops.object.select_all(action="DESELECT") == {"FINISHED"}, "deselect")
    bpy.context.view_layer.objects.active = dom
    T.check(bpy.ops.wisp.grid_material() == {"FINISHED"}, "%s: Match material" % name)
    return dom


cam, sun = T.add_camera_and_sun(location=(0.3, -5.5, 1.6), target=(0.0, 0.0, 1.0))
cam.data.sensor_fit = "HORIZONTAL"
sun.data.energy = 4.0 * np.pi
bgn = sc.world.node_tree.nodes["Background"]
bgn.inputs["Color"].default_value = (0.02, 0.03, 0.06, 1.0)
BG = np.array(bgn.inputs["Color"].default_value[:3])

cache = os.path.join(T.TMP, "manta")
dom = make_domain("domain", cache)
ds = dom.modifiers["Fluid"].domain_settings
before = digest(cache)
cache_setting = ds.cache_directory


def compare_placement(tag, frames):
    worst = 0.0
    for fr in frames:
        sc.frame_set(fr)
        c1, c2 = cycles(1, "%s%d" % (tag, fr)), cycles(2, "%s%d" % (tag, fr))
        w = preview()
        a, b, m = centroid(c1, BG), centroid(c2, BG), centroid(w, BG)
        spread = np.abs(a - b).max()
        off = np.abs(m - 0.5 * (a + b)).max()
        worst = max(worst, off)
        print("%s frame %d: Cycles centroid %s (seeds %.3f px apart), wisp %s: %.3f px" % (
            tag, fr, 0.5 * (a + b), spread, m, off))
        T.check(spread < 1.0 / 3, "%s frame %d: Cycles' two seeds agree to %.3f px" % (tag, fr, spread))
        T.check(off <= 1.0, "%s frame %d: wisp's plume within 1 px of Cycles' (%.3f px)"
                % (tag, fr, off))
        lum = (w - BG) @ np.array([0.2126, 0.7152, 0.0722])
        T.check((lum > 0.02).sum() > 50, "%s frame %d: the plume shows (%d px)"
                % (tag, fr, (lum > 0.02).sum()))
    return worst


compare_placement("domain", (4, 6, 8))

# POV-Ray's render of the export of frame 8 against wisp's pov37
sc.frame_set(8)
doc = scene_dict.scene_dict(sc, bpy.context.evaluated_depsgraph_get(), W // 2, H // 2)
T.check(any("emission_grid" in v for v in doc["volumes"]), "the domain's flame is an emission grid")
sp = os.path.join(T.TMP, "domain8.json")
with open(sp, "w") as f:
    json.dump(doc, f)
r = crosscheck.crosscheck(sp, work=os.path.join(T.TMP, "x8"), wisp=os.environ.get("WISP_CLI"),
                          res=48, tolerance=0.01)
print("domain frame 8 export: mae %.5f max %.4f within %.4f" % (r["mae"], r["max"], r["within"]))
T.check(r["pov_warnings"] == [], "POV-Ray warns of nothing")
T.check(r["mae"] <= 0.002, "POV-Ray's render of the export matches pov37 (MAE %.5f)" % r["mae"])
os.makedirs(os.path.join(T.TMP, "pov"))
pov = export_pov.export(bpy.context, os.path.join(T.TMP, "pov", "sim.pov"), animation=True,
                        frame_start=6, frame_end=8)
T.check(len(pov) == 3 and all(os.path.exists(p) for p in pov), "a frame range exports: %s" % pov)
T.check(all("domain_emission" in open(p).read() for p in pov), "each frame carries its flame")

# wisp changed nothing of Mantaflow's (checked before the next bake: a
# replay cache's domain re-simulates when the scene goes back to frame 1)
T.check(digest(cache) == before, "Mantaflow's cache files are unchanged (%d files)" % len(before))
T.check(ds.cache_directory == cache_setting, "the domain's cache folder is unchanged")

# scaled and moved, not rotated: the bounds carry it
dom.hide_render = True
dom2 = make_domain("domain_scaled", os.path.join(T.TMP, "manta2"), location=(0.3, 0.2, 0.9),
                   scale=(1.25, 1.0, 0.8))
compare_placement("scaled", (8,))
dom2.hide_render = True

# rotated and scaled: needs volume transforms
with binding.wisp.Context() as ctx:
    try:
        binding.wisp.Scene({"volumes": [{"model": "uniform", "transform": {
            "matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}}]}, context=ctx)
        has_transform, why = True, ""
    except binding.wisp.WispError as e:
        has_transform = False
        why = str(e)
if has_transform:
    dom3 = make_domain("domain_rotated", os.path.join(T.TMP, "manta3"), location=(0.1, 0.0, 1.0),
                       scale=(1.2, 1.0, 0.8), rotation=(0.0, np.radians(20.0), np.radians(30.0)))
    compare_placement("rotated", (8,))
    dom3.hide_render = True
else:
    print("SKIP rotated domain: the scene format has no volume \"transform\" key yet (%s)" % why)


# ---- the user's own .vdb ----------------------------------------------------
for ob in (dom,):
    ob.hide_render = True
user = os.path.join(T.TMP, "user")
os.makedirs(user)
WRITER = """
import sys, numpy as np, pyopenvdb as vdb
path = sys.argv[1]
n = 20
i = np.arange(n, dtype=np.float32)
X, Y, Z = np.meshgrid(i, i, i, indexing="ij")
c = (n - 1) / 2.0
smoke = np.clip(1 - np.sqrt((X - c) ** 2 + (Y - c) ** 2 + ((Z - c) * 0.8) ** 2) / (n / 2), 0, None)
flame = np.clip(1 - np.sqrt((X - c) ** 2 + (Y - c) ** 2 + (Z - c + 4) ** 2) / (n / 3.5), 0, None)
grids = []
for name, a in (("density", 0.8 * smoke), ("flame", flame)):
    g = vdb.FloatGrid(0.0)
    g.name = name
    g.gridClass = vdb.GridClass.FOG_VOLUME
    g.transform = vdb.createLinearTransform(voxelSize=0.06)
    g.copyFromArray(a.astype(np.float32), ijk=(-10, -10, 0), tolerance=0)
    grids.append(g)
vdb.write(path, grids=grids)
"""
vpath = os.path.join(user, "fire.vdb")
env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
res = subprocess.run(["/usr/bin/python3", "-c", WRITER, vpath], capture_output=True, text=True,
                     env=env)
T.check(res.returncode == 0, "Debian's python3-openvdb writes the user's .vdb (%s)"
        % res.stderr.strip()[-300:])
ubefore = digest(user)
vol = bpy.data.volumes.new("user_fire")
vol.filepath = vpath
uob = bpy.data.objects.new("user_fire", vol)
sc.collection.objects.link(uob)
vol.grids.load()
uob.wisp_grid.enabled = True
uob.wisp_grid.emission_grid = "flame"
uob.wisp_grid.temperature = 3000.0
uob.wisp_grid.density = 3.0
uob.wisp.scattering = 0.0  # sooty smoke that only absorbs: the flame's own light
uob.wisp.absorption = 1.0
img = preview()
reddest = img.reshape(-1, 3)[np.argsort((img[..., 0] - img[..., 2]).ravel())[-20:]]
T.check(reddest[:, 0].mean() > 2 * reddest[:, 2].mean(),
        "the user's fire shows its flame in Render preview (%s)" % reddest.mean(0))
pov = export_pov.export(bpy.context, os.path.join(T.TMP, "pov", "user.pov"))
T.check(os.path.exists(pov[0]) and "user_fire_emission" in open(pov[0]).read(),
        "the user's .vdb exports with its flame")
# a re-bake forced on it from Python is refused, and the Volume keeps its file
uob.wisp.enabled = True
err = bake.request(uob, scene=sc)
T.check("never repoints" in err, "a forced re-bake is refused: %s" % err)
uob.wisp.enabled = False
T.check(vol.filepath == vpath, "the user's Volume still reads %s" % vol.filepath)
T.check(digest(user) == ubefore, "the user's .vdb is unchanged")
T.done()
# Every check has run.  Blender 3.4 does not quit cleanly after Mantaflow
# ran in the session (measured: "can't clean grid cache, some grids are
# still in use" from Mantaflow's solver at exit, or with the domains
# removed first a crash in addon_utils.disable_all), which would fail the
# run; so the test ends the process itself.
sys.stdout.flush()
sys.stderr.flush()
os._exit(0)
