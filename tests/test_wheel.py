"""lib as a student who copies it into their own project gets it: the wheel built from the
checkout, installed (not editable) into an empty virtual environment, imports every module
and passes lib's doctests there, with no checkout on the path.

The wheel is built once (setuptools, offline, no build isolation) from a copy of the
checkout, so that the build's own files (build/, *.egg-info) never land in the worktree; the
copy holds a top-level ``tools`` package, as the checkout does or will, which must stay out of
the wheel. The new environment borrows numpy, scipy, matplotlib and ipywidgets from this
venv's site-packages through a plain path line in a .pth file (a path line is appended to
sys.path; the editable install's own .pth hook in that folder is not run), so lib itself can
only come from the wheel.
"""

import doctest
import importlib
import json
import os
import pkgutil
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

import lib

ROOT = Path(__file__).resolve().parents[1]
# what a build or a run leaves in a checkout, and the environments: never part of the source
SKIP = {".git", ".venv", "_build", "build", "dist", "__pycache__", ".hypothesis"}
SKIP |= {".pytest_cache", ".ruff_cache", ".ipynb_checkpoints", "node_modules"}


def checkout_modules():
    """Every module of the checkout's lib, by name (the package itself first)."""
    return ["lib"] + sorted(m.name for m in pkgutil.walk_packages(lib.__path__, "lib."))


def source_files():
    """The files of lib a wheel must carry: its modules and the panels' script."""
    root = Path(lib.__file__).parent
    files = {p for p in root.rglob("*.py") if "__pycache__" not in p.parts}
    files |= set((root / "panels").glob("*.js"))
    return {p.relative_to(root.parent).as_posix() for p in files}


# the child: imports every module of the installed lib and runs its doctests, writing what it
# found to the file named by its argument (doctest reports failures on stdout)
CHILD = """
import doctest, importlib, json, pkgutil, sys, sysconfig
import lib
names = ["lib"] + sorted(m.name for m in pkgutil.walk_packages(lib.__path__, "lib."))
found = {"purelib": sysconfig.get_path("purelib"), "path": sys.path, "modules": {}}
for name in names:
    module = importlib.import_module(name)
    result = doctest.testmod(module, verbose=False)
    found["modules"][name] = [module.__file__, result.attempted, result.failed]
with open(sys.argv[1], "w") as f:
    json.dump(found, f)
"""


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    """The wheel built from a copy of the checkout."""
    base = tmp_path_factory.mktemp("wheel")
    src = base / "src"
    shutil.copytree(
        ROOT,
        src,
        ignore=lambda _, names: {n for n in names if n in SKIP or n.endswith(".egg-info")},
    )
    (src / "tools").mkdir(exist_ok=True)
    (src / "tools" / "__init__.py").touch()
    out = base / "dist"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation"]
        + ["--no-index", "--quiet", "--wheel-dir", str(out), str(src)],
        check=True,
        capture_output=True,
        cwd=base,
    )
    (built,) = out.glob("*.whl")
    return built


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory):
    """(the wheel's path, what the child found in the fresh environment, its stdout)."""
    base = tmp_path_factory.mktemp("venv")
    venv = base / "venv"
    subprocess.run(
        [sys._base_executable, "-m", "venv", "--without-pip", str(venv)],
        check=True,
        capture_output=True,
    )
    python = venv / "bin" / "python"
    purelib = subprocess.run(
        [python, "-I", "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    (Path(purelib) / "project_site.pth").write_text(sysconfig.get_path("purelib") + "\n")
    uv = Path(sys.executable).with_name("uv")
    subprocess.run(
        [uv, "pip", "install", "--no-config", "--offline", "--no-deps", "--quiet"]
        + ["--python", str(python), str(wheel)],
        check=True,
        capture_output=True,
    )

    cwd = base / "elsewhere"  # an empty folder: nothing of the checkout beside the child
    cwd.mkdir()
    report = base / "found.json"
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    env["MPLBACKEND"] = "Agg"
    run = subprocess.run(
        [python, "-I", "-c", CHILD, str(report)],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr[-4000:]
    return wheel, json.loads(report.read_text()), run.stdout


def test_the_wheel_carries_every_module_of_lib_and_the_panels_script(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    missing = source_files() - names
    assert not missing, sorted(missing)


def test_the_wheel_carries_only_lib(wheel):
    tops = {n.split("/")[0] for n in zipfile.ZipFile(wheel).namelist()}
    assert tops == {"lib", f"{wheel.name.split('-')[0]}-{wheel.name.split('-')[1]}.dist-info"}


def test_the_source_file_list_holds_the_subpackages():
    # the list the wheel is held to reaches into every subpackage (no vacuous comparison)
    folders = {Path(f).parent.as_posix() for f in source_files()}
    assert {"lib", "lib/bug", "lib/plotting", "lib/panels"} <= folders


def test_every_module_of_lib_imports_from_the_installed_wheel(installed):
    _, found, _ = installed
    assert sorted(found["modules"]) == checkout_modules()


def test_every_imported_module_comes_from_the_new_environment(installed):
    _, found, _ = installed
    outside = {
        name: file
        for name, (file, _, _) in found["modules"].items()
        if not file.startswith(found["purelib"] + os.sep)
    }
    assert outside == {}


def test_no_checkout_is_on_the_childs_path(installed):
    _, found, _ = installed
    on_path = [p for p in found["path"] if p and Path(p).resolve().is_relative_to(ROOT)]
    # this venv's site-packages, on the path for numpy and the rest, may lie in the checkout
    # (make's .venv); the checkout itself, and lib's folder in it, are not on the path
    borrowed = sysconfig.get_path("purelib")
    assert on_path == ([borrowed] if Path(borrowed).resolve().is_relative_to(ROOT) else [])


def test_the_borrowed_site_packages_holds_no_lib():
    # what the child borrows from this venv cannot stand in for the wheel's lib: the editable
    # install there is a hook that a plain path line never runs
    assert not (Path(sysconfig.get_path("purelib")) / "lib").exists()


def test_the_installed_doctests_all_pass(installed):
    _, found, stdout = installed
    failed = {name: f for name, (_, _, f) in found["modules"].items() if f}
    assert failed == {}, stdout[-4000:]


def test_the_installed_doctests_are_the_checkouts(installed):
    # as many examples ran from the wheel as the checkout's modules hold: none was lost
    _, found, _ = installed
    finder = doctest.DocTestFinder()
    expected = {
        name: sum(len(t.examples) for t in finder.find(importlib.import_module(name)))
        for name in checkout_modules()
    }
    ran = {name: attempted for name, (_, attempted, _) in found["modules"].items()}
    assert ran == expected
    assert sum(ran.values()) > 0
