"""The boundary holds (docs/architecture.md): only native/src/api/ defines
the public functions wisp.h declares WISP_API, and no layer below it calls
one.  The proof is in the compiled objects, not the sources: nm lists every
symbol each object of the layer object libraries (wisp_<layer>) defines or
leaves undefined, so a call through a macro or a renamed declaration is
caught as surely as a plain one.

Usage: check_boundary.py wisp.h LAYER=OBJ[:OBJ...] ...  (api is not given)."""
import os
import re
import subprocess
import sys

header = sys.argv[1]
text = open(header, encoding="utf-8").read()
public = set(re.findall(r"WISP_API[^;(]*?\b(wisp_\w+)\s*\(", text, re.S))
failed = passed = 0
objects = 0
for arg in sys.argv[2:]:
    layer, _, objs = arg.partition("=")
    for obj in filter(None, objs.split(":")):
        objects += 1
        out = subprocess.run(["nm", obj], capture_output=True, text=True, check=True).stdout
        src = os.path.basename(obj).rsplit(".o", 1)[0]
        for line in out.splitlines():
            parts = line.split()
            if len(parts) < 2 or parts[-1] not in public:
                continue
            kind, name = parts[-2], parts[-1]
            if kind == "U":
                failed += 1
                print(f"FAIL native/src/{layer}/{src}: calls the public {name}; call the layer's internal function")
            elif kind.isupper():
                failed += 1
                print(f"FAIL native/src/{layer}/{src}: defines the public {name}; only native/src/api/ may")
        passed += 1
if objects == 0 or len(public) < 50:
    print(f"FAIL found {objects} objects and {len(public)} public names: the test reads nothing")
    failed += 1
print(f"{len(public)} public names, {objects} objects below api/")
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
