"""The version is stated once, in CMakeLists.txt's project(); every file
that states it again agrees.  Generated at build time (checked here as
built): wisp/version.h and the add-on's blender_manifest.toml.  Literals
that must exist before any build (checked against CMake): the binding's
_version.py and pyproject.toml, and the add-on's bl_info, which Blender
reads as a literal without running the module.

Usage: check_version.py SOURCE_DIR BINARY_DIR PROJECT_VERSION"""
import ast
import os
import re
import sys

src, build, want = sys.argv[1], sys.argv[2], sys.argv[3]
major, minor, patch = (int(x) for x in want.split("."))
failed = passed = 0


def check(ok, what):
    global failed, passed
    if ok:
        passed += 1
    else:
        failed += 1
        print("FAIL", what)


def read(*parts):
    with open(os.path.join(*parts), encoding="utf-8") as f:
        return f.read()


cm = re.search(r"project\(wisp VERSION (\d+\.\d+\.\d+)", read(src, "CMakeLists.txt"))
check(cm and cm.group(1) == want, "CMakeLists.txt project() says %s, CMake %s" % (cm and cm.group(1), want))

vh = read(build, "native", "include", "wisp", "version.h")
m = re.search(r'#define WISP_VERSION_STRING "([^"]+)"', vh)
check(m and m.group(1) == want, "version.h WISP_VERSION_STRING %s" % (m and m.group(1)))
parts = [re.search(r"#define WISP_VERSION_%s (\d+)" % k, vh) for k in ("MAJOR", "MINOR", "PATCH")]
check([int(m.group(1)) if m else None for m in parts] == [major, minor, patch],
      "version.h WISP_VERSION_MAJOR/MINOR/PATCH %s" % [m and m.group(1) for m in parts])

man = os.path.join(build, "blender_manifest.toml")
if os.path.isfile(man):
    m = re.search(r'^version = "([^"]+)"', read(man), re.M)
    check(m and m.group(1) == want, "blender_manifest.toml version %s" % (m and m.group(1)))

tree = ast.parse(read(src, "native", "python", "wisp", "_version.py"))
ver = [n.value.value for n in tree.body if isinstance(n, ast.Assign)
       and getattr(n.targets[0], "id", "") == "__version__"]
check(ver == [want], "native/python/wisp/_version.py __version__ %s" % ver)

m = re.search(r'^version = "([^"]+)"', read(src, "native", "python", "pyproject.toml"), re.M)
check(m and m.group(1) == want, "native/python/pyproject.toml version %s" % (m and m.group(1)))

tree = ast.parse(read(src, "blender_addon", "wisp_clouds", "__init__.py"))
bl = [ast.literal_eval(n.value) for n in tree.body if isinstance(n, ast.Assign)
      and getattr(n.targets[0], "id", "") == "bl_info"]
check(len(bl) == 1 and tuple(bl[0].get("version", ())) == (major, minor, patch),
      "blender_addon/wisp_clouds/__init__.py bl_info version %r" % ((bl and bl[0].get("version")),))

print("version %s" % want)
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
