"""Object.wisp read into plain data for the core (core/volumes.py), which
makes the volume description the live preview, Bake sequence, the preview
render and the POV-Ray export start from; `wisp bake` reads the same
description from a scene file, so the add-on's grid and the CLI's are the
same function of the same numbers.  Only reading properties here: the
placing is the core's."""

from . import props as _props
from .core import names, volumes

dims_for = volumes.dims_for
make_volume = volumes.make_volume
_safe_name = names.safe_name


def shape_fields(s):
    """One WISP_PG_shape's fields as plain values."""
    return {"type": s.type, "center": tuple(s.center), "radius": s.radius,
            "radii": tuple(s.radii), "strength": s.strength, "rounding": s.rounding}


def child_empties(ob):
    """(location, scale, display size) of ob's child empties in ob's local
    space (Blender's own matrix product and decomposition)."""
    out = []
    inv = ob.matrix_world.inverted()
    for ch in ob.children:
        if ch.type != "EMPTY":
            continue
        loc, _rot, scl = (inv @ ch.matrix_world).decompose()
        out.append((tuple(loc), tuple(scl), ch.empty_display_size))
    return out


def params_of(p):
    """{name: value} of the current model's table-built property group (a
    bool as 0 or 1, an enum row's menu as its item's number)."""
    group = _props.model_params(p)
    if group is None:
        return {}
    out = {}
    for name in type(group).wisp_params:
        v = getattr(group, name)
        if isinstance(v, bool):
            out[name] = 1.0 if v else 0.0
        elif isinstance(v, str):
            out[name] = float(group.bl_rna.properties[name].enum_items[v].value)
        else:
            out[name] = float(v)
    return out


def optics_of(p):
    return volumes.optics(p.absorption, tuple(p.scattering_color), p.scattering,
                          tuple(p.emission_color), p.emission, p.phase, _props.phase_params(p))


def wisp_time(p, scene=None):
    if scene is None:
        return volumes.wisp_time(p.time)
    return volumes.wisp_time(p.time, p.use_scene_time, scene.frame_current,
                             scene.render.fps / scene.render.fps_base)


def matrix_rows(m):
    return [[float(m[r][c]) for c in range(4)] for r in range(4)]


def volume_dict(ob, p=None, world=False):
    """ob's wisp volume description (core.volumes.volume), in ob's local
    space or, with world=True, placed by ob.matrix_world."""
    p = p if p is not None else ob.wisp
    shapes = volumes.shapes([shape_fields(s) for s in p.shapes],
                            child_empties(ob) if p.use_child_empties else ())
    return volumes.volume(ob.name, p.model, params_of(p), tuple(p.bounds_min),
                          tuple(p.bounds_max), p.bounds_shape, shapes, optics_of(p),
                          matrix_rows(ob.matrix_world) if world else None)
