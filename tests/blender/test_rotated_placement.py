"""A rotated and scaled add-on cloud: wisp's Render preview puts it where
Cycles does.  The object is turned about all three axes and stretched, so a
dropped rotation (or a transposed or inverted matrix) moves and reshapes
the cloud's silhouette; both images are 160x120, and the brightness
centroid of what differs from the sky (|pixel - sky| summed over the
channels, a weight that does not care how either renderer shades) must
agree within 1 pixel on each axis.  Light: "single" scattering in wisp,
Cycles with volume bounces 0, so both show one bounce and the same
silhouette; the centroid's own noise at 32 Cycles samples is far below a
pixel (measured in the log as the two-seed spread).  The silhouette's
orientation (the principal axis of the same weight's second moments) must
agree within 2 degrees.  And against the same object with its location and
scale but no rotation (what the add-on rendered when it dropped rotation)
the orientation must differ by more than 5 degrees, so the test can fail."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402

import wisp_blender_test as T  # noqa: E402

T.setup()
W, H = 160, 120

T.check(bpy.ops.wisp.add_cloud() == {"FINISHED"}, "add a cloud")
ob = bpy.context.active_object
cam, sun = T.add_camera_and_sun(location=(0.0, -9.0, 0.8))
sc = bpy.context.scene
sun.data.energy = 4.0 * np.pi
bg = sc.world.node_tree.nodes["Background"]
bg.inputs["Color"].default_value = (0.25, 0.35, 0.55, 1.0)
sky = np.array(bg.inputs["Color"].default_value[:3])
r = sc.render
r.resolution_x, r.resolution_y, r.resolution_percentage = W, H, 100
cy = sc.cycles
cy.samples = 32
cy.use_adaptive_sampling = False
cy.max_bounces = 1
cy.volume_bounces = 0
cy.diffuse_bounces = cy.glossy_bounces = cy.transmission_bounces = 0
cy.transparent_max_bounces = 64
cy.pixel_filter_type = "BOX"
cy.filter_width = 1.0
r.image_settings.file_format = "OPEN_EXR"
r.image_settings.color_depth = "32"


def centroid(img):
    w = np.abs(img - sky).sum(axis=2)
    w = np.where(w > 0.02, w, 0.0)
    ys, xs = np.mgrid[0:H, 0:W]
    return np.array([(w * xs).sum() / w.sum(), (w * ys).sum() / w.sum()])


def axis_angle(img):
    """Degrees of the principal axis of the weight's second moments."""
    w = np.abs(img - sky).sum(axis=2)
    w = np.where(w > 0.02, w, 0.0)
    ys, xs = np.mgrid[0:H, 0:W]
    cx, cyy = centroid(img)
    dx, dy = xs - cx, ys - cyy
    a, b, c = (w * dx * dx).sum(), (w * dx * dy).sum(), (w * dy * dy).sum()
    return np.degrees(0.5 * np.arctan2(2 * b, a - c))


def cycles(seed):
    cy.seed = seed
    path = os.path.join(T.TMP, "cycles_%d.exr" % seed)
    r.filepath = path
    bpy.ops.render.render(write_still=True)
    return T.load_pixels(path)[::-1, :, :3].astype(np.float64)


def preview():
    st = sc.wisp_settings
    st.preview_light = "single"
    res = bpy.ops.wisp.render_preview(percentage=100)
    T.check(res == {"FINISHED"}, "Render preview")
    img = bpy.data.images["wisp preview"]
    px = np.empty(W * H * 4, np.float32)
    img.pixels.foreach_get(px)
    return px.reshape(H, W, 4)[::-1, :, :3].astype(np.float64)


ob.scale = (1.4, 0.8, 1.0)
ob.location = (0.4, 0.0, 0.2)
bpy.context.view_layer.update()
unturned = preview()
ob.rotation_euler = (np.radians(25.0), np.radians(-20.0), np.radians(40.0))
bpy.context.view_layer.update()
T.check(not ob.wisp.bake_error, "baked: %s" % (ob.wisp.bake_error or "ok"))
i1, i2 = cycles(1), cycles(2)
c1, c2 = centroid(i1), centroid(i2)
wi = preview()
w = centroid(wi)
np.save(os.path.join(T.TMP, "images.npy"), np.stack([unturned, wi, i1]))
print("centroids (x, y pixels): Cycles %s and %s (seed spread %.3f), wisp %s, unrotated wisp %s"
      % (c1, c2, np.abs(c1 - c2).max(), w, centroid(unturned)))
T.check(np.abs(w - 0.5 * (c1 + c2)).max() <= 1.0,
        "rotated cloud: wisp's centroid %s within 1 pixel of Cycles' %s" % (w, 0.5 * (c1 + c2)))
aw, ac1, ac2, au = axis_angle(wi), axis_angle(i1), axis_angle(i2), axis_angle(unturned)
print("principal axis (degrees): Cycles %.2f and %.2f, wisp %.2f, unrotated wisp %.2f"
      % (ac1, ac2, aw, au))
T.check(abs(aw - 0.5 * (ac1 + ac2)) <= 2.0, "orientation: wisp %.2f, Cycles %.2f degrees"
        % (aw, 0.5 * (ac1 + ac2)))
T.check(abs(aw - au) > 5.0, "the rotation turns the silhouette (%.2f against %.2f degrees "
        "unrotated)" % (aw, au))
T.done()
