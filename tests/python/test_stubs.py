"""The type stubs (.pyi) name every function, class, method and property of the module."""

import ast
import pathlib

import wheelset_kin as wk
from wheelset_kin import _core

STUBS = pathlib.Path(wk.__file__).resolve().parent


def stub_names(path):
    tree = ast.parse(path.read_text())
    names, classes = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        if isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
        if isinstance(node, ast.ClassDef):
            members = set()
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    members.add(item.name)
                elif isinstance(item, ast.AnnAssign):
                    members.add(item.target.id)
            classes[node.name] = members
    return names, classes


def test_core_stubs_cover_the_extension():
    names, classes = stub_names(STUBS / "_core.pyi")
    public = {n for n in dir(_core) if not n.startswith("_")} | {"__version__"}
    assert public - names == set()
    for cls, members in classes.items():
        if cls in ("InputError", "ComputationError"):
            continue
        actual = {n for n in dir(getattr(_core, cls)) if not n.startswith("_")}
        assert actual - members == set(), cls


def test_package_stubs_reexport_everything():
    text = (STUBS / "__init__.pyi").read_text()
    for name in wk.__all__:
        assert f"{name} as {name}" in text or f"def {name}" in text, name
    assert (STUBS / "py.typed").exists()
