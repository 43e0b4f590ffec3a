"""An enum parameter of a model's table (the noise basis) is a menu of the
library's names in the panel, and the scene dict the add-on hands the
library carries its integer, which reads as the name.  A new volume's
optics start at the library's artist defaults (wisp.optics(),
wisp.default_phase(artist=True))."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402

import wisp_blender_test as T  # noqa: E402

T.setup()
from wisp_clouds import binding, spec  # noqa: E402

w = binding.wisp
T.check(bpy.ops.wisp.add_cloud() == {"FINISHED"}, "add a cloud")
ob = bpy.context.active_object
group = ob.wisp.params_cloud
basis = next(p for p in w.params("cloud") if p.name == "basis")
prop = group.bl_rna.properties["basis"]
T.check(prop.type == "ENUM" and [i.identifier for i in prop.enum_items] == list(basis.choices),
        "basis is a menu of the library's names: %s" % [i.identifier for i in prop.enum_items])
T.check(group.basis == basis.choices[int(basis.default)], "its default is the table's (%s)" % group.basis)
group.basis = "worley_f1"
d = spec.volume_dict(ob)
T.check(d["params"]["basis"] == 3.0, "the scene dict carries its integer: %r" % d["params"]["basis"])
artist = {o.name: o.artist_default for o in w.optics()}
T.check(abs(ob.wisp.absorption - artist["absorption"]) < 1e-7 and
        abs(ob.wisp.scattering - artist["scattering"]) < 1e-7,
        "absorption %g and scattering %g are the library's artist defaults"
        % (ob.wisp.absorption, ob.wisp.scattering))
T.check(ob.wisp.phase == w.default_phase(artist=True), "the phase starts as %s" % ob.wisp.phase)
T.done()
