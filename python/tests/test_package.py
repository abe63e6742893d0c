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


def _stub_function(tree: ast.Module, func: str, cls: str | None = None) -> ast.FunctionDef:
    body = tree.body
    if cls is not None:
        body = next(n for n in body if isinstance(n, ast.ClassDef) and n.name == cls).body
    return next(n for n in body if isinstance(n, ast.FunctionDef) and n.name == func)


def _stub_defaults(f: ast.FunctionDef) -> dict:
    return {a.arg: ast.literal_eval(d) for a, d in zip(f.args.kwonlyargs, f.args.kw_defaults)}


def test_stubs_list_every_keyword_of_the_table_with_its_default():
    tree = ast.parse(STUB.read_text())
    table = rodgas.parameters()

    def expected(scopes, **overrides):
        d = {p["name"]: p["default"] for p in table if p["scope"] in scopes}
        d.update(overrides)
        return d

    physics = expected({"physics"})
    engine = expected({"physics", "engine"})
    everything = expected({"physics", "engine", "run"})
    cases = [
        (_stub_function(tree, "theory"), physics),
        (_stub_function(tree, "curve"), physics),
        (_stub_function(tree, "__init__", "Simulation"), engine),
        (_stub_function(tree, "run"), {**everything, "progress": False}),
        (_stub_function(tree, "sweep"), {"threads": None, **everything, "observers": "none", "progress": False}),
    ]
    for f, want in cases:
        got = _stub_defaults(f)
        assert list(got) == list(want), f.name
        assert got == want, f.name


def test_signatures_are_the_stubs():
    tree = ast.parse(STUB.read_text())
    for f, stub in [
        (rodgas.run, _stub_function(tree, "run")),
        (rodgas.sweep, _stub_function(tree, "sweep")),
        (rodgas.theory, _stub_function(tree, "theory")),
        (rodgas.Simulation, _stub_function(tree, "__init__", "Simulation")),
    ]:
        sig = inspect.signature(f)
        kw = {n: p.default for n, p in sig.parameters.items() if p.kind == p.KEYWORD_ONLY}
        assert kw == _stub_defaults(stub), f


def test_help_explains_each_argument_with_its_unit():
    doc = inspect.getdoc(rodgas.run)
    for p in rodgas.parameters():
        assert f"\n{p['name']} : {p['kind']}, default " in doc, p["name"]
        assert p["help"] in doc
        if p["unit"]:
            assert f"{p['help']} [{p['unit']}]." in doc, p["name"]
    assert "\nprogress : " in doc
    assert "dt : float, default automatic from the state point" in doc
    assert "observers : observers, default 'none'" in inspect.getdoc(rodgas.sweep)
    for f in (rodgas.theory, rodgas.curve, rodgas.Simulation, rodgas.load, rodgas.sweep_table, rodgas.Result):
        assert len(inspect.getdoc(f) or "") > 80, f
    sig = inspect.signature(rodgas.Simulation)
    assert sig.parameters["restitution"].default == 0.6
    assert sig.parameters["dt"].default is None
