"""Every public function of the bug package against a family of bad values for each of its
arguments: a correct answer, or a TypeError / ValueError whose message starts with the
argument's name; never an OverflowError, IndexError, AttributeError, a warning or a NaN."""

import warnings

import numpy as np
import pytest

from lib import bug

SQUARE = [np.array([(3, 3), (4, 3), (4, 4), (3, 4)], float)]
BAD = [
    None,
    "x",
    np.nan,
    np.inf,
    -1,
    0,
    1e300,
    -1e300,
    10**400,
    1 + 2j,
    [1, 2, 3],
    [[1, 2]],
    (np.nan, 1),
    (1e300, 1e300),
    True,
    2.5,
]
GOOD = dict(
    obstacles=SQUARE,
    start=(1, 1),
    goal=(6, 6),
    x=(1, 1),
    step=0.05,
    safety=0.1,
    max_steps=2000,
    sensor_range=1.0,
    n_rays=36,
    spacing=0.1,
    n_bins=36,
    jump=0.2,
    n=3,
    seed=0,
    path=[(0, 0), (1, 1)],
    angles=[0.0, 1.0],
    ranges=[1.0, 1.0],
    radius=(0.3, 0.8),
    gap=0.4,
    clearance=0.3,
)
CALLS = {
    bug.bug1: ["obstacles", "start", "goal", "step", "safety", "max_steps"],
    bug.bug2: ["obstacles", "start", "goal", "step", "safety", "max_steps"],
    bug.tangent_bug: ["obstacles", "start", "goal", "step", "safety", "max_steps", "sensor_range"],
    bug.shortest_path: ["obstacles", "start", "goal", "safety"],
    bug.scan: ["obstacles", "x", "n_rays", "sensor_range"],
    bug.sampled_scan: ["obstacles", "x", "spacing", "n_bins", "sensor_range"],
    bug.endpoints: ["x", "angles", "ranges", "jump"],
    bug.random_obstacles: ["start", "goal", "n", "seed", "radius", "gap", "clearance"],
    bug.clearance: ["path", "obstacles"],
    bug.safety_rings: ["obstacles", "safety"],
    bug.clearance_tolerance: ["safety"],
}
POSITIONAL = {"obstacles", "start", "goal", "x", "angles", "ranges", "path", "n", "seed"}
CASES = [(f, name, i) for f, names in CALLS.items() for name in names for i in range(len(BAD))]


def call(f, names, **values):
    args = [values[n] for n in names if n in POSITIONAL]
    kwargs = {n: values[n] for n in names if n not in POSITIONAL}
    if f is bug.safety_rings:  # safety is positional there
        return f(values["obstacles"], values["safety"])
    if f is bug.clearance_tolerance:
        return f(values["safety"])
    return f(*args, **kwargs)


@pytest.mark.parametrize(
    ("f", "name", "i"), CASES, ids=[f"{f.__name__}-{n}-{i}" for f, n, i in CASES]
)
def test_a_bad_value_gives_an_answer_or_an_error_naming_the_argument(f, name, i):
    names = CALLS[f]
    values = {n: GOOD[n] for n in names}
    values[name] = BAD[i]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            out = call(f, names, **values)
        except (ValueError, TypeError) as exc:
            message = str(exc)
            own = message.startswith(name)
            mismatch = f is bug.endpoints and message.startswith("ranges and angles disagree")
            assert own or mismatch, message
            return
    for field in ("path", "length"):
        if hasattr(out, field):
            assert not np.any(np.isnan(np.asarray(getattr(out, field), dtype=float)))
    if isinstance(out, float | np.ndarray):
        assert not np.any(np.isnan(np.asarray(out, dtype=float)))


def test_the_family_reaches_every_kind_of_fault():
    # of the 768 probes, some are refused as a wrong type and some as a wrong value
    kinds = set()
    for f, name, i in CASES[:200]:
        values = {n: GOOD[n] for n in CALLS[f]}
        values[name] = BAD[i]
        try:
            call(f, CALLS[f], **values)
        except (ValueError, TypeError) as exc:
            kinds.add(type(exc))
    assert kinds == {ValueError, TypeError}


BOOLEAN_POINTS = [
    (True, False),
    (0.0, True),
    np.array([True, True]),
    np.array([1.0, np.False_], dtype=object),
    [np.True_, 2.0],
]


@pytest.mark.parametrize("planner", [bug.bug1, bug.bug2, bug.tangent_bug, bug.shortest_path])
@pytest.mark.parametrize("name", ["start", "goal"])
@pytest.mark.parametrize("i", range(len(BOOLEAN_POINTS)))
def test_booleans_are_no_coordinates(planner, name, i):
    # lib's own check reads True and False as 1 and 0; a bug world refuses them by name
    values = {"start": (1.0, 1.0), "goal": (6.0, 6.0)}
    values[name] = BOOLEAN_POINTS[i]
    with pytest.raises(TypeError, match=f"^{name} must hold real numbers, got (the |a )boolean"):
        planner(SQUARE, values["start"], values["goal"])


@pytest.mark.parametrize("planner", [bug.bug1, bug.tangent_bug, bug.safety_rings])
def test_booleans_are_no_vertices(planner):
    polygon = [(3.0, 3.0), (4.0, 3.0), (True, 4.0)]
    args = (
        ([SQUARE[0], polygon], 0.1)
        if planner is bug.safety_rings
        else ([SQUARE[0], polygon], (1, 1), (6, 6))
    )
    with pytest.raises(TypeError, match=r"^obstacles\[1\] must hold real numbers"):
        planner(*args)
