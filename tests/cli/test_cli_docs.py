"""docs/scene-format.md stays true: every example marked as a scene loads
and bakes, the parameter tables name the library's parameters, and the
examples/ scenes load.

    WISP_BIN=build/wisp python3 tests/cli/test_cli_docs.py --regenerate

rewrites the doc's parameter tables from `wisp params --json`."""
import json
import os
import re

import pytest

from conftest import SOURCE_DIR, model_tables, run, write_scene

DOC = os.path.join(SOURCE_DIR, "docs", "scene-format.md")


def doc_scenes():
    text = open(DOC).read()
    return re.findall(r"<!-- scene -->\n```json\n(.*?)```", text, re.S)


def test_doc_has_an_example_per_model_and_a_full_scene():
    models = [json.loads(s)["volumes"][0].get("model", "cloud") for s in doc_scenes()]
    assert {"uniform", "gas", "cloud", "grid"} <= set(models) and len(models) >= 5


@pytest.mark.parametrize("index", range(len(doc_scenes())))
def test_doc_scene_bakes(tmp_path, index):
    scene = write_scene(tmp_path / "doc.json", doc_scenes()[index])
    if "spiral.df3" in scene.read_text() and not os.path.exists("/usr/share/povray-3.7/include/spiral.df3"):
        pytest.skip("povray-includes is not installed")
    r = run("bake", scene, "--res", 3, "-o", tmp_path / "o.df3", "--quiet")
    assert r.returncode == 0, r.stderr


def test_doc_parameter_names_match_the_library():
    text = open(DOC).read()
    for model, (_, rows) in model_tables().items():
        m = re.search(r"### `%s`:.*?\n\n(\|.*?)\n\n" % model, text, re.S)
        assert m, "no table for %s in the doc" % model
        names = re.findall(r"^\| `([a-z_0-9]+)` \|", m.group(1), re.M)
        assert names == [r["name"] for r in rows], (
            "%s: the doc's table is stale; run: WISP_BIN=... python3 tests/cli/test_cli_docs.py --regenerate" % model)


@pytest.mark.parametrize("name", sorted(f for f in os.listdir(os.path.join(SOURCE_DIR, "examples"))
                                        if f.endswith(".json")))
def test_example_loads(tmp_path, name):
    path = os.path.join(SOURCE_DIR, "examples", name)
    r = run("bake", path, "--res", 2, "-o", tmp_path / "o.df3", "--quiet")
    # A scene without volumes (a solids-only figure) has nothing to bake;
    # that message proves it loaded.
    assert r.returncode == 0 or "has no volumes" in r.stderr, r.stderr


def params_markdown():
    r = run("params", "--json")
    assert r.returncode == 0, r.stderr
    out = []
    for m in json.loads(r.stdout)["models"]:
        out.append("### `%s`: %s\n" % (m["name"], m["help"]))
        out.append("| name | type | default | min | max | unit | meaning |")
        out.append("|---|---|---|---|---|---|---|")
        for p in m["params"]:
            d = ("true" if p["default"] else "false") if p["type"] == "bool" else "%.10g" % p["default"]
            if p["type"] == "enum":
                d = "`%s`" % p["choices"][int(p["default"])]
            out.append("| `%s` | %s | %s | %.10g | %.10g | %s | %s |" % (
                p["name"], p["type"], d, p["min"], p["max"], p["unit"], p["help"]))
        out.append("")
    return "\n".join(out)


if __name__ == "__main__":
    import sys
    if sys.argv[1:] != ["--regenerate"] or not os.environ.get("WISP_BIN"):
        sys.exit("usage: WISP_BIN=path/to/wisp python3 %s --regenerate" % sys.argv[0])
    text = open(DOC).read()
    a = text.index("<!-- params:begin -->\n") + len("<!-- params:begin -->\n")
    b = text.index("<!-- params:end -->")
    open(DOC, "w").write(text[:a] + params_markdown() + text[b:])
    print("rewrote the parameter tables of", DOC)
