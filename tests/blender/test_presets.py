"""Presets through Blender's own preset system: the wisp panel's preset
menu saves the active cloud's model, parameters and optics into a preset
file, and loading it brings them back after they were changed.  The
user's scripts folder is a temporary one (BLENDER_USER_SCRIPTS, read by
Blender at each call), so no file of the user's is touched."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402

import wisp_blender_test as T  # noqa: E402

T.setup()
os.environ["BLENDER_USER_SCRIPTS"] = os.path.join(T.TMP, "scripts")
from wisp_clouds import presets  # noqa: E402

T.check(bpy.ops.wisp.add_cloud() == {"FINISHED"}, "add a cloud")
ob = bpy.context.active_object
p = ob.wisp
T.check("p.params_cloud.wispiness" in presets.preset_values() and "p.phase" in presets.preset_values(),
        "a preset stores the model's table parameters and the optics")
p.params_cloud.density = 7.25
p.params_cloud.wispiness = 0.8
p.absorption = 0.125
T.check(bpy.ops.wisp.preset_add(name="Storm Front") == {"FINISHED"}, "save a preset")
folder = os.path.join(T.TMP, "scripts", "presets", presets.PRESET_SUBDIR)
files = os.listdir(folder) if os.path.isdir(folder) else []
T.check(files == ["Storm_Front.py"], "it is a file in the user's presets folder: %s" % files)

p.params_cloud.density = 1.0
p.params_cloud.wispiness = 0.1
p.absorption = 0.5
T.check(bpy.ops.script.execute_preset(filepath=os.path.join(folder, "Storm_Front.py"),
                                      menu_idname="WISP_MT_presets") == {"FINISHED"}, "load it")
T.check(abs(p.params_cloud.density - 7.25) < 1e-6 and abs(p.params_cloud.wispiness - 0.8) < 1e-6
        and abs(p.absorption - 0.125) < 1e-6,
        "its values come back: %g %g %g" % (p.params_cloud.density, p.params_cloud.wispiness,
                                            p.absorption))
T.check(ob.data.grids.is_loaded and p.bake_error == "", "and the cloud re-bakes from them")
T.done()
