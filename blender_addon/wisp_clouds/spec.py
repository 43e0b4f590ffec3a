"""Object.wisp -> a scene-format volume dict (docs/scene-format.md).

The same dict feeds the live preview, Bake sequence, the preview render and
the POV-Ray export, and is what `wisp bake` reads from a scene file, so the
add-on's grid and the CLI's are the same function of the same numbers.
No density math here: only reading properties and placing them."""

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
    space (location and scale applied; rotation is not representable in an
    axis-aligned wisp volume and is ignored)."""
    p = p if p is not None else ob.wisp
    mn, mx = _vec(p.bounds_min), _vec(p.bounds_max)
    shapes = _shapes(ob, p)
    if world:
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
    return d


def _safe_name(name):
    """Volume names end up in df3 file names: keep them plain."""
    out = "".join(c if c.isalnum() or c in "-_" else "_" for c in name)
    return out[:60] or "volume"


def dims_for(bounds_min, bounds_max, res):
    """Voxels per axis for res along the longest side: near-cubic voxels."""
    ext = [max(bounds_max[i] - bounds_min[i], 1e-9) for i in range(3)]
    h = max(ext) / max(int(res), 1)
    return tuple(max(1, int(round(e / h))) for e in ext)


def make_volume(wisp, ctx, d, name="blender"):
    """A committed volume from a volume dict, through the library's scene
    reader (the one `wisp bake SCENE.json` uses, so the same dict gives the
    same grid; its messages name the JSON path).  Returns (scene, volume):
    the volume is borrowed from the scene and keeps it alive."""
    scene = wisp.Scene({"volumes": [d]}, context=ctx, name=name)
    return scene, scene.volume(0)
