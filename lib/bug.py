"""Bug planners in polygon worlds: range sensor, Bug1, Bug2 and Tangent Bug (report ch. 3).

A world is a list of polygon obstacles, each a ``(k, 2)`` array of vertices, plus a start and
a goal; lengths are in the world's own unit. Obstacles may touch or overlap: the robot then
meets their union. The robot is a point that keeps a safety distance ``safety`` from every
obstacle, so it moves in the plane minus the obstacles grown by ``safety`` (the *inflated
region*, a shapely buffer with ``QUAD_SEGS`` segments per quarter circle).

The robot moves in steps of length ``step``:

- *motion to goal*: a straight step toward a target (the goal, or for Tangent Bug an endpoint
  of the sensed curves). A step that would enter the inflated region stops where it meets the
  region's boundary (exact segment intersection), and boundary following starts there.
- *boundary following*: the robot walks ``step`` of arc length along the boundary ring of the
  inflated region, passing through the ring's vertices, so the path lies on the ring.

So no path segment comes closer to an obstacle than ``safety`` minus the buffer's chord error
``clearance_tolerance(safety)`` (6.8e-4 safety).
The goal counts as reached when it is within ``step`` and the segment to it is free; the goal
is then the last path point. Every loop is bounded by ``max_steps`` iterations.

Directions along a ring: ``+1`` keeps the obstacle on the robot's left (counter-clockwise
around an obstacle's outside), ``-1`` on its right. Bug1 and Bug2 always use ``+1``.
"""

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.polygon import orient

from lib._checks import finite_array

QUAD_SEGS = 32
"""Segments per quarter circle of the buffer that makes the inflated region."""

MOTION_TO_GOAL = "motion-to-goal"
BOUNDARY_FOLLOWING = "boundary-following"

_EPS = 1e-9  # a length below which two points are the same, in world units


def clearance_tolerance(safety):
    """Largest amount by which a path may come closer than ``safety`` to an obstacle.

    The inflated region is a polygon whose arcs are made of chords of circles of radius
    ``safety``. GEOS splits an arc of angle a into ``round(a / q)`` chords, q = pi / (2
    QUAD_SEGS), so a chord spans at most 1.5 q and its midpoint lies ``safety (1 - cos(0.75
    q))`` inside the circle: 6.8e-4 safety for ``QUAD_SEGS = 32``.

    >>> round(clearance_tolerance(0.1) / 0.1, 6)
    0.000678
    """
    return float(safety * (1.0 - np.cos(0.75 * np.pi / (2 * QUAD_SEGS))))


# --------------------------------------------------------------------------- input checks


def _point(value, name):
    arr = finite_array(value, name)
    if arr.shape != (2,):
        raise ValueError(f"{name} must have shape (2,), got shape {arr.shape}")
    return arr


def _positive(value, name):
    try:
        number = float(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a number, got {value!r}") from exc
    if not np.isfinite(number) or number <= 0:
        raise ValueError(f"{name} must be positive and finite, got {value!r}")
    return number


def _count(value, name, minimum):
    if isinstance(value, bool) or int(value) != value or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _sensor_range(value):
    try:
        number = float(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"sensor_range must be a number, got {value!r}") from exc
    if np.isnan(number) or number < 0:
        raise ValueError(f"sensor_range must be >= 0 (inf allowed), got {value!r}")
    return number


def check_obstacles(obstacles):
    """Return the obstacles as a tuple of ``(k, 2)`` float arrays, or raise ``ValueError``.

    Each obstacle must be a simple polygon: ``k >= 3`` finite vertices, non-zero area, no
    self-intersection. The message names ``obstacles[i]``.

    >>> [p.shape for p in check_obstacles([[(0, 0), (1, 0), (0, 1)]])]
    [(3, 2)]
    """
    if isinstance(obstacles, np.ndarray) and obstacles.ndim == 2:
        raise ValueError("obstacles must be a sequence of (k, 2) vertex arrays, got one array")
    try:
        items = list(obstacles)
    except TypeError as exc:
        raise ValueError(f"obstacles must be a sequence of polygons, got {obstacles!r}") from exc
    out = []
    for i, vertices in enumerate(items):
        name = f"obstacles[{i}]"
        v = finite_array(vertices, name)
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
            raise ValueError(f"{name} must have shape (k, 2) with k >= 3, got shape {v.shape}")
        polygon = Polygon(v)
        if polygon.area <= 1e-12:
            raise ValueError(f"{name} has zero area")
        if not polygon.is_valid:
            raise ValueError(f"{name} is not a simple polygon (its edges intersect)")
        v.setflags(write=False)
        out.append(v)
    return tuple(out)


# --------------------------------------------------------------------------- worlds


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
            p = _point(getattr(self, field), field)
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
    ValueError
        For a bad argument, named.

    >>> obs = random_obstacles((1, 2), (7, 6), 4, seed=1)
    >>> len(obs), all(o.shape[1] == 2 for o in obs)
    (4, True)
    """
    start, goal = _point(start, "start"), _point(goal, "goal")
    n = _count(n, "n", 0)
    r_lo, r_hi = (float(r) for r in finite_array(radius, "radius"))
    if not 0 < r_lo <= r_hi:
        raise ValueError(f"radius must be (min, max) with 0 < min <= max, got {radius!r}")
    if gap < 0 or clearance < 0:
        raise ValueError("gap and clearance must be >= 0")
    rng = np.random.default_rng(seed)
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


def report_world():
    """The report's scenario (§3.3): start (1, 2), goal (7, 6), six generated obstacles.

    The seed is fixed so that the straight segment from start to goal is blocked.
    """
    start, goal = (1.0, 2.0), (7.0, 6.0)
    return World(tuple(random_obstacles(start, goal, 6, seed=3)), start, goal, "report")


def trap_world():
    """A U-shaped obstacle opening away from the goal, with the start inside the U."""
    u = [(3.0, 1.0), (5.0, 1.0), (5.0, 5.0), (3.0, 5.0), (3.0, 4.4), (4.4, 4.4),
         (4.4, 1.6), (3.0, 1.6)]
    return World((np.array(u),), (4.0, 3.0), (7.0, 3.0), "trap")


def enclosed_world():
    """A goal inside a closed ring made of two overlapping U shapes: unreachable."""
    left = [(3.0, 3.0), (6.0, 3.0), (6.0, 3.6), (3.6, 3.6), (3.6, 6.4), (6.0, 6.4),
            (6.0, 7.0), (3.0, 7.0)]
    right = [(8.0, 3.0), (8.0, 7.0), (5.0, 7.0), (5.0, 6.4), (7.4, 6.4), (7.4, 3.6),
             (5.0, 3.6), (5.0, 3.0)]
    return World((np.array(left), np.array(right)), (1.0, 1.0), (5.5, 5.0), "enclosed")


def empty_world():
    """No obstacles: start (1, 2), goal (7, 6)."""
    return World((), (1.0, 2.0), (7.0, 6.0), "empty")


WORLDS = {f.__name__.removesuffix("_world"): f for f in
          (report_world, trap_world, enclosed_world, empty_world)}
"""The named worlds: name -> function returning a fresh ``World``."""


# --------------------------------------------------------------------------- sensor


def _edges(obstacles):
    """All polygon edges as (E, 2, 2): start and end vertex of each edge."""
    if not obstacles:
        return np.zeros((0, 2, 2))
    return np.concatenate([np.stack([v, np.roll(v, -1, axis=0)], axis=1) for v in obstacles])


def _edge_table(obstacles):
    """For each edge of ``_edges``: its polygon, its position in the polygon, the polygon's k."""
    sizes = [len(v) for v in obstacles]
    poly = np.repeat(np.arange(len(sizes)), sizes)
    pos = np.concatenate([np.arange(k) for k in sizes]) if sizes else np.zeros(0, int)
    return poly, pos, np.repeat(sizes, sizes)


def _neighbour_edges(a, b, table):
    """True where edges ``a`` and ``b`` are the same edge or meet at a vertex of a polygon."""
    poly, pos, k = table
    ok = (a >= 0) & (b >= 0)
    a, b = np.where(ok, a, 0), np.where(ok, b, 0)
    gap = np.mod(pos[a] - pos[b], k[a])
    return ok & (poly[a] == poly[b]) & ((gap == 0) | (gap == 1) | (gap == k[a] - 1))


def _cast(edges, x, angles, sensor_range, with_edges=False):
    """First-hit ranges of rays from ``x`` (..., 2) at ``angles`` (n,): shape (..., n).

    With ``with_edges`` also the index of the edge each ray hits (-1 for none)."""
    d = np.stack([np.cos(angles), np.sin(angles)], axis=-1)  # (n, 2)
    shape = x.shape[:-1] + (len(angles),)
    if len(edges) == 0:
        none = np.full(shape, np.inf)
        return (none, np.full(shape, -1)) if with_edges else none
    if np.isfinite(sensor_range) and x.ndim == 1:
        # edges wholly beyond the range cannot be seen: drop them before the (n, E) work
        a, e = edges[:, 0], edges[:, 1] - edges[:, 0]
        along = np.clip(np.sum((x - a) * e, axis=1) / np.sum(e * e, axis=1), 0.0, 1.0)
        near = np.flatnonzero(np.linalg.norm(a + along[:, None] * e - x, axis=1)
                              <= sensor_range + 1e-12)
        if len(near) < len(edges):
            ranges, which = _cast(edges[near], x, angles, np.inf, with_edges=True)
            seen = ranges <= sensor_range
            ranges = np.where(seen, ranges, np.inf)
            which = np.where(seen, near[np.maximum(which, 0)], -1) if len(near) else which
            return (ranges, which) if with_edges else ranges
    a = edges[:, 0]  # (E, 2)
    e = edges[:, 1] - a
    w = a - x[..., None, :]  # (..., E, 2)
    den = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]  # (n, E)
    crossing = np.abs(den) > 1e-15  # a ray parallel to an edge meets it at a vertex, if at all
    safe = np.where(crossing, den, 1.0)
    w = w[..., None, :, :]  # (..., 1, E, 2)
    t = (w[..., 0] * e[:, 1] - w[..., 1] * e[:, 0]) / safe  # (..., n, E)
    u = (w[..., 0] * d[:, None, 1] - w[..., 1] * d[:, None, 0]) / safe
    hit = crossing & (t >= 0) & (u >= -1e-12) & (u <= 1 + 1e-12)
    t = np.where(hit, t, np.inf)
    which = np.argmin(t, axis=-1)
    ranges = np.take_along_axis(t, which[..., None], axis=-1)[..., 0]
    seen = ranges <= sensor_range
    ranges = np.where(seen, ranges, np.inf)
    return (ranges, np.where(seen, which, -1)) if with_edges else ranges


def scan(obstacles, x, n_rays=360, sensor_range=np.inf):
    """The range sensor rho_R(x, theta) of eqs 3.1-3.2 by exact ray casting.

    Rays leave ``x`` at ``theta_j = 2 pi j / n_rays``; each reports the distance to its first
    crossing of an obstacle edge (so nothing behind a nearer edge is seen, unlike the report's
    sampled sensor), or ``inf`` when that is farther than ``sensor_range``. ``x`` is meant to
    be outside the obstacles; ``sensor_range=0`` sees only what touches ``x``.

    Parameters
    ----------
    obstacles : sequence of (k, 2) arrays
    x : array_like, shape (..., 2)
    n_rays : int
    sensor_range : float, >= 0, may be inf

    Returns
    -------
    angles : ndarray, shape (n_rays,) [rad]
    ranges : ndarray, shape (..., n_rays)

    >>> wall = [[(2, -1), (3, -1), (3, 1), (2, 1)]]
    >>> angles, ranges = scan(wall, (0, 0), n_rays=4)
    >>> ranges.tolist()
    [2.0, inf, inf, inf]
    """
    obstacles = check_obstacles(obstacles)
    x = finite_array(x, "x", last=2)
    n_rays = _count(n_rays, "n_rays", 1)
    sensor_range = _sensor_range(sensor_range)
    angles = 2 * np.pi * np.arange(n_rays) / n_rays
    return angles, _cast(_edges(obstacles), x, angles, sensor_range)


def endpoints(x, angles, ranges, *, jump=0.2, obstacles=None):
    """The intervals of continuity of a scan and their endpoints O_i (report §3.1, Fig 3.1).

    Neighbouring rays (cyclically) are continuous when both ranges are finite and differ by at
    most ``jump`` (world units). A discontinuity is a switch between finite and infinite
    range, or a larger jump. An interval is a maximal run of continuous finite rays.
    A wall seen at a grazing angle makes large jumps between rays that hit the same edge;
    given the ``obstacles`` the scan was taken in, two rays that hit one edge, or two edges
    meeting at a polygon vertex, are continuous whatever the jump (``tangent_bug`` does this).

    Parameters
    ----------
    x : array_like, shape (2,)
        The sensor's position.
    angles, ranges : array_like, shape (n,)
        A scan, as from ``scan``.
    jump : float, > 0
    obstacles : sequence of (k, 2) arrays, optional
        The world of the scan, to recognise grazing walls.

    Returns
    -------
    points : ndarray, shape (m, 2)
        The hit points of each interval's first and last ray: rows ``2 j`` and ``2 j + 1``
        belong to interval ``j``. When every ray is finite and continuous (the robot is
        enclosed and sees all of it) there is one interval and no endpoint (m = 0).
    intervals : ndarray of int, shape (k, 2)
        ``(first, last)`` ray indices with ``first <= last < first + n``; the rays are
        ``first, ..., last`` taken modulo n.

    >>> angles = np.radians([0.0, 90.0, 180.0, 270.0])
    >>> pts, iv = endpoints((0, 0), angles, [1.0, 1.0, np.inf, np.inf])
    >>> np.round(pts, 6) + 0.0, iv
    (array([[1., 0.],
           [0., 1.]]), array([[0, 1]]))
    """
    x = _point(x, "x")
    angles = np.asarray(angles, dtype=float)
    ranges = np.asarray(ranges, dtype=float)
    if angles.ndim != 1 or ranges.shape != angles.shape:
        raise ValueError(f"angles and ranges must have the same shape (n,), got "
                         f"{angles.shape} and {ranges.shape}")
    jump = _positive(jump, "jump")
    same = None
    if obstacles is not None:
        obstacles = check_obstacles(obstacles)
        _, hit = _cast(_edges(obstacles), x, angles, np.inf, with_edges=True)
        same = _neighbour_edges(hit, np.roll(hit, -1), _edge_table(obstacles))
    return _endpoints(x, angles, ranges, jump, same)


def _endpoints(x, angles, ranges, jump, same=None):
    n = len(ranges)
    finite = np.isfinite(ranges)
    if not finite.any():
        return np.zeros((0, 2)), np.zeros((0, 2), dtype=int)
    nxt = np.roll(ranges, -1)
    with np.errstate(invalid="ignore"):
        big = np.abs(nxt - ranges) > jump
    if same is not None:
        big &= ~same
    cut = (finite != np.roll(finite, -1)) | (finite & big)
    if not cut.any():
        return np.zeros((0, 2)), np.array([[0, n - 1]])
    starts = np.flatnonzero(finite & np.roll(cut, 1))
    ends = np.flatnonzero(finite & cut)
    idx = np.searchsorted(ends, starts) % len(ends)
    last = np.where(ends[idx] >= starts, ends[idx], ends[idx] + n)
    intervals = np.column_stack([starts, last])
    rays = intervals.ravel() % n
    points = x + ranges[rays, None] * np.column_stack([np.cos(angles[rays]), np.sin(angles[rays])])
    return points, intervals


# --------------------------------------------------------------------------- geometry


class _Ring:
    """A closed boundary ring of the inflated region, parametrised by arc length."""

    def __init__(self, coords, component):
        c = np.asarray(coords, dtype=float)
        keep = np.r_[True, np.linalg.norm(np.diff(c, axis=0), axis=1) > 1e-12]
        c = c[keep]
        if np.linalg.norm(c[0] - c[-1]) > 1e-12:
            c = np.vstack([c, c[:1]])
        self.coords = c
        self.seg = np.linalg.norm(np.diff(c, axis=0), axis=1)
        self.cum = np.r_[0.0, np.cumsum(self.seg)]
        self.length = self.cum[-1]
        self.component = component

    def point(self, s):
        s = np.mod(s, self.length)
        j = np.clip(np.searchsorted(self.cum, s, side="right") - 1, 0, len(self.seg) - 1)
        t = (s - self.cum[j]) / self.seg[j]
        t = np.asarray(t)[..., None]
        return self.coords[j] + t * (self.coords[j + 1] - self.coords[j])

    def project(self, p):
        """Arc length of the ring point nearest to ``p``, and the distance to it."""
        a, b = self.coords[:-1], self.coords[1:]
        t = np.clip(np.sum((p - a) * (b - a), axis=1) / self.seg**2, 0.0, 1.0)
        dist = np.linalg.norm(a + t[:, None] * (b - a) - p, axis=1)
        j = int(np.argmin(dist))
        return float(np.mod(self.cum[j] + t[j] * self.seg[j], self.length)), float(dist[j])

    def walk(self, s, ds):
        """Points passed walking arc ``ds`` (signed) from ``s``: ring vertices, then the end."""
        vertex_arcs = self.cum[:-1]
        arcs = np.concatenate([vertex_arcs - self.length, vertex_arcs,
                               vertex_arcs + self.length, vertex_arcs + 2 * self.length])
        lo, hi = (s, s + ds) if ds >= 0 else (s + ds, s)
        inside = arcs[(arcs > lo + 1e-12) & (arcs < hi - 1e-12)]
        inside = np.sort(inside) if ds >= 0 else np.sort(inside)[::-1]
        pts = np.vstack([self.point(inside).reshape(-1, 2), self.point(s + ds)[None]])
        return pts, float(np.mod(s + ds, self.length))

    def tangent(self, s, h):
        t = self.point(s + h) - self.point(s - h)
        return t / max(np.linalg.norm(t), 1e-300)


class _Geometry:
    """The union of the obstacles, its inflated region and boundary rings, the sensor edges."""

    def __init__(self, obstacles, safety):
        self.obstacles = obstacles
        self.edges = _edges(obstacles)
        self.safety = safety
        polygons = [Polygon(v) for v in obstacles]
        self.union = shapely.unary_union(polygons) if polygons else Polygon()
        region = self.union.buffer(safety, quad_segs=QUAD_SEGS) if polygons else Polygon()
        parts = [] if region.is_empty else getattr(region, "geoms", [region])
        self.components = [orient(p, 1.0) for p in parts]
        self.rings = []
        for i, comp in enumerate(self.components):
            self.rings.append(_Ring(comp.exterior.coords, i))
            self.rings.extend(_Ring(hole.coords, i) for hole in comp.interiors)
        self.region = shapely.MultiPolygon(self.components) if self.components else Polygon()
        shapely.prepare(self.region)
        for comp in self.components:
            shapely.prepare(comp)

    def free_length(self, x, target, length):
        """How far the robot can go from ``x`` toward ``target`` (up to ``length``)."""
        v = target - x
        dist = np.linalg.norm(v)
        if dist < _EPS or length <= 0:
            return 0.0
        length = min(length, dist)
        end = x + v / dist * length
        seg = LineString([x, end])
        if not self.components or not self.region.intersects(seg):
            return length
        inside = seg.intersection(self.region)
        pieces = getattr(inside, "geoms", [inside])
        entry = length
        for piece in pieces:
            if piece.geom_type == "LineString" and piece.length > _EPS:
                entry = min(entry, min(seg.project(Point(c)) for c in piece.coords))
        return float(entry)

    def nearest_ring(self, p):
        best = min(((r.project(p), i) for i, r in enumerate(self.rings)),
                   key=lambda item: item[0][1])
        (s, _), i = best
        return self.rings[i], s

    def sensed(self, x, angles, ranges, component):
        """Finite hit points of a scan that lie on obstacles of one inflated component."""
        ok = np.isfinite(ranges)
        pts = x + ranges[ok, None] * np.column_stack([np.cos(angles[ok]), np.sin(angles[ok])])
        if len(pts) == 0:
            return pts
        inside = shapely.contains_xy(self.components[component], pts[:, 0], pts[:, 1])
        return pts[inside]


def safety_rings(obstacles, safety):
    """The boundary rings of the obstacles grown by ``safety``: the curves boundary following
    walks, each a closed ``(m, 2)`` array (first point repeated last).

    >>> [r.shape[1] for r in safety_rings([[(0, 0), (1, 0), (0, 1)]], 0.1)]
    [2]
    """
    geo = _Geometry(check_obstacles(obstacles), _positive(safety, "safety"))
    return [ring.coords.copy() for ring in geo.rings]


def _setup(obstacles, start, goal, step, safety, max_steps):
    obstacles = check_obstacles(obstacles)
    start, goal = _point(start, "start"), _point(goal, "goal")
    step = _positive(step, "step")
    safety = _positive(safety, "safety")
    max_steps = _count(max_steps, "max_steps", 1)
    geo = _Geometry(obstacles, safety)
    for name, p in (("start", start), ("goal", goal)):
        if obstacles and geo.union.distance(Point(p)) < safety:
            raise ValueError(f"{name} {p.tolist()} lies inside an obstacle or closer than the "
                             f"safety distance {safety} to one")
    return geo, start, goal, step, safety, max_steps


# --------------------------------------------------------------------------- result


@dataclass(frozen=True, eq=False)
class BugResult:
    """What a Bug planner did.

    Attributes
    ----------
    path : ndarray, shape (N, 2)
        The points visited, start first (the goal last when reached). Boundary following
        contributes the inflated ring's vertices it passes, so N exceeds ``steps``.
    modes : ndarray of str, shape (N - 1,)
        The mode of each path segment ``path[i] -> path[i + 1]``: ``"motion-to-goal"`` or
        ``"boundary-following"``.
    status : str
        ``"reached"``, ``"unreachable"`` or ``"step limit"``.
    steps : int
        Iterations used (each moves the robot at most ``step``; ``max_steps`` at most).
    """

    path: np.ndarray
    modes: np.ndarray
    status: str
    steps: int

    @property
    def reached(self):
        """True when the goal was reached."""
        return self.status == "reached"

    @property
    def length(self):
        """Length of the path, in world units."""
        return float(np.linalg.norm(np.diff(self.path, axis=0), axis=1).sum())

    @property
    def turning(self):
        """Total turning of the path [rad]: the sum of the absolute heading changes between
        consecutive segments, a measure of how smooth it is (0 for a straight line)."""
        d = np.diff(self.path, axis=0)
        heading = np.arctan2(d[:, 1], d[:, 0])
        return float(np.abs(np.angle(np.exp(1j * np.diff(heading)))).sum())

    @property
    def switches(self):
        """Path indices where the mode changes (``modes[i - 1] != modes[i]``), shape (s,)."""
        return np.flatnonzero(self.modes[1:] != self.modes[:-1]) + 1


class _Recorder:
    def __init__(self, start):
        self.points = [np.asarray(start, dtype=float)]
        self.modes = []

    @property
    def x(self):
        return self.points[-1]

    def add(self, pts, mode):
        for p in np.reshape(pts, (-1, 2)):
            if np.linalg.norm(p - self.points[-1]) > _EPS:
                self.points.append(np.array(p, dtype=float))
                self.modes.append(mode)

    def result(self, status, steps):
        path = np.array(self.points)
        modes = np.array(self.modes, dtype="<U18")
        path.setflags(write=False)
        modes.setflags(write=False)
        return BugResult(path, modes, status, steps)


def _try_goal(geo, rec, goal, step):
    """Step onto the goal when it is within ``step`` and the way is free."""
    d = np.linalg.norm(goal - rec.x)
    if d <= step and geo.free_length(rec.x, goal, d) >= d - _EPS:
        return True
    return False


def _straight(geo, rec, target, step, mode):
    """One straight step toward ``target``; returns True when the safety boundary stopped it."""
    x = rec.x
    v = target - x
    dist = np.linalg.norm(v)
    length = min(step, dist)
    free = geo.free_length(x, target, length)
    rec.add(x + v / dist * free, mode)
    return free < length - _EPS


# --------------------------------------------------------------------------- Bug1 and Bug2


def bug1(obstacles, start, goal, *, step=0.05, safety=0.1, max_steps=20000):
    """Bug1 (Choset et al. 2005, §2.1): go once around each obstacle met, leave at its point
    closest to the goal.

    Motion to goal is a straight line to the goal. On meeting the inflated boundary the robot
    follows it (direction ``+1``, obstacle on the left) for one full loop back to the hit
    point, then walks the shorter way round to the ring point closest to the goal and leaves
    from there. If the goal direction is blocked at that point the goal is unreachable.

    Parameters
    ----------
    obstacles : sequence of (k, 2) arrays
    start, goal : array_like, shape (2,)
    step : float, > 0
        Step length in world units.
    safety : float, > 0
        Distance the robot keeps from the obstacles.
    max_steps : int
        Iteration cap; the result's status is ``"step limit"`` when it is hit.

    Returns
    -------
    BugResult

    Raises
    ------
    ValueError
        For malformed obstacles, a start or goal closer than ``safety`` to an obstacle, a
        non-positive step or safety, naming the argument.

    >>> r = bug1([], (0, 0), (1, 0), step=0.3)
    >>> r.status, r.path[-1].tolist(), round(r.length, 12)
    ('reached', [1.0, 0.0], 1.0)
    """
    geo, start, goal, step, safety, max_steps = _setup(obstacles, start, goal, step, safety,
                                                       max_steps)
    rec = _Recorder(start)
    phase, ring, s, travelled, remaining, direction = "goal", None, 0.0, 0.0, 0.0, 1
    for n in range(1, max_steps + 1):
        if _try_goal(geo, rec, goal, step):
            rec.add(goal, MOTION_TO_GOAL if phase == "goal" else BOUNDARY_FOLLOWING)
            return rec.result("reached", n)
        if phase == "goal":
            if _straight(geo, rec, goal, step, MOTION_TO_GOAL):
                ring, s = geo.nearest_ring(rec.x)
                s_hit, travelled, phase = s, 0.0, "loop"
            continue
        if phase == "loop":
            ds = min(step, ring.length - travelled)
            pts, s = ring.walk(s, ds)
            rec.add(pts, BOUNDARY_FOLLOWING)
            travelled += ds
            if travelled >= ring.length - _EPS:
                s = s_hit
                s_best, _ = ring.project(goal)
                forward = np.mod(s_best - s_hit, ring.length)
                direction = 1 if forward <= ring.length / 2 else -1
                remaining = forward if direction == 1 else ring.length - forward
                phase = "return"
            continue
        # phase == "return": the shorter way back to the point closest to the goal
        if remaining > _EPS:
            ds = min(step, remaining)
            pts, s = ring.walk(s, direction * ds)
            rec.add(pts, BOUNDARY_FOLLOWING)
            remaining -= ds
            continue
        if geo.free_length(rec.x, goal, min(step, np.linalg.norm(goal - rec.x))) < 0.5 * step:
            return rec.result("unreachable", n)
        phase = "goal"
    return rec.result("step limit", max_steps)


def bug2(obstacles, start, goal, *, step=0.05, safety=0.1, max_steps=20000):
    """Bug2 (Choset et al. 2005, §2.1): follow obstacles until the m-line is met again closer
    to the goal.

    The m-line is the segment from start to goal. Motion to goal runs along it. On meeting the
    inflated boundary at a hit point H the robot follows it (direction ``+1``) until it
    crosses the m-line at a point closer to the goal than H from which a step toward the goal
    is free, and leaves there. Coming back to H means the goal is unreachable.

    Parameters and result as for ``bug1``.

    >>> r = bug2([[(0.4, -0.5), (0.6, -0.5), (0.6, 0.5), (0.4, 0.5)]], (0, 0), (1, 0))
    >>> r.status, bool(r.length > 1.0)
    ('reached', True)
    """
    geo, start, goal, step, safety, max_steps = _setup(obstacles, start, goal, step, safety,
                                                       max_steps)
    mline = LineString([start, goal])
    rec = _Recorder(start)
    following, ring, s, travelled, d_hit = False, None, 0.0, 0.0, np.inf
    for n in range(1, max_steps + 1):
        if _try_goal(geo, rec, goal, step):
            rec.add(goal, BOUNDARY_FOLLOWING if following else MOTION_TO_GOAL)
            return rec.result("reached", n)
        if not following:
            if _straight(geo, rec, goal, step, MOTION_TO_GOAL):
                ring, s = geo.nearest_ring(rec.x)
                following, travelled = True, 0.0
                d_hit = np.linalg.norm(goal - rec.x)
            continue
        ds = min(step, ring.length - travelled)
        x = rec.x
        pts, s_new = ring.walk(s, ds)
        walked = LineString(np.vstack([x, pts]))
        leave = None
        crossing = walked.intersection(mline)
        if not crossing.is_empty:
            cands = shapely.get_coordinates(crossing)
            order = np.argsort([walked.project(Point(c)) for c in cands])
            for c in cands[order]:
                dc = np.linalg.norm(goal - c)
                if dc < d_hit - _EPS and (
                        geo.free_length(c, goal, min(step, dc)) >= min(0.5 * step, dc - _EPS)):
                    leave = c
                    break
        if leave is None:
            rec.add(pts, BOUNDARY_FOLLOWING)
            s, travelled = s_new, travelled + ds
            if travelled >= ring.length - _EPS:
                return rec.result("unreachable", n)
            continue
        upto = walked.project(Point(leave))
        keep = [p for p in pts if walked.project(Point(p)) < upto - _EPS]
        rec.add(np.vstack(keep + [leave]) if keep else leave, BOUNDARY_FOLLOWING)
        following = False
    return rec.result("step limit", max_steps)


# --------------------------------------------------------------------------- Tangent Bug


def tangent_bug(obstacles, start, goal, *, step=0.05, sensor_range=np.inf, safety=0.1,
                n_rays=360, jump=0.2, max_steps=20000):
    """Tangent Bug (Choset et al. 2005, §2.2) with a range sensor of range R (eqs 3.1-3.2).

    *Motion to goal.* Each step the robot scans (``scan`` with ``n_rays`` rays). If the
    segment toward the goal of length ``min(R, d(x, goal))`` is free, the target is the goal;
    otherwise it is the endpoint O_i (``endpoints`` with ``jump``, grazing walls recognised)
    minimising the heuristic
    ``d(x, O_i) + d(O_i, goal)``. When the target is an endpoint and either the heuristic
    stops decreasing or the step toward it would not bring the robot closer to the goal (the
    local minimum of Choset's §2.2), the robot goes straight toward the goal until it meets
    the safety boundary of the obstacle that blocks it. A step that meets the boundary starts
    boundary following there, in the direction (along the ring) of the last target endpoint
    (of the goal when there was none). With no endpoint in view the target is the goal. So
    every motion-to-goal step brings the robot closer to the goal.

    *Boundary following* walks the ring, scanning, and keeps ``d_followed``: the smallest
    distance to the goal of the sensed points of the followed obstacle (its scan hits, and the
    boundary points the robot has touched on earlier steps). ``d_reach`` is the distance to
    the goal of the farthest free point T toward the goal within R (``d(x, goal)`` itself when
    R = 0), or of the visible followed-obstacle points. The robot leaves when
    ``d_reach < d_followed`` and its next motion-to-goal step is free for at least half a step
    and brings it closer to the goal;
    one full loop around the ring means the goal is unreachable.

    ``sensor_range=0`` is the tactile variant: the robot senses only its own contact with the
    safety boundary, moves straight to the goal, and leaves a boundary when it is closer to
    the goal than anywhere before on it and can step toward the goal.
    A range at or just above ``safety`` is degenerate (the sensor then sees only grazing
    points of the obstacle it follows): use 0 or a range clearly larger than ``safety``.

    Parameters
    ----------
    obstacles, start, goal, step, safety, max_steps
        As for ``bug1``.
    sensor_range : float, >= 0, may be inf
    n_rays : int
        Rays per scan.
    jump : float
        Range jump between neighbouring rays that counts as a discontinuity.

    Returns
    -------
    BugResult

    Raises
    ------
    ValueError
        As ``bug1``, and for a negative ``sensor_range``.

    >>> r = tangent_bug([], (0, 0), (1, 1), step=0.5)
    >>> r.status, r.path.shape
    ('reached', (4, 2))
    """
    sensor_range = _sensor_range(sensor_range)
    n_rays = _count(n_rays, "n_rays", 4)
    jump = _positive(jump, "jump")
    geo, start, goal, step, safety, max_steps = _setup(obstacles, start, goal, step, safety,
                                                       max_steps)
    angles = 2 * np.pi * np.arange(n_rays) / n_rays
    blind = np.full(n_rays, np.inf)
    table = _edge_table(geo.obstacles)
    same = None

    def look(x):
        nonlocal same
        if sensor_range == 0 or len(geo.edges) == 0:
            same = None
            return blind
        ranges, hit = _cast(geo.edges, x, angles, sensor_range, with_edges=True)
        same = _neighbour_edges(hit, np.roll(hit, -1), table)
        return ranges

    def closer(x, target):
        """Does a step toward ``target`` bring the robot closer to the goal?"""
        v = target - x
        length = min(step, np.linalg.norm(v))
        ahead = x + v / max(np.linalg.norm(v), 1e-300) * length
        return np.linalg.norm(goal - ahead) < np.linalg.norm(goal - x) - _EPS

    def choose(x, ranges):
        """Motion-to-goal target: (point, heuristic, is_endpoint)."""
        d = np.linalg.norm(goal - x)
        reach = min(sensor_range, d)
        if geo.free_length(x, goal, reach) >= reach - _EPS:
            return goal, d, False
        pts, _ = _endpoints(x, angles, ranges, jump, same)
        if len(pts) == 0:
            return goal, d, False
        h = np.linalg.norm(pts - x, axis=1) + np.linalg.norm(goal - pts, axis=1)
        i = int(np.argmin(h))
        return pts[i], float(h[i]), True

    rec = _Recorder(start)
    following = False
    h_prev, committed = np.inf, None
    ring, s, direction, travelled = None, 0.0, 1, 0.0
    d_sensed, d_touched = np.inf, np.inf
    for n in range(1, max_steps + 1):
        x = rec.x
        if _try_goal(geo, rec, goal, step):
            rec.add(goal, BOUNDARY_FOLLOWING if following else MOTION_TO_GOAL)
            return rec.result("reached", n)
        ranges = look(x)
        if not following:
            if committed is None:
                target, h, is_endpoint = choose(x, ranges)
                if is_endpoint and (h >= h_prev - _EPS or not closer(x, target)):
                    committed = target  # a local minimum: on to the blocking obstacle
                h_prev = h if is_endpoint else np.inf
            if committed is not None:
                target = committed
            if _straight(geo, rec, goal if committed is not None else target, step,
                         MOTION_TO_GOAL):
                ring, s = geo.nearest_ring(rec.x)
                tangent = ring.tangent(s, step / 2)
                aim = target - rec.x
                score = tangent @ aim / max(np.linalg.norm(aim), 1e-300)
                if abs(score) < 0.1:
                    g = goal - rec.x
                    score = tangent @ g / max(np.linalg.norm(g), 1e-300)
                direction = 1 if score >= -1e-12 else -1
                following, travelled = True, 0.0
                d_sensed, d_touched = np.inf, np.inf
            continue
        # boundary following
        d = np.linalg.norm(goal - x)
        sensed = geo.sensed(x, angles, ranges, ring.component)
        if len(sensed):
            d_sensed = min(d_sensed, float(np.linalg.norm(goal - sensed, axis=1).min()))
        d_followed = min(d_sensed, d_touched)
        free = geo.free_length(x, goal, min(sensor_range, d)) if sensor_range > 0 else 0.0
        d_reach = d - free  # the free point T toward the goal
        if len(sensed):  # visible points of the followed obstacle (never below d_sensed)
            d_reach = min(d_reach, float(np.linalg.norm(goal - sensed, axis=1).min()))
        if d_reach < d_followed:
            target, h, is_endpoint = choose(x, ranges)
            if geo.free_length(x, target, step) >= 0.5 * step and closer(x, target):
                following, committed, h_prev = False, None, np.inf
                continue
        d_touched = min(d_touched, d)
        ds = min(step, ring.length - travelled)
        pts, s = ring.walk(s, direction * ds)
        rec.add(pts, BOUNDARY_FOLLOWING)
        travelled += ds
        if travelled >= ring.length - _EPS:
            return rec.result("unreachable", n)
    return rec.result("step limit", max_steps)
