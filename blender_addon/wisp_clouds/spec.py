"""Object.wisp -> a scene-format volume dict (docs/scene-format.md).

The same dict feeds the live preview, Bake sequence, the preview render and
the POV-Ray export, and is what `wisp bake` reads from a scene file, so the
add-on's grid and the CLI's are the same function of the same numbers.
No density math here: only reading properties and placing them."""

from . import binding
from . import props as _props


def _vec(v):
    return [float(x) for x in v]


def _shapes(ob, p):
    out = []
    for s in p.shapes:
        # The keys of the kind's row, from the properties that edit them
        # (props.shape_fields: a box's corners from its centre and half
        # extents).
        kind = _props.shape_kind(s.type)
        if kind is None:
            continue
        c, r = _vec(s.center), _vec(s.radii)
        d = {"type": s.type}
        for key in kind.keys:
            if key.name == "min":
                d["min"] = [c[i] - r[i] for i in range(3)]
            elif key.name == "max":
                d["max"] = [c[i] + r[i] for i in range(3)]
            elif key.components == 3:
                d[key.name] = _vec(getattr(s, key.name))
            else:
                d[key.name] = getattr(s, key.name)
        out.append(d)
    if p.use_child_empties:
        inv = ob.matrix_world.inverted()
        for ch in ob.children:
            if ch.type != "EMPTY":
                continue
            m = inv @ ch.matrix_world  # the empty in this object's local space
            loc, _rot, scl = m.decompose()
            r = [abs(scl[i]) * ch.empty_display_size for i in range(3)]
            if max(r) - min(r) < 1e-6:
                out.append({"type": "blob", "center": _vec(loc), "radius": r[0],
                            "strength": 1.0})
            else:
                out.append({"type": "ellipsoid", "center": _vec(loc), "radii": r})
    return out


def params_of(p):
    """{name: value} of the current model's table-built property group."""
    group = _props.model_params(p)
    if group is None:
        return {}
    out = {}
    for name in type(group).wisp_params:
        v = getattr(group, name)
        if isinstance(v, bool):
            out[name] = 1.0 if v else 0.0
        elif isinstance(v, str):  # an enum row's menu: its value is the item's number
            out[name] = float(group.bl_rna.properties[name].enum_items[v].value)
        else:
            out[name] = float(v)
    return out


def optics_of(p):
    s = [c * p.scattering for c in p.scattering_color]
    o = {"absorption": p.absorption, "scattering": s}
    if p.emission > 0:
        o["emission"] = [c * p.emission for c in p.emission_color]
    o["phase"] = dict({"type": p.phase}, **_props.phase_params(p))
    return o


def wisp_time(p, scene=None):
    t = p.time
    if p.use_scene_time and scene is not None:
        fps = scene.render.fps / scene.render.fps_base
        t += scene.frame_current / fps
    return float(t)


def volume_dict(ob, p=None, world=False):
    """ob's wisp volume as a scene-format dict, in ob's local space (the
    .vdb is placed by the object's transform) or, with world=True, in world
    space: an object without rotation or shear gets its location and scale
    applied to the bounds and shapes; any other keeps them local and
    carries ob.matrix_world as the volume's "transform" matrix (world =
    M local, as Blender places the object's data)."""
    p = p if p is not None else ob.wisp
    mn, mx = _vec(p.bounds_min), _vec(p.bounds_max)
    shapes = _shapes(ob, p)
    matrix = None
    if world and not _axis_aligned(ob.matrix_world):
        matrix = [[float(ob.matrix_world[r][c]) for c in range(4)] for r in range(4)]
    elif world:
        loc, _rot, scl = ob.matrix_world.decompose()

        def P(v):
            return [loc[i] + scl[i] * v[i] for i in range(3)]
        a, b = P(mn), P(mx)
        mn, mx = [min(a[i], b[i]) for i in range(3)], [max(a[i], b[i]) for i in range(3)]
        k = (abs(scl[0]) + abs(scl[1]) + abs(scl[2])) / 3.0
        for s in shapes:
            for key in ("center", "min", "max"):
                if key in s:
                    s[key] = P(s[key])
            if "radii" in s:
                s["radii"] = [abs(scl[i]) * s["radii"][i] for i in range(3)]
            for key in ("radius", "rounding"):
                if key in s:
                    s[key] *= k
    d = {"name": _safe_name(ob.name), "model": p.model, "params": params_of(p),
         "bounds": {"min": mn, "max": mx, "shape": p.bounds_shape},
         "optics": optics_of(p), "self_shadow": True, "shadow": "density"}
    if shapes:
        d["shape"] = shapes
    if matrix is not None:
        d["transform"] = {"matrix": matrix}
    return d


def _axis_aligned(m):
    """Whether the 4x4 matrix only scales and translates (no rotation,
    shear or projective part): then the bounds can carry it."""
    return all(abs(m[r][c]) <= 1e-12 for r in range(3) for c in range(3) if r != c) and \
        all(abs(m[3][c] - (1.0 if c == 3 else 0.0)) <= 1e-12 for c in range(4))


def _safe_name(name):
    """Volume names end up in df3 file names: the library's one rule
    (wisp_safe_name), at most 60 bytes, "volume" when nothing is left."""
    return binding.require().safe_name(name, 60) or "volume"


def dims_for(bounds_min, bounds_max, res):
    """Voxels per axis for res along the longest side, as the library
    sizes every bake (wisp_grid_dims_for_res)."""
    return binding.require().grid_dims(bounds_min, bounds_max, max(int(res), 1))


def make_volume(wisp, ctx, d):
    """A committed volume from a volume dict, by the library's volume calls
    (model, parameters, bounds, primitives: the ones the scene reader makes
    for `wisp bake SCENE.json`, so the same dict gives the same grid), with
    no scene and no JSON.  The caller closes it."""
    b = d["bounds"]
    return wisp.Volume(d["model"], params=d.get("params"), bounds=(b["min"], b["max"]),
                       bounds_shape=b.get("shape", "box"), primitives=d.get("shape", ()),
                       context=ctx)
