"""The library's layers hold (docs/architecture.md): every source file of
native/src sits in a layer folder with a README, and every #include "..."
names a header of its own folder or of a lower-ranked one, by the ranks in
native/CMakeLists.txt's WISP_LAYERS.  The build enforces the same through
include paths; this test names the offending line."""
import os
import re
import sys

root = sys.argv[1]
src = os.path.join(root, "native", "src")
cmake = open(os.path.join(root, "native", "CMakeLists.txt"), encoding="utf-8").read()
layers = dict((n, int(r)) for n, r in re.findall(r"(\w+):(\d+)", re.search(r"set\(WISP_LAYERS ([^)]*)\)", cmake).group(1)))
failed = passed = 0

def fail(msg):
    global failed
    failed += 1
    print("FAIL", msg)

owner = {}
for entry in sorted(os.listdir(src)):
    path = os.path.join(src, entry)
    if os.path.isfile(path):
        fail(f"native/src/{entry}: a source file outside every layer folder")
        continue
    if entry not in layers:
        fail(f"native/src/{entry}/: a folder WISP_LAYERS does not rank")
        continue
    if not os.path.isfile(os.path.join(path, "README.md")):
        fail(f"native/src/{entry}/: no README.md")
    for f in os.listdir(path):
        if f.endswith((".h", ".c", ".cpp")):
            owner[f] = entry
for name in layers:
    if not os.path.isdir(os.path.join(src, name)):
        fail(f"WISP_LAYERS names {name}, which has no folder")

for f, layer in sorted(owner.items()):
    for n, line in enumerate(open(os.path.join(src, layer, f), encoding="utf-8"), 1):
        m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
        if not m:
            continue
        inc = m.group(1)
        if inc.startswith("wisp/"):
            passed += 1
            continue
        there = owner.get(inc)
        if there is None:
            fail(f"native/src/{layer}/{f}:{n}: includes {inc}, which no layer holds")
        elif there != layer and layers[there] >= layers[layer]:
            fail(f"native/src/{layer}/{f}:{n}: {layer} (rank {layers[layer]}) includes {there}/{inc} (rank {layers[there]})")
        else:
            passed += 1
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
