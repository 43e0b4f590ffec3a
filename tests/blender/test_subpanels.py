"""The wisp panel folds into sub-panels as Blender's own Properties editors
do: shape, noise, motion, optics and bake under the main panel, which keeps
the model and its density and edge parameters.  Every parameter of every
model of the library is drawn in exactly one of them."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402

import wisp_blender_test as T  # noqa: E402

T.setup()
from wisp_clouds import binding, panel  # noqa: E402

subs = ["WISP_PT_shape", "WISP_PT_noise", "WISP_PT_motion", "WISP_PT_optics", "WISP_PT_bake"]
for name in subs:
    cls = getattr(bpy.types, name, None)
    T.check(cls is not None and cls.bl_parent_id == "WISP_PT_volume",
            "%s is registered under the wisp panel" % name)
T.check(getattr(bpy.types, "WISP_PT_motion").bl_options == {"DEFAULT_CLOSED"},
        "Motion starts folded")

w = binding.wisp
for m in w.models():
    names = [p.name for p in m.params]
    g = panel.param_groups(names)
    drawn = g["edges"] + g["noise"] + g["motion"]
    T.check(sorted(drawn) == sorted(names) and len(drawn) == len(set(drawn)),
            "%s: each of its %d parameters in exactly one group" % (m.name, len(names)))
cloud = panel.param_groups([p.name for p in w.params("cloud")])
T.check(cloud["noise"] == ["seed", "basis", "frequency", "octaves", "lacunarity", "gain"],
        "the cloud's noise rows fold into Noise: %s" % cloud["noise"])
T.check(cloud["motion"] == ["wind_x", "wind_y", "wind_z", "evolve"],
        "its wind and evolution into Motion: %s" % cloud["motion"])
T.check("density" in cloud["edges"] and "wispiness" in cloud["edges"],
        "density and the edge parameters stay in the main panel")

# The sub-panels show for a wisp volume only.
T.check(bpy.ops.wisp.add_cloud() == {"FINISHED"}, "add a cloud")
ctx = bpy.context
for name in subs:
    T.check(getattr(bpy.types, name).poll(ctx), "%s shows for a wisp cloud" % name)
bpy.ops.object.volume_add()
T.check(not any(getattr(bpy.types, name).poll(bpy.context) for name in subs),
        "and none for a Volume that is not wisp's")

# A cloud layer over kilometres says its viewport grid is a reduced preview;
# a cloud of a few metres says nothing.
cloud = next(o for o in bpy.data.objects if o.type == "VOLUME" and o.wisp.enabled)
T.check(panel.preview_note(cloud.wisp) == "", "a cloud's panel has no preview note")
T.check(bpy.ops.wisp.add_cloud_layer() == {"FINISHED"}, "add a cloud layer")
layer = bpy.context.active_object
note = panel.preview_note(layer.wisp)
size = max(layer.wisp.bounds_max[a] - layer.wisp.bounds_min[a] for a in range(3))
T.check("reduced preview" in note and "%.0f m voxels" % (size / layer.wisp.preview_res) in note,
        "the layer's panel notes its reduced preview: %r" % note)
T.check(layer.data.grids.is_loaded and layer.wisp.bake_error == "",
        "and the layer's preview is baked (%.0f ms)" % layer.wisp.bake_ms)
T.done()
