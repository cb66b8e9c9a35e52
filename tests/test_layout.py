"""The rooms of lib: math apart from drawing, and each module importing only the rooms below
it (DESIGN.md's table).

The rooms themselves are import-linter contracts in pyproject.toml, which lint-imports checks
here (direct imports and those through another module); each contract is shown to catch a
module that breaks it. What import-linter does not see stays here: what importing a module
really loads, lib without its drawing extras, and names private to one module of the bug
package."""

import ast
import pkgutil
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

LIB = Path(__file__).resolve().parents[1] / "lib"
PYPROJECT = LIB.parent / "pyproject.toml"
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")


def contracts():
    """import-linter's contracts in pyproject.toml, by id."""
    config = tomllib.loads(PYPROJECT.read_text())["tool"]["importlinter"]
    return {c["id"]: c for c in config["contracts"]}


# the math modules: the sources of the contract that keeps them off the drawing packages
MATH_MODULES = contracts()["math-draws-nothing"]["source_modules"]


def lint_imports(cwd, config=PYPROJECT):
    """(return code, names of the broken contracts, output) of lint-imports run in ``cwd``,
    where the ``lib`` it checks is found."""
    run = subprocess.run(
        [LINT_IMPORTS, "--config", str(config), "--no-cache"],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )
    broken = {
        line.rsplit(" ", 1)[0] for line in run.stdout.splitlines() if line.endswith(" BROKEN")
    }
    return run.returncode, broken, run.stdout + run.stderr


def test_the_import_contracts_are_kept():
    returncode, broken, output = lint_imports(LIB.parent)
    assert broken == set(), output
    assert returncode == 0, output


def layer_modules(contract):
    """The modules a layers contract names, with its container in front."""
    names = {n.strip() for layer in contract["layers"] for n in re.split(r"[|:]", layer)}
    containers = contract.get("containers", [""])
    return {f"{c}.{n}" if c else n for c in containers for n in names}


def test_every_module_of_lib_is_in_a_layer():
    # a module no layer names would be held to no room at all: lib's own modules in the rooms
    # contract, and the modules of a package with a layers contract of its own in that one
    layered = [c for c in contracts().values() if c["type"] == "layers"]
    containers = {c["containers"][0]: layer_modules(c) for c in layered if "containers" in c}
    rooms = layer_modules(contracts()["rooms"])
    modules = [m.name for m in pkgutil.walk_packages([str(LIB)], "lib.")]
    missing = []
    for name in modules:
        package = name.rsplit(".", 1)[0]
        named = containers.get(package, rooms if package == "lib" else None)
        if named is not None and name not in named:
            missing.append(name)
    assert missing == []
    assert {"lib.bug", "lib.plotting"} <= set(containers)


# a line that breaks one rule, added to one module of a copy of lib, and the contract that
# must say so (others may break too: a forbidden import also reaches whoever imports it)
BREAKS = [
    ("dh.py", "import matplotlib", "math-draws-nothing"),
    ("bug/sensor.py", "from lib import plotting", "math-draws-nothing"),
    ("obstacles.py", "from lib import lynxmotion", "rooms"),
    ("dh.py", "from lib import trajectory", "rooms"),
    ("lynxmotion.py", "import scipy", "arm-numpy-only"),
    ("parallel.py", "from lib import obstacles", "parallel-room"),
    ("bug/result.py", "from lib import dh", "bug-room"),
    ("bug/sensor.py", "from lib.bug import geometry", "bug-rooms"),
    ("bug/tangent.py", "from lib.bug import shortest", "bug-rooms"),
    ("plotting/bug.py", "from lib.plotting import arm", "plotting-rooms"),
    ("plotting/player.py", "from lib import bug", "plotting-shared-parts"),
    ("plotting/arm.py", "from lib import parallel", "plotting-arm-subject"),
    ("plotting/parallel.py", "from lib import lynxmotion", "plotting-parallel-subject"),
    ("plotting/bug.py", "from lib import arm_paths", "plotting-bug-subject"),
]


@pytest.mark.parametrize(("path", "line", "contract"), BREAKS, ids=[b[2] for b in BREAKS])
def test_a_contract_catches_a_module_that_breaks_it(tmp_path, path, line, contract):
    shutil.copytree(LIB, tmp_path / "lib", ignore=shutil.ignore_patterns("__pycache__"))
    module = tmp_path / "lib" / path
    module.write_text(module.read_text() + f"\n{line}\n")
    returncode, broken, output = lint_imports(tmp_path)
    assert contracts()[contract]["name"] in broken, output
    assert returncode != 0


def test_the_unchanged_copy_breaks_no_contract(tmp_path):
    # the copy the cases above change is checked as the checkout is
    shutil.copytree(LIB, tmp_path / "lib", ignore=shutil.ignore_patterns("__pycache__"))
    returncode, broken, output = lint_imports(tmp_path)
    assert broken == set(), output
    assert returncode == 0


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
    project = tomllib.loads(PYPROJECT.read_text())["project"]
    assert sorted(project["dependencies"]) == ["numpy", "scipy", "shapely"]
    assert project["optional-dependencies"]["plot"] == ["matplotlib"]
    assert "ipywidgets" in project["optional-dependencies"]["widgets"]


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
