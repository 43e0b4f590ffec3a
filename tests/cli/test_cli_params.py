"""`wisp params`: the tables it prints are the library's own, field by field."""
import json

from conftest import model_tables, run


def test_json_matches_the_library_exactly():
    tables = model_tables()
    r = run("params", "--json")
    assert r.returncode == 0, r.stderr
    printed = {m["name"]: m for m in json.loads(r.stdout)["models"]}
    assert set(printed) == set(tables) and {"uniform", "gas", "cloud", "grid"} <= set(tables)
    for name, (help_, rows) in tables.items():
        assert printed[name]["help"] == help_
        # Numbers are printed with enough digits to read back bit for bit.
        assert printed[name]["params"] == rows, name


def test_text_table_has_a_row_per_parameter_with_its_default():
    tables = model_tables()
    r = run("params")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    for name, (help_, rows) in tables.items():
        assert "%s: %s" % (name, help_) in lines
        start = lines.index("%s: %s" % (name, help_))
        header = lines[start + 1].split()
        assert header[:6] == ["name", "type", "default", "min", "max", "unit"]
        for k, row in enumerate(rows):
            cells = lines[start + 2 + k].split()
            assert cells[0] == row["name"] and cells[1] == row["type"]
            if row["type"] == "bool":
                assert cells[2] == ("true" if row["default"] else "false")
            elif row["type"] == "enum":
                assert len(row["choices"]) == row["max"] + 1
                assert cells[2] == row["choices"][int(row["default"])]
            else:
                # %.10g: within 1e-9 relative of the library's value.
                assert abs(float(cells[2]) - row["default"]) <= 1e-9 * max(1.0, abs(row["default"]))
                assert abs(float(cells[3]) - row["min"]) <= 1e-9 * max(1.0, abs(row["min"]))
                assert abs(float(cells[4]) - row["max"]) <= 1e-9 * max(1.0, abs(row["max"]))
            assert row["help"] in lines[start + 2 + k]


def test_one_model():
    r = run("params", "gas")
    assert r.returncode == 0
    assert r.stdout.startswith("gas: ") and "cloud:" not in r.stdout
    r = run("params", "grid", "--json")
    models = json.loads(r.stdout)["models"]
    assert [m["name"] for m in models] == ["grid"]
    assert "density" in [p["name"] for p in models[0]["params"]]


def test_unknown_model_is_bad_usage():
    r = run("params", "smoke")
    assert r.returncode == 2 and r.stdout == ""
    assert "smoke" in r.stderr and "cloud" in r.stderr and len(r.stderr.splitlines()) == 1
    assert run("params", "--colour").returncode == 2
