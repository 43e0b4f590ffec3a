"""File > Export > wisp POV-Ray writes .pov + df3 through the library, and
POV-Ray renders it showing the cloud; a frame range gets per-frame names."""
import math
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402

import wisp_blender_test as T  # noqa: E402

T.setup()
T.check(bpy.ops.wisp.add_cloud() == {"FINISHED"}, "add a cloud")
ob = bpy.context.active_object
ob.wisp.preview_res = 16
ob.wisp.final_res = 24
ob.wisp.params_cloud.density = 20.0
T.add_camera_and_sun()
sc = bpy.context.scene
sc.render.resolution_x, sc.render.resolution_y, sc.render.resolution_percentage = 48, 32, 100

pov = os.path.join(T.TMP, "scene.pov")
have_povray = shutil.which("povray") is not None
r = bpy.ops.wisp.export_pov(filepath=pov, run_povray=have_povray)
T.check(r == {"FINISHED"}, "bpy.ops.wisp.export_pov")
T.check(os.path.exists(pov), "scene.pov written")
df3 = os.path.join(T.TMP, "scene_wisp_Cloud.df3")
T.check(os.path.exists(df3), "one df3 per volume named <stem>_<volume>.df3")
# df3 header: three big-endian 16-bit sizes; 24 along the longest side.
with open(df3, "rb") as f:
    dims = [int.from_bytes(f.read(2), "big") for _ in range(3)]
# The exporter may pad every side with zero voxels (POV-Ray's interpolation
# wraps at the edges): 24 plus at most a few.
T.check(24 <= max(dims) <= 32 and dims[0] > dims[1] > dims[2],
        "df3 has the final resolution along the longest side (x): %s" % dims)
text = open(pov).read()
T.check("scene_wisp_Cloud.df3" in text and "camera" in text and "light_source" in text,
        "the .pov names the df3, a camera and the sun")

if have_povray:
    img = bpy.data.images.get("wisp POV-Ray")
    T.check(img is not None and tuple(img.size) == (48, 32), "POV-Ray's picture loaded (48x32)")
    px = np.empty(48 * 32 * 4, np.float32)
    img.pixels.foreach_get(px)
    px = px.reshape(32, 48, 4)[:, :, :3]
    corner = np.mean([px[:4, :4].mean(axis=(0, 1)), px[-4:, -4:].mean(axis=(0, 1))], axis=0)
    dev = np.abs(px - corner).mean(axis=2)
    cov = float((dev[12:21, 16:34] > 0.03).mean())
    T.check(cov > 0.5, "POV-Ray shows the cloud: %.0f%% of the centre differs from the sky"
            % (100 * cov))
else:
    print("povray not installed: render step skipped")

sc.frame_start, sc.frame_end = 1, 2
r = bpy.ops.wisp.export_pov(filepath=os.path.join(T.TMP, "anim.pov"), animation=True)
T.check(r == {"FINISHED"}, "export a frame range")
names = sorted(f for f in os.listdir(T.TMP) if f.startswith("anim"))
T.check(names == ["anim_0001.pov", "anim_0001_wisp_Cloud_0001.df3", "anim_0002.pov",
                  "anim_0002_wisp_Cloud_0002.df3"],
        "one .pov and one per-frame df3 per frame: %s" % names)

# What wisp cannot carry over is said, not silently dropped: a single
# volume has nothing to report, rotated or not; a rotated one carries
# its object's matrix as the volume's transform, and the .pov its matrix.
from wisp_clouds import scene_dict, spec  # noqa: E402
T.check(scene_dict.limitations(sc) == "", "nothing to warn about: %r" % scene_dict.limitations(sc))
ob.rotation_euler = (0.0, 0.0, 0.5)
bpy.context.view_layer.update()
T.check(scene_dict.limitations(sc) == "", "a rotation is no limitation: %r" % scene_dict.limitations(sc))
d = spec.volume_dict(ob, world=True)
m = d.get("transform", {}).get("matrix")
T.check(m is not None and abs(m[0][1] + math.sin(0.5)) < 1e-6,
        "the rotated volume carries matrix_world: %r" % (m,))
r = bpy.ops.wisp.export_pov(filepath=os.path.join(T.TMP, "turned.pov"))
T.check(r == {"FINISHED"}, "export the rotated volume")
T.check("// wisp's transform of the volume, in POV-Ray's axes\n  matrix <"
        in open(os.path.join(T.TMP, "turned.pov")).read(),
        "the container is placed by POV-Ray's matrix")
T.done()
