"""A generated cloud's layout from its type, seed and scale: the macro
shape's ellipsoids from the library's generator (never retyped here), the
model parameters the type gives them, and the bounds a scene file would
give them (the reader's default: the shapes' extent above the base plane,
grown by the displacement plus 5 %)."""

from .. import binding


def types():
    """The library's cloud types, [] without the library or a generator."""
    if not binding.available():
        return []
    try:
        return binding.wisp.cloud_types()
    except (AttributeError, RuntimeError, OSError):
        return []


def find(name):
    return next((t for t in types() if t.name == name), None)


def layout(name, seed, scale):
    """{"shapes": [(center, radii)...], "params": {...}, "bounds_min",
    "bounds_max"} of type name at seed, its default size times scale,
    centred at the origin; None for an unknown type."""
    w = binding.require()
    t = find(name)
    if t is None:
        return None
    size = tuple(v * scale for v in t.default_size)
    prims = w.cloud_generate(t.name, seed=seed, size=size, center=(0.0, 0.0, 0.0))
    params = w.cloud_type_params(t.name, seed=seed, size=size)
    lo, hi = [float("inf")] * 3, [float("-inf")] * 3
    for q in prims:
        for a in range(3):
            lo[a] = min(lo[a], q["center"][a] - q["radii"][a])
            hi[a] = max(hi[a], q["center"][a] + q["radii"][a])
    lo[2] = max(lo[2], 0.0)  # the base plane: nothing below it
    m = [params["displacement"] + 0.05 * (hi[a] - lo[a]) for a in range(3)]
    return {"shapes": [(q["center"], q["radii"]) for q in prims], "params": params,
            "bounds_min": tuple(lo[a] - m[a] for a in range(3)),
            "bounds_max": tuple(hi[a] + m[a] for a in range(3))}


def base(bounds_min, bounds_max):
    """The cloud model's base parameter for a cloud standing on z = 0 in
    these bounds (wisp.cloud_type_base)."""
    return binding.require().cloud_type_base(0.0, bounds_min, bounds_max)
