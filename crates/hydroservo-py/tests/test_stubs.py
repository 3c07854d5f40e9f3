"""The type stubs describe the module as built: the same names, the same
parameters (kinds and defaults) and every attribute of the result classes."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import hydroservo

STUB = Path(hydroservo.__file__).with_name("__init__.pyi")


def stub_tree() -> ast.Module:
    assert STUB.is_file(), f"{STUB} is not installed"
    assert STUB.with_name("py.typed").is_file()
    return ast.parse(STUB.read_text())


def stub_signature(fn: ast.FunctionDef) -> list[tuple[str, str, object]]:
    a = fn.args
    out = []
    positional = a.posonlyargs + a.args
    defaults = [None] * (len(positional) - len(a.defaults)) + a.defaults
    for arg, d in zip(positional, defaults):
        out.append((arg.arg, "POSITIONAL_OR_KEYWORD", None if d is None else ast.literal_eval(d)))
    for arg, d in zip(a.kwonlyargs, a.kw_defaults):
        out.append((arg.arg, "KEYWORD_ONLY", None if d is None else ast.literal_eval(d)))
    return out


def real_signature(f) -> list[tuple[str, str, object]]:
    out = []
    for p in inspect.signature(f).parameters.values():
        default = None if p.default is inspect.Parameter.empty else p.default
        out.append((p.name, p.kind.name, default))
    return out


def test_the_stub_names_what_the_module_exports():
    tree = stub_tree()
    names = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    public = set(hydroservo.__all__) - {"__version__"}
    assert names - {"Scenario"} == public
    stub_all = next(n for n in tree.body if isinstance(n, ast.Assign) and n.targets[0].id == "__all__")
    assert sorted(ast.literal_eval(stub_all.value)) == sorted(hydroservo.__all__)


def test_functions_have_the_stubs_parameters_and_docstrings():
    for node in stub_tree().body:
        if isinstance(node, ast.FunctionDef):
            f = getattr(hydroservo, node.name)
            assert stub_signature(node) == real_signature(f), node.name
            assert f.__doc__ and len(f.__doc__) > 40, node.name


def test_result_classes_have_the_stubs_attributes():
    r = hydroservo.run(preset="open-loop-sine")
    for node in stub_tree().body:
        if isinstance(node, ast.ClassDef) and node.name in ("RunResult", "SweepResult"):
            fields = [n.target.id for n in node.body if isinstance(n, ast.AnnAssign)]
            methods = [n.name for n in node.body if isinstance(n, ast.FunctionDef)]
            cls = getattr(hydroservo, node.name)
            for name in fields + methods:
                assert hasattr(cls, name), f"{node.name}.{name}"
            real = {n for n in dir(cls) if not n.startswith("_")}
            assert real == set(fields) | set(methods), node.name
    assert isinstance(r.elapsed, float) and isinstance(r.scenario, str)


def test_error_classes_match_their_stubs():
    for node in stub_tree().body:
        if isinstance(node, ast.ClassDef) and node.name.endswith(("Error", "Diverged", "Failed")):
            cls = getattr(hydroservo, node.name)
            bases = [b.id for b in node.bases]
            assert [b.__name__ for b in cls.__bases__] == bases, node.name
            init = next((n for n in node.body if isinstance(n, ast.FunctionDef) and n.name == "__init__"), None)
            if init is not None:
                stub = [p for p in stub_signature(init) if p[0] != "self"]
                assert stub == real_signature(cls.__init__)[1:], node.name
