"""The Blender scene read into plain data for the core (core/scene.py):
the active camera's frame and lens, the Sun and Point lamps, the world's
Background, the render size and colour management, the preview's light
mode, and every wisp volume in world space.  The core makes the scene
description of it, and core/build.py the library scene (the preview
render and the POV-Ray export)."""

from . import compat, foreign, spec
from .core import scene as core


def _v(x):
    return [float(a) for a in x]


def image_size(scene):
    r = scene.render
    return core.image_size(r.resolution_x, r.resolution_y, r.resolution_percentage)


def camera_dict(cam_ob, width, height):
    """The camera's frame by Blender's own vector maths (position, one
    metre along its -Z, its +Y), its lens as Blender holds it."""
    m = cam_ob.matrix_world
    pos = m.translation
    fwd = -(m.to_3x3().col[2]).normalized()
    up = (m.to_3x3().col[1]).normalized()
    c = cam_ob.data
    return core.camera(_v(pos), _v(pos + fwd), _v(up), c.type, c.angle, c.ortho_scale,
                       c.sensor_fit, width, height)


def _lamps(scene):
    return [ob for ob in scene.objects if ob.type == "LIGHT" and not ob.hide_render]


def light_dicts(scene, depsgraph=None):
    """wisp lights for the scene's visible Sun and Point lamps."""
    out = []
    for ob in _lamps(scene):
        L = ob.data
        if L.type == "SUN":
            out.append(core.sun(_v(-(ob.matrix_world.to_3x3().col[2]).normalized()),
                                _v(L.color), L.energy, L.angle))
        elif L.type == "POINT":
            out.append(core.point(_v(ob.matrix_world.translation), _v(L.color), L.energy))
    return out


def _background_node(w):
    """The world's Background node, or None (no node tree, or none by that
    name)."""
    nt = compat.world_node_tree(w)
    return nt.nodes.get("Background") if nt is not None else None


def world_color(scene):
    w = scene.world
    if w is None:
        return core.world_color(None)
    bg = _background_node(w)
    if bg is not None:
        return core.world_color(bg.inputs["Color"].default_value,
                                bg.inputs["Strength"].default_value)
    return core.world_color(_v(w.color))


def view_of(scene):
    vs = scene.view_settings
    return core.view(vs.view_transform, vs.exposure)


def cycles_bounces(scene):
    cy = getattr(scene, "cycles", None)
    if cy is None:
        return core.cycles_bounces()
    return core.cycles_bounces(cy.volume_bounces, cy.max_bounces)


def march_dict(scene, spp=None):
    """The "march" settings and samples per pixel of the scene's light mode
    (Scene.wisp_settings.preview_light; core.scene.march)."""
    st = scene.wisp_settings
    return core.march(st.preview_light, spp, st.preview_samples, st.preview_seed,
                      cycles_bounces(scene))


def wisp_objects(scene):
    return [ob for ob in scene.objects
            if ob.type == "VOLUME" and getattr(ob, "wisp", None) is not None and ob.wisp.enabled
            and not ob.hide_render]


def _evaluated(ob, depsgraph):
    return ob.evaluated_get(depsgraph) if depsgraph is not None else ob


def scene_dict(scene, depsgraph=None, width=None, height=None, spp=1, sky_light=False):
    """The scene description (core.scene.description): sky_light=False for
    the POV-Ray export (the thesis's lighting), True for the Render
    preview (the world as sky light, the light mode's march settings, the
    colour management's view)."""
    if scene.camera is None:
        raise RuntimeError("the scene has no active camera")
    w, h = image_size(scene)
    w, h = width or w, height or h
    vols = [spec.volume_dict(ob, _evaluated(ob, depsgraph).wisp, world=True)
            for ob in wisp_objects(scene)]
    vols += foreign.volume_dicts(scene)  # the user's own .vdb and Mantaflow domains
    return core.description(camera_dict(scene.camera, w, h), (w, h), spp, world_color(scene),
                            vols, light_dicts(scene, depsgraph), sky_light,
                            march_dict(scene, spp) if sky_light else None,
                            view_of(scene) if sky_light else None)


def limitations(scene, depsgraph=None):
    """What the wisp scene cannot carry over from Blender, as one sentence
    for a WARNING report, or "" (core.scene.limitations)."""
    lamps = [(ob.name, ob.data.type) for ob in _lamps(scene)]
    bg = _background_node(scene.world)
    linked = bg is not None and (bg.inputs["Color"].is_linked or bg.inputs["Strength"].is_linked)
    obs = wisp_objects(scene)
    times = [(ob.name, spec.wisp_time(_evaluated(ob, depsgraph).wisp, scene)) for ob in obs] \
        if len(obs) > 1 else []
    return core.limitations(lamps, linked, times)


def scene_time(scene, depsgraph=None):
    """The wisp time of the first wisp volume (the library takes one time
    per render or export)."""
    obs = wisp_objects(scene)
    if not obs:
        return 0.0
    return spec.wisp_time(_evaluated(obs[0], depsgraph).wisp, scene)
