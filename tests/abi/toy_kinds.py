"""Adding a phase function, a primitive kind or a density model is one file
plus one row (docs/architecture.md, "Tables, one row per kind"): this copies
the source into a scratch folder, adds the three worked examples of that
document (the code blocks that open with their file's path, taken from the
document itself so the two cannot drift), each in one new file plus its row
and extern in the table's file, builds only the library and the command,
and renders with each:

- the Schlick phase (k = (1 - s^2) / (1 - s alpha)^2): at g = 0, s = 0 and
  k = 1 exactly, so the render equals the isotropic one byte for byte; at
  g = 0.6 a back-lit volume is brighter than the isotropic one (forward
  scattering, k(1) = (1 + s) / (1 - s) > 1);
- the "cube" primitive: the box kind's field without rounding, so a cloud
  shaped by a cube of dyadic centre and half side (all exact in float)
  renders byte for byte as the same cloud shaped by the equal box;
- the "ramp" model (density rising linearly with height through the
  bounds): with absorption only, the centre pixel looks along x through
  the middle height, where the density is half the top's, so it reads
  background exp(-sigma d L / 2) (Beer-Lambert), to 1e-5 relative (the
  exact integrator is exact for a constant density along the ray; the
  rest is float rounding).

Usage: toy_kinds.py SOURCE_DIR SCRATCH_DIR"""
import os
import re
import shutil
import struct
import subprocess
import sys

src, scratch = sys.argv[1], sys.argv[2]
failures, passes = [], []


def check(ok, what):
    print(("ok     " if ok else "FAILED ") + what)
    (passes if ok else failures).append(what)


# 1. The scratch copy of the source, and the document's three examples.
shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(scratch)
for part in ("CMakeLists.txt", "cmake", "native", "blender_addon"):
    p = os.path.join(src, part)
    (shutil.copytree if os.path.isdir(p) else shutil.copy)(p, os.path.join(scratch, part))
doc = open(os.path.join(src, "docs", "architecture.md"), encoding="utf-8").read()
blocks = re.findall(r"```c\n(/\* (native/src/\S+\.c): .*?)```", doc, re.S)
files = {path: text for text, path in blocks}
want = {"native/src/phase/phase_schlick.c", "native/src/shape/shape_cube.c",
        "native/src/density/density_ramp.c"}
check(set(files) == want, "docs/architecture.md has the three worked examples %s" % sorted(want))
for path, text in files.items():
    with open(os.path.join(scratch, path), "w", encoding="utf-8") as f:
        f.write(text)


def add_row(path, array, ctype, symbol):
    """The row &symbol at the end of array's initialiser in path, and its
    extern just before the array: the only edit besides the new file."""
    p = os.path.join(scratch, path)
    text = open(p, encoding="utf-8").read()
    m = re.search(r"(\n[^\n]*\b%s\[\] = \{)(.*?)(\n?\};)" % re.escape(array), text, re.S)
    if not m:
        check(False, "%s: no table %s[]" % (path, array))
        return
    rows = m.group(2).rstrip().rstrip(",")
    text = (text[:m.start()] + "\nextern const %s %s;" % (ctype, symbol) + m.group(1) + rows +
            ", &%s," % symbol + m.group(3) + text[m.end():])
    with open(p, "w", encoding="utf-8") as f:
        f.write(text)


add_row("native/src/phase/phase.c", "phase_kinds", "phase_kind", "phase_schlick")
add_row("native/src/shape/shape.c", "shape_kinds", "shape_kind", "shape_cube")
add_row("native/src/density/density.c", "models", "density_model", "density_ramp_model")

# 2. Build only the library and the command.
build = os.path.join(scratch, "build")
cfg = subprocess.run(["cmake", "-S", scratch, "-B", build, "-DWISP_BUILD_TESTS=OFF",
                      "-DWISP_WITH_OPENVDB=OFF", "-DCMAKE_BUILD_TYPE=RelWithDebInfo"],
                     capture_output=True, text=True)
check(cfg.returncode == 0, "configure the scratch copy" + ("" if cfg.returncode == 0 else "\n" + cfg.stderr[-2000:]))
mk = subprocess.run(["cmake", "--build", build, "-j2", "--target", "wisp_cli"],
                    capture_output=True, text=True)
check(mk.returncode == 0, "build libwisp and wisp with the three new rows" +
      ("" if mk.returncode == 0 else "\n" + (mk.stdout + mk.stderr)[-3000:]))
if failures:
    sys.exit(1)
wisp = os.path.join(build, "wisp")

params = subprocess.run([wisp, "params", "ramp"], capture_output=True, text=True)
check(params.returncode == 0 and "density" in params.stdout,
      "wisp params lists the new model's table")


def render(name, scene, size=33):
    import json
    path = os.path.join(scratch, name + ".json")
    with open(path, "w", encoding="utf-8") as f:
        json.dump(scene, f)
    out = os.path.join(scratch, name + ".pfm")
    r = subprocess.run([wisp, "render", path, "-o", out, "--threads", "2", "--quiet"],
                       capture_output=True, text=True)
    check(r.returncode == 0, "render %s" % name + ("" if r.returncode == 0 else ": " + r.stderr.strip()))
    return out


def pfm(path):
    data = open(path, "rb").read()
    header = data.split(b"\n", 3)
    w, h = (int(v) for v in header[1].split())
    scale = float(header[2])
    fmt = "<" if scale < 0 else ">"
    values = struct.unpack(fmt + "%df" % (w * h * 3), header[3][:w * h * 12])
    return w, h, values


def same_bytes(a, b):
    return open(a, "rb").read() == open(b, "rb").read()


camera = {"type": "perspective", "position": [-5, 0, 0], "look_at": [0, 0, 0], "up": [0, 0, 1],
          "fov": 40}
box = {"min": [-1, -1, -1], "max": [1, 1, 1]}
march = {"integrator": "exact", "jitter": False}
image = {"width": 33, "height": 33, "spp": 1}


def lit(volume):
    return {"camera": camera, "image": image, "background": [0.1, 0.1, 0.1],
            "lights": [{"type": "directional", "direction": [-1, 0, 0], "color": [2, 2, 2]}],
            "volumes": [volume], "march": march}


# 3a. The phase function.
def phase_scene(phase):
    return lit({"name": "v", "model": "uniform", "bounds": box, "params": {"density": 1.5},
                "optics": {"absorption": 0.05, "scattering": 1, "phase": phase}})


iso = render("phase_isotropic", phase_scene({"type": "isotropic"}))
s0 = render("phase_schlick_g0", phase_scene({"type": "schlick", "g": 0}))
s6 = render("phase_schlick_g06", phase_scene({"type": "schlick", "g": 0.6}))
check(same_bytes(iso, s0), "Schlick at g = 0 renders byte for byte as isotropic")
mean_iso = sum(pfm(iso)[2]) / len(pfm(iso)[2])
mean_s6 = sum(pfm(s6)[2]) / len(pfm(s6)[2])
s = 1.55 * 0.6 - 0.55 * 0.6 ** 3
check(mean_s6 > 1.2 * mean_iso,
      "Schlick at g = 0.6, lit from behind the volume, is brighter than isotropic "
      "(mean %.4f vs %.4f; k(1) = (1+s)/(1-s) = %.2f)" % (mean_s6, mean_iso, (1 + s) / (1 - s)))


# 3b. The primitive kind.
def cloud_scene(shape):
    return lit({"name": "c", "model": "cloud", "bounds": box, "params": {"seed": 3, "displacement": 0.25},
                "shape": [shape], "optics": {"absorption": 0.05, "scattering": 1}})


cube = render("shape_cube", cloud_scene({"type": "cube", "center": [0.125, 0, -0.25], "radius": 0.5}))
boxr = render("shape_box", cloud_scene({"type": "box", "min": [-0.375, -0.5, -0.75],
                                        "max": [0.625, 0.5, 0.25]}))
vals = pfm(cube)[2]
check(max(vals) > 0.1 + 1e-3, "the cube cloud scatters light (max %.4f above the background 0.1)" % max(vals))
check(same_bytes(cube, boxr), "a cube renders byte for byte as the equal unrounded box")

# 3c. The density model.
sigma, d = 1.0, 0.7
ramp = render("model_ramp", {"camera": camera, "image": image, "background": [1, 1, 1],
                             "volumes": [{"name": "r", "model": "ramp", "bounds": box,
                                          "params": {"density": d},
                                          "optics": {"absorption": sigma, "scattering": 0}}],
                             "march": march})
w, h, vals = pfm(ramp)
centre = vals[3 * ((h // 2) * w + w // 2)]
expect = 2.718281828459045 ** (-sigma * d / 2 * 2.0)
check(abs(centre - expect) <= 1e-5 * expect,
      "ramp: the centre pixel %.7f is background exp(-sigma d L / 2) = %.7f (1e-5 relative)" % (centre, expect))
# PFM rows run bottom to top: the lower row sees less density, the upper more.
low, high = vals[3 * ((h // 4) * w + w // 2)], vals[3 * ((3 * h // 4) * w + w // 2)]
check(high < centre < low,
      "ramp: a row below the centre is brighter (%.4f) and one above darker (%.4f)" % (low, high))

print("%d passed, %d failed" % (len(passes), len(failures)))
sys.exit(1 if failures else 0)
