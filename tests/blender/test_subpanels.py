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
T.done()
