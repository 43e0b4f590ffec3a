"""The add-on's import graph, read from the source (every relative import,
at module level or inside a function): no cycles, and the core reaches
no module that imports bpy (or any other module only Blender has)."""
import ast
import os

PKG = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                   "blender_addon", "wisp_clouds")
BLENDER_ONLY = {"bpy", "bpy_extras", "mathutils", "bl_operators", "bl_ui", "addon_utils", "bmesh",
                "gpu", "blf", "aud"}


def _modules():
    """{dotted name inside the package: path}: "ops", "core.build", ..."""
    out = {}
    for root, _dirs, files in os.walk(PKG):
        rel = os.path.relpath(root, PKG)
        prefix = "" if rel == "." else rel.replace(os.sep, ".") + "."
        for f in files:
            if f.endswith(".py") and f != "__init__.py":
                out[prefix + f[:-3]] = os.path.join(root, f)
    return out


def _graph():
    """({module: set of package modules it imports}, {module: set of
    absolute top-level modules it imports})."""
    mods = _modules()
    edges, absolute = {}, {}
    for name, path in mods.items():
        pkg = name.split(".")[:-1]
        deps, outside = set(), set()
        for node in ast.walk(ast.parse(open(path).read(), path)):
            if isinstance(node, ast.Import):
                outside |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                outside.add(node.module.split(".")[0])
            elif isinstance(node, ast.ImportFrom):
                base = pkg[:len(pkg) - (node.level - 1)]
                head = base + (node.module.split(".") if node.module else [])
                for a in node.names:
                    cand = ".".join(head + [a.name])
                    if cand in mods:
                        deps.add(cand)
                    elif ".".join(head) in mods:
                        deps.add(".".join(head))
        edges[name], absolute[name] = deps, outside
    return edges, absolute


def test_the_graph_is_read():
    edges, absolute = _graph()
    # the reading itself: known edges of the Blender layer and the core
    assert "core.build" in edges["ops"] and "props" in edges["spec"]
    assert "binding" in edges["core.names"] and "bpy" in absolute["props"]
    assert len(edges) >= 20


def test_no_circular_imports():
    edges, _ = _graph()
    state = {}

    def visit(m, stack):
        state[m] = 1
        for d in sorted(edges[m]):
            if state.get(d) == 1:
                raise AssertionError("import cycle: " + " -> ".join(stack + [m, d]))
            if d not in state:
                visit(d, stack + [m])
        state[m] = 2
    for m in sorted(edges):
        if m not in state:
            visit(m, [])


def test_core_never_reaches_bpy():
    edges, absolute = _graph()
    core = [m for m in edges if m.startswith("core.")]
    assert {"core.build", "core.scene", "core.volumes", "core.bake", "core.names"} <= set(core)
    for start in core:
        seen, todo = set(), [start]
        while todo:
            m = todo.pop()
            if m in seen:
                continue
            seen.add(m)
            bad = absolute[m] & BLENDER_ONLY
            assert not bad, "%s reaches %s, which imports %s" % (start, m, ", ".join(sorted(bad)))
            todo += edges[m]
        assert seen <= set(core) | {"binding"}, \
            "%s reaches the Blender layer: %s" % (start, sorted(seen - set(core)))
