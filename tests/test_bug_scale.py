"""Scale-free planners: the same world in other units (every length times 10^k, k = -6 .. 6)
gives the same verdicts, the same modes and causes, and the same paths in those units, to a
relative tolerance of RTOL of the world's span; every path keeps the scaled safety distance
(less the buffer's chord error). The worlds: the report's, one clutter world (25 random
convex obstacles), the enclosed goal (unreachable) and the U-shaped trap; small sensor ranges
keep it quick."""

import numpy as np
import pytest

from lib import bug

RTOL = 1e-9
"""Relative tolerance of the scaled answers (of the world's span; the largest deviation seen
is 6.3e-16: the scaling by 10^k is a rounding away from exact)."""

SCALES = list(range(-6, 7))


def clutter_world():
    start, goal = (0.0, 0.0), (12.0, 12.0)
    return bug.World(tuple(bug.random_obstacles(start, goal, 25, seed=5)), start, goal, "clutter")


WORLDS = {
    "report": bug.report_world,
    "clutter": clutter_world,
    "enclosed": bug.enclosed_world,
    "trap": bug.trap_world,
}
#: per world, the planners run at each scale (name -> keyword arguments in world units)
RUNS = {
    "report": {"TB R=1": (bug.tangent_bug, {"sensor_range": 1.0}), "Bug2": (bug.bug2, {})},
    "clutter": {"TB R=0.5": (bug.tangent_bug, {"sensor_range": 0.5})},
    "enclosed": {"Bug1": (bug.bug1, {}), "TB R=0": (bug.tangent_bug, {"sensor_range": 0.0})},
    "trap": {"TB R=1": (bug.tangent_bug, {"sensor_range": 1.0})},
}
STEP, SAFETY = 0.05, 0.1


def scaled(world, f):
    return [o * f for o in world.obstacles], world.start * f, world.goal * f


def span(world):
    pts = np.vstack([*world.obstacles, world.start, world.goal])
    return float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))


REFERENCE = {}


def reference(wname, pname):
    """The run at scale 1 (k = 0)."""
    key = (wname, pname)
    if key not in REFERENCE:
        w = WORLDS[wname]()
        planner, kw = RUNS[wname][pname]
        REFERENCE[key] = planner(*scaled(w, 1.0), step=STEP, safety=SAFETY, **kw)
    return REFERENCE[key]


CASES = [(w, p, k) for w in RUNS for p in RUNS[w] for k in SCALES if k != 0]


@pytest.mark.parametrize(("wname", "pname", "k"), CASES)
def test_a_scaled_world_gives_the_scaled_run(wname, pname, k):
    f = 10.0**k
    w = WORLDS[wname]()
    planner, kw = RUNS[wname][pname]
    kw = {name: value * f for name, value in kw.items()}
    obstacles, start, goal = scaled(w, f)
    r = planner(obstacles, start, goal, step=STEP * f, safety=SAFETY * f, **kw)
    ref = reference(wname, pname)
    assert r.status == ref.status
    assert r.steps == ref.steps
    assert list(r.modes) == list(ref.modes)
    assert list(r.causes) == list(ref.causes)
    assert r.path.shape == ref.path.shape
    deviation = np.abs(r.path / f - ref.path).max() / span(w)
    assert deviation <= RTOL, deviation
    assert abs(r.length / f - ref.length) <= RTOL * ref.length
    floor = (SAFETY - bug.clearance_tolerance(SAFETY)) * f
    assert bug.clearance(r.path, obstacles) >= floor * (1 - RTOL)


@pytest.mark.parametrize("wname", ["report", "clutter", "enclosed"])
@pytest.mark.parametrize("k", [-6, -3, 3, 6])
def test_a_scaled_world_gives_the_scaled_shortest_path(wname, k):
    f = 10.0**k
    w = WORLDS[wname]()
    ref = bug.shortest_path(*scaled(w, 1.0), safety=SAFETY)
    r = bug.shortest_path(*scaled(w, f), safety=SAFETY * f)
    assert r.status == ref.status
    assert r.path.shape == ref.path.shape
    if ref.reached:
        assert np.abs(r.path / f - ref.path).max() <= RTOL * span(w)
        assert abs(r.length / f - ref.length) <= RTOL * ref.length


@pytest.mark.parametrize("safety", [1e-4, 1e-7])
def test_the_report_world_in_kilometres_keeps_its_safety_distance(safety):
    # the report's world read in kilometres: every length 1e-3, safety 1e-4 (0.1 m) or
    # 1e-7 (0.1 mm); each Tangent Bug path keeps the safety distance less the chord error
    w = bug.report_world()
    f = safety / SAFETY
    obstacles, start, goal = scaled(w, f)
    floor = safety - bug.clearance_tolerance(safety)
    for R in (0.0, 1.0, np.inf):
        r = bug.tangent_bug(obstacles, start, goal, step=STEP * f, safety=safety, sensor_range=R)
        assert r.reached
        assert bug.clearance(r.path, obstacles) >= floor * (1 - RTOL), R


def test_a_world_larger_than_a_million_is_planned_and_a_too_small_safety_is_named():
    w = bug.report_world()
    obstacles, start, goal = scaled(w, 1e7)
    r = bug.tangent_bug(obstacles, start, goal, step=5e5, safety=1e6, sensor_range=1e7)
    assert r.reached
    with pytest.raises(ValueError, match="^goal and safety clash: .* safety >= 35, "):
        bug.shortest_path(obstacles, start, goal, safety=0.1)
    with pytest.raises(ValueError, match="^obstacles and safety clash: .* safety >= 1e-06"):
        bug.shortest_path([[(0, 0), (2, 0), (2, 1)]], (-1.0, 0.5), (1.9, 0.5), safety=1e-10)


@pytest.mark.parametrize("safety", [1e-6, 1e-5, 1e-4, 1e-3])
def test_a_box_with_a_small_safety_distance_is_gone_round_not_through(safety):
    box = [[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]]
    r = bug.shortest_path(box, (-1.0, 0.5), (2.0, 0.5), safety=safety)
    assert r.reached
    # round a corner: at least the way over the box's top, never through it
    assert r.length >= 2 * np.hypot(1.0, 0.5) + 1.0 - 1e-9
    assert bug.clearance(r.path, box) >= safety - bug.clearance_tolerance(safety)
