"""What a planner did: the path, the mode of each segment, and each mode switch with its cause."""

from dataclasses import dataclass, field

import numpy as np

from lib._checks import choice, count, frozen
from lib.bug.checks import fast_point, point, points
from lib.bug.geometry import EPS

MOTION_TO_GOAL = "motion-to-goal"
BOUNDARY_FOLLOWING = "boundary-following"

LOCAL_MINIMUM = "local minimum"
"""Tangent Bug: the heuristic d(x, O_i) + d(O_i, goal) stopped decreasing."""
BLOCKED = "blocked"
"""A straight step toward the goal met the safety boundary (Bug1, Bug2; Tangent Bug with no
endpoint in view)."""
LEAVE_CONDITION = "leave condition"
"""Tangent Bug: d_reach < d_followed; Bug2: back on the m-line, closer to the goal."""
LOOP_CLOSED = "loop closed"
"""Bug1: once round the obstacle and back to its point closest to the goal."""
CAUSES = (LOCAL_MINIMUM, BLOCKED, LEAVE_CONDITION, LOOP_CLOSED)


MODES = (MOTION_TO_GOAL, BOUNDARY_FOLLOWING)


def _labels(values, name, allowed=None):
    """A read-only object array of strings (never cut short), each in ``allowed``."""
    arr = np.empty(len(values), dtype=object)
    arr[:] = [v if isinstance(v, str) else str(v) for v in values]
    if allowed is not None and not set(arr.tolist()) <= set(allowed):
        raise ValueError(
            f"{name} must be taken from {list(allowed)}, got "
            f"{sorted(set(arr.tolist()) - set(allowed))}"
        )
    return frozen(arr)


@dataclass(frozen=True, eq=False)
class BugResult:
    """What a Bug planner did.

    Attributes
    ----------
    path : ndarray, shape (N, 2)
        The points visited, start first (the goal last when reached). Boundary following
        contributes the grown ring's vertices it passes, so N exceeds ``steps``.
    modes : ndarray of str (object), shape (N - 1,)
        The mode of each path segment ``path[i] -> path[i + 1]``: ``"motion-to-goal"`` or
        ``"boundary-following"``.
    status : str
        ``"reached"``, ``"unreachable"`` or ``"step limit"``.
    steps : int
        Iterations used (each moves the robot at most ``step``; ``max_steps`` at most).
    causes : ndarray of str (object), shape (s,)
        Why each mode switch happened, one of ``CAUSES``, in the order of ``switches``.
    """

    path: np.ndarray
    modes: np.ndarray
    status: str
    steps: int
    causes: np.ndarray = field(default=())

    def __post_init__(self):
        object.__setattr__(self, "path", frozen(np.asarray(self.path, dtype=float)))
        object.__setattr__(self, "modes", _labels(list(self.modes), "modes", MODES))
        object.__setattr__(self, "causes", _labels(list(self.causes), "causes"))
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

    def count(self, cause):
        """How many switches had this cause."""
        if not isinstance(cause, str):
            raise TypeError(f"cause must be a string, one of {list(CAUSES)}, got {cause!r:.80}")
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
        self.cause = cause

    def add(self, pts, mode):
        """Add the points ``pts`` ((k, 2) or one (2,)) reached in ``mode``."""
        pts = points(pts, "pts")
        if not (type(mode) is str and mode in MODES):  # the planners pass one of MODES
            mode = choice(mode, "mode", MODES)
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

    def result(self, status, steps):
        return BugResult(np.array(self.points), self.modes, status, steps, self.causes)
