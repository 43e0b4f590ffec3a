"""The macro-shape panel is the library's primitive table: the type menu
lists its rows (names, titles, help), the panel draws the properties of the
row's keys, and the scene dict the add-on hands the library carries exactly
the row's keys, a box's corners from its centre and half extents; each
shape's dict is then read by the library (wisp.Volume), which refuses any
key its row lacks."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402

import wisp_blender_test as T  # noqa: E402

T.setup()
from wisp_clouds import binding, props, spec  # noqa: E402

w = binding.wisp
kinds = w.primitive_kinds()
items = [(i.identifier, i.name, i.description)
         for i in props.WISP_PG_shape.bl_rna.properties["type"].enum_items]
T.check(items == [(k.name, k.title, k.help) for k in kinds],
        "the type menu is the primitive table: %s" % [i[0] for i in items])

T.check(bpy.ops.wisp.add_cloud() == {"FINISHED"}, "add a cloud")
ob = bpy.context.active_object
p = ob.wisp
p.shapes.clear()
p.use_child_empties = False
for k in kinds:
    s = p.shapes.add()
    s.type = k.name
    s.center = (0.25, -0.5, 0.125)
    s.radius, s.radii, s.strength, s.rounding = 0.75, (0.5, 0.25, 0.375), 1.5, 0.125
shapes = spec.volume_dict(ob)["shape"]
for k, d in zip(kinds, shapes):
    T.check(list(d) == ["type"] + [key.name for key in k.keys],
            "%s: the dict has the row's keys %s" % (k.name, list(d)[1:]))
    fields = props.shape_fields(k)
    T.check(all(hasattr(p.shapes[0], f) for f in fields),
            "%s: the panel draws %s" % (k.name, fields))
box = next(d for d in shapes if d["type"] == "box")
T.check(box["min"] == [-0.25, -0.75, -0.25] and box["max"] == [0.75, -0.25, 0.5],
        "the box's corners are centre -/+ half extents: %s %s" % (box["min"], box["max"]))
v = w.Volume("cloud", bounds=((-2, -2, -2), (2, 2, 2)), primitives=shapes)
T.check(v.density(0.25, -0.5, 0.125) >= 0.0, "the library takes every shape dict (%d)" % len(shapes))
T.done()
