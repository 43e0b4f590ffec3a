"""The Blender scene -> a wisp scene-format dict (docs/scene-format.md):
active camera, sun and point lights, world colour, and every wisp volume in
world space, for the preview render and the POV-Ray export."""

import math

from . import compat, foreign, spec


def _v(x):
    return [float(a) for a in x]


def image_size(scene):
    r = scene.render
    return (max(1, int(r.resolution_x * r.resolution_percentage / 100)),
            max(1, int(r.resolution_y * r.resolution_percentage / 100)))


def camera_dict(cam_ob, width, height):
    m = cam_ob.matrix_world
    pos = m.translation
    fwd = -(m.to_3x3().col[2]).normalized()
    up = (m.to_3x3().col[1]).normalized()
    c = cam_ob.data
    aspect = width / height
    d = {"position": _v(pos), "look_at": _v(pos + fwd), "up": _v(up)}
    wide = c.sensor_fit == "HORIZONTAL" or (c.sensor_fit == "AUTO" and width >= height)
    if c.type == "ORTHO":
        w = c.ortho_scale if wide else c.ortho_scale * aspect
        d.update({"type": "orthographic", "width": w})
    else:
        half = c.angle / 2.0  # Blender's angle spans the fitted side
        hfov = 2 * half if wide else 2 * math.atan(math.tan(half) * aspect)
        d.update({"type": "perspective", "fov": math.degrees(hfov)})
    return d


# Cycles normalises its phase functions by 1/(4 pi), wisp follows POV-Ray and
# does not (isotropic k = 1): a Cycles sun of strength E lights a volume as a
# wisp directional light of colour E / (4 pi) (measured: single scattering
# in a uniform box agrees to a mean ratio of 1.00003).  The world colour is
# radiance in both, so it carries over unchanged as wisp's sky light.
FOUR_PI = 4.0 * math.pi


def light_dicts(scene, depsgraph=None):
    """wisp lights for the scene's visible Sun and Point lamps.  Sun:
    direction from the lamp's rotation, colour x strength / (4 pi), the
    lamp's angular diameter.  Point: a POV-Ray-style point light whose
    fade approximates inverse square (see _point)."""
    out = []
    for ob in scene.objects:
        if ob.type != "LIGHT" or ob.hide_render:
            continue
        L = ob.data
        col = _v(L.color)
        if L.type == "SUN":
            d = -(ob.matrix_world.to_3x3().col[2]).normalized()
            out.append({"type": "directional", "direction": _v(d),
                        "color": [c * L.energy / FOUR_PI for c in col],
                        "angle": math.degrees(L.angle)})
        elif L.type == "POINT":
            out.append(_point(ob, col))
    return out


def _point(ob, col):
    """wisp's point light has no inverse square (POV-Ray's light_source);
    POV-Ray's fade 2 / (1 + (d/1)^2) ~ 2/d^2 stands in for it: colour
    P / (8 pi) / (4 pi) matches Cycles' P / (4 pi d^2) far away and is too
    bright by (1 + 1/d^2) within a few metres.  Measured once by hand
    (Blender 3.4.1, single scattering, a 1000 W lamp of radius 0 some 6-9 m
    from an add-on cloud): Cycles / wisp 1.03 over the cloud, where
    1 + 1/d^2 is about 1.02.  Approximate all the same, since wisp has no
    lamp radius and no true inverse square (limitations() says so)."""
    L = ob.data
    return {"type": "point", "position": _v(ob.matrix_world.translation),
            "color": [c * L.energy / (8 * math.pi) / FOUR_PI for c in col],
            "fade_distance": 1.0, "fade_power": 2.0}


def _background_node(w):
    """The world's Background node, or None (no node tree, or none by that
    name)."""
    nt = compat.world_node_tree(w)
    return nt.nodes.get("Background") if nt is not None else None


def world_color(scene):
    """The world's Background Color x Strength (world.color without
    nodes): radiance, the same number in Cycles and in wisp."""
    w = scene.world
    if w is None:
        return [0.05, 0.05, 0.05]
    bg = _background_node(w)
    if bg is not None:
        c = bg.inputs["Color"].default_value
        s = bg.inputs["Strength"].default_value
        return [c[0] * s, c[1] * s, c[2] * s]
    return _v(w.color)


def view_of(scene):
    """wisp's image.exposure and image.view for the scene's colour
    management: Filmic and AgX -> wisp's filmic curve, anything else ->
    standard sRGB; exposure in stops as Blender's."""
    vs = scene.view_settings
    t = (vs.view_transform or "").lower()
    view = "filmic" if ("filmic" in t or "agx" in t) else "standard"
    return float(vs.exposure), view


def cycles_bounces(scene):
    """The volume bounces Cycles would give a path (Volume bounces, capped
    by Total bounces), or 64 where the scene has no Cycles settings."""
    cy = getattr(scene, "cycles", None)
    if cy is None:
        return 64
    return int(min(cy.volume_bounces, cy.max_bounces))


def march_dict(scene, spp=None):
    """The "march" block and samples per pixel for the scene's light mode
    (Scene.wisp_settings.preview_light): single: exact; multiple: exact
    with the multiple-scattering light grid; path: the path integrator
    with max_bounces = Cycles' volume bounces + 1 (wisp counts the
    single-scattering event as bounce 1, Cycles does not count it)."""
    st = scene.wisp_settings
    mode = st.preview_light
    if mode == "path":
        return ({"integrator": "path", "max_bounces": cycles_bounces(scene) + 1,
                 "seed": int(st.preview_seed)}, int(st.preview_samples))
    m = {"integrator": "exact"}
    if mode == "multiple":
        m["multiple_scattering"] = True
    return m, spp


def wisp_objects(scene):
    return [ob for ob in scene.objects
            if ob.type == "VOLUME" and getattr(ob, "wisp", None) is not None and ob.wisp.enabled
            and not ob.hide_render]


def scene_dict(scene, depsgraph=None, width=None, height=None, spp=1, sky_light=False):
    """The scene as a wisp scene dict.  sky_light=False: the thesis's
    lighting (the world colour as unshadowed ambient, single scattering),
    which the POV-Ray export carries; sky_light=True (Render preview): the
    world lights the volumes as Cycles' world does (sky_light, ambient 0),
    and "march" and samples follow Scene.wisp_settings' light mode, the
    image's exposure and view Blender's colour management."""
    if scene.camera is None:
        raise RuntimeError("the scene has no active camera")
    w, h = image_size(scene)
    w, h = width or w, height or h
    vols = []
    for ob in wisp_objects(scene):
        ev = ob.evaluated_get(depsgraph) if depsgraph is not None else ob
        vols.append(spec.volume_dict(ob, ev.wisp, world=True))
    vols += foreign.volume_dicts(scene)  # the user's own .vdb and Mantaflow domains
    if not vols:
        raise RuntimeError("the scene has no wisp volumes (Add > Volume > wisp Cloud, or "
                           "Render with wisp in a Volume's or fluid domain's wisp (grid) panel)")
    sky = world_color(scene)
    d = {"camera": camera_dict(scene.camera, w, h),
         "image": {"width": w, "height": h, "spp": spp},
         "background": sky,
         "ambient": sky,
         "volumes": vols}
    if sky_light:
        d["sky_light"] = True
        d["ambient"] = [0.0, 0.0, 0.0]  # the sky light replaces it: not twice
        d["march"], d["image"]["spp"] = march_dict(scene, spp)
        d["image"]["exposure"], d["image"]["view"] = view_of(scene)
    lights = light_dicts(scene, depsgraph)
    if lights:  # none: the reader's default sun, rather than darkness
        d["lights"] = lights
    return d


def limitations(scene, depsgraph=None):
    """What the wisp scene cannot carry over from Blender, as one sentence
    for a WARNING report, or "": the library takes one time per render or
    export (the first volume's).  Rotation, scale and location are carried
    (spec.volume_dict's transform)."""
    from . import spec as _spec
    obs = wisp_objects(scene)
    notes = []
    lamps = [ob for ob in scene.objects if ob.type == "LIGHT" and not ob.hide_render]
    points = [ob.name for ob in lamps if ob.data.type == "POINT"]
    if points:
        notes.append("point lamp%s %s approximate%s: wisp's point light has no inverse "
                     "square (POV-Ray's fade stands in)"
                     % ("s" if len(points) > 1 else "", ", ".join(points),
                        "" if len(points) > 1 else "s"))
    other = [ob.name for ob in lamps if ob.data.type not in ("SUN", "POINT")]
    if other:
        notes.append("%s ignored (wisp has sun and point lights only)" % ", ".join(other))
    bg = _background_node(scene.world)
    if bg is not None and (bg.inputs["Color"].is_linked or bg.inputs["Strength"].is_linked):
        notes.append("the world's Background input is a node link: only its unlinked "
                     "Color x Strength is used")
    if len(obs) > 1:
        times = []
        for ob in obs:
            ev = ob.evaluated_get(depsgraph) if depsgraph is not None else ob
            times.append(_spec.wisp_time(ev.wisp, scene))
        if max(times) - min(times) > 1e-9:
            notes.append("every volume uses %s's time %.4g s (one time per render)"
                         % (obs[0].name, times[0]))
    return "; ".join(notes)


def scene_time(scene, depsgraph=None):
    """The wisp time of the first wisp volume (the library takes one time
    per render or export)."""
    from . import spec as _spec
    obs = wisp_objects(scene)
    if not obs:
        return 0.0
    ob = obs[0]
    ev = ob.evaluated_get(depsgraph) if depsgraph is not None else ob
    return _spec.wisp_time(ev.wisp, scene)
