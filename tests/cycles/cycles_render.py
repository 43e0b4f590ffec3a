"""cycles_render.py: renders a wisp scene file in Blender Cycles and writes
its linear float pixels as a .npy array of shape (height, width, 3), row 0
at the top (as wisp's images), float32.

Run inside Blender (Debian's 3.4, headless):

    blender -b --factory-startup -noaudio --python-exit-code 1 \
        --python cycles_render.py -- SCENE.json OUT.npy \
        [--spp N] [--seed S ...] [--bounces B] [--width W --height H] [--threads T]
        [--volume-step-rate R]

With several seeds, OUT must contain `{seed}`; each seed is one render.

Only the subset of the scene format that wisp and Cycles share exactly is
accepted (scene_subset.py reads it); anything else is an error naming the
scene file and the JSON path:

- `camera`: `type` perspective (horizontal `fov`) or orthographic (`width`),
  `position`, `look_at`, `up`; all given explicitly (wisp's default framing
  is not reproduced here).
- `image.width`, `image.height` (overridden by --width/--height).
- `background`: a constant colour; `ambient` must be 0 (Cycles has no
  unshadowed ambient).
- `sky_light`: true makes the background light the volume (Cycles' world);
  otherwise the world is seen only by camera rays.
- `lights`: none, or directional lights (`direction`, `color`, `angle` in
  degrees, the angular diameter, default 0).
- `volumes`: `uniform` boxes, or `grid` volumes reading a .vdb `file`
  (its float grid `density`, bounds from the file), with `optics`
  absorption, scattering, extinction, phase isotropic or hg; no emission.

The conversions (measured, docs/rendering.md "Cross-checks against
Cycles"):

- wisp's phase functions follow POV-Ray and have no 1/(4 pi) (isotropic is
  1); Cycles' integrate to 1 over the sphere. A sun of wisp colour c is
  therefore a Cycles sun of strength 4 pi c. The world is not affected:
  wisp's sky light is radiance, as Cycles' world colour.
- wisp's sigma_t = d (A + x S) and sigma_s = d S per channel; Cycles gets a
  Volume Scatter node (colour x density = sigma_s) plus a Volume Absorption
  node (colour (1 - c) x density = sigma_a = sigma_t - sigma_s), so sigma_t
  and the albedo are exact per channel.
- A .vdb grid is a Volume object of the file, its shader's densities the
  grid's value (an Attribute node reading `density`) times the sigma_s
  and sigma_a above, so the medium is the grid model's. wisp reads the
  .vdb as OpenVDB does (value (i, j, k) at the transform of the index
  point, trilinear between voxel centres); Blender before 5.0 draws the
  grid half a voxel towards +x, +y, +z of that, so the object is moved
  back by the add-on's measured rule (blender_addon/wisp_clouds/compat.py
  `vdb_voxel_offset()`, imported from that file) times the voxel size.
  Heterogeneous volumes are ray marched by Cycles: the step is the voxel
  size times `--volume-step-rate`, with up to 4096 steps.

Cycles settings: CPU, fixed sample count (adaptive sampling, time limit,
denoising, clamping and light threshold off), `--bounces` volume bounces
with every other bounce limit at least as high, a 1 px box pixel filter
(the pixel's area average, as wisp's stratified samples),
homogeneous volume sampling for the constant box (distance sampling in
both kinds of volume), view transform Standard,
exposure 0, no film transparency.
"""
import math
import os
import sys
import tempfile
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scene_subset import SceneError, parse  # noqa: E402


def look_matrix(position, look_at, up):
    """Blender's camera looks along its local -Z with +Y up."""
    from mathutils import Matrix
    f = look_at - position
    f = f / np.linalg.norm(f)
    r = np.cross(f, up)
    if np.linalg.norm(r) < 1e-9:
        raise SceneError("camera.up is parallel to the view")
    r = r / np.linalg.norm(r)
    u = np.cross(r, f)
    m = Matrix(((r[0], u[0], -f[0], position[0]),
                (r[1], u[1], -f[1], position[1]),
                (r[2], u[2], -f[2], position[2]),
                (0, 0, 0, 1)))
    return m


def split_colour(sigma):
    """(colour, density) with colour x density = sigma per channel."""
    dmax = max(sigma)
    if dmax <= 0:
        return [1.0, 1.0, 1.0], 0.0
    return [s / dmax for s in sigma], dmax


def compat_vdb_voxel_offset():
    """The add-on's vdb_voxel_offset(), loaded from its file alone (the
    add-on's package __init__ registers UI classes)."""
    import importlib.util
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "blender_addon",
                        "wisp_clouds", "compat.py")
    spec = importlib.util.spec_from_file_location("wisp_compat", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.vdb_voxel_offset()


def volume_material(vol):
    mat = bpy.data.materials.new(vol["name"])
    mat.use_nodes = True
    mat.cycles.homogeneous_volume = vol["vdb"] is None
    mat.cycles.volume_sampling = "DISTANCE"
    nt = mat.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    outn = nt.nodes.new("ShaderNodeOutputMaterial")
    value = None
    if vol["vdb"] is not None:
        attr = nt.nodes.new("ShaderNodeAttribute")
        attr.attribute_name = "density"
        value = attr.outputs["Fac"]

    def density(node, dens):
        if value is None:
            node.inputs["Density"].default_value = dens
            return
        mul = nt.nodes.new("ShaderNodeMath")
        mul.operation = "MULTIPLY"
        nt.links.new(value, mul.inputs[0])
        mul.inputs[1].default_value = dens
        nt.links.new(mul.outputs[0], node.inputs["Density"])

    scat = nt.nodes.new("ShaderNodeVolumeScatter")
    c, dens = split_colour(vol["sigma_s"])
    scat.inputs["Color"].default_value = c + [1.0]
    density(scat, dens)
    scat.inputs["Anisotropy"].default_value = vol["g"]
    absn = nt.nodes.new("ShaderNodeVolumeAbsorption")
    c, dens = split_colour(vol["sigma_a"])
    # Volume Absorption's sigma_a is (1 - colour) x density.
    absn.inputs["Color"].default_value = [1.0 - x for x in c] + [1.0]
    density(absn, dens)
    add = nt.nodes.new("ShaderNodeAddShader")
    nt.links.new(scat.outputs[0], add.inputs[0])
    nt.links.new(absn.outputs[0], add.inputs[1])
    nt.links.new(add.outputs[0], outn.inputs["Volume"])
    return mat


def box_object(vol):
    lo, hi = vol["min"], vol["max"]
    verts = [(lo[0] if i & 1 == 0 else hi[0], lo[1] if i & 2 == 0 else hi[1],
              lo[2] if i & 4 == 0 else hi[2]) for i in range(8)]
    faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    me = bpy.data.meshes.new(vol["name"])
    me.from_pydata(verts, [], faces)
    me.update()
    ob = bpy.data.objects.new(vol["name"], me)
    ob.data.materials.append(volume_material(vol))
    return ob


def vdb_object(vol):
    """A Volume object of the .vdb, moved by the measured voxel offset."""
    from mathutils import Vector
    vd = bpy.data.volumes.new(vol["name"])
    vd.filepath = vol["vdb"]
    if not vd.grids.load() or "density" not in vd.grids:
        raise SceneError("%s: Blender could not read its grid density" % vol["vdb"])
    m = vd.grids["density"].matrix_object
    h = [Vector((m[0][a], m[1][a], m[2][a])).length for a in range(3)]
    off = compat_vdb_voxel_offset()
    ob = bpy.data.objects.new(vol["name"], vd)
    ob.location = [off * x for x in h]
    ob.data.materials.append(volume_material(vol))
    # Cycles marches the grid with steps of the voxel size times the
    # scene's volume step rate.
    vd.render.space = "OBJECT"
    vd.render.step_size = 0.0
    return ob


def build(sc, spp, seed, bounces, threads, step_rate=1.0):
    scene = bpy.context.scene
    for ob in list(bpy.data.objects):
        bpy.data.objects.remove(ob)
    col = scene.collection
    r = scene.render
    r.engine = "CYCLES"
    r.resolution_x, r.resolution_y = sc["width"], sc["height"]
    r.resolution_percentage = 100
    r.pixel_aspect_x = r.pixel_aspect_y = 1
    r.film_transparent = False
    r.use_border = False
    if threads:
        r.threads_mode = "FIXED"
        r.threads = threads
    cy = scene.cycles
    cy.device = "CPU"
    cy.samples = spp
    cy.use_adaptive_sampling = False
    cy.time_limit = 0
    cy.use_denoising = False
    cy.seed = seed
    cy.use_animated_seed = False
    cy.sample_clamp_direct = 0
    cy.sample_clamp_indirect = 0
    cy.light_sampling_threshold = 0
    cy.volume_bounces = bounces
    cy.max_bounces = max(bounces, 1)
    cy.diffuse_bounces = cy.glossy_bounces = cy.transmission_bounces = max(bounces, 1)
    # Crossing the box's faces (no surface shader) costs transparent bounces.
    cy.transparent_max_bounces = 1024
    cy.min_light_bounces = 0
    cy.min_transparent_bounces = 0
    cy.pixel_filter_type = "BOX"
    cy.filter_width = 1.0
    cy.caustics_reflective = cy.caustics_refractive = True
    cy.blur_glossy = 0
    cy.volume_step_rate = step_rate
    cy.volume_max_steps = 4096
    vs = scene.view_settings
    vs.view_transform = "Standard"
    vs.look = "None"
    vs.exposure = 0
    vs.gamma = 1
    vs.use_curve_mapping = False
    scene.display_settings.display_device = "sRGB"

    cam = sc["camera"]
    cd = bpy.data.cameras.new("camera")
    cd.sensor_fit = "HORIZONTAL"
    cd.clip_start = 1e-3
    cd.clip_end = 1e5
    if cam["type"] == "perspective":
        cd.type = "PERSP"
        cd.lens_unit = "FOV"
        cd.angle = math.radians(cam["fov"])
    else:
        cd.type = "ORTHO"
        cd.ortho_scale = cam["width"]
    co = bpy.data.objects.new("camera", cd)
    co.matrix_world = look_matrix(cam["position"], cam["look_at"], cam["up"])
    col.objects.link(co)
    scene.camera = co

    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    bgn = world.node_tree.nodes["Background"]
    bgn.inputs["Color"].default_value = sc["background"] + [1.0]
    bgn.inputs["Strength"].default_value = 1.0
    vis = world.cycles_visibility
    vis.camera = True
    lit = sc["sky_light"]
    vis.diffuse = vis.glossy = vis.transmission = vis.scatter = lit
    world.cycles.sampling_method = "MANUAL" if lit else "NONE"
    world.cycles.sample_map_resolution = 64
    scene.world = world

    for i, li in enumerate(sc["lights"]):
        ld = bpy.data.lights.new("sun%d" % i, "SUN")
        ld.angle = math.radians(li["angle"])
        c = li["color"]
        strength = max(c)
        ld.color = [x / strength for x in c] if strength > 0 else [1, 1, 1]
        ld.energy = 4 * math.pi * strength
        ld.cycles.cast_shadow = True
        lo = bpy.data.objects.new("sun%d" % i, ld)
        # A sun shines along its local -Z.
        lo.matrix_world = look_matrix(np.zeros(3), li["direction"],
                                      np.array([0, 0, 1.0]) if abs(li["direction"][2]) < 0.99
                                      else np.array([0, 1.0, 0]))
        col.objects.link(lo)

    for v in sc["volumes"]:
        col.objects.link(box_object(v) if v["vdb"] is None else vdb_object(v))


def render_pixels(out_npy):
    scene = bpy.context.scene
    tmpdir = tempfile.mkdtemp(prefix="cycles_render-")
    exr = os.path.join(tmpdir, "render.exr")
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    scene.render.image_settings.exr_codec = "ZIP"
    scene.render.filepath = exr
    t0, c0 = time.monotonic(), time.process_time()
    bpy.ops.render.render(write_still=True)
    seconds, cpu = time.monotonic() - t0, time.process_time() - c0
    img = bpy.data.images.load(exr)
    w, h = img.size
    px = np.empty(w * h * 4, dtype=np.float32)
    img.pixels.foreach_get(px)
    bpy.data.images.remove(img)
    os.remove(exr)
    os.rmdir(tmpdir)
    # Blender's pixels start at the bottom row.
    a = px.reshape(h, w, 4)[::-1, :, :3].copy()
    tmp = out_npy + ".tmp.npy"
    np.save(tmp, a)
    os.replace(tmp, out_npy)
    return seconds, cpu


def main(argv):
    import argparse
    ap = argparse.ArgumentParser(prog="cycles_render.py")
    ap.add_argument("scene")
    ap.add_argument("out")
    ap.add_argument("--spp", type=int, default=256)
    ap.add_argument("--seed", type=int, nargs="+", default=[0])
    ap.add_argument("--bounces", type=int, default=0)
    ap.add_argument("--width", type=int)
    ap.add_argument("--height", type=int)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--volume-step-rate", type=float, default=1.0)
    a = ap.parse_args(argv)
    try:
        sc = parse(a.scene)
    except SceneError as e:
        print("cycles_render: %s" % e, file=sys.stderr)
        sys.exit(2)
    if a.width:
        sc["width"] = a.width
    if a.height:
        sc["height"] = a.height
    if len(a.seed) > 1 and "{seed}" not in a.out:
        print("cycles_render: %s: with several seeds the output name needs {seed}" % a.out,
              file=sys.stderr)
        sys.exit(2)
    for seed in a.seed:
        build(sc, a.spp, seed, a.bounces, a.threads, a.volume_step_rate)
        out = a.out.replace("{seed}", str(seed))
        seconds, cpu = render_pixels(out)
        # the render call's CPU time (every thread of the process) before
        # its wall time, which the callers read as "render N s)"
        print("cycles_render: wrote %s (%dx%d, %d spp, seed %d, %d volume bounces, Blender %s, "
              "cpu %.2f s, render %.2f s)" % (out, sc["width"], sc["height"], a.spp, seed, a.bounces,
                                             bpy.app.version_string, cpu, seconds))


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
