"""The rooms of lib: math apart from drawing, and each math module importing only the rooms
README's table gives it."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

LIB = Path(__file__).resolve().parents[1] / "lib"
MATH_MODULES = [
    "lib._checks",
    "lib.dh",
    "lib.lynxmotion",
    "lib.trajectory",
    "lib.obstacles",
    "lib.arm_paths",
    "lib.parallel",
    "lib.bug",
]

# module -> the packages and lib rooms it may import (README's room table)
ROOMS = {
    "_checks": {"numpy", "numbers"},
    "dh": {"numpy", "lib._checks"},
    "lynxmotion": {"numpy", "dataclasses", "enum", "lib.dh", "lib._checks"},
    "trajectory": {"numpy", "dataclasses", "lib._checks"},
    "obstacles": {"numpy", "dataclasses", "lib._checks"},
    "arm_paths": {
        "numpy",
        "dataclasses",
        "enum",
        "lib.dh",
        "lib.lynxmotion",
        "lib.trajectory",
        "lib.obstacles",
        "lib._checks",
    },
    "parallel": {"numpy", "dataclasses", "itertools", "lib.dh", "lib._checks"},
}


# the rooms of lib/bug (README's lib/bug row): each module and what it may import; a name
# ending in ".*" allows every module of that package
BUG_ROOMS = {
    "bug/__init__": {"lib.bug.*"},
    "bug/checks": {"numbers", "numpy", "shapely", "lib._checks"},
    "bug/sensor": {"numpy", "lib._checks", "lib.obstacles", "lib.bug.checks"},
    "bug/geometry": {
        "dataclasses",
        "numpy",
        "shapely",
        "lib._checks",
        "lib.obstacles",
        "lib.bug.checks",
        "lib.bug.sensor",
    },
    "bug/result": {"dataclasses", "numpy", "lib._checks", "lib.bug.checks", "lib.bug.geometry"},
    "bug/planners": {"numpy", "shapely", "lib.bug.checks", "lib.bug.geometry", "lib.bug.result"},
    "bug/tangent": {
        "math",
        "numpy",
        "lib.bug.checks",
        "lib.bug.geometry",
        "lib.bug.planners",
        "lib.bug.result",
        "lib.bug.sensor",
    },
    "bug/shortest": {
        "dataclasses",
        "numpy",
        "scipy",
        "lib._checks",
        "lib.bug.checks",
        "lib.bug.geometry",
        "lib.bug.sensor",
    },
    "bug/registry": {
        "collections",
        "functools",
        "numpy",
        "lib.bug.checks",
        "lib.bug.planners",
        "lib.bug.tangent",
        "lib.bug.worlds",
    },
    "bug/worlds": {"dataclasses", "numpy", "shapely", "lib._checks", "lib.bug.checks"},
    "bug/experiments": {
        "collections",
        "concurrent",
        "dataclasses",
        "functools",
        "inspect",
        "numpy",
        "os",
        "lib._checks",
        "lib.bug.*",
    },
}


# the rooms of lib/plotting, drawing by subject: each module draws with matplotlib what one
# math room computes, and the subjects share only the player
PLOTTING_ROOMS = {
    "plotting/__init__": {"lib.plotting.*"},
    # PIL is matplotlib's own dependency; IPython shows the player in a notebook
    "plotting/player": {
        "base64",
        "html",
        "io",
        "itertools",
        "json",
        "re",
        "matplotlib",
        "PIL",
        "IPython",
    },
    "plotting/arm": {
        "textwrap",
        "numpy",
        "matplotlib",
        "mpl_toolkits",
        "lib.lynxmotion",
        "lib.plotting.player",
        "lib.plotting.style",
    },
    "plotting/parallel": {"numpy", "matplotlib", "lib.parallel", "lib.plotting.player"},
    "plotting/bug": {"numpy", "matplotlib", "lib.bug", "lib.plotting.player"},
    "plotting/flowchart": {"textwrap", "numpy", "matplotlib", "lib.plotting.style"},
    "plotting/style": {"contextlib", "functools", "matplotlib"},
}


def allowed(found, room):
    wild = {r[:-1] for r in room if r.endswith(".*")}
    return {m for m in found if m not in room and not any(m.startswith(w) for w in wild)}


def imports_of(name):
    tree = ast.parse((LIB / f"{name}.py").read_text())
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.module == "lib":
                found |= {f"lib.{alias.name}" for alias in node.names}
            elif node.module.startswith("lib."):
                found.add(node.module)
            else:
                found.add(node.module.split(".")[0])
    return found


@pytest.mark.parametrize("name", sorted(ROOMS))
def test_math_module_imports_only_its_rooms(name):
    extra = imports_of(name) - ROOMS[name]
    assert not extra, f"lib/{name}.py imports {sorted(extra)}"


@pytest.mark.parametrize("module", MATH_MODULES)
def test_math_module_does_not_import_matplotlib(module):
    code = (
        f"import sys, {module}; "
        "bad = [m for m in ('matplotlib', 'ipywidgets', 'IPython') if m in sys.modules]; "
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"{module} imports {out.stdout.strip()}"


DRAWING = {"lib.plotting", "lib.widgets"}  # and every module of the plotting package


def test_every_math_module_imports_without_matplotlib_and_ipywidgets():
    # a child interpreter in which matplotlib and ipywidgets cannot be imported (an install
    # without the extras): every module of lib but the drawing ones imports there
    code = """
import importlib, pkgutil, sys
for blocked in ("matplotlib", "ipywidgets"):
    sys.modules[blocked] = None
import lib
names = sorted(m.name for m in pkgutil.walk_packages(lib.__path__, "lib."))
failed = []
for name in names:
    if name in DRAWING or name.startswith("lib.plotting."):
        continue
    try:
        importlib.import_module(name)
    except ImportError as exc:
        failed.append(f"{name}: {exc}")
try:
    import lib.plotting
except ImportError:
    blocked = True
else:
    blocked = False
print(len(names), blocked, failed)
"""
    code = f"DRAWING = {sorted(DRAWING)!r}\n" + code
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    count, blocked, failed = out.stdout.strip().split(" ", 2)
    assert failed == "[]"
    assert blocked == "True"  # the drawing module does need what was blocked
    assert int(count) >= len(MATH_MODULES) + len(DRAWING)


def test_the_package_needs_only_numpy_scipy_and_shapely():
    import tomllib

    project = tomllib.loads((LIB.parent / "pyproject.toml").read_text())["project"]
    assert sorted(project["dependencies"]) == ["numpy", "scipy", "shapely"]
    assert project["optional-dependencies"]["plot"] == ["matplotlib"]
    assert "ipywidgets" in project["optional-dependencies"]["widgets"]


def test_every_module_of_the_bug_package_has_a_room():
    present = {f"bug/{p.stem}" for p in (LIB / "bug").glob("*.py")}
    assert present <= set(BUG_ROOMS), sorted(present - set(BUG_ROOMS))


@pytest.mark.parametrize("name", sorted(BUG_ROOMS))
def test_bug_module_imports_only_its_rooms(name):
    assert (LIB / f"{name}.py").exists(), f"a room for lib/{name}.py, which is gone"
    extra = allowed(imports_of(name), BUG_ROOMS[name])
    assert not extra, f"lib/{name}.py imports {sorted(extra)}"


def private_imports(path):
    """Names starting with an underscore imported from a module of the bug package."""
    tree = ast.parse(path.read_text())
    return [
        (node.module, alias.name)
        for node in ast.walk(tree)
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("lib.bug")
        for alias in node.names
        if alias.name.startswith("_")
    ]


@pytest.mark.parametrize("path", sorted((LIB / "bug").glob("*.py")), ids=lambda p: p.stem)
def test_no_bug_module_imports_another_modules_private_names(path):
    assert private_imports(path) == []


def test_the_private_import_check_sees_one():
    import tempfile

    with tempfile.NamedTemporaryFile("w", suffix=".py", delete=False) as f:
        f.write("from lib.bug.sensor import _edge_table\nfrom lib.bug import scan\n")
    assert private_imports(Path(f.name)) == [("lib.bug.sensor", "_edge_table")]


def test_every_module_of_the_plotting_package_has_a_room():
    present = {f"plotting/{p.stem}" for p in (LIB / "plotting").glob("*.py")}
    assert present == set(PLOTTING_ROOMS), sorted(present ^ set(PLOTTING_ROOMS))


@pytest.mark.parametrize("name", sorted(PLOTTING_ROOMS))
def test_plotting_module_imports_only_its_rooms(name):
    extra = allowed(imports_of(name), PLOTTING_ROOMS[name])
    assert not extra, f"lib/{name}.py imports {sorted(extra)}"
