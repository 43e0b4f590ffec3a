"""Every key of every scene the project ships, made hostile one at a time.

The scenes are the examples and the cross-check scenes.  Each distinct key
path (array indices kept, so `volumes[0].params.density`) is replaced in
turn by a value of the wrong JSON type, an overflowing number, or the node
grows an unknown key, and `wisp render` of the result must either accept it
(only where the format documents two forms, listed in TWO_FORMS) or exit 2
with one line that names the file and the key's JSON path (or, for an
element of a fixed-length array, the array's), and write no image.  Never
exit 1, a signal, or a sanitizer report.  A key added to the scene format
is covered as soon as an example uses it."""
import copy
import glob
import json
import os
import re

import pytest

from conftest import SOURCE_DIR, assert_clear_message, run

SCENES = sorted(glob.glob(os.path.join(SOURCE_DIR, "examples", "*.json")) +
                glob.glob(os.path.join(SOURCE_DIR, "tests", "povray", "scenes", "*.json")))

# Keys that take a second JSON type on purpose (docs/scene-format.md): the
# wrong-type variant of these may be accepted.  "volumes[]" stands for any
# volume.
TWO_FORMS = {
    "march.multiple_scattering",     # true/false or {"res", "paths"}
    "march.cache",                   # "auto", a number, or false
    "march.step",                    # "auto" or a length
    "background",                    # a colour or {"sky": ...}
    "volumes[].shape",               # primitives, or {"generate": TYPE, ...}
}


def absolutise(node, base):
    """Relative file names made absolute, so the scene can move to tmp."""
    if isinstance(node, dict):
        return {k: absolutise(v, base) for k, v in node.items()}
    if isinstance(node, list):
        return [absolutise(v, base) for v in node]
    if isinstance(node, str) and not os.path.isabs(node) and \
            os.path.isfile(os.path.join(base, node)):
        return os.path.join(base, node)
    return node


def leaves(node, path=""):
    """(path, key list) of every value in the tree."""
    if isinstance(node, dict):
        for k, v in node.items():
            p = "%s.%s" % (path, k) if path else k
            yield p, v
            yield from leaves(v, p)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            p = "%s[%d]" % (path, i)
            yield p, v
            yield from leaves(v, p)


def wrong_types(value):
    if isinstance(value, bool):
        return [("a number", 1)]
    if isinstance(value, (int, float)):
        return [("a string", "x"), ("an overflowing number", "1e309")]
    if isinstance(value, str):
        return [("a number", 7)]
    if isinstance(value, list):
        return [("an object", {})]
    if isinstance(value, dict):
        return [("an array", [])]
    return []


def cases():
    seen = set()
    for scene in SCENES:
        with open(scene, encoding="utf-8") as f:
            tree = json.load(f)
        for path, value in leaves(tree):
            for what, bad in wrong_types(value):
                key = (path, what, type(value).__name__)
                if key in seen:
                    continue
                seen.add(key)
                yield pytest.param(scene, path, what, bad, id="%s=%s" % (path, what.replace(" ", "_")))
            if isinstance(value, dict) and ("unknown", path) not in seen:
                seen.add(("unknown", path))
                yield pytest.param(scene, path, "an unknown key", None, id="%s.zz_unknown" % path)


def replace(tree, path, bad, what):
    """tree with the node at path replaced (or, for an unknown key, grown)."""
    import re
    parts = re.findall(r"[^.\[\]]+|\[\d+\]", path)
    node = tree
    for p in parts[:-1]:
        node = node[int(p[1:-1])] if p.startswith("[") else node[p]
    last = parts[-1]
    slot = int(last[1:-1]) if last.startswith("[") else last
    if what == "an unknown key":
        node[slot]["zz_unknown"] = 1
    else:
        node[slot] = bad
    return tree


@pytest.mark.parametrize("scene,path,what,bad", list(cases()))
def test_hostile_key(tmp_path, scene, path, what, bad):
    with open(scene, encoding="utf-8") as f:
        tree = absolutise(json.load(f), os.path.dirname(scene))
    tree = replace(copy.deepcopy(tree), path, bad, what)
    text = json.dumps(tree).replace('"1e309"', "1e309")
    target = tmp_path / "hostile.json"
    target.write_text(text, encoding="utf-8")
    out = tmp_path / "out.pfm"
    r = run(["render", target, "--width", "4", "--height", "3", "--spp", "1", "-o", out],
            timeout=120)
    if what == "an unknown key":
        want = path + ".zz_unknown"
    else:
        want = path
    if r.rc == 0:
        assert what != "an unknown key" and re.sub(r"^volumes\[\d+\]", "volumes[]", path) in TWO_FORMS, \
            "%s as %s was accepted (%s)" % (path, what, os.path.basename(scene))
        return
    assert r.rc == 2, r
    assert_clear_message(r)
    line = r.err.strip().splitlines()[0]
    parent = path.rsplit("[", 1)[0] if path.endswith("]") else path
    assert str(target) in line, line
    assert want in line or (path.endswith("]") and parent in line), \
        "%s as %s: the message does not name %s: %s" % (path, what, want, line)
    assert not out.exists()
