"""The Blender scene -> a wisp scene-format dict (docs/scene-format.md):
active camera, sun and point lights, world colour, and every wisp volume in
world space, for the preview render and the POV-Ray export."""

import math

from . import spec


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


def light_dicts(scene, depsgraph=None):
    out = []
    for ob in scene.objects:
        if ob.type != "LIGHT" or ob.hide_render:
            continue
        L = ob.data
        col = _v(L.color)
        if L.type == "SUN":
            # Sun strength is irradiance (W/m^2): strength 1 -> colour 1.
            d = -(ob.matrix_world.to_3x3().col[2]).normalized()
            out.append({"type": "directional", "direction": _v(d),
                        "color": [c * L.energy for c in col]})
        elif L.type == "POINT":
            # Inverse-square through POV-Ray's fade 2 / (1 + (d/1)^2) ~ 2/d^2:
            # colour P / (8 pi) matches P / (4 pi d^2) far away (approximate:
            # Cycles' own watt scale differs by a constant).
            out.append({"type": "point", "position": _v(ob.matrix_world.translation),
                        "color": [c * L.energy / (8 * math.pi) for c in col],
                        "fade_distance": 1.0, "fade_power": 2.0})
    return out


def world_color(scene):
    w = scene.world
    if w is None:
        return [0.05, 0.05, 0.05]
    if w.use_nodes and w.node_tree:
        bg = w.node_tree.nodes.get("Background")
        if bg is not None:
            c = bg.inputs["Color"].default_value
            s = bg.inputs["Strength"].default_value
            return [c[0] * s, c[1] * s, c[2] * s]
    return _v(w.color)


def wisp_objects(scene):
    return [ob for ob in scene.objects
            if ob.type == "VOLUME" and getattr(ob, "wisp", None) is not None and ob.wisp.enabled
            and not ob.hide_render]


def scene_dict(scene, depsgraph=None, width=None, height=None, spp=1):
    if scene.camera is None:
        raise RuntimeError("the scene has no active camera")
    w, h = image_size(scene)
    w, h = width or w, height or h
    vols = []
    for ob in wisp_objects(scene):
        ev = ob.evaluated_get(depsgraph) if depsgraph is not None else ob
        vols.append(spec.volume_dict(ob, ev.wisp, world=True))
    if not vols:
        raise RuntimeError("the scene has no wisp volumes (Add > Volume > wisp Cloud)")
    sky = world_color(scene)
    d = {"camera": camera_dict(scene.camera, w, h),
         "image": {"width": w, "height": h, "spp": spp},
         "background": sky,
         "ambient": sky,
         "volumes": vols}
    lights = light_dicts(scene, depsgraph)
    if lights:  # none: the reader's default sun, rather than darkness
        d["lights"] = lights
    return d


def limitations(scene, depsgraph=None):
    """What the wisp scene cannot carry over from Blender, as one sentence
    for a WARNING report, or "": wisp volumes are axis-aligned boxes
    (rotation is dropped) and the library takes one time per render or
    export (the first volume's)."""
    from . import spec as _spec
    obs = wisp_objects(scene)
    notes = []
    rotated = [ob.name for ob in obs
               if abs(ob.matrix_world.to_quaternion().angle) > 1e-6]
    if rotated:
        notes.append("rotation of %s is ignored (wisp volumes are axis-aligned)"
                     % ", ".join(rotated))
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
