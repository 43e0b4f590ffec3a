"""The Blender scene's conversion into a wisp scene description, from
plain data: the camera's frame and lens, the lamps, the world's colour,
the render size and colour management, the preview's light mode.  The
description uses the scene format's keys (docs/scene-format.md), the one
vocabulary of the library's scene; build.scene() makes it a library scene
through the scene builder.

Light units.  Cycles normalises its phase functions by 1/(4 pi), wisp
follows POV-Ray and does not (isotropic k = 1): a Cycles sun of strength E
lights a volume as a wisp directional light of colour E / (4 pi) (measured:
single scattering in a uniform box agrees to a mean ratio of 1.00003).
The world colour is radiance in both, so it carries over unchanged as
wisp's sky light."""

import math

FOUR_PI = 4.0 * math.pi
NO_WORLD = (0.05, 0.05, 0.05)  # the background of a scene without a world


def _v(x):
    return [float(a) for a in x]


def image_size(resolution_x, resolution_y, percentage):
    """The rendered size: the render resolution at its percentage, at
    least 1 x 1 (Blender's integer truncation)."""
    return (max(1, int(resolution_x * percentage / 100)),
            max(1, int(resolution_y * percentage / 100)))


def camera(position, look_at, up, lens_type, angle, ortho_scale, sensor_fit, width, height):
    """The scene format's camera for a Blender camera whose frame is
    position, look_at (position + its view direction, -Z) and up (its +Y),
    for a width x height image.  Blender's angle and ortho_scale span the
    fitted side: the width for sensor fit HORIZONTAL, or AUTO on a
    landscape (or square) image; else the height.  wisp's fov and width
    are horizontal: tan(fov/2) = tan(angle/2) x aspect, width = scale x
    aspect where the height is fitted."""
    aspect = width / height
    d = {"position": _v(position), "look_at": _v(look_at), "up": _v(up)}
    wide = sensor_fit == "HORIZONTAL" or (sensor_fit == "AUTO" and width >= height)
    if lens_type == "ORTHO":
        w = ortho_scale if wide else ortho_scale * aspect
        d.update({"type": "orthographic", "width": w})
    else:
        half = angle / 2.0
        hfov = 2 * half if wide else 2 * math.atan(math.tan(half) * aspect)
        d.update({"type": "perspective", "fov": math.degrees(hfov)})
    return d


def sun(direction, color, energy, angle):
    """A Sun lamp (direction: the way its light travels, its -Z; energy:
    Strength in W/m^2; angle: angular diameter, radians) as a directional
    light of colour x strength / (4 pi)."""
    return {"type": "directional", "direction": _v(direction),
            "color": [c * energy / FOUR_PI for c in _v(color)],
            "angle": math.degrees(angle)}


def point(position, color, energy):
    """A Point lamp (energy: Power in W) as a POV-Ray-style point light.
    wisp's point light has no inverse square (POV-Ray's light_source);
    POV-Ray's fade 2 / (1 + (d/1)^2) ~ 2/d^2 stands in for it: colour
    P / (8 pi) / (4 pi) matches Cycles' P / (4 pi d^2) far away and is too
    bright by (1 + 1/d^2) within a few metres.  Measured once by hand
    (Blender 3.4.1, single scattering, a 1000 W lamp of radius 0 some 6-9 m
    from an add-on cloud): Cycles / wisp 1.03 over the cloud, where
    1 + 1/d^2 is about 1.02.  Approximate all the same, since wisp has no
    lamp radius and no true inverse square (limitations() says so)."""
    return {"type": "point", "position": _v(position),
            "color": [c * energy / (8 * math.pi) / FOUR_PI for c in _v(color)],
            "fade_distance": 1.0, "fade_power": 2.0}


def world_color(color=None, strength=1.0):
    """The world's radiance: its Background Color x Strength (or World
    Color, strength 1), NO_WORLD without a world (color None)."""
    if color is None:
        return list(NO_WORLD)
    return [color[0] * strength, color[1] * strength, color[2] * strength]


def view(view_transform, exposure):
    """wisp's image exposure and view for Blender's colour management:
    Filmic and AgX -> wisp's filmic curve, anything else -> standard sRGB;
    exposure in stops as Blender's."""
    t = (view_transform or "").lower()
    return float(exposure), ("filmic" if ("filmic" in t or "agx" in t) else "standard")


def cycles_bounces(volume_bounces=None, max_bounces=None):
    """The volume bounces Cycles gives a path (Volume bounces, capped by
    Total bounces), or 64 where the scene has no Cycles settings (None)."""
    if volume_bounces is None:
        return 64
    return int(min(volume_bounces, max_bounces))


def march(mode, spp=None, samples=64, seed=0, bounces=64):
    """(the "march" settings, samples per pixel) of a preview light mode:
    single: exact; multiple: exact with the multiple-scattering light
    grid; path: the path integrator with max_bounces = Cycles' volume
    bounces + 1 (wisp counts the single-scattering event as bounce 1,
    Cycles does not count it), its own samples and seed."""
    if mode == "path":
        return {"integrator": "path", "max_bounces": int(bounces) + 1, "seed": int(seed)}, \
            int(samples)
    m = {"integrator": "exact"}
    if mode == "multiple":
        m["multiple_scattering"] = True
    return m, spp


def description(camera_dict, size, spp, world, volumes, lights, sky_light=False,
                march_spp=None, view_pair=None):
    """The scene description.  sky_light=False: the thesis's lighting (the
    world colour as unshadowed ambient, single scattering), which the
    POV-Ray export carries; sky_light=True (Render preview): the world
    lights the volumes as Cycles' world does (sky light, ambient 0), with
    march_spp = march()'s pair and view_pair = view()'s.  No lights keeps
    the library's default sun rather than darkness.  RuntimeError without
    volumes."""
    if not volumes:
        raise RuntimeError("the scene has no wisp volumes (Add > Volume > wisp Cloud, or "
                           "Render with wisp in a Volume's or fluid domain's wisp (grid) panel)")
    w, h = size
    d = {"camera": camera_dict,
         "image": {"width": w, "height": h, "spp": spp},
         "background": list(world),
         "ambient": list(world),
         "volumes": list(volumes)}
    if sky_light:
        d["sky_light"] = True
        d["ambient"] = [0.0, 0.0, 0.0]  # the sky light replaces it: not twice
        d["march"], d["image"]["spp"] = march_spp
        d["image"]["exposure"], d["image"]["view"] = view_pair
    if lights:
        d["lights"] = list(lights)
    return d


def limitations(lamps, world_linked, volume_times):
    """What the wisp scene cannot carry over, as one sentence for a WARNING
    report, or "".  lamps: (name, Blender type) of the rendered lamps;
    world_linked: whether the world's Background input is a node link;
    volume_times: (name, time) of the wisp volumes in order (the library
    takes one time per render or export, the first volume's)."""
    notes = []
    points = [n for n, t in lamps if t == "POINT"]
    if points:
        notes.append("point lamp%s %s approximate%s: wisp's point light has no inverse "
                     "square (POV-Ray's fade stands in)"
                     % ("s" if len(points) > 1 else "", ", ".join(points),
                        "" if len(points) > 1 else "s"))
    other = [n for n, t in lamps if t not in ("SUN", "POINT")]
    if other:
        notes.append("%s ignored (wisp has sun and point lights only)" % ", ".join(other))
    if world_linked:
        notes.append("the world's Background input is a node link: only its unlinked "
                     "Color x Strength is used")
    if len(volume_times) > 1:
        times = [t for _n, t in volume_times]
        if max(times) - min(times) > 1e-9:
            notes.append("every volume uses %s's time %.4g s (one time per render)"
                         % volume_times[0])
    return "; ".join(notes)
