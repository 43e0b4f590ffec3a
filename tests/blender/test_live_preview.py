"""Add a cloud, change a parameter and see the grid change; keyframe a
parameter and see the frame handler re-bake from the evaluated value."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402

import wisp_blender_test as T  # noqa: E402

addon = T.setup()
from wisp_clouds import binding, spec  # noqa: E402

T.check(binding.available(), "library loaded: " + binding.error)
T.check(bpy.ops.wisp.add_cloud() == {"FINISHED"}, "bpy.ops.wisp.add_cloud")
ob = bpy.context.active_object
vol = ob.data
ob.wisp.preview_res = 24  # keep the test quick on a loaded machine
T.check(ob.type == "VOLUME" and ob.wisp.enabled and ob.wisp.model == "cloud", "a wisp cloud")
T.check(vol.grids.is_loaded and "density" in [g.name for g in vol.grids],
        "the Volume shows a grid named density (%s)" % vol.grids.error_message)
mat = vol.materials[0]
T.check(any(n.bl_idname == "ShaderNodeVolumePrincipled" for n in mat.node_tree.nodes),
        "Principled Volume material")

# Optics -> Principled Volume: with Cycles' sigma_s = D C and
# sigma_t = D (C + (1 - C)(1 - sqrt(Ca))), D = k * density, the material must
# give sigma_s = d S and sigma_t = d (A + S) per channel (material.py).
path_before_optics = vol.filepath
ob.wisp.absorption = 0.3
ob.wisp.scattering_color = (1.0, 0.8, 0.5)
ob.wisp.scattering = 2.0
pv = mat.node_tree.nodes["wisp Principled Volume"]
k = pv.inputs["Density"].default_value
C = pv.inputs["Color"].default_value
Ca = pv.inputs["Absorption Color"].default_value
for ch, S in enumerate((2.0, 1.6, 1.0)):
    T.check(abs(k * C[ch] - S) < 1e-5, "channel %d: k C = S = %g" % (ch, S))
    st = k * (C[ch] + (1 - C[ch]) * (1 - Ca[ch] ** 0.5))
    T.check(abs(st - (0.3 + S)) < 1e-5, "channel %d: sigma_t / d = A + S = %g (got %g)"
            % (ch, 0.3 + S, st))
T.check(vol.filepath == path_before_optics, "optics edits update the material, not the grid")

# Defaults come from the library's table, not from Python.
for info in binding.wisp.params("cloud"):
    v = getattr(ob.wisp.params_cloud, info.name)
    if info.type == "enum":  # a menu: its item's number is the value
        v = ob.wisp.params_cloud.bl_rna.properties[info.name].enum_items[v].value
    T.check(abs(float(v) - info.default) <= 1e-6 * max(1.0, abs(info.default)),
            "default of %s is the table's %g" % (info.name, info.default))
rna = ob.wisp.params_cloud.bl_rna.properties["octaves"]
info = {p.name: p for p in binding.wisp.params("cloud")}["octaves"]
T.check(rna.hard_min == info.min and rna.hard_max == info.max and rna.description.startswith(
    info.help), "octaves range and tooltip from the table")

a0, b0 = T.read_grid(bpy.path.abspath(vol.filepath))
path0 = vol.filepath
ob.wisp.params_cloud.density = ob.wisp.params_cloud.density * 0.5
T.check(vol.filepath != path0 and not os.path.exists(path0),
        "a parameter change re-baked into a new file and removed the old one")
a1, b1 = T.read_grid(bpy.path.abspath(vol.filepath))
T.check(a1.shape == a0.shape and b1 == b0, "same voxels and bounds")
nz = a0 > 0
T.check(np.allclose(a1[nz], 0.5 * a0[nz], rtol=1e-5),
        "halving density halves every voxel (the grid changed as asked)")

ob.wisp.params_cloud.seed = 7
a2, _ = T.read_grid(bpy.path.abspath(vol.filepath))
T.check(not np.array_equal(a2 > 0, a1 > 0) or not np.allclose(a2, a1),
        "a new seed changes the grid")

# Keyframes: update= callbacks do not fire for fcurves; the handler must.
sc = bpy.context.scene
g = ob.wisp.params_cloud
g.density = 2.0
g.keyframe_insert("density", frame=1)
g.density = 6.0
g.keyframe_insert("density", frame=3)
sc.frame_set(1)
T.check(abs(ob.evaluated_get(bpy.context.evaluated_depsgraph_get()).wisp.params_cloud.density
            - 2.0) < 1e-6, "frame 1 evaluates density 2")
f1, _ = T.read_grid(bpy.path.abspath(vol.filepath))
sc.frame_set(3)
f3, _ = T.read_grid(bpy.path.abspath(vol.filepath))
nz = f1 > 0
T.check(nz.any() and np.allclose(f3[nz], 3.0 * f1[nz], rtol=1e-5),
        "frame_change_post re-baked from the evaluated keyframed density (6 vs 2)")

# The preview equals the library's own bake of the same settings.
w = binding.wisp
d = spec.volume_dict(ob)
dims = spec.dims_for(d["bounds"]["min"], d["bounds"]["max"], ob.wisp.preview_res)
with w.Context() as ctx:
    s = w.Scene({"volumes": [d]}, context=ctx)
    want = w.bake(s.volume(0), dims)
arr = np.zeros_like(want)
got, gb = T.read_grid(bpy.path.abspath(vol.filepath))
# The reader returns the active bounding box: place it back.
h = [(d["bounds"]["max"][i] - d["bounds"]["min"][i]) / dims[i] for i in range(3)]
from wisp_clouds import vdb  # noqa: E402
placed_min = vdb.placed(want, (d["bounds"]["min"], d["bounds"]["max"]))[0]
i0 = [int(round((gb[0][i] - placed_min[i]) / h[i])) for i in range(3)]
arr[i0[2]:i0[2] + got.shape[0], i0[1]:i0[1] + got.shape[1], i0[0]:i0[0] + got.shape[2]] = got
T.check(np.array_equal(arr, want), "viewport grid == library bake, voxel for voxel")

# The threaded path the UI uses: rapid edits supersede running bakes and
# only the newest generation reaches the Volume.
from wisp_clouds import bake as wb  # noqa: E402
ob.animation_data_clear()
wb.synchronous = False
ob.wisp.preview_res = 48
before = vol.filepath
for dens in (1.0, 2.0, 3.0, 4.0, 5.0, 7.5):
    ob.wisp.params_cloud.density = dens
T.check(vol.filepath == before, "edits return at once; the bake runs on the worker")
T.check(wb.wait_idle(30.0), "the worker finishes")
last = wb._latest[ob.name]
T.check(vol.filepath.endswith("%06d.vdb" % last), "the Volume shows the newest generation")
cache = os.path.dirname(bpy.path.abspath(vol.filepath))
left = [f for f in os.listdir(cache) if f.startswith("wisp_Cloud_preview_")]
T.check(left == [os.path.basename(vol.filepath)], "superseded bakes left no files: %s" % left)
d = spec.volume_dict(ob)
dims = spec.dims_for(d["bounds"]["min"], d["bounds"]["max"], 48)
with w.Context() as ctx:
    want = w.bake(w.Scene({"volumes": [d]}, context=ctx).volume(0), dims)
got, _ = T.read_grid(bpy.path.abspath(vol.filepath))
T.check(abs(float(got.max()) - float(want.max())) <= 1e-6 * float(want.max()) and
        abs(float(got.sum()) - float(want.sum())) <= 1e-4 * float(want.sum()),
        "and its grid is the last edit's (density 7.5)")
wb.synchronous = None

# Child empties as shapes: an empty parented to the cloud adds a blob, and
# moving it re-bakes (depsgraph_update_post: no wisp property changed).
ob.wisp.preview_res = 24
emp = bpy.data.objects.new("puff", None)
bpy.context.scene.collection.objects.link(emp)
emp.parent = ob
emp.empty_display_size = 0.8
emp.location = (1.6, 0.0, 0.8)
bpy.context.view_layer.update()
ob.wisp.use_child_empties = True
d = spec.volume_dict(ob)
last = d["shape"][-1]
T.check(last["type"] == "blob" and np.allclose(last["center"], [1.6, 0.0, 0.8], atol=1e-5)
        and abs(last["radius"] - 0.8) < 1e-5,
        "a child empty becomes a blob at its local position: %s" % last)
p_before = vol.filepath
emp.location = (-1.6, 0.0, 0.8)
bpy.context.view_layer.update()
T.check(vol.filepath != p_before, "moving the empty re-baked the cloud")

T.check(bpy.ops.wisp.add_steam() == {"FINISHED"}, "bpy.ops.wisp.add_steam")
st = bpy.context.active_object
T.check(st.wisp.model == "gas" and st.data.grids.is_loaded, "steam volume baked")
T.done()
