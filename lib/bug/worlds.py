"""Worlds of the bug planners: polygon obstacles, a start and a goal (report §3.2.1)."""

from dataclasses import dataclass

import numpy as np
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.polygon import orient

from lib.bug.checks import array, check_obstacles, count, non_negative, point
from lib.bug.checks import seed as check_seed


@dataclass(frozen=True, eq=False)
class World:
    """Obstacles (tuple of ``(k, 2)`` arrays), ``start`` and ``goal`` (2,), and a name."""

    obstacles: tuple
    start: np.ndarray
    goal: np.ndarray
    name: str = ""

    def __post_init__(self):
        object.__setattr__(self, "obstacles", check_obstacles(self.obstacles))
        for field in ("start", "goal"):
            p = point(getattr(self, field), field)
            p.setflags(write=False)
            object.__setattr__(self, field, p)


def random_obstacles(start, goal, n, seed=None, *, radius=(0.3, 0.8), gap=0.4, clearance=0.3):
    """Up to ``n`` random convex polygons inside the rectangle spanned by start and goal.

    The report's obstacle generator (§3.2.1) with its faults removed: each polygon is the
    convex hull of 3 to 8 points on a jittered circle of random circumradius in ``radius``
    about a random centre, and lies inside the rectangle ``[min(start, goal), max(start,
    goal)]``. A candidate is kept only if it is more than ``gap`` from every kept polygon
    (keep ``gap > 2 safety`` so the inflated obstacles stay apart; the default suits the
    planners' default safety 0.1) and more than ``clearance`` from start and goal. Candidates
    are drawn at most ``100 (n + 1)`` times, so fewer than ``n`` may come back.

    Parameters
    ----------
    start, goal : array_like, shape (2,)
    n : int
    seed : int, numpy.random.Generator or None

    Returns
    -------
    list of ndarray, each (k, 2)

    Raises
    ------
    ValueError, TypeError
        For a bad argument (a wrong type gives ``TypeError``), named.

    >>> obs = random_obstacles((1, 2), (7, 6), 4, seed=1)
    >>> len(obs), all(o.shape[1] == 2 for o in obs)
    (4, True)
    """
    start, goal = point(start, "start"), point(goal, "goal")
    n = count(n, "n", minimum=0, maximum=1000)
    radius = array(radius, "radius")
    if radius.shape != (2,) or not 0 < radius[0] <= radius[1]:
        raise ValueError(f"radius must be (min, max) with 0 < min <= max, got {radius!r}")
    r_lo, r_hi = (float(r) for r in radius)
    gap = non_negative(gap, "gap")
    clearance = non_negative(clearance, "clearance")
    rng = np.random.default_rng(check_seed(seed))
    lo, hi = np.minimum(start, goal), np.maximum(start, goal)
    ends = [Point(start), Point(goal)]
    kept, out = [], []
    for _ in range(100 * (n + 1)):
        if len(out) == n:
            break
        r = rng.uniform(r_lo, r_hi)
        k = int(rng.integers(3, 9))
        centre = rng.uniform(lo + r, np.maximum(hi - r, lo + r))
        angles = (np.arange(k) + rng.uniform(-0.3, 0.3, k)) * 2 * np.pi / k + rng.uniform(0, 7)
        radii = r * rng.uniform(0.6, 1.0, k)
        pts = centre + radii[:, None] * np.column_stack([np.cos(angles), np.sin(angles)])
        hull = Polygon(pts).convex_hull
        if hull.geom_type != "Polygon" or hull.area < 0.05 * r * r:
            continue
        if not np.all((pts >= lo) & (pts <= hi)):
            continue  # the rectangle is too small for this radius
        if any(hull.distance(p) <= clearance for p in ends):
            continue
        if any(hull.distance(other) <= gap for other in kept):
            continue
        kept.append(hull)
        out.append(np.array(orient(hull).exterior.coords)[:-1])
    return out


def elongated_convex_world(seed):
    """One convex obstacle of another kind than ``random_obstacles`` draws, across the line
    from start (0, 0) to goal (10, 0): the hull of 3 to 8 random points on an ellipse of
    aspect 1 to 8 and half-length 1 to 5, turned at random, centred at x in [3, 7], y in
    [-1, 1] and meeting the line; start and goal keep 0.3 from it. Where it is long and
    oblique, Tangent Bug's first choice (the endpoint of smallest heuristic) can be the
    longer way round, and its path then exceeds the shortest by more than 2 %.

    >>> w = elongated_convex_world(38)
    >>> w.name, len(w.obstacles), w.goal.tolist()
    ('elongated 38', 1, [10.0, 0.0])
    """
    seed = count(seed, "seed", minimum=0)
    rng = np.random.default_rng([36, seed])
    start, goal = np.zeros(2), np.array([10.0, 0.0])
    line = LineString([start, goal])
    for _ in range(100):
        n, aspect, size = int(rng.integers(3, 9)), rng.uniform(1, 8), rng.uniform(1, 5)
        t = rng.uniform(0, 2 * np.pi, n)
        pts = np.column_stack([size * np.cos(t), size / aspect * np.sin(t)])
        a = rng.uniform(0, np.pi)
        turn = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        pts = pts @ turn.T + [rng.uniform(3, 7), rng.uniform(-1, 1)]
        hull = Polygon(pts).convex_hull
        if hull.geom_type != "Polygon" or hull.area < 0.05 or hull.distance(line) > 0:
            continue
        if hull.distance(Point(start)) < 0.3 or hull.distance(Point(goal)) < 0.3:
            continue
        vertices = np.array(orient(hull).exterior.coords)[:-1]
        return World((vertices,), start, goal, f"elongated {seed}")
    raise ValueError(f"seed {seed} gives no obstacle in 100 draws")  # never seen: a bound


def report_world():
    """The report's scenario (§3.3): start (1, 2), goal (7, 6), six generated obstacles.

    The seed is fixed so that the straight segment from start to goal is blocked.
    """
    start, goal = (1.0, 2.0), (7.0, 6.0)
    return World(tuple(random_obstacles(start, goal, 6, seed=3)), start, goal, "report")


def trap_world():
    """A U-shaped obstacle opening away from the goal, with the start inside the U."""
    u = [
        (3.0, 1.0),
        (5.0, 1.0),
        (5.0, 5.0),
        (3.0, 5.0),
        (3.0, 4.4),
        (4.4, 4.4),
        (4.4, 1.6),
        (3.0, 1.6),
    ]
    return World((np.array(u),), (4.0, 3.0), (7.0, 3.0), "trap")


def enclosed_world():
    """A goal inside a closed ring made of two overlapping U shapes: unreachable."""
    left = [
        (3.0, 3.0),
        (6.0, 3.0),
        (6.0, 3.6),
        (3.6, 3.6),
        (3.6, 6.4),
        (6.0, 6.4),
        (6.0, 7.0),
        (3.0, 7.0),
    ]
    right = [
        (8.0, 3.0),
        (8.0, 7.0),
        (5.0, 7.0),
        (5.0, 6.4),
        (7.4, 6.4),
        (7.4, 3.6),
        (5.0, 3.6),
        (5.0, 3.0),
    ]
    return World((np.array(left), np.array(right)), (1.0, 1.0), (5.5, 5.0), "enclosed")


def wall_world():
    """One wall across the straight line: start (0, 0), goal (10, 0), wall x in [4, 5],
    y in [-3, 3]. With safety 0.1 the shortest safe path goes round a corner of the wall
    grown by 0.1 (its length is computed by ``shortest_path``)."""
    wall = [(4.0, -3.0), (5.0, -3.0), (5.0, 3.0), (4.0, 3.0)]
    return World((np.array(wall),), (0.0, 0.0), (10.0, 0.0), "wall")


def empty_world():
    """No obstacles: start (1, 2), goal (7, 6)."""
    return World((), (1.0, 2.0), (7.0, 6.0), "empty")


WORLDS = {
    f.__name__.removesuffix("_world"): f
    for f in (report_world, wall_world, trap_world, enclosed_world, empty_world)
}
"""The named worlds: name -> function returning a fresh ``World``."""
