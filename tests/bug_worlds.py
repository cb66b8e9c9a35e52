"""Seeded generators of bug worlds, one family each, for the planner tests.

Each generator takes a ``numpy.random.Generator`` and returns ``(obstacles, start, goal)``
with start and goal at least the safety distance 0.1 (plus a margin) from every obstacle.
"""

import numpy as np
from shapely.geometry import Point, Polygon

from lib import bug

SAFETY = 0.1


def box(x0, y0, x1, y1):
    return np.array([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], dtype=float)


def turn(vertices, degrees, centre=(0.0, 0.0)):
    a = np.radians(degrees)
    rot = np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]])
    return np.asarray(vertices, float) @ rot + np.asarray(centre, float)


def ends_clear(obstacles, *points, margin=1e-6):
    polys = [Polygon(o) for o in obstacles]
    return all(p.distance(Point(q)) >= SAFETY + margin for p in polys for q in points)


def convex_hull(rng):
    """One random convex hull across the line from (0, 0) to (8, 0)."""
    r = rng.uniform(0.5, 2.5)
    k = int(rng.integers(3, 12))
    pts = rng.uniform(-r, r, (k, 2)) + (4.0, rng.uniform(-1, 1))
    hull = Polygon(pts).convex_hull
    return [np.array(hull.exterior.coords)[:-1]], np.array([0.0, 0]), np.array([8.0, 0])


def thin_wall(rng):
    """A thin wall, turned by a random angle, near the middle of the line."""
    length, width = rng.uniform(2, 6), rng.uniform(0.02, 0.1)
    wall = turn(
        box(-length / 2, -width / 2, length / 2, width / 2),
        rng.uniform(0, 180),
        (4.0, rng.uniform(-1, 1)),
    )
    return [wall], np.array([0.0, 0]), np.array([8.0, 0])


def star(rng):
    """A star polygon (k points, inner radius a fraction of the outer)."""
    k = int(rng.integers(4, 9))
    outer = rng.uniform(1.0, 2.0)
    inner = outer * rng.uniform(0.25, 0.7)
    a = np.arange(2 * k) * np.pi / k + rng.uniform(0, 2 * np.pi)
    r = np.where(np.arange(2 * k) % 2 == 0, outer, inner)
    pts = np.column_stack([r * np.cos(a), r * np.sin(a)]) + (4.0, rng.uniform(-0.7, 0.7))
    return [pts], np.array([0.0, 0]), np.array([8.0, 0])


def c_shape(rng):
    """A C or U shape opening in a random direction; the start or the goal may lie inside."""
    w, h = rng.uniform(1.5, 3.0), rng.uniform(1.5, 3.0)
    t = rng.uniform(0.15, 0.5)
    deep = rng.uniform(0.4, 1.0) * (w - t)  # the arms' length: a U when short, a C when long
    a = w - t - deep
    u = np.array(
        [(a, 0), (w, 0), (w, h), (a, h), (a, h - t), (w - t, h - t), (w - t, t), (a, t)], float
    )
    centre = np.array([4.0, rng.uniform(-0.5, 0.5)])
    shape = turn(u - (w / 2, h / 2), rng.uniform(0, 360), centre)
    start, goal = np.array([0.0, 0]), np.array([8.0, 0])
    pocket = Polygon(shape).convex_hull.difference(Polygon(shape))
    if rng.random() < 0.5 and not pocket.is_empty:
        p = pocket.representative_point()
        q = np.array([p.x, p.y])
        if rng.random() < 0.5:
            start = q
        else:
            goal = q
    return [shape], start, goal


def grid(rng):
    """A grid of small boxes, turned, with gaps between them wider than 2 x safety."""
    n, m = int(rng.integers(2, 4)), int(rng.integers(2, 4))
    size = rng.uniform(0.2, 0.6)
    gap = rng.uniform(0.22, 0.6)
    cells = [
        box(i * (size + gap), j * (size + gap), i * (size + gap) + size, j * (size + gap) + size)
        for i in range(n)
        for j in range(m)
    ]
    centre = np.array([n, m]) * (size + gap) / 2
    angle = rng.uniform(0, 90)
    shift = np.array([4.0, rng.uniform(-0.5, 0.5)])
    return [turn(c - centre, angle, shift) for c in cells], np.array([0.0, 0]), np.array([8.0, 0])


def slit(rng):
    """A wall across the line with one slit whose width is within 1 % of 2 x safety (never
    exactly 2 x safety): passable when wider, closed when narrower."""
    width = 2 * SAFETY * (1 + rng.choice([-1, 1]) * rng.uniform(0.001, 0.01))
    y = rng.uniform(-0.6, 0.6)
    depth = rng.uniform(0.1, 0.6)
    top = box(4.0, y + width / 2, 4.0 + depth, 3.0)
    bottom = box(4.0, -3.0, 4.0 + depth, y - width / 2)
    angle = rng.uniform(-30, 30)
    return (
        [turn(o - (4, 0), angle, (4, 0)) for o in (top, bottom)],
        np.array([0.0, 0]),
        np.array([8.0, 0]),
    )


def touching(rng):
    """Two to four boxes that touch or overlap (one obstacle for the robot), sometimes
    closed round the goal."""
    if rng.random() < 0.25:  # four walls round the goal: a closed ring, the goal unreachable
        a = rng.uniform(0.8, 1.5)
        t = rng.uniform(0.1, 0.3)
        overlap = rng.uniform(0, t)
        c = np.array([6.0, 0.0])
        walls = [
            box(-a, -a, a, -a + t),
            box(-a, a - t, a, a),
            box(-a, -a + t - overlap, -a + t, a - t + overlap),
            box(a - t, -a + t - overlap, a, a - t + overlap),
        ]
        return [w + c for w in walls], np.array([0.0, 0]), c
    k = int(rng.integers(2, 5))
    out = [box(0, 0, rng.uniform(0.4, 1.5), rng.uniform(0.4, 1.5))]
    for _ in range(k - 1):
        prev = out[-1]
        x1, y1 = prev[:, 0].max(), prev[:, 1].max()
        w, h = rng.uniform(0.4, 1.5), rng.uniform(0.4, 1.5)
        shift = -rng.uniform(0, 0.3) if rng.random() < 0.5 else 0.0  # overlap or touch
        if rng.random() < 0.5:
            out.append(box(x1 + shift, y1 - h, x1 + shift + w, y1))
        else:
            out.append(box(x1 - w, y1 + shift, x1, y1 + shift + h))
    centre = np.mean(np.vstack(out), axis=0)
    angle = rng.uniform(0, 360)
    shift = np.array([4.0, rng.uniform(-0.5, 0.5)])
    return [turn(o - centre, angle, shift) for o in out], np.array([0.0, 0]), np.array([8.0, 0])


def near(rng):
    """A random convex obstacle with the start or the goal just outside the safety band."""
    obstacles, start, goal = convex_hull(rng)
    poly = Polygon(obstacles[0])
    ring = poly.exterior
    p = ring.interpolate(rng.uniform(0, ring.length))
    gap = SAFETY + rng.uniform(1e-6, 1e-2)
    grown = poly.buffer(gap, quad_segs=64).exterior
    q = grown.interpolate(grown.project(p))
    point = np.array([q.x, q.y])
    if rng.random() < 0.5:
        start = point
    else:
        goal = point
    return obstacles, start, goal


FAMILIES = {
    f.__name__: f for f in (convex_hull, thin_wall, star, c_shape, grid, slit, touching, near)
}


def world(family, seed):
    """The world of ``family`` for ``seed`` (redrawn until start and goal are clear)."""
    rng = np.random.default_rng([sum(map(ord, family)), seed])
    for _ in range(100):
        obstacles, start, goal = FAMILIES[family](rng)
        if ends_clear(obstacles, start, goal) and np.linalg.norm(goal - start) > 1.0:
            return obstacles, start, goal
    raise RuntimeError(f"no clear start and goal for {family} {seed}")


def elongated_convex(seed):
    """``bug.elongated_convex_world(seed)`` as (obstacles, start, goal)."""
    w = bug.elongated_convex_world(seed)
    return list(w.obstacles), w.start, w.goal
