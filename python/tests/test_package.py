"""The package itself: version, the parameter table against the CLI's
flags and defaults, the type stubs against the table, docstrings."""

from __future__ import annotations

import ast
import inspect
import re
from pathlib import Path

import rodgas
from conftest import ROOT

STUB = Path(rodgas.__file__).with_name("__init__.pyi")


def test_version_is_the_workspace_version():
    text = (ROOT / "Cargo.toml").read_text()
    version = re.search(r'\[workspace\.package\][^\[]*?version = "([^"]+)"', text).group(1)
    assert rodgas.__version__ == version


def test_package_ships_stubs_and_py_typed():
    assert STUB.is_file()
    assert STUB.with_name("py.typed").is_file()


def _help_defaults(text: str) -> dict:
    """--flag -> the text of its [default: ...] in `rodgas run --help`."""
    out = {}
    for line in text.splitlines():
        m = re.match(r"\s+--([a-z-]+)", line)
        if m:
            d = re.search(r"\[default: ([^\]]+)\]", line)
            out[m.group(1)] = d.group(1) if d else None
    return out


def test_keywords_are_the_cli_flags_with_the_cli_defaults(cli):
    code, out, _ = cli("run", "--help")
    assert code == 0
    helped = _help_defaults(out)
    for p in rodgas.parameters():
        flag = p["name"].replace("_", "-")
        assert flag in helped, f"{p['name']} is no flag of `rodgas run`"
        shown = helped[flag]
        if p["default"] is None or p["kind"] in ("bool", "observers"):
            continue
        if p["kind"] == "str":
            assert shown == p["default"], p["name"]
        else:
            assert float(shown) == float(p["default"]), (p["name"], shown, p["default"])
    # Every physics and control flag of `run` is a keyword (not --config, --out).
    names = {p["name"].replace("_", "-") for p in rodgas.parameters()}
    assert set(helped) - names == {"config", "out"}


def _stub_keywords(tree: ast.Module, func: str, cls: str | None = None) -> list:
    body = tree.body
    if cls is not None:
        body = next(n for n in body if isinstance(n, ast.ClassDef) and n.name == cls).body
    f = next(n for n in body if isinstance(n, ast.FunctionDef) and n.name == func)
    return [a.arg for a in f.args.kwonlyargs]


def test_stubs_list_every_keyword_of_the_table():
    tree = ast.parse(STUB.read_text())
    names = lambda scope: [p["name"] for p in rodgas.parameters() if p["scope"] in scope]
    assert _stub_keywords(tree, "theory") == names({"physics"})
    assert _stub_keywords(tree, "__init__", "Simulation") == names({"physics", "engine"})


def test_help_explains_each_argument_with_its_unit():
    doc = inspect.getdoc(rodgas.theory)
    for p in rodgas.parameters():
        if p["scope"] == "physics":
            assert f"\n{p['name']} : " in doc
            if p["unit"]:
                assert f"[{p['unit']}]" in doc
    sig = inspect.signature(rodgas.Simulation)
    assert sig.parameters["restitution"].default == 0.6
    assert sig.parameters["dt"].default is None
