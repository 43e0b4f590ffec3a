"""Add > Volume > wisp Cloud's submenu of cloud types, the Cloud type
sub-panel's type, seed and Randomise seed, and wisp Cloud Layer: each
produces the library's generated cloud (the same primitives as
wisp.cloud_generate, float32 within 1e-6 relative), a flat-base cut at the
base plane, and a preview grid that is not empty."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402

import wisp_blender_test as T  # noqa: E402

T.setup()
from wisp_clouds import bake as wb  # noqa: E402
from wisp_clouds import binding  # noqa: E402
w = binding.wisp
names = [t.name for t in w.cloud_types()]
T.check(len(names) == 6 and "cumulonimbus" in names, "the library's six cloud types: %s" % names)

# The submenu lists every type through wisp.add_cloud_type.
T.check(hasattr(bpy.types, "VIEW3D_MT_wisp_cloud"), "the wisp Cloud submenu is registered")


def same_shapes(ob, prims):
    if len(ob.wisp.shapes) != len(prims):
        return False
    for s, q in zip(ob.wisp.shapes, prims):
        for a in range(3):
            if abs(s.center[a] - q["center"][a]) > 1e-6 * (1 + abs(q["center"][a])) or \
                    abs(s.radii[a] - q["radii"][a]) > 1e-6 * (1 + abs(q["radii"][a])):
                return False
    return True


T.check(bpy.ops.wisp.add_cloud_type(type="cumulus_congestus", seed=3) == {"FINISHED"},
        "add a cumulus congestus")
ob = bpy.context.active_object
g = ob.wisp_gen
t = [t for t in w.cloud_types() if t.name == "cumulus_congestus"][0]
size = tuple(v * g.scale for v in t.default_size)
prims = w.cloud_generate("cumulus_congestus", seed=3, size=size)
T.check(g.type == "cumulus_congestus" and g.seed == 3 and g.generated == "cumulus_congestus",
        "the object keeps its type and seed")
T.check(same_shapes(ob, prims), "its shapes are the generator's %d primitives" % len(prims))
base = ob.wisp.params_cloud.base
want = w.cloud_type_base(0.0, ob.wisp.bounds_min, ob.wisp.bounds_max)
T.check(0.0 < base < 0.5 and abs(base - want) < 1e-6, "the base cut at the base plane: %g" % base)
T.check(abs(ob.wisp.params_cloud.frequency - 2.0 / (t.billow * size[2])) < 1e-4,
        "the noise scaled to the billow size")
wb.wait_idle()
T.check(ob.data.grids.is_loaded and ob.wisp.bake_error == "", "the preview baked: %s"
        % ob.wisp.bake_error)

# Randomise seed: a new seed, a new layout.
old = [tuple(s.center) for s in ob.wisp.shapes]
bpy.context.view_layer.objects.active = ob
T.check(bpy.ops.wisp.randomise_seed() == {"FINISHED"}, "randomise the seed")
T.check(g.seed != 3, "a new seed: %d" % g.seed)
T.check(same_shapes(ob, w.cloud_generate("cumulus_congestus", seed=g.seed, size=size))
        and [tuple(s.center) for s in ob.wisp.shapes] != old, "and the generator's new cloud")

# The type drop-down lays it out as another type.
g.type = "altocumulus"
t2 = [t for t in w.cloud_types() if t.name == "altocumulus"][0]
size2 = tuple(v * g.scale for v in t2.default_size)
T.check(g.generated == "altocumulus" and
        same_shapes(ob, w.cloud_generate("altocumulus", seed=g.seed, size=size2)),
        "the type drop-down re-lays it out as altocumulus")

# An unknown type is a reported error, not a crash.
try:
    r = bpy.ops.wisp.add_cloud_type(type="cumulus_tallus")
    raised = None
except RuntimeError as e:
    raised = str(e)
T.check(raised is not None and "cumulus_tallus" in raised, "an unknown type is reported: %s" % raised)

# wisp Cloud Layer.
T.check(bpy.ops.wisp.add_cloud_layer() == {"FINISHED"}, "add a cloud layer")
lay = bpy.context.active_object
T.check(lay.wisp.model == "cloud_layer", "its model is cloud_layer")
T.check(tuple(lay.wisp.bounds_min)[2] == lay.wisp.params_cloud_layer.base and
        tuple(lay.wisp.bounds_max)[2] == lay.wisp.params_cloud_layer.top,
        "its bounds lie between base and top")
wb.wait_idle()
T.check(lay.data.grids.is_loaded and lay.wisp.bake_error == "", "the layer's preview baked: %s"
        % lay.wisp.bake_error)
T.done()
