"""The type stubs (quadctl/__init__.pyi) name everything the module has, and nothing else."""

import ast
import inspect
import os

import pytest

import quadctl

STUB = os.path.join(os.path.dirname(quadctl.__file__), "__init__.pyi")


def _stub_tree():
    with open(STUB, encoding="utf-8") as f:
        return ast.parse(f.read(), STUB)


def _names_in(body):
    names = set()
    for node in body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return names


def _stub_classes():
    tree = _stub_tree()
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}

    def members(name):
        node = classes[name]
        found = _names_in(node.body)
        for base in node.bases:
            if isinstance(base, ast.Name) and base.id in classes:
                found |= members(base.id)
        return found

    return classes, members


def test_stub_lists_every_public_name_of_the_module():
    public = {n for n in dir(quadctl) if not n.startswith("_")}
    stub = {n for n in _names_in(_stub_tree().body) if not n.startswith("_")}
    assert public - stub == set(), "in the module, missing from the stub"
    assert stub - public == set(), "in the stub, missing from the module"


def _runtime_members(cls):
    if issubclass(cls, BaseException):
        return set()
    own = set()
    for klass in cls.__mro__:
        if klass.__module__ == "builtins" or klass.__name__ == "pybind11_object":
            continue
        own |= {n for n in vars(klass) if not n.startswith("_")}
    return own


@pytest.mark.parametrize(
    "name", sorted(n for n in dir(quadctl) if inspect.isclass(getattr(quadctl, n)) and
                   not n.startswith("_"))
)
def test_stub_class_lists_every_member(name):
    cls = getattr(quadctl, name)
    classes, members = _stub_classes()
    stub = members(name)
    runtime = _runtime_members(cls)
    if issubclass(cls, int) and hasattr(cls, "__members__") and not hasattr(cls, "_fields"):
        runtime -= {"name", "value"}  # enum machinery
        stub -= {"name", "value"}
    missing = runtime - stub
    assert missing == set(), f"{name}: in the module, missing from the stub"
    if hasattr(cls, "_fields"):
        # Every field is an attribute and a keyword of __init__, in the stub as in the module.
        assert set(cls._fields) <= stub, f"{name}: fields missing from the stub"
        init = next(
            n for n in classes[name].body if isinstance(n, ast.FunctionDef) and n.name == "__init__"
        )
        keywords = {a.arg for a in init.args.kwonlyargs}
        assert keywords == set(cls._fields), f"{name}.__init__ keywords differ from the fields"
        cls(**{f: getattr(cls(), f) for f in cls._fields})  # and the module takes them all
