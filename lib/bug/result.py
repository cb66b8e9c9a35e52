"""What a planner did: the path, the mode of each segment, and each mode switch with its cause."""

from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from lib._checks import count, frozen
from lib.bug.checks import fast_point, instance, point, points
from lib.bug.geometry import EPS, Setup


class Mode(StrEnum):
    """The two modes of every Bug planner: what each path segment does."""

    MOTION_TO_GOAL = "motion-to-goal"
    BOUNDARY_FOLLOWING = "boundary-following"


class Cause(StrEnum):
    """Why a planner switched mode."""

    LOCAL_MINIMUM = "local minimum"
    """Tangent Bug: the heuristic d(x, O_i) + d(O_i, goal) stopped decreasing."""
    BLOCKED = "blocked"
    """A straight step toward the goal met the safety boundary (Bug1, Bug2; Tangent Bug with
    no endpoint in view)."""
    LEAVE_CONDITION = "leave condition"
    """Tangent Bug: d_reach < d_followed; Bug2: back on the m-line, closer to the goal than
    the hit point."""
    LOOP_CLOSED = "loop closed"
    """Bug1: once round the obstacle and back to its point closest to the goal."""


class Status(StrEnum):
    """How a run (or the shortest-path search) ended."""

    REACHED = "reached"
    UNREACHABLE = "unreachable"
    STEP_LIMIT = "step limit"
    """The run used ``max_steps`` steps without reaching the goal or proving it
    unreachable (never the shortest path's answer)."""


class Phase(StrEnum):
    """What a planner is doing within its mode (the states of its loop); ``mode`` is the
    mode of the path segments it adds. One phase, one name: Tangent Bug's motion to goal is
    ``TOWARD_GOAL``, its walk along a ring ``FOLLOWING``."""

    TOWARD_GOAL = "toward goal"
    """Straight toward the goal (Bug1, Bug2) or toward the best endpoint (Tangent Bug)."""
    LEAVING = "leaving"
    """Tangent Bug: toward the point that met the leaving rule."""
    APPROACH = "approach"
    """Tangent Bug: a local minimum away from the boundary; toward the endpoint it was
    steering to, until the boundary is met."""
    FOLLOWING = "following"
    """Along a grown ring (Tangent Bug, Bug2)."""
    LOOP = "loop"
    """Bug1: once round the ring from the hit point."""
    RETURN = "return"
    """Bug1: the shorter way back to the ring point closest to the goal."""

    @property
    def mode(self):
        """The ``Mode`` of the path segments added in this phase."""
        toward = (Phase.TOWARD_GOAL, Phase.LEAVING)
        return Mode.MOTION_TO_GOAL if self in toward else Mode.BOUNDARY_FOLLOWING


# the members under their own names, as chapter 5 and the panels read them
MOTION_TO_GOAL = Mode.MOTION_TO_GOAL
BOUNDARY_FOLLOWING = Mode.BOUNDARY_FOLLOWING
LOCAL_MINIMUM = Cause.LOCAL_MINIMUM
BLOCKED = Cause.BLOCKED
LEAVE_CONDITION = Cause.LEAVE_CONDITION
LOOP_CLOSED = Cause.LOOP_CLOSED
CAUSES = tuple(Cause)


def vocabulary(value, kind, name):
    """``value`` as a member of the StrEnum ``kind`` (a member, or its string); ``TypeError``
    for a value that is no string, ``ValueError`` listing the members for an unknown one,
    both naming ``name``."""
    if type(value) is kind:  # the planners pass members: no further check
        return value
    if not (isinstance(kind, type) and issubclass(kind, StrEnum)):
        raise TypeError(f"kind must be a StrEnum class, got {kind!r:.80}")
    if not isinstance(name, str):
        raise TypeError(f"name must be a string, got {name!r:.80}")
    if not isinstance(value, str):
        raise TypeError(
            f"{name} must be a {kind.__name__}, one of {[str(m) for m in kind]}, got {value!r:.80}"
        )
    try:
        return kind(value)
    except ValueError:
        raise ValueError(
            f"{name} must be one of {[str(m) for m in kind]}, got {value!r:.80}"
        ) from None


def _labels(values, name, kind):
    """A read-only object array of ``kind`` members (never cut short)."""
    arr = np.empty(len(values), dtype=object)
    arr[:] = [vocabulary(v, kind, f"{name}[{i}]") for i, v in enumerate(values)]
    return frozen(arr)


@dataclass(frozen=True, eq=False)
class BugResult:
    """What a Bug planner did.

    Attributes
    ----------
    path : ndarray, shape (N, 2)
        The points visited, start first (the goal last when reached). Boundary following
        contributes the grown ring's vertices it passes, so N exceeds ``steps``.
    modes : ndarray of Mode (object), shape (N - 1,)
        The mode of each path segment ``path[i] -> path[i + 1]``: ``Mode.MOTION_TO_GOAL``
        (``"motion-to-goal"``) or ``Mode.BOUNDARY_FOLLOWING`` (``"boundary-following"``).
    status : Status
        ``Status.REACHED``, ``UNREACHABLE`` or ``STEP_LIMIT`` (a StrEnum: each equals its
        string, ``"reached"``, ``"unreachable"``, ``"step limit"``).
    steps : int
        Iterations used (each moves the robot at most ``step``; ``max_steps`` at most).
    causes : ndarray of Cause (object), shape (s,)
        Why each mode switch happened, in the order of ``switches``.

    Each label is checked when the result is made: a string that names no member raises
    ``ValueError`` naming the field.
    """

    path: np.ndarray
    modes: np.ndarray
    status: Status
    steps: int
    causes: np.ndarray = field(default=())

    def __post_init__(self):
        object.__setattr__(self, "path", frozen(np.asarray(self.path, dtype=float)))
        object.__setattr__(self, "status", vocabulary(self.status, Status, "status"))
        object.__setattr__(self, "modes", _labels(list(self.modes), "modes", Mode))
        object.__setattr__(self, "causes", _labels(list(self.causes), "causes", Cause))
        if self.path.ndim != 2 or self.path.shape[1] != 2 or len(self.path) < 1:
            raise ValueError(f"path must have shape (N, 2), got shape {self.path.shape}")
        if self.modes.shape != (len(self.path) - 1,):
            raise ValueError(
                f"modes must have shape ({len(self.path) - 1},), got shape {self.modes.shape}"
            )
        if len(self.causes) != len(self.switches):
            raise ValueError(
                f"causes must give one cause per switch ({len(self.switches)}), "
                f"got {len(self.causes)}"
            )

    @property
    def reached(self):
        """True when the goal was reached."""
        return self.status == Status.REACHED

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

    def count(self, cause):
        """How many switches had this cause."""
        cause = vocabulary(cause, Cause, "cause")
        return int(np.sum(self.causes == cause))

    def upto(self, i):
        """The run up to path point ``i`` (for drawing it as it unfolds)."""
        i = count(i, "i", minimum=0, maximum=len(self.path) - 1)
        n = int(np.sum(self.switches <= i - 1))
        return BugResult(self.path[: i + 1], self.modes[:i], self.status, i, self.causes[:n])


class Recorder:
    """Collects a planner's path point by point (the shared robot model's log): ``add`` the
    points reached in a mode, ``switch`` before a change of mode, naming its cause."""

    def __init__(self, start):
        self.points = [point(start, "start")]
        self.modes = []
        self.causes = []
        self.cause = None

    @property
    def x(self):
        """The robot's position: the last point."""
        return self.points[-1]

    @property
    def mode(self):
        """The mode of the last segment (None before the first)."""
        return self.modes[-1] if self.modes else None

    def switch(self, cause):
        """The next point added in a new mode switched for ``cause``."""
        self.cause = vocabulary(cause, Cause, "cause")

    def add(self, pts, mode):
        """Add the points ``pts`` ((k, 2) or one (2,)) reached in ``mode``."""
        pts = points(pts, "pts")
        mode = vocabulary(mode, Mode, "mode")
        for p in pts:
            gap = p - self.points[-1]
            if np.sqrt(gap.dot(gap)) > EPS:  # np.linalg.norm's own sum, without its checks
                if self.modes and mode != self.modes[-1]:
                    self.causes.append(self.cause)
                self.points.append(np.array(p, dtype=float))
                self.modes.append(mode)

    def arrive(self, goal, mode):
        """Add the goal as the last point (exactly, even when the robot is within EPS)."""
        goal = fast_point(goal, "goal")
        self.add(goal, mode)
        self.points[-1] = np.array(goal, dtype=float)

    def result(self, status, steps, run=None):
        """The ``BugResult`` of the points recorded, with ``status`` and ``steps``; with the
        ``Setup`` ``run`` of a scaled problem, the path in world units, from its start as
        given (and to its goal as given, when reached)."""
        path = np.array(self.points)
        if run is not None:
            run = instance(run, Setup, "run")
            path = run.world(path)
            path[0] = run.world_start
            if vocabulary(status, Status, "status") == Status.REACHED:
                path[-1] = run.world_goal
        return BugResult(path, self.modes, status, steps, self.causes)
