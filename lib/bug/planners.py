"""Bug1 and Bug2 (Choset et al. 2005, §2.1), and what every planner shares.

Every planner moves the same robot: a point that keeps ``safety`` from the obstacles and moves
in steps of length ``step``.

- *motion to goal*: a straight step toward a target. A step toward the goal that would enter
  the grown obstacles stops where it meets their boundary (exact segment intersection), and
  boundary following starts there (cause ``"blocked"``).
- *boundary following*: the robot walks ``step`` of arc length along the boundary ring of the
  grown obstacles, passing through the ring's vertices, so the path lies on the ring. Its
  direction is chosen by one rule for every planner, ``direction_rule``: the way closer to
  the heading the robot arrived with.

So no path segment comes closer to an obstacle than ``safety`` minus the buffer's chord error
``clearance_tolerance(safety)`` (6.8e-4 safety). The goal counts as reached when it is within
``step`` and the segment to it is free; the goal is then the last path point. Every loop is
bounded by ``max_steps`` iterations, and ``setup`` refuses a budget that could not be honoured
(a ``step`` longer than ``safety``, a straight distance beyond ``max_steps`` steps). Bug1 and
Bug2 sense only contact (a tactile robot): a leave point counts when the robot can move
toward the goal from it at all (however little, before another obstacle stops it).
"""

import numpy as np
import shapely
from shapely.geometry import LineString, Point

from lib.bug.checks import fast_number, fast_point, fast_positive, instance
from lib.bug.geometry import EPS, Geometry, Ring, setup
from lib.bug.result import (
    BLOCKED,
    BOUNDARY_FOLLOWING,
    LEAVE_CONDITION,
    LOOP_CLOSED,
    MOTION_TO_GOAL,
    Phase,
    Recorder,
    Status,
)


def _norm(v):
    """``np.linalg.norm`` of a float vector, the same number (the square root of
    ``v.dot(v)``) without its dispatch: a run takes thousands."""
    return float(np.sqrt(v.dot(v)))


def goal_in_reach(geo, x, goal, step):
    """Is the goal within ``step`` of ``x`` with the way to it free (the robot steps onto
    it)?"""
    geo = instance(geo, Geometry, "geo")
    x, goal = fast_point(x, "x"), fast_point(goal, "goal")
    step = fast_positive(step, "step")
    d = _norm(goal - x)
    return d <= step and geo.free_length(x, goal, d) >= d - EPS


def can_move_toward(geo, x, target, step):
    """Can the robot move from ``x`` toward ``target`` at all (a free first piece of the
    next step, however short)?"""
    geo = instance(geo, Geometry, "geo")
    x, target = fast_point(x, "x"), fast_point(target, "target")
    step = fast_positive(step, "step")
    d = _norm(target - x)
    return d > EPS and geo.free_length(x, target, min(step, d)) > EPS


def direction_rule(ring, s, heading):
    """The one boundary-following direction rule of every planner: go the way along the ring
    that is closer to the robot's heading when it arrived (+1 keeps the obstacle on the left;
    a head-on arrival, within 1e-9, also takes +1)."""
    ring = instance(ring, Ring, "ring")
    s, heading = fast_number(s, "s"), fast_point(heading, "heading")
    tangent = ring.tangent(s, min(1e-3 * ring.length, 1e-4))
    size = float(np.hypot(*heading))
    score = tangent @ heading / size if size > 0 else 0.0
    return 1 if score >= -1e-9 else -1


def straight_step(geo, rec, target, step, mode):
    """One straight step of at most ``step`` toward ``target``, stopped where it meets the
    grown boundary; returns True when the boundary stopped it."""
    geo, rec = instance(geo, Geometry, "geo"), instance(rec, Recorder, "rec")
    target, step = fast_point(target, "target"), fast_positive(step, "step")
    x = rec.x
    v = target - x
    dist = _norm(v)
    length = min(step, dist)
    free = geo.free_length(x, target, length)
    rec.add(x + v / dist * free, mode)
    return free < length - EPS


# --------------------------------------------------------------------------- Bug1 and Bug2


def bug1(obstacles, start, goal, *, step=0.05, safety=0.1, max_steps=20000):
    """Bug1 (Choset et al. 2005, §2.1): go once around each obstacle met, leave at its point
    closest to the goal.

    Motion to goal is a straight line to the goal. On meeting the inflated boundary the robot
    follows it (in the direction of ``direction_rule``) for one full loop back to the hit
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
        Iteration cap; the result's status is ``"step limit"`` when it is hit. ``setup``
        refuses a cap the straight distance already exceeds, or whose work (``max_steps``
        times the grown vertices) passes ``WORK_LIMIT``.

    Work: each hit point is nearer the goal than the leave point before it, so no grown ring
    is met twice, and a run takes at most ``d(start, goal) / step + sum(1.5 L_i / step + 3)``
    steps over the rings met (``L_i`` their lengths), each costing one pass over the V grown
    vertices.

    Returns
    -------
    BugResult

    Raises
    ------
    ValueError
        For malformed obstacles, a start or goal closer than ``safety`` to an obstacle, a
        non-positive step or safety, naming the argument.

    >>> r = bug1([], (0, 0), (1, 0), step=0.1, safety=0.3)
    >>> str(r.status), r.path[-1].tolist(), round(r.length, 12)
    ('reached', [1.0, 0.0], 1.0)
    """
    run = setup(obstacles, start, goal, step, safety, max_steps)
    geo, goal, step = run.geometry, run.goal, run.step
    rec = Recorder(run.start)
    phase, ring, s, travelled, remaining, direction = Phase.TOWARD_GOAL, None, 0.0, 0.0, 0.0, 1
    for n in range(1, run.max_steps + 1):
        if goal_in_reach(geo, rec.x, goal, step):
            rec.arrive(goal, phase.mode)
            return rec.result(Status.REACHED, n, run)
        if phase == Phase.TOWARD_GOAL:
            if straight_step(geo, rec, goal, step, phase.mode):
                i, s, _ = geo.nearest_ring(rec.x)
                ring = geo.rings[i]
                s_hit, travelled, phase = s, 0.0, Phase.LOOP
                way = direction_rule(ring, s, goal - rec.x)
                rec.switch(BLOCKED)
            continue
        if phase == Phase.LOOP:
            ds = min(step, ring.length - travelled)
            pts, s = ring.walk(s, way * ds)
            rec.add(pts, BOUNDARY_FOLLOWING)
            travelled += ds
            if travelled >= ring.length - EPS:
                s = s_hit
                s_best, _ = ring.project(goal)
                forward = np.mod(s_best - s_hit, ring.length)
                direction = 1 if forward <= ring.length / 2 else -1
                remaining = forward if direction == 1 else ring.length - forward
                phase = Phase.RETURN
            continue
        # Phase.RETURN: the shorter way back to the point closest to the goal
        if remaining > EPS:
            ds = min(step, remaining)
            pts, s = ring.walk(s, direction * ds)
            rec.add(pts, BOUNDARY_FOLLOWING)
            remaining -= ds
            continue
        if not can_move_toward(geo, rec.x, goal, step):
            return rec.result(Status.UNREACHABLE, n, run)
        rec.switch(LOOP_CLOSED)
        phase = Phase.TOWARD_GOAL
    return rec.result(Status.STEP_LIMIT, run.max_steps, run)


def bug2(obstacles, start, goal, *, step=0.05, safety=0.1, max_steps=20000):
    """Bug2 (Choset et al. 2005, §2.1): follow obstacles until the m-line is met again closer
    to the goal.

    The m-line is the segment from start to goal. Motion to goal runs along it. On meeting the
    grown boundary at a hit point H the robot follows it (``direction_rule``) until it
    crosses the m-line at a point closer to the goal than H from which a step toward the goal
    is free, and leaves there. Coming back to H means the goal is unreachable.

    Parameters and result as for ``bug1``. Work: a ring is left only on the m-line nearer the
    goal than its hit point, so it is walked at most ``c_i / 2`` times (``c_i`` the m-line's
    crossings of ring i), and a run takes at most ``d(start, goal) / step + sum(c_i L_i /
    (2 step) + 2)`` steps.

    >>> r = bug2([[(0.4, -0.5), (0.6, -0.5), (0.6, 0.5), (0.4, 0.5)]], (0, 0), (1, 0))
    >>> str(r.status), bool(r.length > 1.0)
    ('reached', True)
    """
    run = setup(obstacles, start, goal, step, safety, max_steps)
    geo, goal, step = run.geometry, run.goal, run.step
    mline = LineString([run.start, goal])
    rec = Recorder(run.start)
    following, ring, s, travelled, d_hit = False, None, 0.0, 0.0, np.inf
    for n in range(1, run.max_steps + 1):
        if goal_in_reach(geo, rec.x, goal, step):
            rec.arrive(goal, BOUNDARY_FOLLOWING if following else MOTION_TO_GOAL)
            return rec.result(Status.REACHED, n, run)
        if not following:
            if straight_step(geo, rec, goal, step, MOTION_TO_GOAL):
                i, s, _ = geo.nearest_ring(rec.x)
                ring = geo.rings[i]
                following, travelled = True, 0.0
                d_hit = _norm(goal - rec.x)
                way = direction_rule(ring, s, goal - rec.x)
                rec.switch(BLOCKED)
            continue
        ds = min(step, ring.length - travelled)
        x = rec.x
        pts, s_new = ring.walk(s, way * ds)
        walked = LineString(np.vstack([x, pts]))
        leave = None
        crossing = walked.intersection(mline)
        if not crossing.is_empty:
            cands = shapely.get_coordinates(crossing)
            order = np.argsort([walked.project(Point(c)) for c in cands])
            for c in cands[order]:
                dc = _norm(goal - c)
                if dc < d_hit - EPS and can_move_toward(geo, c, goal, step):
                    leave = c
                    break
        if leave is None:
            rec.add(pts, BOUNDARY_FOLLOWING)
            s, travelled = s_new, travelled + ds
            if travelled >= ring.length - EPS:
                return rec.result(Status.UNREACHABLE, n, run)
            continue
        upto = walked.project(Point(leave))
        keep = [p for p in pts if walked.project(Point(p)) < upto - EPS]
        rec.add(np.vstack(keep + [leave]) if keep else leave, BOUNDARY_FOLLOWING)
        rec.switch(LEAVE_CONDITION)
        following = False
    return rec.result(Status.STEP_LIMIT, run.max_steps, run)
