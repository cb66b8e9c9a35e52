import fcntl
import hashlib
import os
import pickle
from pathlib import Path

import matplotlib
import pytest
from hypothesis import settings

matplotlib.use("Agg")

# CI runs the same examples every time (a failure there can be replayed); a local run
# explores new ones. No deadline: a loaded 2-core machine must not turn speed into failure.
settings.register_profile("ci", derandomize=True, deadline=None)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")


# --- the bug panel's runs, computed once per test run --------------------------------------
# ``widgets.bug_panel`` runs a planner for each of its static states (about 100 runs), and its
# live drawing runs one per redraw. Several test files build the panel, on different workers:
# ``bug_runs`` memoises ``widgets._run`` (a pure function of lib's code and its arguments) in
# a folder the workers of this test run share, one file per run, keyed on a hash of lib's
# source, so each run is computed once per test run. A new test run starts empty.


def _lib_hash():
    root = Path(__file__).resolve().parents[1] / "lib"
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(str(path.relative_to(root)).encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


@pytest.fixture(scope="session")
def bug_runs(tmp_path_factory):
    """``widgets._run`` shared by this test run's workers (see above); yields the folder."""
    from lib import widgets

    base = tmp_path_factory.getbasetemp()
    # under xdist each worker's basetemp lies in the run's own folder, which they share
    folder = (base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base) / "bug_runs"
    folder.mkdir(exist_ok=True)
    tag, run, memo = _lib_hash(), widgets._run, {}

    def shared_run(world, planner, sensor_range, step):
        key = (world, planner, str(sensor_range), float(step))
        if key in memo:
            return memo[key]
        path = folder / (f"{tag}-{world}-{planner}-{key[2]}-{key[3]!r}.pkl".replace(" ", "_"))
        with open(folder / "lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)  # one worker computes, the other reads it
            if path.exists():
                result = pickle.loads(path.read_bytes())
            else:
                result = run(world, planner, sensor_range, step)
                part = path.with_suffix(".part")
                part.write_bytes(pickle.dumps(result))
                part.replace(path)
        memo[key] = result
        return result

    widgets._run = shared_run
    yield folder
    widgets._run = run


@pytest.fixture(scope="session")
def bug_panel(bug_runs):
    """The bug panel as built by default, one per worker, its runs shared (``bug_runs``)."""
    import matplotlib.pyplot as plt

    from lib import widgets

    panel = widgets.bug_panel()
    plt.close("all")
    return panel


# --- the order of the files -------------------------------------------------------------------
# ``--dist loadfile`` hands each file to a worker whole, in collection order, as workers come
# free: a long file handed out last runs alone at the end. The longest files go first (their
# durations on a 2-core machine, longest first); the rest keep their order.
FIRST = [
    "book/chapters/05_tangent_bug.ipynb",
    "tests/test_panels_explain.py",
    "tests/test_grading.py",  # mostly waiting: a graded cell's time limit
    "tests/test_grading_attacks.py",  # a class of kernels, started one after another
    "tests/test_bug_convex.py",
    "tests/test_bug.py",
    "book/chapters/02_inverse_kinematics.ipynb",
    "tests/test_bug_families.py",
    "tests/test_project_kit.py",
    "tests/test_parallel.py",
]


def pytest_collection_modifyitems(config, items):
    root = Path(config.rootpath)
    rank = {name: k for k, name in enumerate(FIRST)}

    def key(item):
        path = Path(item.path).resolve()
        name = path.relative_to(root).as_posix() if path.is_relative_to(root) else str(path)
        return rank.get(name, len(FIRST))

    items.sort(key=key)  # stable: a file's own tests keep their order


@pytest.fixture(autouse=True)
def _no_figure_left_open():
    """Every test starts with no open figure: a test that checks a function closes its
    figure must not see one another test left open (the file order above varies)."""
    import matplotlib.pyplot as plt

    plt.close("all")
