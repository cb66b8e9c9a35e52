"""Tangent Bug with unlimited range on one convex hull or one turned thin wall: when the
heuristic's first choice (the endpoint with the smallest d(x, O) + d(O, goal) seen from the
start) is on the side of the shortest safe path, the robot goes round that side and its path
is within 2 % of the shortest on at least 98 % of at least 150 generated worlds of each family
(the exceptions are named in the message)."""

import numpy as np
import pytest
from bug_worlds import elongated_convex, world
from shapely.geometry import LineString, Polygon

from lib import bug


def side(a, b, p):
    """+1 when p is left of the line from a to b, -1 when right."""
    return np.sign((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]))


def first_choice(obstacles, start, goal, safety=0.1):
    """The endpoint the heuristic picks at the start, from the grown polygons."""
    geo = bug.Geometry(bug.check_obstacles(obstacles), safety)
    pts, _ = geo.endpoints(start, np.inf)
    pts = pts[geo.visible(start, pts)]
    h = np.linalg.norm(pts - start, axis=1) + np.linalg.norm(pts - goal, axis=1)
    return pts[np.argmin(h)]


def runs(family, seeds):
    """(seed, length / shortest) of the worlds of ``family`` whose obstacle blocks the line
    and where the heuristic's first choice is the shorter way round."""
    out = []
    for seed in seeds:
        obstacles, start, goal = world(family, seed)
        if LineString([start, goal]).distance(Polygon(obstacles[0])) > 0.1:
            continue  # nothing in the way
        shortest = bug.shortest_path(obstacles, start, goal)
        choice = first_choice(obstacles, start, goal)
        if side(start, goal, choice) != side(start, goal, shortest.path[1]):
            continue  # the heuristic starts round the longer side
        r = bug.tangent_bug(obstacles, start, goal, sensor_range=np.inf)
        assert r.reached, (family, seed)
        out.append((seed, r.length / shortest.length))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("family", ["convex_hull", "thin_wall"])
def test_unlimited_tangent_bug_is_within_2_percent_on_98_percent(family):
    found = runs(family, range(190))
    ratios = np.array([q for _, q in found])
    assert len(found) >= 150  # most worlds block the line and the heuristic picks the short side
    over = [(seed, round(q, 4)) for seed, q in found if q > 1.02]
    assert len(over) <= 0.02 * len(found), over
    assert ratios.min() >= 1.0 - 1e-12


COUNTEREXAMPLE = [(0.727, -0.703), (9.904, 0.721), (8.677, 2.073), (3.999, 2.089), (0.793, 0.464)]


def test_the_bound_fails_where_the_first_choice_is_the_longer_side():
    # chapter 5's "within 2 %" holds for its generator's round obstacles; this long oblique
    # convex obstacle turns the heuristic's first choice to the longer side (issue 33)
    start, goal = np.zeros(2), np.array([10.0, 0.0])
    shortest = bug.shortest_path([COUNTEREXAMPLE], start, goal)
    choice = first_choice([COUNTEREXAMPLE], start, goal)
    assert side(start, goal, choice) != side(start, goal, shortest.path[1])
    r = bug.tangent_bug([COUNTEREXAMPLE], start, goal, step=0.05, sensor_range=np.inf)
    assert r.reached
    assert round(r.length, 3) == 11.955
    assert round(shortest.length, 3) == 10.401
    assert r.length / shortest.length > 1.14


@pytest.mark.slow
def test_on_elongated_convex_obstacles_the_bound_holds_exactly_where_the_first_choice_is_short():
    # a generator of our own (tests/bug_worlds.elongated_convex), 300 seeds, step 0.05: the
    # 2 % bound holds on every world whose first choice is the shorter side, and fails on a
    # share of the others
    short, long = [], []
    for seed in range(300):
        obstacles, start, goal = elongated_convex(seed)
        shortest = bug.shortest_path(obstacles, start, goal)
        choice = first_choice(obstacles, start, goal)
        r = bug.tangent_bug(obstacles, start, goal, step=0.05, sensor_range=np.inf)
        assert r.reached, seed
        same = side(start, goal, choice) == side(start, goal, shortest.path[1])
        (short if same else long).append((seed, r.length / shortest.length))
    assert len(short) >= 250
    assert all(q <= 1.02 for _, q in short), [(s, q) for s, q in short if q > 1.02]
    over = [(s, round(q, 3)) for s, q in long if q > 1.02]
    assert 1 <= len(over) <= len(long), over
