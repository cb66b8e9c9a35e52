"""Tangent Bug (Choset et al. 2005, §2.2; Kamon, Rivlin and Rimon 1998) on the grown obstacles.

The robot plans in the configuration space: a point outside the obstacles grown by ``safety``.
Its range function is that of the grown polygons, and its endpoints O_i are where that range
function jumps (``Geometry.endpoints``): tangent vertices of the lines of sight, and the points
where the range reaches R. Everything the robot decides on is computed from the polygons, not
sampled by rays.
"""

import math
from enum import StrEnum

import numpy as np

from lib.bug.geometry import EPS, nearest_on_polyline, setup
from lib.bug.planners import direction_rule, goal_in_reach
from lib.bug.result import (
    BLOCKED,
    BOUNDARY_FOLLOWING,
    LEAVE_CONDITION,
    LOCAL_MINIMUM,
    MOTION_TO_GOAL,
    Phase,
    Recorder,
    Status,
)
from lib.bug.sensor import ray_hits

H_TOL = 1e-8
"""The heuristic counts as increasing when it grows by more than this (world units): the
rounding of the geometry, far below any step."""


class Aim(StrEnum):
    """What one step of motion to goal heads for."""

    GOAL = "goal"
    """The goal itself: the segment toward it is free within R."""
    ENDPOINT = "endpoint"
    """The endpoint O_i with the smallest heuristic."""
    NOTHING = "nothing in view"
    """No endpoint in view: straight toward the goal until the boundary stops it."""


BATCH = 16
"""Candidates checked for clear sight at a time, nearest (by the ordering at hand) first."""


def _norm(v):
    """``np.linalg.norm`` of a float vector, the same number (the square root of
    ``v.dot(v)``) without its dispatch: a run takes thousands."""
    return math.sqrt(v.dot(v))


def _row_norms(p):
    """``np.linalg.norm(p, axis=1)`` of a float (k, 2) array, the same numbers (the root of
    the sum of the two squares), column by column."""
    p0, p1 = p[:, 0], p[:, 1]
    return np.sqrt(p0 * p0 + p1 * p1)


class _Robot:
    """The state of one Tangent Bug run; ``tangent_bug`` drives it step by step.

    ``phase`` is a ``Phase``: ``TOWARD_GOAL`` (motion to goal), ``APPROACH`` (a local minimum
    away from the boundary: boundary following heads for the endpoint it was steering to),
    ``FOLLOWING`` (on the ring) or ``LEAVING`` (after the leaving rule, toward the point that
    met it); ``phase.mode`` is the mode of the segments it adds.
    """

    def __init__(self, run, sensor_range):
        self.geo, self.goal, self.step, self.R = run.geometry, run.goal, run.step, sensor_range
        self.rec = Recorder(run.start)
        self.phase = Phase.TOWARD_GOAL
        self.h_prev = np.inf
        self.target, self.target_ring = None, -1
        self.side = 0  # the side of the goal line where the endpoints of target_ring are taken
        self.ring_index, self.s, self.way, self.travelled = -1, 0.0, 1, 0.0
        n = len(self.geo.rings)
        self.followed = np.full(n, np.inf)  # d_followed of each ring, kept over the run
        self.left_at = np.full(n, np.inf)  # distance to the goal where it last left each ring
        self.leave_point, self.leave_level = None, np.inf
        self.step_from = run.start

    def dist(self, p):
        return math.hypot(self.goal[0] - p[0], self.goal[1] - p[1])

    # ------------------------------------------------------------------ sensing
    def goal_free(self, x):
        """Is the segment toward the goal free as far as the sensor sees, min(R, d)?"""
        d = self.dist(x)
        reach = min(self.R, d)
        return reach > 0 and self.geo.free_length(x, self.goal, reach) >= reach - EPS

    def best_endpoint(self, x):
        """The endpoint O_i in clear sight with the smallest heuristic d(x, O) + d(O, goal),
        leaving out the points of a ring already left that are farther from the goal than
        where the robot left it: (O, h, ring), or (None, inf, -1)."""
        pts, rings = self.geo.endpoints(x, self.R)
        if len(pts) == 0:
            return None, np.inf, -1
        to_goal = _row_norms(self.goal - pts)
        h = _row_norms(pts - x) + to_goal
        allowed = to_goal <= self.left_at[rings] + EPS
        if self.side and self.target_ring >= 0:  # keep to the side chosen on this ring
            allowed &= ~((rings == self.target_ring) & (self.sides(x, pts) == -self.side))
        order = np.flatnonzero(allowed)[np.argsort(h[allowed], kind="stable")]
        for lo in range(0, len(order), BATCH):
            chunk = order[lo : lo + BATCH]
            seen = chunk[self.geo.visible(x, pts[chunk])]
            if len(seen):
                k = seen[0]  # the chunk is sorted by h: its first clear candidate
                return pts[k], float(h[k]), int(rings[k])
        return None, np.inf, -1

    def sides(self, x, pts):
        """+1 for the points left of the line from x toward the goal, -1 right, 0 on it."""
        g, p = self.goal - x, np.reshape(pts, (-1, 2)) - x
        cross = g[0] * p[:, 1] - g[1] * p[:, 0]
        return np.where(np.abs(cross) <= 1e-12, 0, np.sign(cross)).astype(int)

    def aim(self, x, target, ring):
        """Head for the endpoint ``target`` on ``ring``; a new ring fixes the side of the
        goal line the robot goes round it by."""
        if ring != self.target_ring or self.target is None:
            self.side = int(self.sides(x, target)[0])
        self.target, self.target_ring = target, ring

    def followed_in_sight(self, x, level):
        """The point of the followed ring in clear sight within R that is nearest the goal,
        if it is nearer than ``level``: (point, distance to the goal), else (None, inf).

        On each edge the nearest point to the goal within the range is a candidate; where it
        is hidden, the visible part of that edge ends where a grazing ray from x lands on it,
        so those landing points are candidates too. The smallest distance over the part of the
        ring in sight is at one of them."""
        geo, goal = self.geo, self.goal
        if self.R == 0:
            return None, np.inf
        mine = geo.ring_slices[self.ring_index]  # the followed ring's edges
        a, e = geo.edge_start[mine], geo.edge_offset[mine]
        e0, e1 = e[:, 0], e[:, 1]
        qa = e0 * e0 + e1 * e1  # |e|^2, the dot products by columns
        lo, hi = np.zeros(len(a)), np.ones(len(a))
        if np.isfinite(self.R):  # the part of each edge within the range
            w0, w1 = a[:, 0] - x[0], a[:, 1] - x[1]  # w = a - x
            qb = 2 * (w0 * e0 + w1 * e1)
            qc = (w0 * w0 + w1 * w1) - self.R**2
            disc = qb * qb - 4 * qa * qc
            root = np.sqrt(np.maximum(disc, 0.0))
            lo = np.maximum(lo, (-qb - root) / (2 * qa))
            hi = np.minimum(hi, (-qb + root) / (2 * qa))
            hi = np.where(disc >= 0, hi, -1.0)
        keep = lo <= hi
        t = np.clip(((goal[0] - a[:, 0]) * e0 + (goal[1] - a[:, 1]) * e1) / qa, lo, hi)
        cand = (a + t[:, None] * e)[keep]
        found, d_found = self._nearest_visible(x, cand, level)
        if found is not None:
            return found, d_found
        # hidden candidates: add where the rays grazing the tangent vertices land on the ring
        pts, rings = geo.endpoints(x, np.inf)
        if len(pts) == 0:
            return None, np.inf
        landing = self._landings(x, pts)
        on_ring = landing[geo.edge_ring[landing[:, 2].astype(int)] == self.ring_index]
        within = _row_norms(on_ring[:, :2] - x) <= self.R
        return self._nearest_visible(x, on_ring[within, :2], level)

    def _landings(self, x, pts):
        """Where rays from x through the points ``pts`` land after passing them: (k, 3) rows
        of landing point and the ring edge met."""
        d = pts - x
        u = d / _row_norms(d)[:, None]
        beyond = pts + 1e-7 * u
        ranges, which = ray_hits(self.geo.ring_edges, beyond, u)
        hit = which >= 0
        return np.column_stack([beyond[hit] + ranges[hit, None] * u[hit], which[hit]])

    def _nearest_visible(self, x, cand, level):
        if len(cand) == 0:
            return None, np.inf
        d = _row_norms(self.goal - cand)
        order = np.flatnonzero((d < level - EPS) & (_row_norms(cand - x) > EPS))
        order = order[np.argsort(d[order], kind="stable")]
        for lo in range(0, len(order), BATCH):
            chunk = order[lo : lo + BATCH]
            seen = chunk[self.geo.visible(x, cand[chunk])]
            seen = seen[~self.grazing(x, cand[seen])] if len(seen) else seen
            if len(seen):
                return cand[seen[0]], float(d[seen[0]])
        return None, np.inf

    def grazing(self, x, pts):
        """For each point: does the segment from x to it run along the grown boundary (its
        midpoint on a ring)? Such a point lies beyond the near end of a grazed edge, where
        the range function has already met the obstacle: it is not in sight."""
        return self.geo.boundary_distance(0.5 * (np.reshape(pts, (-1, 2)) + x)) <= 1e-9

    def free_point(self, x):
        """T: the end of the free part of the segment toward the goal within the sensor's
        reach (R, or one step for the tactile robot, R = 0), or None when the goal direction
        enters an obstacle at once."""
        d = self.dist(x)
        reach = min(self.R if self.R > 0 else self.step, d)
        free = self.geo.free_length(x, self.goal, reach)
        if free <= EPS:
            return None
        return x + (self.goal - x) / d * free

    # ------------------------------------------------------------------ motion to goal
    def choose(self, x, remaining):
        """What motion to goal heads for from ``x``: (kind, target, h, ring, a) with kind an
        ``Aim``: ``GOAL`` (free within R; ``a`` the distance to go this step, stopping where an
        obstacle comes into range on that segment), ``ENDPOINT`` (the best O_i) or ``NOTHING``
        (no endpoint in view: straight toward the goal)."""
        d = self.dist(x)
        if self.goal_free(x):
            if not np.isfinite(self.R):
                return Aim.GOAL, self.goal, d, -1, min(remaining, d)
            ahead = min(d, self.R + remaining)
            clear = self.geo.free_length(x, self.goal, ahead)
            a = min(remaining, d) if clear >= ahead - EPS else max(clear - self.R, 0.0)
            if a > 1e-12:
                return Aim.GOAL, self.goal, d, -1, a
        if self.R > 0:
            target, h, ring = self.best_endpoint(x)
            if target is not None:
                return Aim.ENDPOINT, target, h, ring, 0.0
        return Aim.NOTHING, self.goal, d, -1, 0.0

    def motion_to_goal(self):
        """One step: toward the goal while it is free within R, else toward the endpoint with
        the smallest heuristic, while the heuristic decreases from step to step. An endpoint
        reached with step to spare is passed and the robot goes on from it, so a corner is
        rounded along the grown boundary within one step of length ``step``."""
        remaining = self.step
        kind, target, h, ring, a = self.choose(self.rec.x, remaining)
        if h >= self.h_prev - H_TOL:
            if self.target is None and kind == Aim.ENDPOINT:  # it was heading for the goal
                self.aim(self.rec.x, target, ring)
            self.local_minimum()
            return
        self.h_prev = h
        self.step_from = self.rec.x
        for _ in range(len(self.geo.ring_edges) + 2):
            x = self.rec.x
            d = self.dist(x)
            if kind == Aim.GOAL:
                self.rec.add(x + (self.goal - x) / d * a, MOTION_TO_GOAL)
                self.target, self.target_ring = None, -1
                return
            if kind == Aim.NOTHING:
                a = min(remaining, d)
                free = self.geo.free_length(x, self.goal, a)
                self.rec.add(x + (self.goal - x) / d * free, MOTION_TO_GOAL)
                self.target, self.target_ring = None, -1
                if free < a - EPS:
                    self.start_following(BLOCKED, None, self.goal - x)
                return
            gap = _norm(target - x)
            a = min(remaining, gap)
            self.aim(x, target, ring)
            self.rec.add(x + (target - x) * (a / gap), self.phase.mode)
            remaining -= a
            if remaining <= EPS or a < gap - EPS:
                return
            x = self.rec.x
            d = self.dist(x)
            if d <= remaining and self.geo.free_length(x, self.goal, d) >= d - EPS:
                return  # the goal is within the rest of the step: the next step takes it
            kind, target, h, ring, a = self.choose(x, remaining)
            if h >= self.h_prev - H_TOL:
                return  # no better than at the step's start: the next step decides

    def local_minimum(self):
        """The heuristic would not decrease: boundary following begins, in the direction of
        the robot's last move. On the boundary it starts here; away from it the robot first
        heads for the endpoint it was steering to, or, when it was heading for the goal, for
        the best endpoint now in view (Choset's boundary following moves toward the endpoint
        on the chosen side; with none in view, toward the goal), and follows from where it
        meets the boundary."""
        x = self.rec.x
        self.rec.switch(LOCAL_MINIMUM)
        # the heading: the net move of the last step (within it the robot may have stepped
        # back and forth between two ring vertices), else its last segment
        heading = x - self.step_from
        if _norm(heading) <= EPS:
            heading = x - self.rec.points[-2] if len(self.rec.points) > 1 else self.goal - x
        if self.rings_near(x):
            self.start_following(LOCAL_MINIMUM, None, heading)
            return
        if self.target is None or _norm(self.target - x) <= EPS:
            self.target, self.target_ring = None, -1
        self.phase = Phase.APPROACH

    def rings_near(self, x):
        return bool(self.geo.rings) and self.geo.nearest_ring(x)[2] <= 1e-7

    def approach(self):
        """One step of boundary following toward the endpoint (or, without one, toward the
        goal) until the boundary is reached, where the walk along the ring begins."""
        x = self.rec.x
        target = self.goal if self.target is None else self.target
        gap = _norm(target - x)
        a = min(self.step, gap)
        free = self.geo.free_length(x, target, a)
        self.rec.add(x + (target - x) / gap * free, BOUNDARY_FOLLOWING)
        if free < a - EPS or (self.target is not None and free >= gap - EPS):
            ring = self.target_ring if free >= gap - EPS else None
            self.start_following(None, ring, target - x)

    # ------------------------------------------------------------------ boundary following
    def start_following(self, cause, ring, heading):
        if cause is not None:
            self.rec.switch(cause)
        x = self.rec.x
        if ring is None or ring < 0:
            ring, s, _ = self.geo.nearest_ring(x)
        else:
            s, _ = self.geo.rings[ring].project(x)
        self.ring_index, self.s = ring, s
        self.way = direction_rule(self.geo.rings[ring], s, heading)
        self.phase, self.travelled = Phase.FOLLOWING, 0.0
        self.followed[ring] = min(self.followed[ring], self.dist(x))

    def boundary_following(self):
        """One step along the ring, after checking the leaving rule; returns False when the
        robot has gone once round the ring without leaving (the goal is unreachable)."""
        x = self.rec.x
        level = self.followed[self.ring_index]  # d_followed before this step's sensing
        seen, d_seen = self.followed_in_sight(x, level)
        T = self.free_point(x)
        d_T = self.dist(T) if T is not None else np.inf
        self.followed[self.ring_index] = min(level, d_seen, self.dist(x))
        if min(d_seen, d_T) < level - EPS:
            self.rec.switch(LEAVE_CONDITION)
            self.leave_point = T if d_T <= d_seen else seen
            self.leave_level = level
            self.phase = Phase.LEAVING
            self.leave()
            return True
        ring = self.geo.rings[self.ring_index]
        ds = min(self.step, ring.length - self.travelled)
        pts, s_end = ring.walk(self.s, self.way * ds)
        pts, cut = self.stop_nearest(x, pts)
        if cut is not None:
            ds, s_end = cut, float(np.mod(self.s + self.way * cut, ring.length))
        self.s = s_end
        self.rec.add(pts, BOUNDARY_FOLLOWING)
        self.travelled += ds
        self.followed[self.ring_index] = min(self.followed[self.ring_index], self.dist(self.rec.x))
        return self.travelled < ring.length - EPS

    def stop_nearest(self, x, pts):
        """Cut a boundary step where it passes nearest the goal, when that point lies inside
        the step and is nearer the goal than any point of the ring followed so far: the goal
        and the leaving rule are then checked there, not only at the step's ends (a goal
        just outside a rounded corner is passed mid-step). Returns the points to walk and
        the arc walked, or ``(pts, None)`` for the whole step."""
        poly = np.concatenate((x[None], pts))  # x (2,), pts (k, 2)
        q, best, arc = nearest_on_polyline(poly, self.goal)
        end = self.dist(poly[-1])
        if best >= end - EPS or best >= self.followed[self.ring_index] - EPS or arc <= EPS:
            return pts, None
        passed = np.cumsum(_row_norms(np.diff(poly, axis=0)))
        return np.concatenate((poly[1:][passed < arc - EPS], q[None])), arc

    def leave(self):
        """One step toward the point that met the leaving rule, until the robot is nearer
        the goal than d_followed was; motion to goal resumes there."""
        x = self.rec.x
        gap = _norm(self.leave_point - x)
        a = min(self.step, gap)
        if gap > EPS:
            free = self.geo.free_length(x, self.leave_point, a)
            self.rec.add(x + (self.leave_point - x) / gap * free, MOTION_TO_GOAL)
        if self.dist(self.rec.x) < self.leave_level - EPS or a >= gap - EPS:
            self.left_at[self.ring_index] = min(
                self.left_at[self.ring_index], self.dist(self.rec.x)
            )
            self.phase, self.h_prev = Phase.TOWARD_GOAL, np.inf
            self.target, self.target_ring = None, -1


def tangent_bug(
    obstacles, start, goal, *, step=0.05, sensor_range=np.inf, safety=0.1, max_steps=20000
):
    """Tangent Bug (Choset et al. 2005, §2.2) with a range sensor of range R (eqs 3.1-3.2),
    on the obstacles grown by ``safety``.

    *Motion to goal.* If the segment toward the goal is free up to ``min(R, d(x, goal))`` the
    robot steps toward the goal (with a finite R it stops where an obstacle comes into range
    on that segment). Otherwise it steps toward the endpoint O_i (``Geometry.endpoints``:
    where the range function of the grown polygons jumps) with the smallest heuristic
    ``d(x, O_i) + d(O_i, goal)``, as long as that heuristic decreases; an endpoint reached
    with step to spare is passed and the robot goes on from it, so a corner is rounded along
    the grown boundary in steps of ``step``. When the heuristic would increase (cause ``"local
    minimum"``), or when no endpoint is in view and a straight step toward the goal meets
    the grown boundary (cause ``"blocked"``), boundary following begins, in the direction of
    ``direction_rule`` (the way closer to the robot's heading).

    *Boundary following* walks the ring ``step`` by ``step``. ``d_followed`` is the smallest
    distance to the goal of the points of the followed ring seen so far (kept for each ring
    over the whole run); ``d_reach`` that of the points of it in clear sight now within R,
    and of T, the end of the free part of the segment toward the goal within R. When
    ``d_reach < d_followed`` (as it stood before this step) the robot leaves (cause ``"leave
    condition"``): it moves toward the point that met the rule until it is nearer the goal
    than ``d_followed`` and resumes motion to goal. An endpoint on a ring already left is
    never a target if it is farther from the goal than where the robot left that ring, so the
    robot does not return to follow an obstacle farther from the goal than where it left it.
    Once round a ring without leaving: the goal is unreachable.

    With ``sensor_range=0`` (tactile) the robot sees no endpoint: it moves straight to the
    goal, follows what it meets and leaves where it is nearer the goal than anywhere before
    on that ring and the next step toward the goal is free (T is found within one step).
    A range shorter than ``step`` (1e-300, 1e-9, ...) runs as ``sensor_range=0``: the tactile
    robot already senses one step ahead, and a range below the geometry's rounding could
    not be honoured.

    Work: each step costs one pass over the grown boundary's V vertices (vectorised) and a
    few shapely segment tests; at most ``max_steps`` steps, and ``setup`` refuses a budget
    ``max_steps * V`` beyond ``WORK_LIMIT``.

    Where the discrete robot departs from the continuous definition:

    - the heuristic is compared from one step's start to the next (it must decrease by more
      than ``H_TOL``), and within a step an endpoint reached with step to spare is passed
      only while the heuristic stays below its value at the step's start; on the polygonal
      grown boundary a local minimum is so found within about one step of where the
      continuous robot would find it;
    - ``d_followed`` is kept for each ring over the whole run, not reset when following
      begins again, and the rule "never again follow this obstacle farther from the goal
      than where it was left" is enforced by leaving such endpoints out of the heuristic;
    - with a finite R, motion toward the goal stops where an obstacle comes into range on
      that segment, so the heuristic changes continuously there;
    - with R = 0 the robot finds T within one step (it senses whether its next step toward
      the goal is free).

    - once the robot heads for an endpoint of a ring, it keeps to that side of the line
      toward the goal: endpoints of the same ring on the other side of that line are left
      out of the heuristic until it heads for the goal or another ring again. Choset's
      heuristic measures d(O, goal) in a straight line through the obstacle; near the end
      of a thin wall the two tangents from x are equally long and the one across the goal
      line is nearer the goal in that straight line, so the continuous rule turns the robot
      back (the wall 8 long turned 60 deg in the tests: 2.33 times the shortest path before
      this rule, within 2 % with it);
    - a boundary step is cut where it passes nearest the goal when that point is inside the
      step and nearer than any point of the ring followed so far, so the goal and the
      leaving rule are checked there and not only at the step's ends;
    - a range below ``step`` runs as ``sensor_range=0`` (see above);
    - a point of the followed ring counts as seen (for d_reach) only if the segment to it
      does not run along the grown boundary (a ray grazing an edge meets the obstacle at
      the edge's near end, as eq. 3.1 gives it for the endpoints: no departure);
    - leaving takes steps of its own: when d_reach < d_followed the robot steps straight
      for the point that met the rule until it is nearer the goal than d_followed was, then
      resumes motion to goal.

    Where the heuristic's first choice is the longer way round an obstacle the robot goes
    that way: Choset's rule, not the shortest path.

    Parameters
    ----------
    obstacles, start, goal, step, safety, max_steps
        As for ``bug1``.
    sensor_range : float, >= 0, may be inf

    Returns
    -------
    BugResult

    Raises
    ------
    ValueError, TypeError
        As ``bug1``, and for a negative ``sensor_range``.

    >>> r = tangent_bug([], (0, 0), (1, 1), step=0.1)
    >>> str(r.status), r.path.shape
    ('reached', (16, 2))
    """
    run = setup(obstacles, start, goal, step, safety, max_steps, sensor_range=sensor_range)
    sensor_range = run.sensor_range  # in the run's units, as every length of the run
    if sensor_range < run.step:  # a range within one step adds nothing to the tactile robot
        sensor_range = 0.0
    robot = _Robot(run, sensor_range)
    rec, geo = robot.rec, run.geometry
    for n in range(1, run.max_steps + 1):
        if goal_in_reach(geo, rec.x, run.goal, run.step):
            rec.arrive(run.goal, robot.phase.mode)
            return rec.result(Status.REACHED, n, run)
        if robot.phase == Phase.TOWARD_GOAL:
            robot.motion_to_goal()
        elif robot.phase == Phase.APPROACH:
            robot.approach()
        elif robot.phase == Phase.LEAVING:
            robot.leave()
        elif not robot.boundary_following():
            return rec.result(Status.UNREACHABLE, n, run)
    return rec.result(Status.STEP_LIMIT, run.max_steps, run)
