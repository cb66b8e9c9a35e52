"""The AL5B along paths: straight lines through the IK, clearance from spheres, detours.

This room joins the arm (:mod:`lib.lynxmotion`), the time laws (:mod:`lib.trajectory`) and
the geometry of obstacles (:mod:`lib.obstacles`). Lengths in metres, angles in radians, times
in seconds.
"""

import enum
from dataclasses import dataclass

import numpy as np

from lib import dh, lynxmotion, obstacles, trajectory
from lib._checks import (
    MAX_VALUES,
    MAX_WORK,
    blame,
    count,
    finite_array,
    frozen,
    number,
    positive,
    within_budget,
)

#: The largest joint change between two samples of a straight line [rad] before it counts as
#: a flip (a jump to another branch, or a pass close to a singular posture).
MAX_JOINT_STEP = 0.1

#: The most detour trials :func:`plan_around` makes per segment (``4 max_lift / lift``).
MAX_TRIALS = 400

#: The most samples one straight-line path may have: each costs about 400 numbers of working
#: memory (the IK's four slots, the frames), so that a path stays within
#: :data:`lib._checks.MAX_VALUES`.
MAX_PATH_SAMPLES = MAX_VALUES // 400


class DetourStatus(enum.StrEnum):
    """The statuses of a :class:`DetourPlan` (each equal to its string, for JSON)."""

    #: every segment kept the margin as it was
    CLEAR = "clear"
    #: some segment needed a detour corner
    DETOURED = "detoured"
    #: a segment could not be cleared within ``max_lift``
    NO_DETOUR = "no detour"


CLEAR, DETOURED, NO_DETOUR = DetourStatus.CLEAR, DetourStatus.DETOURED, DetourStatus.NO_DETOUR


#: Floats the clearance holds at its peak per sample, link segment and sphere (the segment
#: distances and their temporaries), and per sample for the frames.
_CLEARANCE_VALUES_PER_PAIR, _FRAME_VALUES_PER_SAMPLE = 12, 200


def _clearance_budget(samples, spheres, name):
    """``ValueError`` naming ``name`` when the clearance of ``samples`` configurations from
    ``spheres`` (a list) would exceed the memory budget; checked before anything is made."""
    need = samples * (
        _FRAME_VALUES_PER_SAMPLE + 4 * max(len(spheres), 1) * _CLEARANCE_VALUES_PER_PAIR
    )
    within_budget(need, name, "values")


def _sphere_list(spheres):
    try:
        spheres = list(spheres)  # once: a generator would be used up by the check
    except TypeError as exc:
        raise TypeError(
            f"spheres must be a sequence of lib.obstacles.Sphere, got {spheres!r}"
        ) from exc
    if not all(isinstance(s, obstacles.Sphere) for s in spheres):
        raise TypeError("spheres must be a sequence of lib.obstacles.Sphere")
    return spheres


class NoBranchError(ValueError):
    """No single IK branch follows the whole straight-line path (:func:`line_trajectory`)."""


def _arm(arm):
    """``arm`` if it is a :class:`lib.lynxmotion.Arm`; ``TypeError`` naming it otherwise."""
    if not isinstance(arm, lynxmotion.Arm):
        raise TypeError(f"arm must be a lib.lynxmotion.Arm, got {type(arm).__name__}")
    return arm


def _motion(points, pitch, roll, u, r, dt):
    """The checks of every straight-line motion, before anything is computed: the corners
    (K, 3) with K >= 2 and distinct neighbours, pitch, roll, the blend's ``u`` and ``r``,
    ``dt``. Returns them checked, and the segments' lengths (K - 1,)."""
    points = finite_array(points, "points", shape=("K", 3))
    if points.shape[0] < 2:
        raise ValueError(f"points must have shape (K, 3) with K >= 2, got {points.shape}")
    pitch, roll = number(pitch, "pitch"), number(roll, "roll")
    u, r = trajectory.blend_arguments(u, r)
    dt = positive(dt, "dt")
    lengths = np.linalg.norm(np.diff(points, axis=0), axis=1)
    if np.any(lengths <= 0):
        raise ValueError("points: consecutive points must differ")
    return points, pitch, roll, u, r, dt, lengths


def _path_samples(lengths, u, r, dt):
    """The number of samples of the path along segments of ``lengths`` (an upper bound)."""
    with np.errstate(over="ignore"):
        return float(np.sum(np.floor(lengths / u * (1 + 1 / r) / dt) + 2))


def _check_samples(lengths, u, r, dt):
    """``ValueError`` naming ``u`` (or ``dt``, if the default one would do) when the path
    would have more than :data:`MAX_PATH_SAMPLES` samples."""
    needed = _path_samples(lengths, u, r, dt)
    if needed > MAX_PATH_SAMPLES:
        name = (
            "dt"
            if _path_samples(lengths, u, r, trajectory.SAMPLE_TIME) <= MAX_PATH_SAMPLES
            else "u"
        )
        value = dt if name == "dt" else u
        raise ValueError(
            f"{name} = {value:g} gives {needed:.3g} samples of the path, more than "
            f"the limit of {MAX_PATH_SAMPLES} (a larger u or dt is needed)"
        )


@dataclass(frozen=True, eq=False)
class LineTrajectory:
    """A gripper path of straight segments and the joint motion that follows it.

    ``t`` (M,) [s], ``p`` (M, 3) and ``pd`` (M, 3) the gripper point and its velocity [m, m/s],
    ``q``, ``qd``, ``qdd`` (M, 5) the joints (derivatives by finite differences), ``branches``
    (M,) the IK slot of each sample (an index into :data:`lib.lynxmotion.IK_BRANCHES`; it
    changes only where the continuous solution passes from one slot to another, at the base
    axis or where the two elbows meet), ``branch`` the slot of the first sample, ``via`` the
    sample indices of the corners. The arrays are read-only.
    """

    t: np.ndarray
    p: np.ndarray
    pd: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    branches: np.ndarray
    via: np.ndarray

    def __post_init__(self):
        for name in ("t", "p", "pd", "q", "qd", "qdd", "branches", "via"):
            object.__setattr__(self, name, frozen(getattr(self, name)))

    @property
    def branch(self):
        """The IK slot of the first sample (an index into :data:`lib.lynxmotion.IK_BRANCHES`)."""
        return int(self.branches[0])


def _samples(points, lengths, u, r, dt):
    """The samples of the straight-line motion through ``points``: ``t`` (M,), ``p`` (M, 3),
    ``pd`` (M, 3) and the corners' sample indices (K,)."""
    t_all, p_all, pd_all, via = [], [], [], [0]
    start = 0.0
    for k, length in enumerate(lengths):  # a few segments; each is vectorised
        prof = trajectory.blend_profile(length, u, r, dt=dt)
        direction = (points[k + 1] - points[k]) / length
        keep = slice(None) if k == len(lengths) - 1 else slice(0, -1)
        t_all.append(prof.t[keep] + start)
        p_all.append(points[k] + prof.q[keep] * direction)
        pd_all.append(prof.qd[keep] * direction)
        start += prof.t[-1]
        via.append(via[-1] + len(prof.t) - 1)
    return np.concatenate(t_all), np.concatenate(p_all), np.concatenate(pd_all), np.array(via)


def _links(q, ok):
    """(M - 1, 4) int bit masks: bit ``j`` of entry ``[k, i]`` is set when slot ``i`` of
    sample ``k`` and slot ``j`` of sample ``k + 1`` both hold a solution and no joint changes
    by more than :data:`MAX_JOINT_STEP` between them (one continuous solution)."""
    filled = np.where(ok[..., None], q, 0.0)
    step = np.abs(dh.wrap(filled[1:, None, :, :] - filled[:-1, :, None, :])).max(axis=-1)
    joined = (step <= MAX_JOINT_STEP) & ok[:-1, :, None] & ok[1:, None, :]  # (M - 1, i, j)
    return (joined * (1 << np.arange(4))).sum(axis=-1)


def _follow(q, ok, usable, start=0b1111):
    """A continuous path through the IK slots, every sample on a usable one.

    ``q`` (M, 4, 5), ``ok`` and ``usable`` (M, 4) as :class:`lib.lynxmotion.IKSolutions`
    gives them (``usable`` the slots allowed, within the limits say); ``start`` a bit mask of
    the slots the first sample may take. Searches every path (a breadth-first sweep over the
    four slots, so a path that changes slot is found as well as one that keeps it). Returns
    ``(slots, None, end)``: the slot of each sample (M,), preferring to keep a slot, and
    the bit mask of every slot of the last sample that some such path reaches; or
    ``(None, k, before)`` with ``k`` the first sample that no continuous path from the
    start reaches and ``before`` the bit mask of the slots reached at sample ``k - 1`` (0 for
    ``k = 0``).
    """
    links = _links(q, ok).tolist()
    allowed = (usable * (1 << np.arange(4))).sum(axis=-1).tolist()
    reach = [allowed[0] & start]
    if not reach[0]:
        return None, 0, 0
    for k in range(1, len(allowed)):  # bounded by the samples, MAX_PATH_SAMPLES
        mask, nxt = reach[-1], 0
        for i in range(4):
            if mask >> i & 1:
                nxt |= links[k - 1][i]
        nxt &= allowed[k]
        if not nxt:
            return None, k, mask
        reach.append(nxt)
    slots = [(reach[-1] & -reach[-1]).bit_length() - 1]  # the lowest slot at the end
    for k in range(len(reach) - 1, 0, -1):
        j = slots[-1]
        before = [i for i in range(4) if reach[k - 1] >> i & 1 and links[k - 1][i] >> j & 1]
        slots.append(j if j in before else before[0])
    return np.array(slots[::-1]), None, reach[-1]


def line_trajectory(
    points, pitch, *, u, r, roll=0.0, dt=trajectory.SAMPLE_TIME, branch=None, arm=lynxmotion.AL5B
):
    """Move the gripper along straight lines through ``points`` at constant pitch.

    Each segment follows :func:`lib.trajectory.blend_profile` (accelerate, cruise at ``u``,
    decelerate, with ``t1 = t2 / r``), so the gripper stops at every corner. The joints come
    from :func:`lib.lynxmotion.ik_batch`: one solution within the joint limits that varies
    continuously along the whole path (no joint changing by more than
    :data:`MAX_JOINT_STEP` between samples). Every such solution is looked for, including one
    that passes from one IK slot to another (at the base axis the forward and back families
    swap; where the arm stretches or folds fully the two elbows meet).

    Parameters
    ----------
    points : array_like, shape (K, 3)
        Corners of the path [m], K >= 2, consecutive ones distinct.
    pitch : float
        Constant pitch [rad] (the report: -pi/2, a horizontal approach).
    u, r : float
        Cruise speed [m/s] and the ratio ``t2 / t1`` of the blend profile.
    roll : float
        Constant q5 [rad].
    dt : float
        Sample time [s].
    arm : lib.lynxmotion.Arm
        The arm (by default the AL5B).
    branch : int, optional
        The IK slot of the first sample (0 to 3, see :data:`lib.lynxmotion.IK_BRANCHES`); by
        default any. Where several continuous solutions follow the path, the one that ends
        in the lowest slot is taken, keeping its slot wherever it can.

    Returns
    -------
    LineTrajectory

    Raises
    ------
    NoBranchError
        A ``ValueError``: no continuous solution within the joint limits follows the path.
        The message names the first sample that none reaches, its point and why: no solution
        at all there, none within the limits, or only ones that no joint path from the
        start joins without a jump.
    ValueError
        For bad arguments, or a path of more than :data:`MAX_PATH_SAMPLES` samples (the
        message names ``u``, or ``dt`` when the default one would do).

    Examples
    --------
    >>> path = line_trajectory([[0.2, 0.1, 0.1], [0.2, -0.1, 0.1]], np.radians(-90), u=0.1, r=3)
    >>> lynxmotion.IK_BRANCHES[path.branch], round(float(path.t[-1]), 3)
    ('forward, elbow up', 2.667)
    """
    arm = _arm(arm)
    points, pitch, roll, u, r, dt, lengths = _motion(points, pitch, roll, u, r, dt)
    if branch is not None:
        branch = count(branch, "branch", minimum=0, maximum=len(lynxmotion.IK_BRANCHES) - 1)
    _check_samples(lengths, u, r, dt)
    t, p, pd, via = _samples(points, lengths, u, r, dt)
    sol = arm.ik(p, pitch, roll)
    start = 0b1111 if branch is None else 1 << branch
    slots, failed, before = _follow(sol.q, sol.ok, sol.inside, start)
    if slots is None:
        raise NoBranchError(_refusal(sol, p, failed, before, branch, arm))
    q = sol.q[np.arange(len(t)), slots]
    qd = np.gradient(q, t, axis=0)
    qdd = np.gradient(qd, t, axis=0)
    return LineTrajectory(t=t, p=p, pd=pd, q=q, qd=qd, qdd=qdd, branches=slots, via=via)


def _refusal(sol, p, k, before, branch, arm):
    """The message of :class:`NoBranchError` for the first sample ``k`` that no continuous
    solution within the limits reaches (``before``: the slots reached at ``k - 1``)."""
    where = f"at sample {k} of {len(p)}, p = {p[k].round(4)}"
    head = "points: no continuous IK solution within the joint limits follows the path: "
    if not sol.ok[k].any():
        return head + f"no IK solution {where} (out of reach)"
    if not sol.inside[k].any():
        return head + f"every IK solution is outside the joint limits {where}"
    if k == 0:  # only a chosen branch can fail at the start with a solution there
        return head + (
            f"the chosen branch {lynxmotion.IK_BRANCHES[branch]} holds no solution within the "
            f"joint limits {where}"
        )
    links = _links(sol.q[k - 1 : k + 1], sol.ok[k - 1 : k + 1])[0]
    followed = sorted(
        {j for i in range(4) if before >> i & 1 for j in range(4) if links[i] >> j & 1}
    )
    lo, hi = arm.limits[:, 0], arm.limits[:, 1]
    parts = []
    for j in followed:
        q = sol.q[k, j]
        bad = [
            f"q{i + 1} = {q[i]:.4f} rad beyond its range [{lo[i]:.4f}, {hi[i]:.4f}]"
            for i in np.flatnonzero((q < lo - 1e-12) | (q > hi + 1e-12))
        ]
        parts.append(f"{lynxmotion.IK_BRANCHES[j]} leaves the limits ({', '.join(bad)})")
    left = "; ".join(parts) if parts else "every solution followed so far jumps there"
    names = ", ".join(lynxmotion.IK_BRANCHES[j] for j in np.flatnonzero(sol.inside[k]))
    return head + (
        f"{where} the solution followed from the start: {left}; within the limits is only "
        f"{names}, which no joint path from the start reaches without a joint jumping by "
        f"more than MAX_JOINT_STEP = {MAX_JOINT_STEP} rad"
    )


def arm_clearance(q, spheres, *, arm=lynxmotion.AL5B):
    """Clearance of the whole AL5B from spheres, for every joint vector.

    Parameters
    ----------
    q : array_like, shape (M, 5)
        Joint vectors [rad].
    spheres : sequence of lib.obstacles.Sphere
    arm : lib.lynxmotion.Arm
        The arm (by default the AL5B).

    Returns
    -------
    ndarray, shape (M,)
        Smallest distance [m] from the arm's segments (base column, upper arm, forearm, wrist
        to gripper point) to a sphere's surface; below 0 in collision.

    Examples
    --------
    The arm straight up clears a sphere of radius 0.05 m centred 0.15 m from its axis by 0.1 m:

    >>> upright = np.radians([[0, 90, 0, -90, 0]])
    >>> arm_clearance(upright, [obstacles.Sphere((0.15, 0.0, 0.2), 0.05)]).round(12).tolist()
    [0.1]
    """
    arm = _arm(arm)
    spheres = _sphere_list(spheres)
    shape = q.shape if hasattr(q, "shape") else None
    if shape is not None and len(shape) == 2:  # a view's size, before it is copied
        _clearance_budget(shape[0], spheres, "q")
    q = finite_array(q, "q", shape=("M", lynxmotion.N_JOINTS))
    _clearance_budget(q.shape[0], spheres, "q")
    return obstacles.link_clearance(arm.frames(q)[..., :3, 3], spheres)


@dataclass(frozen=True, eq=False)
class DetourPlan:
    """The answer of :func:`plan_around`.

    ``status`` is :data:`CLEAR` (every segment kept the margin as it was, on some branch),
    :data:`DETOURED`
    (some needed a detour corner) or :data:`NO_DETOUR` (a segment could not be cleared within
    ``max_lift``; then ``corners`` ends at that segment's start and ``blocked`` is its index).
    ``corners`` (K', 3) [m] is read-only; ``path`` the :class:`LineTrajectory` through them
    (``None`` when there is no detour).
    """

    status: DetourStatus
    corners: np.ndarray
    path: LineTrajectory | None
    blocked: int | None = None

    def __post_init__(self):
        try:
            status = DetourStatus(self.status)
        except ValueError:
            listed = ", ".join(repr(str(v)) for v in DetourStatus)
            raise ValueError(f"status must be one of {listed}, got {self.status!r}") from None
        object.__setattr__(self, "status", status)
        object.__setattr__(self, "corners", frozen(self.corners))

    @property
    def found(self):
        """Whether the plan keeps the margin along the whole path."""
        return self.status != NO_DETOUR


def _detours(a, b, lift, steps):
    """Trial corner lists for the segment a -> b: as it is, then detours, one at a time."""
    yield [a, b]
    middle = (a + b) / 2
    outward = np.array([middle[0], middle[1], 0.0])
    outward = outward / max(np.linalg.norm(outward), 1e-12)
    directions = (np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, -1.0]), -outward, outward)
    for k in range(1, steps + 1):
        for d in directions:
            yield [a, middle + k * lift * d, b]


def _slot_clearance(q, ok, spheres, arm):
    """(M, 4) clearance of the arm on every IK slot of every sample (``-inf`` in an empty
    slot)."""
    filled = np.where(ok[..., None], q, 0.0).reshape(-1, lynxmotion.N_JOINTS)
    gap = obstacles.link_clearance(arm.frames(filled)[..., :3, 3], spheres)
    return np.where(ok, gap.reshape(ok.shape), -np.inf)


def _clear_ends(points, pitch, roll, u, r, spheres, margin, start, arm):
    """The bit mask of the slots in which a continuous solution within the limits that keeps
    ``margin`` along the straight-line motion through ``points`` can end, starting in one of
    the slots of ``start``; 0 if none."""
    lengths = np.linalg.norm(np.diff(points, axis=0), axis=1)
    _, p, _, _ = _samples(points, lengths, u, r, trajectory.SAMPLE_TIME)
    sol = arm.ik(p, pitch, roll)
    usable = sol.inside & (_slot_clearance(sol.q, sol.ok, spheres, arm) >= margin)
    slots, _, ends = _follow(sol.q, sol.ok, usable, start)
    return 0 if slots is None else ends


def _line(points, pitch, roll, u, r, dt, start, spheres, margin, arm):
    """The :class:`LineTrajectory` through ``points`` whose solution keeps ``margin`` from
    ``spheres`` (checked already), or ``None`` if there is none."""
    lengths = np.linalg.norm(np.diff(points, axis=0), axis=1)
    t, p, pd, via = _samples(points, lengths, u, r, dt)
    sol = arm.ik(p, pitch, roll)
    usable = sol.inside & (_slot_clearance(sol.q, sol.ok, spheres, arm) >= margin)
    slots, _, _ = _follow(sol.q, sol.ok, usable, start)
    if slots is None:
        return None
    q = sol.q[np.arange(len(t)), slots]
    qd = np.gradient(q, t, axis=0)
    qdd = np.gradient(qd, t, axis=0)
    return LineTrajectory(t=t, p=p, pd=pd, q=q, qd=qd, qdd=qdd, branches=slots, via=via)


def plan_around(
    points,
    spheres,
    pitch,
    *,
    u,
    r,
    margin=0.01,
    lift=0.01,
    max_lift=0.2,
    roll=0.0,
    arm=lynxmotion.AL5B,
):
    """Corner points for a straight-line path whose whole arm keeps ``margin`` from the spheres.

    Each segment between consecutive ``points`` is tried as it is; while the arm's clearance
    along it falls below ``margin``, a detour corner is put beside the segment's midpoint,
    moved by ``lift``, ``2 lift``, ... up to ``max_lift`` in each of four directions in turn
    (up, down, toward the base axis, away from it); the first detour that the arm can follow
    within its limits with the margin kept is taken. The search is bounded: at most
    ``1 + 4 max_lift / lift`` trials per segment (``4 max_lift / lift`` may not exceed
    :data:`MAX_TRIALS`), made one at a time.

    Parameters
    ----------
    points : array_like, shape (K, 3)
        The corners to visit [m].
    spheres : iterable of lib.obstacles.Sphere
        Read once (a generator will do).
    pitch, u, r, roll : float
        As for :func:`line_trajectory`.
    margin : float
        Clearance to keep [m], at least 0.
    lift, max_lift : float
        Step and largest offset of a detour corner [m], positive.
    arm : lib.lynxmotion.Arm
        The arm (by default the AL5B).

    Returns
    -------
    DetourPlan
        Its ``status`` says whether a detour was needed, or none was found.

    Raises
    ------
    ValueError
        For bad arguments, checked before any search as :func:`line_trajectory` checks them
        (a NaN margin, ``u <= 0``, ``r < 1``, a lift so small that the trials exceed
        :data:`MAX_TRIALS`, ...), or a search whose trials would evaluate more than
        :data:`lib._checks.MAX_WORK` path samples in all (the message names ``u``).

    Notes
    -----
    Every trial is tried on every IK branch: it counts when some continuous solution within
    the limits keeps the margin along it, starting from a slot in which the path so far can
    end (so the joined path is continuous at the corner), and it may pass from one slot to
    another as :func:`line_trajectory` does. The joined path is that solution.
    """
    arm = _arm(arm)
    points, pitch, roll, u, r, _, lengths = _motion(
        points, pitch, roll, u, r, trajectory.SAMPLE_TIME
    )
    margin = positive(margin, "margin", allow_zero=True)
    lift, max_lift = positive(lift, "lift"), positive(max_lift, "max_lift")
    steps = int(round(max_lift / lift)) if max_lift / lift < 2 * MAX_TRIALS else 2 * MAX_TRIALS
    if 4 * steps > MAX_TRIALS:
        name = blame({"lift": lift, "max_lift": max_lift}, {"lift": 0.01, "max_lift": 0.2})
        raise ValueError(
            f"{name} = {lift if name == 'lift' else max_lift:g} m is too "
            f"{'small' if name == 'lift' else 'large'}: lift must be at least "
            f"max_lift / {MAX_TRIALS // 4} = {4 * max_lift / MAX_TRIALS:.3g} m "
            f"(at most {MAX_TRIALS} trials a segment), got {lift}"
        )
    spheres = _sphere_list(spheres)
    # the work: every trial of every segment, each a path of up to this many samples
    longest = np.hypot(lengths / 2, max_lift) * 2
    _check_samples(longest, u, r, trajectory.SAMPLE_TIME)
    # every slot of every sample of the longest trial against every sphere, at once
    per_trial = _path_samples(longest, u, r, trajectory.SAMPLE_TIME)
    _clearance_budget(4 * per_trial, spheres, "spheres")
    work = (1 + 4 * steps) * per_trial
    if work > MAX_WORK:
        raise ValueError(
            f"u = {u:g} m/s asks for up to {work:.3g} path samples over "
            f"{1 + 4 * steps} trials a segment, more than the limit of "
            f"{MAX_WORK:.3g} (a larger u, or a larger lift, is needed)"
        )
    corners, detoured, ends = [points[0]], False, 0b1111
    for index, (a, b) in enumerate(zip(points[:-1], points[1:], strict=True)):
        for trial in _detours(a, b, lift, steps):
            # every slot that the path so far can end in may start the trial, and the trial
            # may pass from slot to slot: a corner counts as soon as any continuous solution
            # within the limits keeps the margin along it
            trial_ends = _clear_ends(np.array(trial), pitch, roll, u, r, spheres, margin, ends, arm)
            if trial_ends:
                corners.extend(trial[1:])
                detoured |= len(trial) > 2
                ends = trial_ends
                break
        else:
            return DetourPlan(NO_DETOUR, np.array(corners), None, blocked=index)
    corners = np.array(corners)
    # each segment's sweep started where the one before could end, so the joined path has a
    # continuous solution that keeps the margin; this sweep finds it
    path = _line(corners, pitch, roll, u, r, trajectory.SAMPLE_TIME, 0b1111, spheres, margin, arm)
    assert path is not None  # each segment's sweep found a start the one before can end in
    return DetourPlan(DETOURED if detoured else CLEAR, corners, path)
