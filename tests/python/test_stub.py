"""The stub that ships with the package declares exactly the package's
public names, and each class's."""

import ast
import inspect
import pathlib

import histvs

STUB = pathlib.Path(histvs.__file__).with_name("__init__.pyi")


def stub_names():
    tree = ast.parse(STUB.read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            top.add(node.target.id)
        elif isinstance(node, ast.Assign):
            top.update(t.id for t in node.targets)
        if isinstance(node, ast.ClassDef):
            names = set()
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    names.add(item.name)
                elif isinstance(item, ast.AnnAssign):
                    names.add(item.target.id)
            for base in node.bases:  # what the stub's base classes declare is inherited
                if isinstance(base, ast.Name) and base.id in members:
                    names |= members[base.id]
            members[node.name] = names
    return {n for n in top if not n.startswith("_") or n == "__version__"}, members


def public(cls):
    own = set()
    for klass in cls.__mro__:
        if klass is object or klass.__module__ == "pybind11_builtins":
            continue
        own.update(vars(klass))
    dunders = {"__init__", "__copy__", "__deepcopy__", "__len__", "__iter__", "__getitem__", "__setitem__",
               "__delitem__", "__bool__"}
    return {n for n in own if not n.startswith("_") or n in dunders}


def test_the_stub_ships_next_to_the_package():
    assert STUB.exists() and STUB.with_name("py.typed").exists()


def test_every_public_name_is_in_the_stub_and_nothing_else():
    top, _ = stub_names()
    module = {n for n in dir(histvs) if not n.startswith("_")} | {"__version__"}
    module -= {"annotations"}
    assert module == top, (sorted(module - top), sorted(top - module))
    assert set(histvs.__all__) | {"__version__"} == top


def test_every_class_member_is_in_the_stub():
    _, members = stub_names()
    for name, declared in members.items():
        if name.startswith("_"):  # the stub's own helper types
            continue
        runtime = public(getattr(histvs, name)) - {"__init__"}
        declared = declared - {"__init__"}
        assert runtime == declared, (name, sorted(runtime - declared), sorted(declared - runtime))


def test_everything_has_a_docstring():
    for name in dir(histvs):
        if name.startswith("_"):
            continue
        obj = getattr(histvs, name)
        assert inspect.getdoc(obj), name
        if inspect.isclass(obj):
            for member in public(obj):
                if member.startswith("__"):
                    continue
                assert inspect.getdoc(getattr(obj, member)), f"{name}.{member}"
