"""The Lynxmotion AL5B arm as a value: its modified-DH model, joint limits, forward kinematics,
workspace, inverse kinematics. Paths of the arm (straight lines, clearance, detours) live in
:mod:`lib.arm_paths`.

:class:`Arm` is any arm of the AL5B's kinematic structure (five revolute joints: a vertical
waist, then parallel shoulder, elbow and wrist-pitch axes, then the wrist roll), given by its
lengths ``d1, a3, a4, d5`` and joint limits; every method reads the arm it is called on, so a
variant is one ``dataclasses.replace`` away:

>>> longer = dataclasses.replace(AL5B, a4=0.15)
>>> (longer.fk(np.radians([0, 90, 0, -90, 0]))[:3, 3].round(12) + 0.0).tolist()
[0.0, 0.0, 0.45]

:data:`AL5B` is the report's Table 1.1 with its typo mended (link 5 has offset ``d5``, not
``d1``; see eq. 1.7): every length is 0.1 m. The module-level functions (``fk``, ``ik``, ...)
and constants (``D1``, ``LIMITS``, ...) are the AL5B's, kept as shortcuts. Angles are
radians, lengths metres; arrays are batched over leading dimensions, so ``q`` of shape
``(..., 5)`` gives ``(..., 4, 4)``.
"""

import dataclasses
import enum
from dataclasses import dataclass

import numpy as np

from lib import dh
from lib._checks import (
    MAX_VALUES,
    count,
    finite_array,
    frozen,
    number,
    positive,
    within_budget,
)

N_JOINTS = 5

#: The link twists ``alpha_{i-1}`` [rad] of the AL5B's structure (Table 1.1): the waist axis
#: vertical, shoulder, elbow and wrist pitch parallel and horizontal, the roll along the tool.
ALPHA = np.radians([0.0, 90.0, 0.0, 0.0, -90.0])
ALPHA.setflags(write=False)

#: The AL5B's joint limits [rad], rows q1..q5, columns (lower, upper). q1..q4 are Table 1.3.
#: Table 1.3 gives no range for q5 (it turns the gripper about its own axis and moves no
#: point of the arm); the book takes the wrist-rotate servo's 180 degree travel.
_AL5B_LIMITS = np.radians(
    [
        [-90.0, 90.0],
        [0.0, 180.0],
        [-135.0, 45.0],
        [-180.0, 0.0],
        [-90.0, 90.0],
    ]
)

#: Slots of the inverse kinematics, in order (see :meth:`Arm.ik`).
IK_BRANCHES = ("forward, elbow up", "forward, elbow down", "back, elbow up", "back, elbow down")
#: the two waist families of :data:`IK_BRANCHES`, as the explanations name them
FAMILIES = ("forward", "back")


class IKReason(enum.StrEnum):
    """Why a target has the IK solutions it has (equal to its string, for JSON)."""

    #: a solution within the joint limits
    REACHED = "reached"
    #: solutions, every one outside a joint limit
    LIMITS = "limits"
    #: no solution: each family's wrist point lies beyond the links' reach
    REACH = "reach"


#: The floats per configuration that the functions of an arm hold at their peak (measured
#: with tracemalloc: ``frames`` 181, ``fk`` 26, ``position`` 14; ``pitch`` and
#: ``within_limits`` hold the angles' copy). A view or a broadcast of more configurations
#: than ``MAX_VALUES`` allows is refused from its shape, before any copy.
_VALUES_PER_CONFIGURATION = {"fk": 26, "frames": 184, "position": 16, "pitch": 6, "limits": 6}
#: Floats per gripper point of :meth:`Arm.pitch_arcs` at its peak (measured 37).
_ARCS_VALUES_PER_POINT = 40


def _rows_within_budget(value, name, per_row):
    """``ValueError`` naming ``name`` when an array's rows (all but its last axis) times
    ``per_row`` floats exceed the memory budget: read from its shape alone, so a broadcast
    view of 10^8 rows is refused before it is copied."""
    shape = value.shape if hasattr(value, "shape") else None
    if shape is not None and len(shape):
        rows = 1
        for n in shape[:-1]:  # exact, in Python integers
            rows *= n
        within_budget(rows * per_row, name, "values")


def _q(q, what):
    """``q`` as a float array (..., 5), its size checked first (:func:`_rows_within_budget`)."""
    _rows_within_budget(q, "q", _VALUES_PER_CONFIGURATION[what])
    return finite_array(q, "q", last=N_JOINTS)


def _length(value, name, *, allow_zero=False):
    return positive(value, name, allow_zero=allow_zero)


@dataclass(frozen=True, eq=False)
class Arm:
    """An arm of the AL5B's kinematic structure; the defaults are the AL5B (Table 1.1).

    ``d1`` is the shoulder's height above the base [m], ``a3`` the upper arm, ``a4`` the
    forearm, ``d5`` the wrist-to-gripper-point distance [m]; ``limits`` the joint ranges
    (5, 2) [rad], rows q1..q5, columns (lower, upper); ``rel_tol`` the tolerance, relative
    to the links' span ``a3 + a4``, within which a wrist point counts as on the edge of the
    links' reach (``edge_tol``) and a point as on the base axis or at the shoulder
    (``axis_tol``): 1e-12 m for the AL5B, and scaled with the arm. The DH table is
    ``alpha = (0, 90, 0, 0, -90) deg``, ``a = (0, 0, a3, a4, 0)``, ``d = (d1, 0, 0, 0, d5)``.

    Two arms are equal when their lengths, limits and tolerance are. Non-finite or negative
    lengths (``a3``, ``a4``, ``d5`` must be positive, ``d1`` at least 0), limits that are not
    (5, 2), run backward or span more than a whole turn raise ``ValueError``.

    >>> AL5B.a4, Arm(a4=0.2).a4
    (0.1, 0.2)
    """

    d1: float = 0.1
    a3: float = 0.1
    a4: float = 0.1
    d5: float = 0.1
    limits: np.ndarray = dataclasses.field(default_factory=lambda: _AL5B_LIMITS.copy())
    rel_tol: float = 5e-12

    def __post_init__(self):
        object.__setattr__(self, "d1", _length(self.d1, "d1", allow_zero=True))
        for name in ("a3", "a4", "d5"):
            object.__setattr__(self, name, _length(getattr(self, name), name))
        limits = finite_array(self.limits, "limits", shape=(N_JOINTS, 2))
        width = limits[:, 1] - limits[:, 0]
        if np.any(width < 0) or np.any(width > 2 * np.pi):
            raise ValueError(
                "limits must give each joint a range (lower, upper) with 0 <= upper - lower "
                f"<= 2 pi, got {limits.tolist()}"
            )
        object.__setattr__(self, "limits", frozen(limits))
        rel_tol = _length(self.rel_tol, "rel_tol")
        if rel_tol >= 1e-3:
            raise ValueError(f"rel_tol must be below 1e-3, got {rel_tol:g}")
        object.__setattr__(self, "rel_tol", rel_tol)

    def _key(self):
        return (self.d1, self.a3, self.a4, self.d5, self.limits.tobytes(), self.rel_tol)

    def __eq__(self, other):
        return isinstance(other, Arm) and self._key() == other._key()

    def __hash__(self):
        return hash(self._key())

    # ---------------------------------------------------------------- the model
    @property
    def alpha(self):
        """Link twists ``alpha_{i-1}`` (5,) [rad]."""
        return ALPHA

    @property
    def a(self):
        """Link lengths ``a_{i-1}`` (5,) [m]: ``(0, 0, a3, a4, 0)``."""
        return frozen([0.0, 0.0, self.a3, self.a4, 0.0])

    @property
    def d(self):
        """Link offsets ``d_i`` (5,) [m]: ``(d1, 0, 0, 0, d5)``."""
        return frozen([self.d1, 0.0, 0.0, 0.0, self.d5])

    @property
    def span(self):
        """The links' span ``a3 + a4`` [m], the length the tolerances scale with."""
        return self.a3 + self.a4

    @property
    def edge_tol(self):
        """A wrist point within this distance [m] of the edge of a family's reach (``a3 +
        a4`` or ``|a3 - a4|`` from the shoulder) counts as on it: the two elbows coincide
        there. ``rel_tol * (a3 + a4)``."""
        return self.rel_tol * self.span

    @property
    def axis_tol(self):
        """A gripper point closer than this to the base axis [m] counts as on it (q1 is then
        free); likewise a wrist point this close to the shoulder (q2 is then free)."""
        return self.rel_tol * self.span

    @property
    def reach(self):
        """The farthest a gripper point gets from the shoulder ``(0, 0, d1)``: ``a3 + a4 +
        d5`` [m]."""
        return self.a3 + self.a4 + self.d5

    # ---------------------------------------------------------------- the arm as a file
    def to_urdf(self, name="al5b"):
        """The arm as a URDF document (the Unified Robot Description Format of ROS).

        Six links, ``base_link`` (frame 0) and ``link1`` .. ``link5`` (frame ``i`` of the DH
        table; the gripper point is the origin of ``link5``), joined by the revolute joints
        ``q1`` .. ``q5`` about their ``z`` axes, with ``limits`` as their ``lower`` and
        ``upper`` limits. Each joint's origin is its link's modified-DH transform at ``q =
        0``: ``R_x(alpha) T_x(a) R_z(theta) T_z(d) = T_x(a) R_x(alpha) T_z(d) R_z(theta)``,
        so ``xyz = (a, -d sin alpha, d cos alpha)`` and ``rpy = (alpha, 0, 0)``, and the
        joint turns its child by ``R_z(q)``; a URDF library's forward kinematics of the file
        is then :meth:`frames`. The report gives no servo ratings: the required ``effort``
        and ``velocity`` are 1 (N m, rad/s) as placeholders. Lengths in metres.

        Parameters
        ----------
        name : str
            The robot's name in the file, letters, digits, ``_`` and ``-``.

        Returns
        -------
        str
            The URDF document (XML).

        Raises
        ------
        ValueError
            If ``name`` is empty or holds other characters; ``TypeError`` unless a string.

        Examples
        --------
        >>> text = AL5B.to_urdf()
        >>> text.count("<joint "), text.count('type="revolute"')
        (5, 5)
        """
        if not isinstance(name, str):
            raise TypeError(f"name must be a string, got {type(name).__name__}")
        if not name or not all(c.isascii() and (c.isalnum() or c in "_-") for c in name):
            raise ValueError(f"name must be letters, digits, _ and -, got {name!r}")
        links = ["base_link"] + [f"link{i}" for i in range(1, N_JOINTS + 1)]
        out = ['<?xml version="1.0"?>', f'<robot name="{name}">']
        out += [f'  <link name="{link}"/>' for link in links]
        for i, (alpha, a, d) in enumerate(zip(self.alpha, self.a, self.d, strict=True)):
            xyz = (a, -d * np.sin(alpha), d * np.cos(alpha))
            lo, hi = self.limits[i]
            out += [
                f'  <joint name="q{i + 1}" type="revolute">',
                f'    <parent link="{links[i]}"/>',
                f'    <child link="{links[i + 1]}"/>',
                '    <origin xyz="{} {} {}" rpy="{} 0 0"/>'.format(
                    *map(repr, map(float, xyz)), repr(float(alpha))
                ),
                '    <axis xyz="0 0 1"/>',
                f'    <limit lower="{float(lo)!r}" upper="{float(hi)!r}" effort="1" velocity="1"/>',
                "  </joint>",
            ]
        out.append("</robot>")
        return "\n".join(out) + "\n"

    # ---------------------------------------------------------------- forward kinematics
    def fk(self, q):
        """End-effector pose ``T_0_5`` for joint angles ``q`` (report eqs. 1.3-1.9, 1.15).

        Evaluates the closed form of the product of the five link transforms (chapter 1
        derives it with sympy; the tests check it against :func:`lib.dh.chain_transform` and
        the Robotics Toolbox). Joints 2-4 are parallel, so only ``q2 + q3 + q4`` enters the
        rotation: ``R = R_z(q1) R_x(90 deg) R_z(q234) R_x(-90 deg) R_z(q5)``, and the gripper
        point is ``(c1 w, s1 w, d1 + a3 s2 + a4 s23 + d5 c234)`` with ``w = a3 c2 + a4 c23 -
        d5 s234``. About ten times faster than multiplying the 4x4 matrices.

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
            If ``q`` does not end in a dimension of 5, holds NaN or inf, or has so many rows
            that the result would exceed the memory budget (checked from its shape first).

        Examples
        --------
        Upper arm, forearm and gripper all straight up (q2 = 90 deg, q4 = -90 deg, so the
        pitch q2 + q3 + q4 is 0): the gripper point sits on the base axis, 0.4 m above the
        table.

        >>> (AL5B.fk(np.radians([0, 90, 0, -90, 0]))[:3, 3].round(12) + 0.0).tolist()
        [0.0, 0.0, 0.4]
        """
        q = _q(q, "fk")
        shape = q.shape[:-1]
        q = q.reshape(-1, N_JOINTS)
        T = np.empty((len(q), 4, 4))
        # blocks of a few thousand configurations keep the temporaries in the cache: about
        # twice as fast as one pass over a sampled workspace of 10^5 configurations
        for lo in range(0, len(q), _FK_BLOCK):
            self._fk_block(q[lo : lo + _FK_BLOCK], T[lo : lo + _FK_BLOCK])
        return T.reshape(shape + (4, 4))

    def _fk_block(self, q, T):
        """Write the closed-form pose of each row of ``q`` (m, 5) into ``T`` (m, 4, 4)."""
        # the five angles that enter, in one contiguous block: one cos and one sin call
        angles = np.empty((5, len(q)))
        angles[0], angles[1], angles[2] = q[:, 0], q[:, 4], q[:, 1]
        np.add(q[:, 1], q[:, 2], out=angles[3])
        np.add(angles[3], q[:, 3], out=angles[4])
        (c1, c5, c2, c23, c234), (s1, s5, s2, s23, s234) = np.cos(angles), np.sin(angles)
        w = self.a3 * c2 + self.a4 * c23 - self.d5 * s234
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
        T[:, 2, 3] = self.d1 + self.a3 * s2 + self.a4 * s23 + self.d5 * c234
        T[:, 3] = (0.0, 0.0, 0.0, 1.0)

    def frames(self, q):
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
            As :meth:`fk`.
        """
        return dh.chain_frames(self.alpha, self.a, self.d, _q(q, "frames"))

    def position(self, q):
        """End-effector position ``p`` [m], shape ``(..., 3)``, for ``q`` of shape ``(..., 5)``.

        The translation column of :meth:`fk` alone, ``(c1 w, s1 w, d1 + a3 s2 + a4 s23 + d5
        c234)`` with ``w = a3 c2 + a4 c23 - d5 s234``: six sines and cosines instead of ten,
        and no rotation, so several times faster than ``fk(q)[..., :3, 3]`` for a sampled
        workspace. Raises ``ValueError`` as :meth:`fk`.
        """
        q = _q(q, "position")
        q1, q2 = q[..., 0], q[..., 1]
        q23 = q2 + q[..., 2]
        q234 = q23 + q[..., 3]
        w = self.a3 * np.cos(q2) + self.a4 * np.cos(q23) - self.d5 * np.sin(q234)
        z = self.d1 + self.a3 * np.sin(q2) + self.a4 * np.sin(q23) + self.d5 * np.cos(q234)
        return np.stack([np.cos(q1) * w, np.sin(q1) * w, z], axis=-1)

    def pitch(self, q):
        """Pitch ``psi = q2 + q3 + q4`` [rad] of the gripper in the arm's vertical plane.

        ``psi = -pi/2`` is a horizontal approach (the report's "zero elevation"). The
        report's text writes ``q1 + q2 + q3``; the approach axis ``z5 = (-c1 s234, -s1 s234,
        c234)`` says ``q2 + q3 + q4``.

        Examples
        --------
        >>> float(np.degrees(AL5B.pitch(np.radians([90, -45, 65, -45, 0]))).round(9))
        -25.0
        """
        q = _q(q, "pitch")
        return q[..., 1] + q[..., 2] + q[..., 3]

    def within_limits(self, q):
        """Boolean mask: which joint vectors lie within ``limits`` (Table 1.3).

        Parameters
        ----------
        q : array_like, shape (..., 5)
            Joint angles [rad].

        Returns
        -------
        ndarray of bool, shape (...)

        Examples
        --------
        >>> AL5B.within_limits(np.radians([[0, 90, -90, -90, 0], [60, -30, 45, -60, 0]])).tolist()
        [True, False]
        """
        q = _q(q, "limits")
        tol = 1e-12  # [rad] endpoints count as inside despite rounding in np.radians
        return np.all((q >= self.limits[:, 0] - tol) & (q <= self.limits[:, 1] + tol), axis=-1)

    def workspace_configurations(self, samples=18):
        """Every combination of ``samples`` evenly spaced angles per joint q1..q4 (q5 = 0).

        The report's sampled workspace (section 1.1.2): each joint range of
        ``limits`` is split into ``samples`` angles including both ends.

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
        >>> AL5B.workspace_configurations(18).shape
        (104976, 5)
        """
        samples = count(samples, "samples", minimum=2, maximum=MAX_WORKSPACE_SAMPLES)
        axes = [np.linspace(lo, hi, samples) for lo, hi in self.limits[:4]]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 4)
        return np.concatenate([grid, np.zeros((grid.shape[0], 1))], axis=1)

    def workspace(self, samples=18):
        """End-effector positions of :meth:`workspace_configurations`, shape
        ``(samples**4, 3)`` [m]: one batched call of :meth:`position`, no Python loop."""
        return self.position(self.workspace_configurations(samples))

    # ---------------------------------------------------------------- inverse kinematics
    def _into_limits(self, q):
        """Each wrapped angle, or its turn by 2 pi where that lies within ``limits`` and
        the angle itself does not: the joint's true angle (q4 = -pi at its lower limit,
        which :func:`lib.dh.wrap` writes as +pi)."""
        tol = 1e-12
        lo, hi = self.limits[:, 0] - tol, self.limits[:, 1] + tol
        out = q.copy()
        with np.errstate(invalid="ignore"):  # empty slots are NaN and stay so
            outside = (q < lo) | (q > hi)
            for turn in (-2 * np.pi, 2 * np.pi):
                moved = q + turn
                out = np.where(outside & (moved >= lo) & (moved <= hi), moved, out)
        return out

    def _q1_from_position(self, p):
        rho = np.hypot(p[:, 0], p[:, 1])
        return np.where(rho > self.axis_tol, np.arctan2(p[:, 1], p[:, 0]), 0.0)

    def _solve(self, p, q1_forward, psi, roll):
        """Core of the inverse kinematics, batched over N targets and the two waist families.

        ``p`` (N, 3) gripper points, ``q1_forward`` (N,) the waist angle of the forward
        family, ``psi`` and ``roll`` (N, 2) the pitch and q5 of each family. Returns ``q``
        (N, 4, 5) with NaN where a slot has no solution, and the mask ``ok`` (N, 4).
        """
        a3, a4, d1, d5 = self.a3, self.a4, self.d1, self.d5
        n = p.shape[0]
        # the pitch reduced before it meets a length: a pitch of 1e15 rad would otherwise
        # carry its rounding (0.125 rad at that size) into q4 and miss the target
        psi = np.arctan2(np.sin(psi), np.cos(psi))
        roll = np.arctan2(np.sin(roll), np.cos(roll))
        rho = np.hypot(p[:, 0], p[:, 1])
        q1 = np.stack([q1_forward, q1_forward + np.pi], axis=1)  # (N, 2)
        w = np.stack([rho, -rho], axis=1)  # gripper's distance from the axis, along (c1, s1)
        # wrist point in the arm plane: step back from the gripper point by d5 along z5
        u = w + d5 * np.sin(psi)
        v = p[:, 2:3] - d1 - d5 * np.cos(psi)
        # planar two-link problem: u = a3 c2 + a4 c23, v = a3 s2 + a4 s23
        r = np.hypot(u, v)  # shoulder to wrist
        longest, shortest = a3 + a4, abs(a3 - a4)
        tol = self.edge_tol
        reachable = (r <= longest + tol) & (r >= shortest - tol)
        edge = reachable & ((r >= longest - tol) | (r <= shortest + tol))
        c3 = np.clip((r**2 - a3**2 - a4**2) / (2 * a3 * a4), -1.0, 1.0)
        # sin q3 from the factored law of cosines, which keeps its precision where the arm
        # is nearly straight or nearly folded (1 - c3^2 would cancel there)
        s3_squared = (
            np.clip(longest - r, 0, None)
            * (longest + r)
            * np.clip(r - shortest, 0, None)
            * (r + shortest)
        )
        s3_abs = np.sqrt(s3_squared) / (2 * a3 * a4)
        s3_abs[edge] = 0.0
        # the elbow's label is the sign of s3 in joint space, "up" for s3 <= 0: a solution
        # keeps it while the target moves, as long as the arm neither stretches nor folds
        # fully (s3 = 0, where the two elbows meet). A label read off the picture instead
        # (the elbow above the line from shoulder to wrist, s3 * u < 0) would change slot
        # wherever the wrist crosses the vertical through the shoulder (u = 0) while the
        # joints move on smoothly; for u > 0 the two labels agree.
        s3 = np.stack([-s3_abs, s3_abs], axis=-1)  # (N, 2 families, 2 elbows)
        q3 = np.arctan2(s3, c3[..., None])
        toward_wrist = np.where(r > self.axis_tol, np.arctan2(v, u), 0.0)
        along = (r**2 + a3**2 - a4**2) / (2 * a3)  # = a3 + a4 c3, without its cancellation
        q2 = toward_wrist[..., None] - np.arctan2(a4 * s3, along[..., None])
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
        q = self._into_limits(dh.wrap(q).reshape(n, 4, 5))
        ok = ok.reshape(n, 4)
        q[~ok] = np.nan
        return q, ok

    def ik(self, positions, pitch, roll=0.0):
        """Every IK solution of one target or many, in four fixed slots per target.

        Parameters
        ----------
        positions : array_like, shape (3,) or (N, 3)
            Gripper point(s) ``p`` [m] in the base frame.
        pitch : float or array_like, shape (N,)
            Pitch ``psi = q2 + q3 + q4`` [rad] of each target; ``-pi/2`` is a horizontal
            approach. Any finite angle: it is reduced to (-pi, pi] before it meets a length.
        roll : float or array_like, shape (N,)
            The wrist roll ``q5`` [rad].

        Returns
        -------
        IKSolutions
            ``q`` (4, 5) or (N, 4, 5) [rad], ``ok``, ``inside`` (4,) or (N, 4), the slots'
            labels :data:`IK_BRANCHES`, and :attr:`IKSolutions.reason`. The joint vectors
            are wrapped to (-pi, pi] (but an angle whose turn by 2 pi lies within
            ``limits`` while it does not, such as q4 = -pi, is given as that turn: the
            limits are closed intervals on the true angle), in the slots of
            :data:`IK_BRANCHES`: forward family (``q1 = atan2(p_y, p_x)``) elbow up, elbow
            down, then the back family (``q1 + pi``, the arm reaching back over its base)
            elbow up, elbow down. The elbow's label is the sign of ``s3 = sin q3`` in joint
            space: "elbow up" is ``s3 <= 0``, the elbow above the straight line from the
            shoulder to the wrist while the wrist lies in front of the shoulder (``u > 0``
            in the family's plane; behind it, ``u < 0``, the same solution has its elbow
            below that line). A solution keeps its label while the target moves, except
            where the elbows meet (the arm fully stretched or folded; there only the
            elbow-up slot is filled) or where the gripper point crosses the base axis (the
            forward and back families swap); so a path that stays in one slot is
            continuous, and :func:`lib.arm_paths.line_trajectory` also follows a continuous
            path through those two exceptions. A slot with no solution is NaN.

        Raises
        ------
        ValueError
            If ``positions`` is not (3,) or (N, 3), ``pitch`` or ``roll`` does not match N,
            any value is not finite, or N exceeds the memory budget.

        Notes
        -----
        Report eqs. 1.16-1.20, corrected. The waist angle comes from the gripper point's
        projection on the base plane; the wrist point is the gripper point moved back by
        ``d5`` along the approach axis, ``(u, v) = (w + d5 sin psi, p_z - d1 - d5 cos
        psi)`` in the arm's plane, with ``w = +-sqrt(p_x^2 + p_y^2)`` for the two families;
        the shoulder and elbow solve the planar two-link problem ``u = a3 c2 + a4 c23``,
        ``v = a3 s2 + a4 s23``; then ``q4 = psi - q2 - q3`` and ``q5 = roll``. Two
        conventions cover the degenerate cases: a gripper point on the base axis (within
        ``axis_tol``) can be reached with any ``q1``, and gets ``q1 = 0`` (forward) and
        ``pi`` (back); a wrist point at the shoulder (possible when ``a3 = a4``) can be
        reached with any ``q2``, and gets ``q2 = 0``.

        Examples
        --------
        A target 0.2 m in front of the base at shoulder height, approached horizontally:
        the back family cannot reach it; of the two forward elbows only the elbow-up one is
        within limits.

        >>> sol = AL5B.ik([0.2, 0.0, 0.1], np.radians(-90))
        >>> np.degrees(sol.solutions).round(6) + 0.0
        array([[   0.,   60., -120.,  -30.,    0.],
               [   0.,  -60.,  120., -150.,    0.]])
        >>> sol.labels, sol.inside[sol.ok].tolist(), sol.reason
        (('forward, elbow up', 'forward, elbow down'), [True, False], <IKReason.REACHED: 'reached'>)
        """
        _rows_within_budget(positions, "positions", _IK_RESULT_VALUES_PER_TARGET)
        p = finite_array(positions, "positions", last=3)
        if p.ndim not in (1, 2):
            raise ValueError(f"positions must have shape (3,) or (N, 3), got shape {p.shape}")
        single = p.ndim == 1
        p = p.reshape(-1, 3)
        n = p.shape[0]
        within_budget(n * _IK_RESULT_VALUES_PER_TARGET, "positions", "values")
        psi = finite_array(pitch, "pitch")
        r = finite_array(roll, "roll")
        for name, value in (("pitch", psi), ("roll", r)):
            if value.ndim > 1 or (value.ndim == 1 and (single or value.shape[0] != n)):
                want = "a scalar" if single else f"a scalar or have shape ({n},)"
                raise ValueError(f"{name} must be {want}, got shape {value.shape}")
        psi, r = np.broadcast_to(psi, (n,)), np.broadcast_to(r, (n,))
        # solved in blocks whose working set stays within the budget; only the result grows
        # with n (its size was checked above)
        q = np.empty((n, len(IK_BRANCHES), N_JOINTS))
        ok = np.empty((n, len(IK_BRANCHES)), dtype=bool)
        inside = np.empty_like(ok)
        for start in range(0, n, _IK_BLOCK):  # at most n / _IK_BLOCK + 1 blocks
            part = slice(start, start + _IK_BLOCK)
            q[part], ok[part] = self._solve(
                p[part],
                self._q1_from_position(p[part]),
                np.stack([psi[part], psi[part]], axis=1),
                np.stack([r[part], r[part]], axis=1),
            )
            inside[part] = ok[part] & self.within_limits(
                np.where(ok[part][..., None], q[part], 0.0)
            )
        if single:
            q, ok, inside = q[0], ok[0], inside[0]
        return IKSolutions(q=q, ok=ok, inside=inside)

    def ik_pose(self, T, *, tol=1e-9):
        """Every IK solution whose :meth:`fk` equals the full pose ``T``.

        A five-joint arm cannot take every orientation: its approach axis ``z5`` must lie
        in the vertical plane through the base axis that holds the gripper point. Each
        waist family then has its own pitch and roll, read off ``T``.

        Parameters
        ----------
        T : array_like, shape (4, 4)
            Target pose of frame 5 in the base frame (a rigid transform; translation in
            metres).
        tol : float
            Tolerance for the checks on ``T`` (orthonormality, the approach axis in the
            plane: both dimensionless), at least 1e-15.

        Returns
        -------
        IKSolutions
            Of one target, as :meth:`ik` gives them.

        Raises
        ------
        ValueError
            If ``T`` is not a finite rigid transform, or its orientation is one the arm
            cannot take (the message gives the approach axis's component across the arm's
            plane).
        """
        T = finite_array(T, "T", shape=(4, 4))
        tol = positive(tol, "tol")
        if tol < 1e-15:
            raise ValueError(
                f"tol must be at least 1e-15 (rounding alone exceeds less), got {tol:g}"
            )
        R = T[:3, :3]
        if not (
            np.allclose(R.T @ R, np.eye(3), atol=tol)
            and np.linalg.det(R) > 0
            and np.allclose(T[3], [0, 0, 0, 1], atol=tol)
        ):
            raise ValueError("T must be a rigid transform: orthonormal rotation, last row 0 0 0 1")
        p, a = T[:3, 3], R[:, 2]
        # the arm's plane: through the gripper point, else through the approach axis, else free
        if np.hypot(p[0], p[1]) > self.axis_tol:
            q1 = np.arctan2(p[1], p[0])
        elif np.hypot(a[0], a[1]) > tol:
            q1 = np.arctan2(-a[1], -a[0])
        else:
            q1 = 0.0
        c1, s1 = np.cos(q1), np.sin(q1)
        across = -s1 * a[0] + c1 * a[1]
        if abs(across) > tol:
            raise ValueError(
                "T has an orientation the 5-joint arm cannot take: its approach axis z5 "
                "leaves the vertical plane through the base axis and the gripper point by "
                f"{across:.3g} (the component of z5 across that plane must be 0)"
            )
        psi, roll = np.empty(2), np.empty(2)
        for k, sign in enumerate((1.0, -1.0)):  # forward family, then back (q1 + pi)
            psi[k] = np.arctan2(-sign * (c1 * a[0] + s1 * a[1]), a[2])
            R_0_4 = _rotation_0_4(q1 + (0.0 if k == 0 else np.pi), psi[k])
            R_4_5 = R_0_4.T @ R  # = R_x(-90 deg) R_z(q5)
            roll[k] = np.arctan2(-R_4_5[2, 0], R_4_5[0, 0])
        q, ok = self._solve(p[None, :], np.array([q1]), psi[None, :], roll[None, :])
        q, ok = q[0], ok[0]
        inside = ok & self.within_limits(np.where(ok[..., None], q, 0.0))
        return IKSolutions(q=q, ok=ok, inside=inside)

    # ---------------------------------------------------------------- why a target is reached
    def pitch_arcs(self, positions):
        """The pitches at which each gripper point has an IK solution (joint limits aside).

        As the pitch ``psi`` turns, the wrist point of a family circles the gripper point at
        the distance ``d5`` in the arm's plane, so its squared distance from the shoulder is
        ``D^2 + d5^2 + 2 d5 D sin(psi - beta)`` with ``D`` the gripper point's distance from
        the shoulder and ``beta = atan2(p_z - d1, w)`` (``w = +-sqrt(p_x^2 + p_y^2)``, the
        family). The family reaches where that distance lies within ``[|a3 - a4|, a3 +
        a4]``: at most two arcs of pitch per family. (:meth:`ik` counts a wrist within
        ``edge_tol`` of that span as on it, and so does this span: at full reach an arc
        is a window of a few microradians, not a point that rounding may lose.)

        Parameters
        ----------
        positions : array_like, shape (..., 3)
            Gripper points ``p`` [m] in the base frame.

        Returns
        -------
        PitchArcs
            ``arcs`` (..., 4, 2): closed arcs ``[start, end]`` [rad], the forward family's
            two, then the back family's (the order of :data:`FAMILIES`); ``start`` lies in
            (-pi, pi], ``end - start`` in [0, 2 pi] (an arc may pass through pi); an arc that
            does not exist is NaN, and ``ok`` (..., 4) says which exist. A pitch ``psi``
            lies on an arc when ``(psi - start) mod 2 pi <= end - start``
            (:meth:`PitchArcs.contains`); :meth:`ik` returns a solution exactly at the
            pitches on some arc.

        Raises
        ------
        ValueError
            If ``positions`` does not end in a dimension of 3 or holds NaN or inf.
        """
        _rows_within_budget(positions, "positions", _ARCS_VALUES_PER_POINT)
        p = finite_array(positions, "positions", last=3)
        a3, a4, d5 = self.a3, self.a4, self.d5
        rho = np.hypot(p[..., 0], p[..., 1])
        h = p[..., 2] - self.d1
        dist = np.hypot(rho, h)
        # ik solves a wrist up to edge_tol beyond the links' reach. At full reach that
        # allowance is a window of microradians of pitch, which the arcs must hold too, or a
        # point ik solves would show no arc; half of it keeps an arc's ends (rounded) inside.
        slack = self.edge_tol / 2
        longest, shortest = a3 + a4 + slack, max(abs(a3 - a4) - slack, 0.0)
        at_shoulder = dist == 0
        with np.errstate(divide="ignore", invalid="ignore"):
            scale = np.where(at_shoulder, 1.0, 2 * d5 * dist)
            base = dist**2 + d5**2
            s_hi = np.where(
                at_shoulder, np.where(d5 <= longest, np.inf, -np.inf), (longest**2 - base) / scale
            )
            s_lo = np.where(
                at_shoulder,
                np.where(d5 >= shortest, -np.inf, np.inf),
                (shortest**2 - base) / scale,
            )
        out = np.full(p.shape[:-1] + (4, 2), np.nan)
        hi_on, lo_on = s_hi < 1, s_lo > -1
        none = (s_hi < -1) | (s_lo > 1) | (s_lo > s_hi)
        big_a = np.arcsin(np.clip(s_hi, -1, 1))
        big_b = np.arcsin(np.clip(s_lo, -1, 1))
        # arcs in t = psi - beta: both bounds [B, A] and [pi - A, pi - B]; the upper bound
        # alone [-pi - A, A]; the lower alone [B, pi - B]; neither, the whole turn
        first_start = np.select(
            [hi_on & lo_on, hi_on, lo_on], [big_b, -np.pi - big_a, big_b], -np.pi
        )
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

    def ik_explain(self, position, pitch):
        """The IK solutions of one target, and why it has no more (see
        :class:`IKExplanation`).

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
        solved = self.ik(p, psi)
        q = solved.solutions
        tol = 1e-12
        outside = (q < self.limits[:, 0] - tol) | (q > self.limits[:, 1] + tol)
        rho = np.hypot(p[0], p[1])
        q1 = np.arctan2(p[1], p[0]) if rho > self.axis_tol else 0.0
        c1, s1 = np.cos(q1), np.sin(q1)
        wrist = np.empty((2, 3))
        for f, sign in enumerate((1.0, -1.0)):
            # the family's in-plane wrist (u, v) along its own facing (sign c1, sign s1)
            u = sign * rho + self.d5 * np.sin(psi)
            wrist[f] = [sign * u * c1, sign * u * s1, p[2] - self.d5 * np.cos(psi)]
        distance = np.hypot(np.hypot(wrist[:, 0], wrist[:, 1]), wrist[:, 2] - self.d1)
        arcs = merge_arcs(self.pitch_arcs(p).arcs)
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
            branches=solved.labels,
            outside=outside,
            wrist=wrist,
            wrist_distance=distance,
            reach=(abs(self.a3 - self.a4), self.a3 + self.a4),
            arcs=arcs,
            nearest_pitch=float(nearest),
            limits=self.limits,
        )


_FK_BLOCK = 4096
#: Floats per target of :meth:`Arm.ik` at its peak (four slots of five angles, the masks,
#: the temporaries of the two families; measured 152)
_IK_VALUES_PER_TARGET = 160
#: Floats per target of the result of :meth:`Arm.ik` (q of four slots of five angles, two
#: masks of four), which bounds how many targets one call takes; the working set is bounded
#: by solving them in blocks of :data:`_IK_BLOCK`
_IK_RESULT_VALUES_PER_TARGET = 28
_IK_BLOCK = MAX_VALUES // _IK_VALUES_PER_TARGET

#: Floats :meth:`Arm.workspace` holds at its peak per configuration (the grid, the joint
#: vectors and the batched transforms of ``position``; measured 15), the estimate of its
#: memory.
WORKSPACE_VALUES_PER_CONFIGURATION = 16

#: The most angles per joint whose ``samples**4`` configurations fit the memory budget
#: (``MAX_VALUES`` floats): 33, 1.19 million configurations.
MAX_WORKSPACE_SAMPLES = int((MAX_VALUES / WORKSPACE_VALUES_PER_CONFIGURATION) ** 0.25)


def _rotation_0_4(q1, psi):
    # R_z(q1) R_x(90 deg) R_z(psi): joints 2-4 are parallel, so only their sum matters
    c1, s1, cp, sp = np.cos(q1), np.sin(q1), np.cos(psi), np.sin(psi)
    return np.array([[c1 * cp, -c1 * sp, s1], [s1 * cp, -s1 * sp, -c1], [sp, cp, 0.0]])


@dataclass(frozen=True, eq=False)
class IKSolutions:
    """The one answer of the arm's inverse kinematics (:meth:`Arm.ik`, :meth:`Arm.ik_pose`):
    four slots per target, in the order of :data:`IK_BRANCHES`, for one target or N.

    ``q`` (..., 4, 5) [rad] holds the joint vectors (NaN in an empty slot), ``ok`` (..., 4)
    which slots hold one, ``inside`` (..., 4) which of those lie within the arm's joint
    limits; all read-only. The leading shape ``...`` is ``()`` for one target and ``(N,)``
    for N.
    """

    q: np.ndarray
    ok: np.ndarray
    inside: np.ndarray

    #: the slots' labels
    slots = IK_BRANCHES

    def __post_init__(self):
        for name in ("q", "ok", "inside"):
            object.__setattr__(self, name, frozen(getattr(self, name)))

    @property
    def counts(self):
        """(...) int: the number of solutions of each target."""
        return self.ok.sum(axis=-1)

    @property
    def counts_inside(self):
        """(...) int: the number of solutions of each target within the joint limits."""
        return self.inside.sum(axis=-1)

    @property
    def reason(self):
        """Why the target has the solutions it has, an :class:`IKReason` (an array of them,
        shape (N,), for N targets): ``REACHED`` (one within the limits), ``LIMITS``
        (solutions, every one outside a limit) or ``REACH`` (none: beyond the links'
        reach at this pitch)."""
        reason = np.where(
            self.inside.any(axis=-1),
            IKReason.REACHED,
            np.where(self.ok.any(axis=-1), IKReason.LIMITS, IKReason.REACH),
        )
        if reason.ndim == 0:
            return IKReason(str(reason))
        return np.array([IKReason(r) for r in reason], dtype=object)

    def _single(self):
        if self.ok.ndim != 1:
            raise ValueError(
                f"these are the solutions of {self.ok.shape[0]} targets: use of(k) for one"
            )

    @property
    def solutions(self):
        """(k, 5) [rad]: the solutions of a single target, in slot order, empty slots left
        out (``ValueError`` for a batch: use :meth:`of`)."""
        self._single()
        return frozen(self.q[self.ok])

    @property
    def labels(self):
        """The slot label of each of :attr:`solutions` (a tuple of k strings)."""
        self._single()
        return tuple(IK_BRANCHES[j] for j in np.flatnonzero(self.ok))

    def of(self, k):
        """The solutions of target ``k``, shape (m, 5), and their branch labels (m,)."""
        if self.ok.ndim == 1:
            k = count(k, "k", minimum=0, maximum=0)
            return self.q[self.ok], list(self.labels)
        k = count(k, "k", minimum=0, maximum=len(self.ok) - 1)
        return self.q[k][self.ok[k]], [IK_BRANCHES[j] for j in np.flatnonzero(self.ok[k])]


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
    """The answer of :meth:`Arm.pitch_arcs`: ``arcs`` (..., 4, 2) [rad], NaN where ``ok``
    (..., 4) is False; both read-only."""

    arcs: np.ndarray
    ok: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "arcs", frozen(self.arcs))
        object.__setattr__(self, "ok", frozen(self.ok))

    def contains(self, pitch):
        """(...) bool: whether each point's pitch ``pitch`` [rad] (a scalar or (...)) lies
        on one of its arcs, i.e. whether :meth:`Arm.ik` solves it. Raises ``ValueError`` if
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
    """The answer of :meth:`Arm.ik_explain`: the IK solutions of one target and why there
    are no more.

    :attr:`reason` is an :class:`IKReason`. ``q`` (k, 5) [rad] and ``branches`` (k,) are
    the solutions as :meth:`Arm.ik` orders them, ``outside`` (k, 5) bool marks each joint
    outside its range of ``limits`` (5, 2) [rad]; ``wrist`` (2, 3) [m] is the wrist centre
    of each family of :data:`FAMILIES` in the base frame, ``wrist_distance`` (2,) [m] its
    distance from the shoulder (0, 0, d1), ``reach`` the links' span ``(|a3 - a4|, a3 +
    a4)``; ``arcs`` (m, 2) [rad] are the pitches at which the point has a solution
    (:func:`merge_arcs` of :meth:`Arm.pitch_arcs`' arcs), ``nearest_pitch`` [rad] the one
    of them nearest the pitch asked for (the lower of two as near; NaN when the point has
    none). The sentences a panel writes from it live with the panels
    (:func:`lib.widgets.ik_explanation_lines`).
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
    limits: np.ndarray

    def __post_init__(self):
        for name in ("position", "q", "outside", "wrist", "wrist_distance", "arcs", "limits"):
            object.__setattr__(self, name, frozen(getattr(self, name)))

    @property
    def reason(self):
        """:class:`IKReason`: ``REACHED``, ``LIMITS`` or ``REACH``."""
        if not len(self.q):
            return IKReason.REACH
        return IKReason.LIMITS if self.outside.any(axis=1).all() else IKReason.REACHED


#: The AL5B of the report (Table 1.1, corrected; limits of Table 1.3).
AL5B = Arm()

# ---------------------------------------------------------------------------------------------
# The AL5B's shortcuts: the notebooks' names, each the method of AL5B (or its table)
# ---------------------------------------------------------------------------------------------

#: The AL5B's lengths [m] (report: "all link lengths are 0.1 m").
D1, A3, A4, D5 = AL5B.d1, AL5B.a3, AL5B.a4, AL5B.d5
#: The AL5B's DH table: ``alpha_{i-1}`` [rad], ``a_{i-1}`` [m], ``d_i`` [m].
A, D = AL5B.a, AL5B.d
#: The AL5B's joint limits [rad] (5, 2).
LIMITS = AL5B.limits
#: The AL5B's tolerances [m] (see :attr:`Arm.edge_tol`, :attr:`Arm.axis_tol`).
EDGE_TOL, AXIS_TOL = AL5B.edge_tol, AL5B.axis_tol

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

fk = AL5B.fk
frames = AL5B.frames
position = AL5B.position
pitch = AL5B.pitch
within_limits = AL5B.within_limits
workspace_configurations = AL5B.workspace_configurations
workspace = AL5B.workspace
pitch_arcs = AL5B.pitch_arcs
ik_explain = AL5B.ik_explain


def ik_batch(positions, pitch, roll=0.0):
    """The AL5B's :meth:`Arm.ik` of N targets: ``positions`` (N, 3) [m], ``pitch`` and
    ``roll`` scalars or (N,) [rad]; an :class:`IKSolutions` with ``q`` (N, 4, 5)."""
    p = (
        finite_array(positions, "positions", last=3)
        if not hasattr(positions, "shape")
        else positions
    )
    if np.ndim(p) != 2:
        raise ValueError(f"positions must have shape (N, 3), got shape {np.shape(p)}")
    return AL5B.ik(p, pitch, roll)


def ik(position, pitch, roll=0.0):
    """The AL5B's IK solutions of one target as an array (k, 5) [rad], in slot order:
    ``AL5B.ik(position, pitch, roll).solutions`` (see :meth:`Arm.ik`).

    >>> q = ik([0.2, 0.0, 0.1], np.radians(-90))
    >>> np.degrees(q).round(6) + 0.0
    array([[   0.,   60., -120.,  -30.,    0.],
           [   0.,  -60.,  120., -150.,    0.]])
    >>> within_limits(q).tolist()
    [True, False]
    """
    p = finite_array(position, "position", shape=(3,))
    number(pitch, "pitch"), number(roll, "roll")
    return AL5B.ik(p, pitch, roll).solutions


def ik_pose(T, *, tol=1e-9):
    """The AL5B's solutions of a full pose ``T`` (4, 4) as an array (k, 5) [rad]:
    ``AL5B.ik_pose(T, tol=tol).solutions`` (see :meth:`Arm.ik_pose`)."""
    return AL5B.ik_pose(T, tol=tol).solutions
