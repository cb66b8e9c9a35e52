"""The Lynxmotion AL5B arm: its modified-DH model, joint limits, forward kinematics, workspace,
inverse kinematics. Paths of the arm (straight lines, clearance, detours) live in
:mod:`lib.arm_paths`.

The model is the report's Table 1.1 with its typo mended (link 5 has offset ``d5``, not
``d1``; see eq. 1.7). Every length is 0.1 m. Angles are radians, lengths metres; arrays are
batched over leading dimensions, so ``q`` of shape ``(..., 5)`` gives ``(..., 4, 4)``.
"""

from dataclasses import dataclass

import numpy as np

from lib import dh
from lib._checks import MAX_VALUES, count, finite_array, frozen, number, positive

#: Link lengths and offsets [m] (report: "all link lengths are 0.1 m").
D1 = 0.1
A3 = 0.1
A4 = 0.1
D5 = 0.1

#: The DH table, one entry per link: ``alpha_{i-1}`` [rad], ``a_{i-1}`` [m], ``d_i`` [m];
#: ``theta_i = q_i`` is the joint variable (Table 1.1, corrected).
ALPHA = np.radians([0.0, 90.0, 0.0, 0.0, -90.0])
A = np.array([0.0, 0.0, A3, A4, 0.0])
D = np.array([D1, 0.0, 0.0, 0.0, D5])

#: Joint limits [rad], rows q1..q5, columns (lower, upper). q1..q4 are Table 1.3.
#: Table 1.3 gives no range for q5 (it turns the gripper about its own axis and moves no
#: point of the arm); the book takes the wrist-rotate servo's 180 degree travel.
LIMITS = np.radians(
    [
        [-90.0, 90.0],
        [0.0, 180.0],
        [-135.0, 45.0],
        [-180.0, 0.0],
        [-90.0, 90.0],
    ]
)

N_JOINTS = 5

#: The report's four joint sets of Table 1.2 [rad], rows set 1..4, columns q1..q5 (q5 = 0).
#: None of them is within LIMITS (erratum E5 of the book).
TABLE_1_2 = np.radians(
    [
        [60.0, -30.0, 45.0, -60.0, 0.0],
        [70.0, -35.0, 55.0, -55.0, 0.0],
        [80.0, -40.0, 60.0, -50.0, 0.0],
        [90.0, -45.0, 65.0, -45.0, 0.0],
    ]
)


def _q(q):
    return finite_array(q, "q", last=N_JOINTS)


def fk(q):
    """End-effector pose ``T_0_5`` for joint angles ``q`` (report eqs. 1.3-1.9, 1.15).

    Evaluates the closed form of the product of the five link transforms (chapter 1 derives
    it with sympy; the tests check it against :func:`lib.dh.chain_transform` and the Robotics
    Toolbox). Joints 2-4 are parallel, so only ``q2 + q3 + q4`` enters the rotation:
    ``R = R_z(q1) R_x(90 deg) R_z(q234) R_x(-90 deg) R_z(q5)``, and the gripper point is
    ``(c1 w, s1 w, d1 + a3 s2 + a4 s23 + d5 c234)`` with ``w = a3 c2 + a4 c23 - d5 s234``.
    About ten times faster than multiplying the 4x4 matrices.

    Parameters
    ----------
    q : array_like, shape (..., 5)
        Joint angles q1..q5 [rad].

    Returns
    -------
    ndarray, shape (..., 4, 4)
        Homogeneous transform of frame 5 in the base frame 0; translation in metres.

    Raises
    ------
    ValueError
        If ``q`` does not end in a dimension of 5 or holds NaN or inf.

    Examples
    --------
    Upper arm, forearm and gripper all straight up (q2 = 90 deg, q4 = -90 deg, so the pitch
    q2 + q3 + q4 is 0): the gripper point sits on the base axis, 0.4 m above the table.

    >>> (fk(np.radians([0, 90, 0, -90, 0]))[:3, 3].round(12) + 0.0).tolist()
    [0.0, 0.0, 0.4]
    """
    q = _q(q)
    shape = q.shape[:-1]
    q = q.reshape(-1, N_JOINTS)
    T = np.empty((len(q), 4, 4))
    # blocks of a few thousand configurations keep the temporaries in the cache: about twice
    # as fast as one pass over a sampled workspace of 10^5 configurations
    for lo in range(0, len(q), _FK_BLOCK):
        _fk_block(q[lo : lo + _FK_BLOCK], T[lo : lo + _FK_BLOCK])
    return T.reshape(shape + (4, 4))


_FK_BLOCK = 4096


def _fk_block(q, T):
    """Write the closed-form pose of each row of ``q`` (m, 5) into ``T`` (m, 4, 4)."""
    # the five angles that enter, in one contiguous block: one cos and one sin call for all
    angles = np.empty((5, len(q)))
    angles[0], angles[1], angles[2] = q[:, 0], q[:, 4], q[:, 1]
    np.add(q[:, 1], q[:, 2], out=angles[3])
    np.add(angles[3], q[:, 3], out=angles[4])
    (c1, c5, c2, c23, c234), (s1, s5, s2, s23, s234) = np.cos(angles), np.sin(angles)
    w = A3 * c2 + A4 * c23 - D5 * s234
    cc, cs = c234 * c5, c234 * s5
    T[:, 0, 0], T[:, 0, 1], T[:, 0, 2], T[:, 0, 3] = (
        c1 * cc - s1 * s5,
        -c1 * cs - s1 * c5,
        -c1 * s234,
        c1 * w,
    )
    T[:, 1, 0], T[:, 1, 1], T[:, 1, 2], T[:, 1, 3] = (
        s1 * cc + c1 * s5,
        c1 * c5 - s1 * cs,
        -s1 * s234,
        s1 * w,
    )
    T[:, 2, 0], T[:, 2, 1], T[:, 2, 2] = s234 * c5, -s234 * s5, c234
    T[:, 2, 3] = D1 + A3 * s2 + A4 * s23 + D5 * c234
    T[:, 3] = (0.0, 0.0, 0.0, 1.0)


def frames(q):
    """All six frames ``T_0_0 .. T_0_5`` of the arm, for drawing.

    Parameters
    ----------
    q : array_like, shape (..., 5)
        Joint angles [rad].

    Returns
    -------
    ndarray, shape (..., 6, 4, 4)
        The base frame (identity) followed by frames 1 to 5.

    Raises
    ------
    ValueError
        As :func:`fk`.
    """
    return dh.chain_frames(ALPHA, A, D, _q(q))


def position(q):
    """End-effector position ``p`` [m], shape ``(..., 3)``, for ``q`` of shape ``(..., 5)``.

    The translation column of :func:`fk` alone, ``(c1 w, s1 w, d1 + a3 s2 + a4 s23 + d5 c234)``
    with ``w = a3 c2 + a4 c23 - d5 s234``: six sines and cosines instead of ten, and no
    rotation, so several times faster than ``fk(q)[..., :3, 3]`` for a sampled workspace.
    """
    q = _q(q)
    q1, q2 = q[..., 0], q[..., 1]
    q23 = q2 + q[..., 2]
    q234 = q23 + q[..., 3]
    w = A3 * np.cos(q2) + A4 * np.cos(q23) - D5 * np.sin(q234)
    z = D1 + A3 * np.sin(q2) + A4 * np.sin(q23) + D5 * np.cos(q234)
    return np.stack([np.cos(q1) * w, np.sin(q1) * w, z], axis=-1)


def pitch(q):
    """Pitch ``psi = q2 + q3 + q4`` [rad] of the gripper in the arm's vertical plane.

    ``psi = -pi/2`` is a horizontal approach (the report's "zero elevation"). The report's text
    writes ``q1 + q2 + q3``; the approach axis ``z5 = (-c1 s234, -s1 s234, c234)`` says
    ``q2 + q3 + q4``.

    Examples
    --------
    >>> float(np.degrees(pitch(np.radians([90, -45, 65, -45, 0]))).round(9))
    -25.0
    """
    q = _q(q)
    return q[..., 1] + q[..., 2] + q[..., 3]


def within_limits(q):
    """Boolean mask: which joint vectors lie within :data:`LIMITS` (Table 1.3).

    Parameters
    ----------
    q : array_like, shape (..., 5)
        Joint angles [rad].

    Returns
    -------
    ndarray of bool, shape (...)

    Examples
    --------
    >>> within_limits(np.radians([[0, 90, -90, -90, 0], [60, -30, 45, -60, 0]])).tolist()
    [True, False]
    """
    q = _q(q)
    tol = 1e-12  # endpoints count as inside despite rounding in np.radians
    return np.all((q >= LIMITS[:, 0] - tol) & (q <= LIMITS[:, 1] + tol), axis=-1)


#: Floats :func:`workspace` holds at its peak per configuration (the grid, the joint vectors
#: and the batched transforms of ``position``; measured 15), the estimate of its memory.
WORKSPACE_VALUES_PER_CONFIGURATION = 16

#: The most angles per joint whose ``samples**4`` configurations fit the memory budget
#: (``MAX_VALUES`` floats): 33, 1.19 million configurations.
MAX_WORKSPACE_SAMPLES = int((MAX_VALUES / WORKSPACE_VALUES_PER_CONFIGURATION) ** 0.25)


def workspace_configurations(samples=18):
    """Every combination of ``samples`` evenly spaced angles per joint q1..q4 (q5 = 0).

    The report's sampled workspace (section 1.1.2): each joint range of Table 1.3 is split
    into ``samples`` angles including both ends.

    Parameters
    ----------
    samples : int
        Angles per joint, at least 2.

    Returns
    -------
    ndarray, shape (samples**4, 5)
        Joint vectors [rad], q1 varying slowest.

    Raises
    ------
    ValueError
        If ``samples`` is below 2 or above :data:`MAX_WORKSPACE_SAMPLES` (the memory
        budget); ``TypeError`` if it is not an integer.

    Examples
    --------
    >>> workspace_configurations(18).shape
    (104976, 5)
    """
    samples = count(samples, "samples", minimum=2, maximum=MAX_WORKSPACE_SAMPLES)
    axes = [np.linspace(lo, hi, samples) for lo, hi in LIMITS[:4]]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 4)
    return np.concatenate([grid, np.zeros((grid.shape[0], 1))], axis=1)


def workspace(samples=18):
    """End-effector positions of :func:`workspace_configurations`, shape ``(samples**4, 3)`` [m].

    One batched call of :func:`fk`: no Python loop over configurations.
    """
    return position(workspace_configurations(samples))


# --------------------------------------------------------------------------------------------
# Inverse kinematics
# --------------------------------------------------------------------------------------------

#: Slots of the batched inverse kinematics, in order (see :func:`ik_batch`).
IK_BRANCHES = ("forward, elbow up", "forward, elbow down", "back, elbow up", "back, elbow down")


def _into_limits(q):
    """Each wrapped angle, or its turn by 2 pi where that lies within :data:`LIMITS` and the
    angle itself does not: the joint's true angle (q4 = -pi at its lower limit, which
    :func:`lib.dh.wrap` writes as +pi)."""
    tol = 1e-12
    lo, hi = LIMITS[:, 0] - tol, LIMITS[:, 1] + tol
    out = q.copy()
    with np.errstate(invalid="ignore"):  # empty slots are NaN and stay so
        outside = (q < lo) | (q > hi)
        for turn in (-2 * np.pi, 2 * np.pi):
            moved = q + turn
            out = np.where(outside & (moved >= lo) & (moved <= hi), moved, out)
    return out


#: A wrist point within this distance [m] of the edge of a family's reach (``a3 + a4`` or
#: ``|a3 - a4|`` from the shoulder) counts as on it: the two elbows coincide there.
EDGE_TOL = 1e-12
#: A gripper point closer than this to the base axis [m] counts as on it (q1 is then free);
#: likewise a wrist point this close to the shoulder (q2 is then free).
AXIS_TOL = 1e-12


def _solve(p, q1_forward, psi, roll):
    """Core of the inverse kinematics, batched over N targets and the two waist families.

    ``p`` (N, 3) gripper points, ``q1_forward`` (N,) the waist angle of the forward family,
    ``psi`` and ``roll`` (N, 2) the pitch and q5 of each family. Returns ``q`` (N, 4, 5) with
    NaN where a slot has no solution, and the mask ``ok`` (N, 4).
    """
    n = p.shape[0]
    rho = np.hypot(p[:, 0], p[:, 1])
    q1 = np.stack([q1_forward, q1_forward + np.pi], axis=1)  # (N, 2)
    w = np.stack([rho, -rho], axis=1)  # gripper's distance from the axis, along (c1, s1)
    # wrist point in the arm plane: step back from the gripper point by d5 along z5
    u = w + D5 * np.sin(psi)
    v = p[:, 2:3] - D1 - D5 * np.cos(psi)
    # planar two-link problem: u = a3 c2 + a4 c23, v = a3 s2 + a4 s23
    r = np.hypot(u, v)  # shoulder to wrist
    longest, shortest = A3 + A4, abs(A3 - A4)
    reachable = (r <= longest + EDGE_TOL) & (r >= shortest - EDGE_TOL)
    edge = reachable & ((r >= longest - EDGE_TOL) | (r <= shortest + EDGE_TOL))
    c3 = np.clip((r**2 - A3**2 - A4**2) / (2 * A3 * A4), -1.0, 1.0)
    # sin q3 from the factored law of cosines, which keeps its precision where the arm is
    # nearly straight or nearly folded (1 - c3^2 would cancel there)
    s3_squared = (
        np.clip(longest - r, 0, None)
        * (longest + r)
        * np.clip(r - shortest, 0, None)
        * (r + shortest)
    )
    s3_abs = np.sqrt(s3_squared) / (2 * A3 * A4)
    s3_abs[edge] = 0.0
    # the elbow's label is the sign of s3 in joint space, "up" for s3 <= 0: a solution keeps
    # it while the target moves, as long as the arm neither stretches nor folds fully
    # (s3 = 0, where the two elbows meet). A label read off the picture instead (the elbow
    # above the line from shoulder to wrist, s3 * u < 0) would change slot wherever the
    # wrist crosses the vertical through the shoulder (u = 0) while the joints move on
    # smoothly; for u > 0 the two labels agree.
    s3 = np.stack([-s3_abs, s3_abs], axis=-1)  # (N, 2 families, 2 elbows)
    q3 = np.arctan2(s3, c3[..., None])
    toward_wrist = np.where(np.hypot(u, v) > AXIS_TOL, np.arctan2(v, u), 0.0)
    along = (r**2 + A3**2 - A4**2) / (2 * A3)  # = a3 + a4 c3, without its cancellation
    q2 = toward_wrist[..., None] - np.arctan2(A4 * s3, along[..., None])
    q4 = psi[..., None] - q2 - q3
    q = np.stack(
        [
            np.broadcast_to(q1[..., None], q2.shape),
            q2,
            q3,
            q4,
            np.broadcast_to(roll[..., None], q2.shape),
        ],
        axis=-1,
    )  # (N, 2, 2, 5)
    ok = np.stack([reachable, reachable & ~edge], axis=2)
    q = _into_limits(dh.wrap(q).reshape(n, 4, 5))
    ok = ok.reshape(n, 4)
    q[~ok] = np.nan
    return q, ok


@dataclass(frozen=True, eq=False)
class IKSolutions:
    """The answer of :func:`ik_batch`: four slots per target, in the order of
    :data:`IK_BRANCHES`.

    ``q`` (N, 4, 5) [rad] holds the joint vectors (NaN in an empty slot), ``ok`` (N, 4) which
    slots hold one; both read-only.
    """

    q: np.ndarray
    ok: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "q", frozen(self.q))
        object.__setattr__(self, "ok", frozen(self.ok))

    @property
    def inside(self):
        """(N, 4) bool: the slots that hold a solution within :data:`LIMITS`."""
        return self.ok & within_limits(np.where(self.ok[..., None], self.q, 0.0))

    @property
    def counts(self):
        """(N,) int: the number of solutions of each target."""
        return self.ok.sum(axis=1)

    @property
    def counts_inside(self):
        """(N,) int: the number of solutions of each target within the joint limits."""
        return self.inside.sum(axis=1)

    def of(self, k):
        """The solutions of target ``k``, shape (m, 5), and their branch labels (m,)."""
        k = count(k, "k", minimum=0, maximum=len(self.ok) - 1)
        return self.q[k][self.ok[k]], [IK_BRANCHES[j] for j in np.flatnonzero(self.ok[k])]


def _q1_from_position(p):
    rho = np.hypot(p[:, 0], p[:, 1])
    return np.where(rho > AXIS_TOL, np.arctan2(p[:, 1], p[:, 0]), 0.0)


def ik_batch(positions, pitch, roll=0.0):
    """Every IK solution for many targets at once, in four fixed slots per target.

    Parameters
    ----------
    positions : array_like, shape (N, 3)
        Gripper points ``p`` [m] in the base frame.
    pitch : float or array_like, shape (N,)
        Pitch ``psi = q2 + q3 + q4`` [rad] of each target.
    roll : float or array_like, shape (N,)
        The wrist roll ``q5`` [rad].

    Returns
    -------
    IKSolutions
        With fields ``q`` and ``ok``:
    q : ndarray, shape (N, 4, 5)
        Joint vectors [rad], wrapped to (-pi, pi] (but an angle whose turn by 2 pi lies
        within :data:`LIMITS` while it does not, such as q4 = -pi, is given as that turn: the
        limits are closed intervals on the true angle), in the slots of :data:`IK_BRANCHES`:
        forward family (``q1 = atan2(p_y, p_x)``) elbow up, elbow down, then the back family
        (``q1 + pi``, the arm reaching back over its base) elbow up, elbow down. The elbow's
        label is the sign of ``s3 = sin q3`` in joint space: "elbow up" is ``s3 <= 0``, the
        elbow above the straight line from the shoulder to the wrist while the wrist lies in
        front of the shoulder (``u > 0`` in the family's plane; behind it, ``u < 0``, the same
        solution has its elbow below that line). A solution keeps its label while the target
        moves, except where the elbows meet (the arm fully stretched or folded) or where the
        gripper point crosses the base axis (there the forward and back families swap); so a
        path that stays in one slot is continuous, and :func:`lib.arm_paths.line_trajectory`
        also follows a continuous path through those two exceptions. A slot with no solution
        is NaN.
    ok : ndarray of bool, shape (N, 4)
        Which slots hold a solution. At the edge of a family's reach the two elbows coincide
        and only the elbow-up slot is filled.

    Raises
    ------
    ValueError
        If ``positions`` is not (N, 3), ``pitch`` or ``roll`` does not match N, or any value
        is not finite.

    Notes
    -----
    Report eqs. 1.16-1.20, corrected. The waist angle comes from the gripper point's
    projection on the base plane; the wrist point is the gripper point moved back by ``d5``
    along the approach axis, ``(u, v) = (w + d5 sin psi, p_z - d1 - d5 cos psi)`` in the arm's
    plane, with ``w = +-sqrt(p_x^2 + p_y^2)`` for the two families; the shoulder and elbow
    solve the planar two-link problem ``u = a3 c2 + a4 c23``, ``v = a3 s2 + a4 s23``; then
    ``q4 = psi - q2 - q3`` and ``q5 = roll``. Two conventions cover the degenerate cases:
    a gripper point on the base axis (within :data:`AXIS_TOL`) can be reached with any
    ``q1``, and gets ``q1 = 0`` (forward) and ``pi`` (back); a wrist point at the shoulder
    (possible because ``a3 = a4``) can be reached with any ``q2``, and gets ``q2 = 0``.
    """
    p = finite_array(positions, "positions", last=3)
    if p.ndim != 2:
        raise ValueError(f"positions must have shape (N, 3), got shape {p.shape}")
    n = p.shape[0]
    psi = finite_array(pitch, "pitch")
    r = finite_array(roll, "roll")
    for name, value in (("pitch", psi), ("roll", r)):
        if value.ndim > 1 or (value.ndim == 1 and value.shape[0] != n):
            raise ValueError(f"{name} must be a scalar or have shape ({n},), got {value.shape}")
    psi = np.broadcast_to(psi, (n,))
    r = np.broadcast_to(r, (n,))
    both = np.stack([psi, psi], axis=1)
    rolls = np.stack([r, r], axis=1)
    return IKSolutions(*_solve(p, _q1_from_position(p), both, rolls))


def ik(position, pitch, roll=0.0):
    """Every joint vector that puts the gripper at ``position`` with pitch ``pitch``.

    Parameters
    ----------
    position : array_like, shape (3,)
        The gripper point ``p`` [m] in the base frame.
    pitch : float
        ``psi = q2 + q3 + q4`` [rad]; ``-pi/2`` is a horizontal approach.
    roll : float
        The wrist roll ``q5`` [rad].

    Returns
    -------
    ndarray, shape (k, 5)
        The ``k`` solutions (0 to 4) [rad], in the order of :data:`IK_BRANCHES` with the empty
        slots left out. Joint limits do not filter them: use :func:`within_limits`.

    Raises
    ------
    ValueError
        If ``position`` is not three finite numbers, or ``pitch`` or ``roll`` not finite.

    Notes
    -----
    See :func:`ik_batch` for the method and the conventions at the degenerate points.

    Examples
    --------
    A target 0.2 m in front of the base at shoulder height, approached horizontally: the back
    family cannot reach it; of the two forward elbows only the elbow-up one is within limits.

    >>> q = ik([0.2, 0.0, 0.1], np.radians(-90))
    >>> np.degrees(q).round(6) + 0.0
    array([[   0.,   60., -120.,  -30.,    0.],
           [   0.,  -60.,  120., -150.,    0.]])
    >>> within_limits(q).tolist()
    [True, False]
    """
    p = finite_array(position, "position", shape=(3,))
    psi, r = number(pitch, "pitch"), number(roll, "roll")
    q, ok = _solve(
        p[None, :], _q1_from_position(p[None, :]), np.full((1, 2), psi), np.full((1, 2), r)
    )
    return q[0][ok[0]]


def ik_pose(T, *, tol=1e-9):
    """Every joint vector whose :func:`fk` equals the full pose ``T``.

    A five-joint arm cannot take every orientation: its approach axis ``z5`` must lie in the
    vertical plane through the base axis that holds the gripper point. Each waist family then
    has its own pitch and roll, read off ``T``.

    Parameters
    ----------
    T : array_like, shape (4, 4)
        Target pose of frame 5 in the base frame (a rigid transform; translation in metres).
    tol : float
        Tolerance for the checks on ``T`` (orthonormality, the approach axis in the plane),
        at least 1e-15.

    Returns
    -------
    ndarray, shape (k, 5)
        The solutions [rad], ordered as in :func:`ik`.

    Raises
    ------
    ValueError
        If ``T`` is not a finite rigid transform, or its orientation is one the arm cannot
        take (the message gives the approach axis's component across the arm's plane).
    """
    T = finite_array(T, "T", shape=(4, 4))
    tol = positive(tol, "tol")
    if tol < 1e-15:
        raise ValueError(f"tol must be at least 1e-15 (rounding alone exceeds less), got {tol:g}")
    R = T[:3, :3]
    if not (
        np.allclose(R.T @ R, np.eye(3), atol=tol)
        and np.linalg.det(R) > 0
        and np.allclose(T[3], [0, 0, 0, 1], atol=tol)
    ):
        raise ValueError("T must be a rigid transform: orthonormal rotation, last row 0 0 0 1")
    p, a = T[:3, 3], R[:, 2]
    # the arm's plane: through the gripper point, else through the approach axis, else free
    if np.hypot(p[0], p[1]) > AXIS_TOL:
        q1 = np.arctan2(p[1], p[0])
    elif np.hypot(a[0], a[1]) > tol:
        q1 = np.arctan2(-a[1], -a[0])
    else:
        q1 = 0.0
    c1, s1 = np.cos(q1), np.sin(q1)
    across = -s1 * a[0] + c1 * a[1]
    if abs(across) > tol:
        raise ValueError(
            "T has an orientation the 5-joint arm cannot take: its approach axis z5 leaves "
            f"the vertical plane through the base axis and the gripper point by {across:.3g} "
            "(the component of z5 across that plane must be 0)"
        )
    psi, roll = np.empty(2), np.empty(2)
    for k, sign in enumerate((1.0, -1.0)):  # forward family, then back (q1 + pi)
        psi[k] = np.arctan2(-sign * (c1 * a[0] + s1 * a[1]), a[2])
        R_0_4 = _rotation_0_4(q1 + (0.0 if k == 0 else np.pi), psi[k])
        R_4_5 = R_0_4.T @ R  # = R_x(-90 deg) R_z(q5)
        roll[k] = np.arctan2(-R_4_5[2, 0], R_4_5[0, 0])
    q, ok = _solve(p[None, :], np.array([q1]), psi[None, :], roll[None, :])
    return q[0][ok[0]]


def _rotation_0_4(q1, psi):
    # R_z(q1) R_x(90 deg) R_z(psi): joints 2-4 are parallel, so only their sum matters
    c1, s1, cp, sp = np.cos(q1), np.sin(q1), np.cos(psi), np.sin(psi)
    return np.array([[c1 * cp, -c1 * sp, s1], [s1 * cp, -s1 * sp, -c1], [sp, cp, 0.0]])


# --------------------------------------------------------------------------------------------
# Why a target is or is not reached
# --------------------------------------------------------------------------------------------

#: the two waist families of :data:`IK_BRANCHES`, as the explanations name them
FAMILIES = ("forward", "back")


def pitch_arcs(positions):
    """The pitches at which each gripper point has an IK solution (joint limits aside).

    As the pitch ``psi`` turns, the wrist point of a family circles the gripper point at the
    distance ``d5`` in the arm's plane, so its squared distance from the shoulder is
    ``D^2 + d5^2 + 2 d5 D sin(psi - beta)`` with ``D`` the gripper point's distance from the
    shoulder and ``beta = atan2(p_z - d1, w)`` (``w = +-sqrt(p_x^2 + p_y^2)``, the family).
    The family reaches where that distance lies within ``[|a3 - a4|, a3 + a4]``: at most two
    arcs of pitch per family. (:func:`ik_batch` counts a wrist within :data:`EDGE_TOL` of
    that span as on it, and so does this span: at full reach an arc is a window of a few
    microradians, not a point that rounding may lose.)

    Parameters
    ----------
    positions : array_like, shape (..., 3)
        Gripper points ``p`` [m] in the base frame.

    Returns
    -------
    PitchArcs
        ``arcs`` (..., 4, 2): closed arcs ``[start, end]`` [rad], the forward family's two,
        then the back family's (the order of :data:`FAMILIES`); ``start`` lies in (-pi, pi],
        ``end - start`` in [0, 2 pi] (an arc may pass through pi); an arc that does not exist
        is NaN, and ``ok`` (..., 4) says which exist. A pitch ``psi`` lies on an arc when
        ``(psi - start) mod 2 pi <= end - start`` (:meth:`PitchArcs.contains`); :func:`ik`
        returns a solution exactly at the pitches on some arc.

    Raises
    ------
    ValueError
        If ``positions`` does not end in a dimension of 3 or holds NaN or inf.
    """
    p = finite_array(positions, "positions", last=3)
    rho = np.hypot(p[..., 0], p[..., 1])
    h = p[..., 2] - D1
    dist = np.hypot(rho, h)
    # ik_batch solves a wrist up to EDGE_TOL beyond the links' reach. At full reach that
    # allowance is a window of microradians of pitch, which the arcs must hold too, or a
    # point ik solves would show no arc; half of it keeps an arc's ends (rounded) inside it.
    slack = EDGE_TOL / 2
    longest, shortest = A3 + A4 + slack, max(abs(A3 - A4) - slack, 0.0)
    at_shoulder = dist == 0
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(at_shoulder, 1.0, 2 * D5 * dist)
        base = dist**2 + D5**2
        s_hi = np.where(
            at_shoulder, np.where(D5 <= longest, np.inf, -np.inf), (longest**2 - base) / scale
        )
        s_lo = np.where(
            at_shoulder, np.where(D5 >= shortest, -np.inf, np.inf), (shortest**2 - base) / scale
        )
    out = np.full(p.shape[:-1] + (4, 2), np.nan)
    hi_on, lo_on = s_hi < 1, s_lo > -1
    none = (s_hi < -1) | (s_lo > 1) | (s_lo > s_hi)
    big_a = np.arcsin(np.clip(s_hi, -1, 1))
    big_b = np.arcsin(np.clip(s_lo, -1, 1))
    # arcs in t = psi - beta: both bounds [B, A] and [pi - A, pi - B]; the upper bound alone
    # [-pi - A, A]; the lower alone [B, pi - B]; neither, the whole turn
    first_start = np.select([hi_on & lo_on, hi_on, lo_on], [big_b, -np.pi - big_a, big_b], -np.pi)
    first_end = np.select([hi_on & lo_on, hi_on, lo_on], [big_a, big_a, np.pi - big_b], np.pi)
    both = hi_on & lo_on & ~none
    for f, w in enumerate((rho, -rho)):
        beta = np.arctan2(h, w)
        for k, (start, end, exists) in enumerate(
            (
                (first_start, first_end, ~none),
                (np.pi - big_a, np.pi - big_b, both),
            )
        ):
            lo = dh.wrap(start + beta)
            out[..., 2 * f + k, 0] = np.where(exists, lo, np.nan)
            out[..., 2 * f + k, 1] = np.where(exists, lo + (end - start), np.nan)
    return PitchArcs(out, ~np.isnan(out[..., 0]))


def _on_arcs(arcs, psi):
    """(...) bool: whether pitch ``psi`` (...) lies on one of ``arcs`` (..., k, 2)."""
    # the pitch as an angle the way ik takes it, through its sine and cosine: a pitch of
    # 1e15 rad differs from its reduction mod the float 2 pi by hundredths of a radian, which
    # would put it on an arc that ik does not solve
    psi = np.arctan2(np.sin(psi), np.cos(psi))
    with np.errstate(invalid="ignore"):
        offset = np.mod(psi[..., None] - arcs[..., 0], 2 * np.pi)
        return np.any(offset <= arcs[..., 1] - arcs[..., 0] + 1e-12, axis=-1)


@dataclass(frozen=True, eq=False)
class PitchArcs:
    """The answer of :func:`pitch_arcs`: ``arcs`` (..., 4, 2) [rad], NaN where ``ok``
    (..., 4) is False; both read-only."""

    arcs: np.ndarray
    ok: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "arcs", frozen(self.arcs))
        object.__setattr__(self, "ok", frozen(self.ok))

    def contains(self, pitch):
        """(...) bool: whether each point's pitch ``pitch`` [rad] (a scalar or (...)) lies
        on one of its arcs, i.e. whether :func:`ik` solves it. Raises ``ValueError`` if
        ``pitch`` is not finite or does not broadcast to the points."""
        psi = finite_array(pitch, "pitch")
        shape = self.ok.shape[:-1]
        try:
            psi = np.broadcast_to(psi, shape)
        except ValueError:
            raise ValueError(
                f"pitch must be a scalar or have shape {shape}, got {psi.shape}"
            ) from None
        return _on_arcs(self.arcs, psi)


def merge_arcs(arcs):
    """The union of arcs of pitch, as disjoint arcs in increasing order of their start.

    Parameters
    ----------
    arcs : array_like, shape (k, 2)
        Arcs ``[start, end]`` [rad], as in :attr:`PitchArcs.arcs` of one point (NaN rows are
        skipped).

    Returns
    -------
    ndarray, shape (m, 2)
        Disjoint arcs, ``start`` in (-pi, pi]; the whole turn is ``[[-pi, pi]]``.

    Raises
    ------
    ValueError
        If ``arcs`` is not (k, 2), or an arc runs backward or more than a whole turn.
    """
    arcs = finite_array(arcs, "arcs", last=2, allow_nan=True)
    if arcs.ndim != 2:
        raise ValueError(f"arcs must have shape (k, 2), got shape {arcs.shape}")
    arcs = arcs[~np.isnan(arcs).any(axis=1)]
    length = arcs[:, 1] - arcs[:, 0]
    if np.any(length < 0) or np.any(length > 2 * np.pi + 1e-9):
        raise ValueError(
            "arcs must each run forward by at most a whole turn (0 <= end - start <= 2 pi)"
        )
    if np.any(length >= 2 * np.pi - 1e-12):
        return np.array([[-np.pi, np.pi]])
    start = dh.wrap(arcs[:, 0])
    order = np.argsort(start, kind="stable")
    merged = []
    for s, e in zip(start[order], (start + length)[order], strict=True):
        if merged and s <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], e)
        else:
            merged.append([s, e])
    # an arc through pi may reach round to the first ones
    while len(merged) > 1 and merged[-1][1] >= merged[0][0] + 2 * np.pi:
        first = merged.pop(0)
        merged[-1][1] = max(merged[-1][1], first[1] + 2 * np.pi)
    if merged and merged[-1][1] - merged[-1][0] >= 2 * np.pi - 1e-12:
        return np.array([[-np.pi, np.pi]])
    return np.array(merged, dtype=float).reshape(-1, 2)


@dataclass(frozen=True, eq=False)
class IKExplanation:
    """The answer of :func:`ik_explain`: the IK solutions of one target and why there are
    no more.

    ``reason`` is ``"reached"`` (a solution within :data:`LIMITS`), ``"limits"`` (solutions,
    every one outside a joint limit) or ``"reach"`` (no solution: each family's wrist point
    lies beyond the links' reach). ``q`` (k, 5) [rad] and ``branches`` (k,) are the solutions
    as :func:`ik` orders them, ``outside`` (k, 5) bool marks each joint outside its range;
    ``wrist`` (2, 3) [m] is the wrist centre of each family of :data:`FAMILIES` in the base
    frame, ``wrist_distance`` (2,) [m] its distance from the shoulder (0, 0, d1), ``reach``
    the links' span ``(|a3 - a4|, a3 + a4)``; ``arcs`` (m, 2) [rad] are the pitches at which
    the point has a solution (:func:`merge_arcs` of :func:`pitch_arcs`' arcs), ``nearest_pitch``
    [rad] the one of them nearest the pitch asked for (the lower of two as near; NaN when the point
    has none).
    """

    position: np.ndarray
    pitch: float
    q: np.ndarray
    branches: tuple
    outside: np.ndarray
    wrist: np.ndarray
    wrist_distance: np.ndarray
    reach: tuple
    arcs: np.ndarray
    nearest_pitch: float

    def __post_init__(self):
        for name in ("position", "q", "outside", "wrist", "wrist_distance", "arcs"):
            object.__setattr__(self, name, frozen(getattr(self, name)))

    @property
    def reason(self):
        """``"reached"``, ``"limits"`` or ``"reach"``."""
        if not len(self.q):
            return "reach"
        return "limits" if self.outside.any(axis=1).all() else "reached"

    @property
    def lines(self):
        """The explanation in short lines of text (degrees and metres), for a figure."""
        deg = np.degrees
        if self.reason == "reach":
            far = " and ".join(
                f"{d:.3f} m ({name})" for d, name in zip(self.wrist_distance, FAMILIES, strict=True)
            )
            lo, hi = self.reach
            span = f"{hi:.3f} m" if lo == 0 else f"{lo:.3f} to {hi:.3f} m"
            out = [
                f"out of reach: wrist centre {far} from the shoulder;",
                f"the links reach {span}",
            ]
            if np.isnan(self.nearest_pitch):
                out.append("no pitch reaches this point")
            else:
                out.append(
                    f"nearest pitch that reaches it: {deg(self.nearest_pitch):.0f} deg"
                    f" (of {format_arcs(self.arcs)})"
                )
            return out
        if self.reason == "limits":
            out = ["every solution breaks a joint limit:"]
            for branch, q, bad in zip(self.branches, self.q, self.outside, strict=True):
                joints = ", ".join(
                    f"q{j + 1} = {deg(q[j]):.0f} deg (range {deg(LIMITS[j, 0]):.0f}"
                    f" to {deg(LIMITS[j, 1]):.0f})"
                    for j in np.flatnonzero(bad)
                )
                out.append(f"{branch}: {joints}")
            return out
        return []


def format_arcs(arcs):
    """Arcs of pitch (m, 2) [rad] as text in whole degrees: ``"-120 to 30 deg"``, arcs
    through 180 deg written with their end turned back (``"150 to -150 deg via 180"``).

    ``arcs`` are as :func:`merge_arcs` returns them: ``start`` in [-pi, pi], each arc running
    forward by at most a whole turn; anything else raises ``ValueError`` (a NaN or inf too).
    """
    arcs = finite_array(arcs, "arcs", last=2)
    if arcs.ndim != 2:
        raise ValueError(f"arcs must have shape (k, 2), got shape {arcs.shape}")
    length = arcs[:, 1] - arcs[:, 0]
    if np.any(length < 0) or np.any(length > 2 * np.pi + 1e-9):
        raise ValueError(
            "arcs must each run forward by at most a whole turn (0 <= end - start <= 2 pi)"
        )
    if np.any(np.abs(arcs[:, 0]) > np.pi + 1e-9):
        raise ValueError("arcs must start within [-pi, pi] (as merge_arcs gives them)")
    if len(arcs) == 1 and arcs[0, 1] - arcs[0, 0] >= 2 * np.pi - 1e-12:
        return "every pitch"
    parts = []
    for s, e in np.degrees(arcs):
        if e > 180:
            parts.append(f"{s:.0f} to {e - 360:.0f} deg via 180")
        else:
            parts.append(f"{s:.0f} to {e:.0f} deg")
    return "; ".join(parts) if parts else "no pitch"


def ik_explain(position, pitch):
    """The IK solutions of one target, and why it has no more (see :class:`IKExplanation`).

    Parameters
    ----------
    position : array_like, shape (3,)
        The gripper point ``p`` [m] in the base frame.
    pitch : float
        ``psi = q2 + q3 + q4`` [rad].

    Returns
    -------
    IKExplanation

    Raises
    ------
    ValueError
        If ``position`` is not three finite numbers or ``pitch`` is not finite.
    """
    p = finite_array(position, "position", shape=(3,))
    psi = number(pitch, "pitch")
    q = ik(p, psi)
    solved = ik_batch(p[None], psi)
    branches = tuple(IK_BRANCHES[j] for j in np.flatnonzero(solved.ok[0]))
    tol = 1e-12
    outside = (q < LIMITS[:, 0] - tol) | (q > LIMITS[:, 1] + tol)
    rho = np.hypot(p[0], p[1])
    q1 = np.arctan2(p[1], p[0]) if rho > AXIS_TOL else 0.0
    c1, s1 = np.cos(q1), np.sin(q1)
    wrist = np.empty((2, 3))
    for f, sign in enumerate((1.0, -1.0)):
        # the family's in-plane wrist (u, v) along its own facing (sign c1, sign s1)
        u = sign * rho + D5 * np.sin(psi)
        wrist[f] = [sign * u * c1, sign * u * s1, p[2] - D5 * np.cos(psi)]
    distance = np.hypot(np.hypot(wrist[:, 0], wrist[:, 1]), wrist[:, 2] - D1)
    arcs = merge_arcs(pitch_arcs(p).arcs)
    if len(arcs):
        ends = np.concatenate([arcs[:, 0], arcs[:, 1]])
        # the pitch as ik takes it, through its sine and cosine (as _on_arcs does), in
        # (-pi, pi] as every angle of lib (dh.wrap): -180 deg is told as 180
        angle = float(dh.wrap(np.arctan2(np.sin(psi), np.cos(psi))))
        if _on_arcs(arcs, np.asarray(angle)):
            nearest = angle
        else:
            # the nearest end; of two as near (to 1e-9 rad), the lower pitch
            ends = dh.wrap(ends)
            gap = np.abs(dh.wrap(ends - angle))
            near = gap <= gap.min() + 1e-9
            nearest = ends[near].min()
    else:
        nearest = np.nan
    return IKExplanation(
        position=p,
        pitch=psi,
        q=q,
        branches=branches,
        outside=outside,
        wrist=wrist,
        wrist_distance=distance,
        reach=(abs(A3 - A4), A3 + A4),
        arcs=arcs,
        nearest_pitch=float(nearest),
    )
