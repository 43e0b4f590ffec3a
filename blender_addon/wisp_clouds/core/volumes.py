"""A wisp volume's description from plain data: the dict of a scene
file's volume (docs/scene-format.md "volumes": name, model, params,
bounds, shape, optics, transform), which the live preview, Bake sequence,
the preview render and the POV-Ray export all start from, and the library
volume made from it (make_volume).  No density math here: only placing
numbers the Blender layer read (Object.wisp, the object's matrix) and the
library's tables (primitive kinds, grid sizing).

Matrices are 4x4 lists of rows (world = M local, column vectors), as
Blender's Object.matrix_world reads row by row."""

from .. import binding
from .names import safe_name


def vec(v):
    return [float(x) for x in v]


def _kind(name):
    for k in binding.require().primitive_kinds():
        if k.name == name:
            return k
    return None


def shape(fields):
    """One macro-shape primitive from the fields the panel edits (type,
    center, radius, radii, strength, rounding: Object.wisp.shapes[i]):
    the keys of its kind's row in the library's primitive table, a box's
    corners (min, max) from its centre and half extents.  None for a kind
    the library does not have."""
    kind = _kind(fields["type"])
    if kind is None:
        return None
    c, r = vec(fields["center"]), vec(fields["radii"])
    d = {"type": fields["type"]}
    for key in kind.keys:
        if key.name == "min":
            d["min"] = [c[i] - r[i] for i in range(3)]
        elif key.name == "max":
            d["max"] = [c[i] + r[i] for i in range(3)]
        elif key.components == 3:
            d[key.name] = vec(fields[key.name])
        else:
            d[key.name] = fields[key.name]
    return d


def empty_shape(location, scale, display_size):
    """A child empty as a primitive (location and scale in the parent's
    local space): a blob of radius scale x display size when the scale is
    uniform, else an ellipsoid of those radii."""
    r = [abs(scale[i]) * display_size for i in range(3)]
    if max(r) - min(r) < 1e-6:
        return {"type": "blob", "center": vec(location), "radius": r[0], "strength": 1.0}
    return {"type": "ellipsoid", "center": vec(location), "radii": r}


def shapes(fields_list, empties=()):
    """The primitives of a volume: shape() of each entry (unknown kinds
    dropped), then empty_shape() of each (location, scale, display size)."""
    out = [d for d in (shape(f) for f in fields_list) if d is not None]
    out += [empty_shape(*e) for e in empties]
    return out


def optics(absorption, scattering_color, scattering, emission_color, emission, phase,
           phase_params):
    """The scene format's optics from the panel's: S = colour x scale,
    E = colour x strength (omitted when the strength is 0), the phase as
    {"type": name, parameters...}."""
    o = {"absorption": absorption, "scattering": [c * scattering for c in scattering_color]}
    if emission > 0:
        o["emission"] = [c * emission for c in emission_color]
    o["phase"] = dict({"type": phase}, **phase_params)
    return o


def wisp_time(time, follow_scene=False, frame=0, fps=24.0):
    """The time passed to the density: the volume's own time, plus frame /
    fps when it follows the scene's time."""
    t = time
    if follow_scene:
        t += frame / fps
    return float(t)


def axis_aligned(m):
    """Whether the 4x4 matrix only scales and translates (no rotation,
    shear or projective part): then the bounds can carry it."""
    return all(abs(m[r][c]) <= 1e-12 for r in range(3) for c in range(3) if r != c) and \
        all(abs(m[3][c] - (1.0 if c == 3 else 0.0)) <= 1e-12 for c in range(4))


def matrix(m):
    return [[float(m[r][c]) for c in range(4)] for r in range(4)]


def volume(name, model, params, bounds_min, bounds_max, bounds_shape="box", shape_list=(),
           optics_dict=None, world_matrix=None):
    """A volume description.  world_matrix None: in the object's local
    space (a .vdb is placed by the object's transform); else in world
    space: a matrix that only scales and translates is applied to the
    bounds and shapes (radii by their axis' scale, a radius or rounding by
    the mean of the three), any other is carried as the volume's
    "transform" (world = M local)."""
    mn, mx = vec(bounds_min), vec(bounds_max)
    prims = [dict(s) for s in shape_list]
    carried = None
    if world_matrix is not None and not axis_aligned(world_matrix):
        carried = matrix(world_matrix)
    elif world_matrix is not None:
        loc = [float(world_matrix[i][3]) for i in range(3)]
        scl = [float(world_matrix[i][i]) for i in range(3)]

        def P(v):
            return [loc[i] + scl[i] * v[i] for i in range(3)]
        a, b = P(mn), P(mx)
        mn, mx = [min(a[i], b[i]) for i in range(3)], [max(a[i], b[i]) for i in range(3)]
        k = (abs(scl[0]) + abs(scl[1]) + abs(scl[2])) / 3.0
        for s in prims:
            for key in ("center", "min", "max"):
                if key in s:
                    s[key] = P(s[key])
            if "min" in s and "max" in s:  # a mirror swaps a box's corners
                s["min"], s["max"] = ([min(s["min"][i], s["max"][i]) for i in range(3)],
                                      [max(s["min"][i], s["max"][i]) for i in range(3)])
            if "radii" in s:
                s["radii"] = [abs(scl[i]) * s["radii"][i] for i in range(3)]
            for key in ("radius", "rounding"):
                if key in s:
                    s[key] *= k
    d = {"name": safe_name(name), "model": model, "params": dict(params),
         "bounds": {"min": mn, "max": mx, "shape": bounds_shape},
         "optics": optics_dict or {}, "self_shadow": True, "shadow": "density"}
    if prims:
        d["shape"] = prims
    if carried is not None:
        d["transform"] = {"matrix": carried}
    return d


def dims_for(bounds_min, bounds_max, res):
    """Voxels per axis (nx, ny, nz) for res along the longest side, as the
    library sizes every bake (wisp_grid_dims_for_res)."""
    return binding.require().grid_dims(bounds_min, bounds_max, max(int(res), 1))


def make_volume(wisp, ctx, d):
    """A committed library volume from a procedural volume description, by
    the library's volume calls (model, parameters, bounds, primitives,
    transform: what the scene reader makes of the same keys, so the same
    description gives the same grid).  The caller closes it, or hands it
    to a scene."""
    b = d["bounds"]
    t = d.get("transform")
    return wisp.Volume(d["model"], params=d.get("params"), bounds=(b["min"], b["max"]),
                       bounds_shape=b.get("shape", "box"), primitives=d.get("shape", ()),
                       transform=t["matrix"] if t else None, context=ctx)


def grid_info(path, name):
    """(the grid called name of the .vdb at path or None, every grid's
    description), from the library's reader (wisp.vdb_grids)."""
    grids = binding.require().vdb_grids(path)
    for g in grids:
        if g["name"] == name:
            return g, grids
    return None, grids


def grid_volume(name, path, grid, density, optics_dict, world_matrix, voxel_offset=0.0,
                fluid=None, emission=None, frame=0):
    """A grid volume description reading the user's .vdb at path in
    place, in world space; None when its grid has no active voxels (a
    simulation's first frames).  RuntimeError naming the object (name) and
    the file when the file or the grid is missing.

    The bounds are the grid's active box, moved to where Blender draws it
    in object space: a .vdb object's voxels lie voxel_offset voxels off
    OpenVDB's box; fluid = (p0, scale) for a Mantaflow domain, whose cache
    is in the domain's scaled frame (metres from its lowest corner p0, the
    object's scale applied, not its rotation: cell i over [i, i + 1] h
    there, OpenVDB's box of voxel i is i h -+ h/2), back to object space by
    the scale.  Then world_matrix: its location and scale on the bounds,
    or, when it rotates or shears, as the volume's "transform".
    emission: the scene format's "emission_grid" dict, or None."""
    import os
    if not os.path.isfile(path):
        raise RuntimeError("%s: its file %s does not exist (frame %d)" % (name, path, frame))
    g, grids = grid_info(path, grid)
    if g is None:
        raise RuntimeError("%s: %s has no grid named '%s'; its grids: %s"
                           % (name, path, grid,
                              ", ".join("'%s' (%s)" % (x["name"], x["value_type"]) for x in grids)))
    if g["empty"]:
        return None
    h = g["voxel_size"]
    m = world_matrix
    if fluid is not None:
        p0, s = fluid
        scl = [abs(x) if abs(x) > 1e-12 else 1.0 for x in s]
        lo = [p0[a] + (g["world_min"][a] + 0.5 * h[a]) / scl[a] for a in range(3)]
        hi = [p0[a] + (g["world_max"][a] + 0.5 * h[a]) / scl[a] for a in range(3)]
    else:
        k = -voxel_offset
        lo = [g["world_min"][a] + k * h[a] for a in range(3)]
        hi = [g["world_max"][a] + k * h[a] for a in range(3)]
    d = {"name": safe_name(name), "model": "grid", "file": path, "grid": grid,
         "params": {"density": density}, "optics": optics_dict,
         "self_shadow": True, "shadow": "density"}
    if all(abs(m[r][c]) <= 1e-12 for r in range(3) for c in range(3) if r != c):
        loc = [float(m[i][3]) for i in range(3)]
        scl = [float(m[i][i]) for i in range(3)]
        a = [loc[i] + scl[i] * lo[i] for i in range(3)]
        b = [loc[i] + scl[i] * hi[i] for i in range(3)]
        lo, hi = [min(a[i], b[i]) for i in range(3)], [max(a[i], b[i]) for i in range(3)]
    else:
        d["transform"] = {"matrix": matrix(m)}
    d["bounds"] = {"min": lo, "max": hi}
    if emission is not None:
        e, _ = grid_info(path, emission["grid"])
        if e is None or not e["empty"]:  # a missing one: the library's message names it
            d["emission_grid"] = dict(emission)
    return d


def emission_grid(grid, mode, temperature=1000.0, intensity=1.0, tint=(1, 1, 1),
                  color=(1, 1, 1), strength=1.0):
    """The scene format's "emission_grid" for a second grid that emits:
    blackbody (the grid a temperature, kelvin for a value of 1) or colour
    (colour x strength x the grid); None when grid is ""."""
    if not grid:
        return None
    eg = {"grid": grid, "mode": mode}
    if mode == "blackbody":
        eg.update({"temperature": temperature, "intensity": intensity, "tint": vec(tint)})
    else:
        eg.update({"color": vec(color), "strength": strength})
    return eg
