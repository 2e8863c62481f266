"""The module as a user gets it: Debian's /usr/bin/python3, any folder, no PYTHONPATH;
and the .pyi type hints that editors read."""
import ast
import inspect
import os
import subprocess

import rendezvous
import _rendezvous

BUILD_DIR = os.environ.get("RENDEZVOUS_PYTHON_BUILD_DIR", "")


def test_importable_by_debian_python_outside_the_repository_without_pythonpath(tmp_path):
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    code = ("import rendezvous, _rendezvous, rendezvous_plot, os; "
            "print(os.path.realpath(_rendezvous.__file__)); "
            "print(rendezvous.Scenario.__name__)")
    p = subprocess.run(["/usr/bin/python3", "-c", code], cwd=tmp_path, env=env,
                       capture_output=True, text=True)
    assert p.returncode == 0, ("import rendezvous failed with no PYTHONPATH (is rendezvous.pth "
                               "installed? bash scripts/setup.sh does it): " + p.stderr)
    so, name = p.stdout.split()
    assert name == "Scenario"
    # The interpreter finds this build's module, not an older copy elsewhere.
    assert so == os.path.realpath(_rendezvous.__file__), (so, _rendezvous.__file__)
    if BUILD_DIR:
        assert os.path.dirname(so) == os.path.realpath(BUILD_DIR)


def _stub():
    path = os.path.join(os.path.dirname(rendezvous.__file__), "__init__.pyi")
    with open(path) as f:
        return ast.parse(f.read())


def test_stub_declares_every_public_name_with_its_signature():
    tree = _stub()
    declared = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            declared[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            declared[node.target.id] = node
        elif isinstance(node, ast.Assign):
            for t in node.targets:
                declared[t.id] = node
    missing = [n for n in rendezvous.__all__ if n not in declared]
    assert not missing, "names of rendezvous.__all__ missing in __init__.pyi: %s" % missing

    def params(fn):
        a = fn.args
        names = [x.arg for x in a.posonlyargs + a.args]
        names += [a.vararg.arg] if a.vararg else []
        names += [x.arg for x in a.kwonlyargs]
        return names + ([a.kwarg.arg] if a.kwarg else [])

    def check(fn_stub, fn_real, where):
        real = [p for p in inspect.signature(fn_real).parameters]
        stub = params(fn_stub)
        if stub and stub[0] in ("self", "cls") and (not real or real[0] != stub[0]):
            stub = stub[1:]
        assert stub == real, "%s: stub %s, module %s" % (where, stub, real)

    for name in rendezvous.__all__:
        obj, node = getattr(rendezvous, name), declared[name]
        if isinstance(node, ast.FunctionDef):
            check(node, obj, name)
        elif isinstance(node, ast.ClassDef) and not issubclass(obj, BaseException):
            compiled = obj.__module__ == "_rendezvous"  # pybind11: no inspectable signatures
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and not item.name.startswith("__"):
                    assert hasattr(obj, item.name), "%s.%s" % (name, item.name)
                    attr = inspect.getattr_static(obj, item.name)
                    if isinstance(attr, property) or compiled:
                        continue
                    check(item, getattr(obj, item.name), "%s.%s" % (name, item.name))
            public = [m for m in vars(obj) if not m.startswith("_")]
            stubbed = {i.name for i in node.body if isinstance(i, ast.FunctionDef)}
            stubbed |= {i.target.id for i in node.body if isinstance(i, ast.AnnAssign)}
            assert set(public) <= stubbed, "%s: not in the stub: %s" % (
                name, sorted(set(public) - stubbed))


def test_stub_declares_every_attribute_of_a_result():
    from conftest import SMALL
    r = rendezvous.run(SMALL)
    node = next(n for n in _stub().body if isinstance(n, ast.ClassDef) and n.name == "Result")
    declared = {i.target.id for i in node.body if isinstance(i, ast.AnnAssign)}
    public = {k for k in vars(r) if not k.startswith("_")}
    assert public == declared


def test_help_shows_docstrings():
    for obj in (rendezvous.run, rendezvous.run_batch, rendezvous.sweep, rendezvous.Scenario,
                rendezvous.Scenario.from_yaml, rendezvous.Result, rendezvous.Result.to_pandas):
        assert obj.__doc__ and len(obj.__doc__.strip()) > 20, obj
