"""A scene description (scene.description(): the scene format's keys as
plain data) made a committed library scene through the library's scene
builder (wisp.Scene.create and its setters), one call per part: camera,
image and its view, background and ambient, lights, the march settings,
the sky light, and each volume with its optics and, for a fire, its
emission grid.  No scene JSON is written or parsed: each value goes to the
builder call that checks it, and a bad one fails with the library's
message naming the call and the field.

missing(description) names what the builder cannot take: nothing today
(library_scene() keeps the scene reader as the way for a key named
there)."""

from .volumes import make_volume

_OPTICS = ("absorption", "scattering", "emission", "extinction", "phase")


def missing(d):
    """The keys of description d the library's builder cannot take, as a
    list of scene-format paths: [], as it takes them all."""
    return []


def _grid_volume(w, ctx, v):
    """A grid volume reading the .vdb file v["file"] in place: its grid
    v["grid"] with the library's OpenVDB sampling, v's bounds, and v's
    transform after the file's own placement (a .vdb whose transform
    rotates), as the scene reader composes them."""
    g = w.Grid.read_vdb(v["file"], v.get("grid", "density"), context=ctx)
    try:
        own = g.transform
        m = own
        if "transform" in v:
            M = v["transform"]["matrix"]
            m = [[sum(M[i][k] * own[k][j] for k in range(4)) for j in range(4)] for i in range(4)]
        b = v["bounds"]
        return w.Volume("grid", params=v.get("params"), bounds=(b["min"], b["max"]),
                        bounds_shape=b.get("shape", "box"), grid=g, transform=m, context=ctx)
    finally:
        g.close()


def _emission_volume(w, ctx, v, vol):
    """The emission grid of grid volume v (its "emission_grid" of v["file"])
    for the committed library volume vol: its own OpenVDB bounds moved and
    stretched as v's bounds move and stretch v's grid (the smoke grid's
    bounds to vol's, as vol keeps them), sampled by vol's "interpolate",
    not committed: Scene.set_volume_emission places it as vol is and
    commits it."""
    own = w.Grid.read_vdb(v["file"], v.get("grid", "density"), context=ctx)
    try:
        gmin, gmax = own.bounds
    finally:
        own.close()
    g = w.Grid.read_vdb(v["file"], v["emission_grid"]["grid"], context=ctx)
    try:
        emin, emax = g.bounds
        mn, mx = vol.bounds
        k = [(mx[a] - mn[a]) / (gmax[a] - gmin[a]) for a in range(3)]
        lo = [mn[a] + (emin[a] - gmin[a]) * k[a] for a in range(3)]
        hi = [mn[a] + (emax[a] - gmin[a]) * k[a] for a in range(3)]
        return w.Volume("grid", params={"interpolate": vol.get_param("interpolate")},
                        bounds=(lo, hi), grid=g, context=ctx, commit=False)
    finally:
        g.close()


def volume(w, ctx, v):
    """The committed library volume of volume description v."""
    if v["model"] == "grid" and "file" in v:
        return _grid_volume(w, ctx, v)
    return make_volume(w, ctx, v)


def scene(w, ctx, d):
    """The committed wisp.Scene of description d (on context ctx); raises
    RuntimeError naming what the library's builder cannot take
    (missing()), WispError for a value it refuses."""
    gaps = missing(d)
    if gaps:
        raise RuntimeError("this wisp library's scene builder cannot take %s"
                           % ", ".join(gaps))
    s = w.Scene.create(context=ctx)
    c = d["camera"]
    s.set_camera(c["position"], c["look_at"], c.get("up", (0.0, 0.0, 1.0)),
                 fov=c.get("fov"), width=c.get("width"),
                 orthographic=c.get("type") == "orthographic")
    im = d["image"]
    s.set_image(im["width"], im["height"], im.get("spp", 1))
    s.set_background(d["background"], d["ambient"])
    if "lights" in d:
        s.set_lights(d["lights"])
    march = d.get("march", {})
    if set(march) - {"integrator"}:
        s.set_march(**march)  # every march setting, the integrator too
    elif "integrator" in march:
        s.set_integrator(march["integrator"])
    if "exposure" in im or "view" in im:
        s.set_view(im.get("exposure", 0.0), im.get("view", "standard"))
    if d.get("sky_light"):
        s.set_sky_light(True)
    for v in d["volumes"]:
        vol = volume(w, ctx, v)
        o = {k: v["optics"][k] for k in _OPTICS if k in v.get("optics", {})}
        for k in ("self_shadow", "shadow"):
            if k in v:
                o[k] = v[k]
        try:
            s.add_volume(vol, v["name"], o)
        except Exception:
            vol.close()
            raise
        if "emission_grid" in v:
            em = _emission_volume(w, ctx, v, vol)
            try:
                s.set_volume_emission(v["name"], em, **v["emission_grid"])
            except Exception:
                em.close()
                raise
    return s.commit()


def library_scene(w, ctx, d):
    """(the committed wisp.Scene of description d, a note or ""): built
    through the builder (scene()); where missing() names keys the builder
    cannot take, read from d by the library's scene reader, the note
    naming those keys."""
    gaps = missing(d)
    if not gaps:
        return scene(w, ctx, d), ""
    return (w.Scene(d, context=ctx, name="blender scene"),
            "read through the scene reader: this library's scene builder cannot take %s"
            % ", ".join(gaps))
