"""The Lynxmotion AL5B arm: its modified-DH model, joint limits, forward kinematics, workspace.

The model is the report's Table 1.1 with its typo mended (link 5 has offset ``d5``, not
``d1``; see eq. 1.7). Every length is 0.1 m. Angles are radians, lengths metres; arrays are
batched over leading dimensions, so ``q`` of shape ``(..., 5)`` gives ``(..., 4, 4)``.
"""

import numpy as np

from lib import dh
from lib._checks import finite_array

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


def _q(q):
    return finite_array(q, "q", last=N_JOINTS)


def fk(q):
    """End-effector pose ``T_0_5`` for joint angles ``q`` (report eqs. 1.3-1.9).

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
    return dh.chain_transform(ALPHA, A, D, _q(q))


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
    """End-effector position ``p`` [m], shape ``(..., 3)``, for ``q`` of shape ``(..., 5)``."""
    return fk(q)[..., :3, 3]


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
        If ``samples`` is not an integer of at least 2.

    Examples
    --------
    >>> workspace_configurations(18).shape
    (104976, 5)
    """
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
        raise ValueError(f"samples must be an integer of at least 2, got {samples!r}")
    axes = [np.linspace(lo, hi, samples) for lo, hi in LIMITS[:4]]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 4)
    return np.concatenate([grid, np.zeros((grid.shape[0], 1))], axis=1)


def workspace(samples=18):
    """End-effector positions of :func:`workspace_configurations`, shape ``(samples**4, 3)`` [m].

    One batched call of :func:`fk`: no Python loop over configurations.
    """
    return position(workspace_configurations(samples))
