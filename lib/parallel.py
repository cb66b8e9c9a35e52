"""The planar 3-RRR parallel robot of report chapter 2: geometry, IK, workspace, FK, Jacobians.

Three legs A, B, C (indices 0, 1, 2) join the base vertices PB_i to the platform vertices PP_i.
Each leg is an actuated revolute joint at PB_i (angle theta_i from the x axis), a proximal link
of length S_i to the passive elbow M_i, and a distal link of length L to the platform joint
PP_i. Lengths in millimetres, angles in radians (Table 2.1).

A leg reaches a platform joint at distance ``e_i = |PP_i - PB_i|`` from its base joint when
``|S_i - L| <= e_i <= S_i + L``; it then has two elbow branches, theta_i = c_i + d_i (branch 0,
"+") and theta_i = c_i - d_i (branch 1, "-"), where c_i is the direction of PP_i - PB_i and
d_i the base angle of the triangle PB_i M_i PP_i. The choice of branch per leg is the robot's
working mode: eight of them, written as strings such as ``"+-+"`` (legs A, B, C).

Every method takes a platform pose as one array ``(..., 3)`` of ``(x [mm], y [mm], alpha
[rad])``, batched over leading dimensions.

>>> robot = Planar3RRR()
>>> pose = [*robot.centroid, 0.0]
>>> np.degrees(robot.ik(pose, mode="+-+").theta).round(2).tolist()
[76.28, 103.72, -43.72]
"""

from dataclasses import dataclass
from itertools import product

import numpy as np

from lib import dh
from lib._checks import MAX_VALUES, count, finite_array, frozen, positive, within_budget

#: the eight working modes: one branch (0 = "+", 1 = "-") per leg A, B, C
MODES = tuple(product((0, 1), repeat=3))
LEGS = ("A", "B", "C")
#: angle of each platform vertex about the centre at alpha = 0 (phi_i - alpha, eqs 2.4-2.6)
PHI_OFFSETS = np.array([np.pi / 6, 5 * np.pi / 6, 3 * np.pi / 2])
#: residual, in units of the distal length L, below which a forward-kinematics pose counts
#: as closing every loop (:attr:`Planar3RRR.fk_tol` is it in mm): the same robot in other
#: units keeps its poses
FK_RTOL = 1e-11
#: :attr:`Planar3RRR.fk_tol` of Table 2.1's robot (L = 130 mm): 1.3e-9 mm
FK_TOL = FK_RTOL * 130.0
#: two poses of one set of angles closer than REPEAT_RTOL L in position and REPEAT_ANGLE
#: in orientation are one (a double root found twice)
REPEAT_RTOL = 1e-8
REPEAT_ANGLE = 1e-6


#: most numbers an array argument of the robot's methods may hold (1.25e6: over 400,000
#: poses), checked from its shape before it is converted or broadcast: an array view
#: (``np.broadcast_to``) of 10^8 poses is refused before it costs a byte
MAX_ENTRIES = MAX_VALUES // 16


def _array(value, name, **kwargs):
    """``finite_array`` after a size check on the argument as given: a numpy array (or view)
    by its shape, anything else once converted, each at most :data:`MAX_ENTRIES` numbers."""
    shape = getattr(value, "shape", None)
    if not (isinstance(value, np.ndarray) or isinstance(shape, tuple)):
        try:
            value = np.asarray(value)
        except ValueError:  # ragged: finite_array names it
            return finite_array(value, name, **kwargs)
        shape = value.shape
    n = int(np.prod(shape, dtype=object)) if shape else 1
    if n > MAX_ENTRIES:
        raise ValueError(f"{name} must hold at most {MAX_ENTRIES} numbers, got shape {shape}")
    return finite_array(value, name, **kwargs)


def mode_label(mode):
    """The working mode as a string of signs.

    Parameters
    ----------
    mode : str or sequence of three 0/1
        A working mode, ``(b_A, b_B, b_C)`` or already a string such as ``"+-+"``.

    Returns
    -------
    str

    Raises
    ------
    ValueError
        If ``mode`` is not a working mode.

    Examples
    --------
    >>> mode_label((0, 1, 0))
    '+-+'
    """
    return "".join("+-"[b] for b in _check_mode(mode))


@dataclass(frozen=True, eq=False)
class Workspace:
    """A boolean grid of platform centres over ``extent`` = (x_min, x_max, y_min, y_max) [mm].

    ``mask[j, i]`` refers to the point ``(x[i], y[j])`` (rows along y, as ``imshow`` with
    ``origin="lower"`` expects); ``area`` [mm^2] is the number of points times the cell area.
    The arrays are read-only.
    """

    x: np.ndarray
    y: np.ndarray
    mask: np.ndarray
    resolution: float

    def __post_init__(self):
        for name in ("x", "y", "mask"):
            object.__setattr__(self, name, frozen(getattr(self, name)))

    @property
    def extent(self):
        """(x_min, x_max, y_min, y_max) [mm] of the cells around the grid points, for
        ``imshow``."""
        h = self.resolution / 2
        return (self.x[0] - h, self.x[-1] + h, self.y[0] - h, self.y[-1] + h)

    @property
    def area(self):
        """Area [mm^2]: the number of reachable grid points times the cell area."""
        return float(self.mask.sum()) * self.resolution**2


@dataclass(frozen=True, eq=False)
class LegAngles:
    """The answer of :meth:`Planar3RRR.ik`, read-only.

    Without a mode: ``theta`` (..., 3, 2) [rad], ``theta[..., leg, branch]``, and ``elbows``
    (..., 3, 2, 2) [mm]; with a mode: ``theta`` (..., 3) and ``elbows`` (..., 3, 2), that
    mode's branch of each leg.
    """

    theta: np.ndarray
    elbows: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "theta", frozen(self.theta))
        object.__setattr__(self, "elbows", frozen(self.elbows))


@dataclass(frozen=True, eq=False)
class AssemblyModes:
    """The answer of :meth:`Planar3RRR.fk_batch`, read-only: ``poses`` (N, 6, 3) (x [mm],
    y [mm], alpha [rad]) with NaN in an empty slot, ``ok`` (N, 6) which slots hold a pose."""

    poses: np.ndarray
    ok: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "poses", frozen(self.poses))
        object.__setattr__(self, "ok", frozen(self.ok))

    @property
    def counts(self):
        """(N,) int: the number of assembly modes of each row of angles."""
        return self.ok.sum(axis=1)


@dataclass(frozen=True, eq=False)
class SingularityMap:
    """The answer of :meth:`Planar3RRR.singularity_map`: the :class:`Workspace` and the
    normalised ``det_a`` and ``det_b`` on its grid (NaN outside it), read-only."""

    workspace: Workspace
    det_a: np.ndarray
    det_b: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "det_a", frozen(self.det_a))
        object.__setattr__(self, "det_b", frozen(self.det_b))


@dataclass(frozen=True, eq=False)
class PoseCircle:
    """A continuum of forward-kinematics poses (the answer of :meth:`Planar3RRR.pose_circles`).

    With the actuators locked at ``theta`` (3,) [rad], the three circles on which the legs
    hold the platform's centre coincide at the orientation ``alpha`` [rad]: every centre on
    the circle of ``radius`` (= L) [mm] about ``centre`` (2,) [mm] closes all three loops.
    The distal links are then parallel (each is the centre minus ``centre``), and the
    platform translates on that circle at the fixed orientation ``alpha``. Read-only.
    """

    theta: np.ndarray
    centre: np.ndarray
    radius: float
    alpha: float

    def __post_init__(self):
        object.__setattr__(self, "theta", frozen(_array(self.theta, "theta", shape=(3,))))
        object.__setattr__(self, "centre", frozen(_array(self.centre, "centre", shape=(2,))))
        object.__setattr__(self, "radius", positive(self.radius, "radius"))
        object.__setattr__(self, "alpha", float(_array(self.alpha, "alpha", shape=())))

    def poses(self, n=8):
        """``n`` poses (n, 3) (x [mm], y [mm], alpha [rad]) evenly round the circle, the
        first at the circle's point of largest x; ``n`` from 1 to 10^6."""
        n = count(n, "n", minimum=1, maximum=1_000_000)
        t = 2 * np.pi * np.arange(n) / n
        xy = self.centre + self.radius * np.stack([np.cos(t), np.sin(t)], axis=-1)
        return np.concatenate([xy, np.full((n, 1), self.alpha)], axis=-1)


@dataclass(frozen=True)
class Planar3RRR:
    """A planar 3-RRR robot; the defaults are Table 2.1 [mm].

    ``S`` is the proximal length of each leg (one number for all three, or three numbers),
    ``L`` the distal length, ``r`` the radius of the circle through the platform joints and
    ``R`` the side of the base triangle. Non-positive or non-finite lengths raise
    ``ValueError``.

    >>> robot = Planar3RRR()
    >>> robot.S, robot.L, robot.r, round(robot.R, 3)
    ((170.0, 170.0, 170.0), 130.0, 130.0, 502.295)
    """

    S: tuple = (170.0, 170.0, 170.0)
    L: float = 130.0
    r: float = 130.0
    R: float = 290.0 * np.sqrt(3.0)

    def __post_init__(self):
        S = finite_array(self.S, "S")
        S = np.full(3, S) if S.ndim == 0 else S
        if S.shape != (3,):
            raise ValueError(f"S must be one length or three, got shape {S.shape}")
        if np.any(S <= 0):
            raise ValueError(f"S must be positive, got {S.tolist()}")
        object.__setattr__(self, "S", tuple(float(s) for s in S))
        for name in ("L", "r", "R"):
            value = finite_array(getattr(self, name), name)
            if value.shape != () or value <= 0:
                raise ValueError(f"{name} must be one positive length, got {getattr(self, name)!r}")
            object.__setattr__(self, name, float(value))

    @property
    def fk_tol(self):
        """The loop residual [mm] below which a forward-kinematics pose closes every loop:
        :data:`FK_RTOL` times L."""
        return FK_RTOL * self.L

    # ---------------------------------------------------------------- geometry (eqs 2.1-2.6)
    @property
    def base(self):
        """Base joints PB_1..PB_3 as a (3, 2) array [mm] (eqs 2.1-2.3)."""
        R = self.R
        return np.array([[0.0, 0.0], [R, 0.0], [R / 2, np.sqrt(3.0) * R / 2]])

    @property
    def centroid(self):
        """Centre of the base triangle [mm]: the pose (x, y) of the symmetric posture."""
        return self.base.mean(axis=0)

    def platform(self, pose):
        """Platform joints PP_1..PP_3 of poses (eqs 2.4-2.6).

        PP_i = (x, y) - r (cos phi_i, sin phi_i) with phi_i = alpha + (pi/6, 5 pi/6, 3 pi/2):
        the report's three forms all reduce to this one.

        Parameters
        ----------
        pose : array_like, shape (..., 3)
            Platform poses (x [mm], y [mm], alpha [rad]).

        Returns
        -------
        ndarray, shape (..., 3, 2)
            The joints of legs A, B, C [mm].

        Raises
        ------
        ValueError
            If ``pose`` does not end in a dimension of 3 or is not finite.

        Examples
        --------
        >>> Planar3RRR().platform([0.0, 0.0, 0.0])[2].round(6).tolist()
        [0.0, 130.0]
        """
        x, y, alpha = np.moveaxis(_array(pose, "pose", last=3), -1, 0)
        phi = alpha[..., None] + PHI_OFFSETS
        return np.stack(
            [x[..., None] - self.r * np.cos(phi), y[..., None] - self.r * np.sin(phi)], axis=-1
        )

    def _legs(self, pose):
        """Per leg: vector PP_i - PB_i (..., 3, 2), its length e (..., 3) and cos d (..., 3)."""
        v = self.platform(pose) - self.base
        e = np.hypot(v[..., 0], v[..., 1])
        S = np.asarray(self.S)
        with np.errstate(divide="ignore", invalid="ignore"):
            # corrected eqs 2.11-2.13: the angle at PB_i between S and PB_i PP_i
            cos_d = (S**2 + e**2 - self.L**2) / (2 * S * e)
        return v, e, cos_d

    def _angles(self, pose):
        """Both branches theta (..., 3, 2) = c +- d of every leg (eqs 2.7-2.13, corrected),
        and each leg's e (..., 3); meaningful only where :meth:`_leg_ok` holds."""
        v, e, cos_d = self._legs(pose)
        c = np.arctan2(v[..., 1], v[..., 0])  # eqs 2.7-2.10, "- R" inside leg B's x argument
        d = np.arccos(np.clip(cos_d, -1.0, 1.0))
        return np.stack([c + d, c - d], axis=-1), e

    def _leg_ok(self, e):
        S = np.asarray(self.S)
        return (e > 0) & (e >= np.abs(S - self.L)) & (e <= S + self.L)

    # ---------------------------------------------------------------- inverse kinematics
    def legs_reach(self, pose):
        """Whether each leg reaches each pose: ``|S_i - L| <= |PP_i PB_i| <= S_i + L``.

        Parameters
        ----------
        pose : array_like, shape (..., 3)
            Platform poses (x [mm], y [mm], alpha [rad]).

        Returns
        -------
        ndarray of bool, shape (..., 3)
            One entry per leg A, B, C.

        Examples
        --------
        >>> Planar3RRR().legs_reach([0.0, 0.0, 0.0]).tolist()
        [True, False, False]
        """
        _, e, _ = self._legs(pose)
        return self._leg_ok(e)

    def reachable(self, pose):
        """Whether every leg reaches each pose (section 2.2).

        The report's workspace condition: ``|S_i - L| <= |PP_i PB_i| <= S_i + L`` for each leg.

        Parameters
        ----------
        pose : array_like, shape (..., 3)
            Platform poses (x [mm], y [mm], alpha [rad]).

        Returns
        -------
        ndarray of bool, shape (...)

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> robot.reachable([[*robot.centroid, 0.0], [0.0, 0.0, 0.0]]).tolist()
        [True, False]
        """
        return np.all(self.legs_reach(pose), axis=-1)

    def ik(self, pose, mode=None):
        """Active joint angles and elbows of poses (eqs 2.7-2.13, corrected).

        Parameters
        ----------
        pose : array_like, shape (..., 3)
            Platform poses (x [mm], y [mm], alpha [rad]).
        mode : str or sequence of three 0/1, optional
            A working mode (``"+-+"`` or ``(0, 1, 0)``); without it both branches of every
            leg are returned.

        Returns
        -------
        LegAngles
            ``theta`` [rad] and ``elbows`` M [mm]: shapes (..., 3, 2) and (..., 3, 2, 2),
            ``theta[..., leg, branch]`` with branch 0 = c + d and branch 1 = c - d; with a
            ``mode``, (..., 3) and (..., 3, 2).

        Raises
        ------
        ValueError
            Naming the legs that cannot reach the (first such) pose, or for a bad ``pose`` or
            ``mode``.

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> np.round(np.degrees(robot.ik([*robot.centroid, 0.0]).theta), 2)
        array([[  76.28,  -16.28],
               [ 196.28,  103.72],
               [ -43.72, -136.28]])
        """
        pose = _array(pose, "pose", last=3)
        if mode is not None:
            mode = _check_mode(mode)
        theta, e = self._angles(pose)
        bad = ~self._leg_ok(e)
        if bad.any():
            first = np.argwhere(bad.any(axis=-1))[0] if bad.ndim > 1 else ()
            which = np.flatnonzero(bad[tuple(first)])
            legs = ", ".join(f"{LEGS[i]} (|PP PB| = {e[tuple(first)][i]:.3f} mm)" for i in which)
            where = f" {tuple(int(k) for k in first)}" if len(first) else ""
            raise ValueError(
                f"pose{where} {pose[tuple(first)].tolist()} is out of reach of leg(s) {legs}"
            )
        if mode is not None:
            theta = self.mode_angles(theta, mode)
            return LegAngles(theta, self.elbows(theta))
        elbows = self.elbows(np.moveaxis(theta, -1, 0))  # (2 branches, ..., 3, 2)
        return LegAngles(theta, np.moveaxis(elbows, 0, -2))

    def elbows(self, theta):
        """Elbows M_i = PB_i + S_i (cos theta_i, sin theta_i) of the legs.

        Parameters
        ----------
        theta : array_like, shape (..., 3)
            Active angles [rad] of legs A, B, C.

        Returns
        -------
        ndarray, shape (..., 3, 2)
            The elbows [mm].

        Raises
        ------
        ValueError
            If ``theta`` does not end in a dimension of 3 or is not finite.

        Examples
        --------
        >>> Planar3RRR().elbows([0.0, 0.0, 0.0]).tolist()[0]
        [170.0, 0.0]
        """
        theta = _array(theta, "theta", last=3)
        S = np.asarray(self.S)[:, None]
        return self.base + S * np.stack([np.cos(theta), np.sin(theta)], axis=-1)

    def mode_angles(self, theta, mode):
        """The three active angles of a working mode, picked from both branches.

        Parameters
        ----------
        theta : array_like, shape (..., 3, 2)
            Both branches of every leg, as :meth:`ik` gives them without a mode [rad].
        mode : str or sequence of three 0/1
            The working mode.

        Returns
        -------
        ndarray, shape (..., 3)

        Raises
        ------
        ValueError
            If ``theta`` is not (..., 3, 2) or ``mode`` not a working mode.

        Examples
        --------
        >>> Planar3RRR().mode_angles([[1.0, -1.0], [2.0, -2.0], [3.0, -3.0]], "+-+").tolist()
        [1.0, -2.0, 3.0]
        """
        theta = _array(theta, "theta", ndim_min=2)
        if theta.shape[-2:] != (3, 2):
            raise ValueError(
                f"theta must have shape (..., 3, 2), both branches of every leg, "
                f"got shape {theta.shape}"
            )
        mode = _check_mode(mode)
        return theta[..., np.arange(3), list(mode)]

    def working_mode(self, pose, theta):
        """The working mode of one pose with given active angles.

        Branch 0 ("+") has the elbow to the left of the line from PB_i to PP_i.

        Parameters
        ----------
        pose : array_like, shape (3,)
            The pose (x [mm], y [mm], alpha [rad]).
        theta : array_like, shape (3,)
            The active angles [rad].

        Returns
        -------
        tuple of three int
            ``(b_A, b_B, b_C)``, 0 for "+" and 1 for "-".

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> pose = [*robot.centroid, 0.0]
        >>> robot.working_mode(pose, robot.ik(pose, mode="-+-").theta)
        (1, 0, 1)
        """
        pose = _array(pose, "pose", shape=(3,))
        v = self.platform(pose) - self.base
        m = self.elbows(_array(theta, "theta", shape=(3,))) - self.base
        cross = v[:, 0] * m[:, 1] - v[:, 1] * m[:, 0]
        return tuple(int(c < 0) for c in cross)

    # ---------------------------------------------------------------- workspace (section 2.2)
    def workspace(self, alpha, resolution=1.0):
        """The constant-orientation workspace (section 2.2) on a grid.

        The grid covers the box that holds every centre each leg can reach (the centre lies
        within S_i + L of PB_i + r (cos phi_i, sin phi_i)); one vectorised evaluation of
        :meth:`reachable`.

        Parameters
        ----------
        alpha : float
            The platform's orientation [rad].
        resolution : float
            Grid step [mm], positive; the grid may hold at most
            :data:`lib._checks.MAX_VALUES` / 4 points.

        Returns
        -------
        Workspace

        Raises
        ------
        ValueError
            For a non-finite ``alpha``, a non-positive ``resolution``, one larger than the
            robot, or one so fine that the grid would exceed :data:`lib._checks.MAX_VALUES` / 4
            points.

        Examples
        --------
        The symmetric posture's centre lies in the workspace at alpha = 0:

        >>> robot = Planar3RRR()
        >>> ws = robot.workspace(0.0, resolution=5.0)
        >>> i, j = (np.abs(ws.x - robot.centroid[0]).argmin(),
        ...         np.abs(ws.y - robot.centroid[1]).argmin())
        >>> bool(ws.mask[j, i])
        True
        """
        alpha = float(_array(alpha, "alpha", shape=()))
        resolution = positive(resolution, "resolution")
        size = max(self.S) + self.L + self.r + self.R  # larger than any workspace's box
        if resolution > size:
            raise ValueError(
                f"resolution must be at most {size:.6g} mm, the robot's size, got {resolution}"
            )
        phi = alpha + PHI_OFFSETS
        centres = self.base + self.r * np.stack([np.cos(phi), np.sin(phi)], axis=-1)
        reach = np.asarray(self.S) + self.L
        lo = np.max(centres - reach[:, None], axis=0)
        hi = np.min(centres + reach[:, None], axis=0)
        if np.any(hi < lo):
            return Workspace(
                np.array([lo[0]]), np.array([lo[1]]), np.zeros((1, 1), bool), resolution
            )
        with np.errstate(over="ignore"):  # a resolution of 1e-300 overflows to inf: refused
            cells = np.prod((hi - lo) / resolution + 2)
        # the mask and about three float arrays of the grid's size at a time
        within_budget(
            4 * cells,
            "resolution",
            f"values (resolution = {resolution} mm gives {cells:.3g} grid points)",
        )
        # a grid anchored at multiples of the resolution, so refining it nests the points
        x = np.arange(np.floor(lo[0] / resolution), np.ceil(hi[0] / resolution) + 1) * resolution
        y = np.arange(np.floor(lo[1] / resolution), np.ceil(hi[1] / resolution) + 1) * resolution
        # at one orientation, leg i reaches the centre c when |c - centres_i| lies within
        # [|S_i - L|, S_i + L] (|c - centres_i| = |PP_i - PB_i|): three annuli on the grid,
        # from the squared distances along x and y alone, with no trigonometry per point
        S = np.asarray(self.S)
        mask = np.ones((len(y), len(x)), dtype=bool)
        for i in range(3):
            e2 = (y[:, None] - centres[i, 1]) ** 2 + (x[None, :] - centres[i, 0]) ** 2
            mask &= (e2 > 0) & (e2 >= (S[i] - self.L) ** 2) & (e2 <= (S[i] + self.L) ** 2)
        return Workspace(x, y, mask, resolution)

    # ---------------------------------------------------------------- velocities, singularities
    def jacobians(self, pose, theta):
        """Matrices A, B of the velocity relation A (x', y', alpha') = B theta'.

        Differentiating the closure ``|PP_i(x, y, alpha) - M_i(theta_i)|^2 = L^2`` of each leg,
        with w_i = PP_i - M_i the distal link: row i of A is (w_ix, w_iy, -r w_i . u_i') with
        u_i' = (-sin phi_i, cos phi_i), and B = diag(S_i (cos theta_i w_iy - sin theta_i w_ix)).
        det B = 0 where a leg is stretched or folded (the workspace boundary); det A = 0 where
        the three distal links' lines meet in a point or are parallel (the platform gains a
        motion with the actuators locked).

        Parameters
        ----------
        pose : array_like, shape (..., 3)
            Platform poses (x [mm], y [mm], alpha [rad]).
        theta : array_like, shape (..., 3)
            Active angles [rad] of each pose.

        Returns
        -------
        A, B : ndarray, shape (..., 3, 3)
            [mm] and [mm^2] per radian: ``A`` maps the platform's velocity, ``B`` (diagonal)
            the actuators'.

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> pose = np.array([*robot.centroid, 0.0])
        >>> A, B = robot.jacobians(pose, robot.ik(pose, mode="+++").theta)
        >>> bool(np.linalg.det(A) > 0), bool(np.allclose(B, np.diag(np.diag(B))))
        (True, True)
        """
        pose = _array(pose, "pose", last=3)
        theta = _array(theta, "theta", last=3)
        alpha = pose[..., 2]
        w = self.platform(pose) - self.elbows(theta)
        phi = alpha[..., None] + PHI_OFFSETS
        du = np.stack([-np.sin(phi), np.cos(phi)], axis=-1)
        A = np.concatenate([w, -self.r * np.sum(w * du, axis=-1)[..., None]], axis=-1)
        b = np.asarray(self.S) * (np.cos(theta) * w[..., 1] - np.sin(theta) * w[..., 0])
        B = b[..., None] * np.eye(3)
        return A, B

    def singularity_map(self, alpha, mode, resolution=2.0):
        """det A and det B over the workspace grid for one working mode (type 1 and 2
        singular curves, section 2.3).

        Parameters
        ----------
        alpha : float
            The platform's orientation [rad].
        mode : str or sequence of three 0/1
            The working mode.
        resolution : float
            Grid step [mm].

        Returns
        -------
        SingularityMap
            The :class:`Workspace` and ``det_a``, ``det_b`` of its grid's shape, NaN outside
            the workspace, normalised by their largest magnitude there so that they read from
            -1 to 1.

        Raises
        ------
        ValueError
            As :meth:`workspace`, or for a bad ``mode``.

        Examples
        --------
        >>> sm = Planar3RRR().singularity_map(0.0, "+++", resolution=10.0)
        >>> float(np.nanmax(np.abs(sm.det_a))), sm.det_a.shape == sm.workspace.mask.shape
        (1.0, True)
        """
        mode = _check_mode(mode)
        ws = self.workspace(alpha, resolution)
        X, Y = np.meshgrid(ws.x, ws.y)
        x, y = X[ws.mask], Y[ws.mask]
        pose = np.stack([x, y, np.full_like(x, float(alpha))], axis=-1)
        both, _ = self._angles(pose)
        theta = both[..., np.arange(3), list(mode)]  # one branch per leg
        A, B = self.jacobians(pose, theta)
        maps = []
        for det in (np.linalg.det(A), np.linalg.det(B)):
            grid = np.full(X.shape, np.nan)
            scale = np.abs(det).max(initial=0.0)
            # normalised by the largest |det|; a map singular everywhere stays 0
            grid[ws.mask] = det / scale if scale > 0 else det
            maps.append(grid)
        return SingularityMap(ws, maps[0], maps[1])

    # ---------------------------------------------------------------- forward kinematics
    def _closure_coefficients(self, M, samples=8):
        """Fourier coefficients of the eliminant F(alpha) of the forward kinematics.

        ``M`` (N, 3, 2) are elbows in units of L. Returns c (N, samples // 2 + 1), complex,
        with F(alpha) = c_0 + 2 Re sum_k c_k e^{ik alpha}; F is a trigonometric polynomial of
        order 3 (Gosselin's sextic), so 8 samples give its coefficients exactly.
        """
        alpha = 2 * np.pi * np.arange(samples) / samples
        values = self._eliminant(M, alpha[None, :])
        return np.fft.rfft(values, axis=-1) / samples

    def eliminant_terms(self, theta, samples=32):
        """The Fourier coefficients of the forward kinematics' eliminant F(alpha).

        F(alpha) = 0 is the one equation in the platform's angle that the forward kinematics
        solves (see :meth:`fk_batch`). It is a trigonometric polynomial of order 3, so its
        coefficients of order 4 and more vanish: sampling it more often than the eight times
        :meth:`fk_batch` does shows that they do.

        Parameters
        ----------
        theta : array_like, shape (N, 3)
            Active angles [rad] of legs A, B, C.
        samples : int
            How many equally spaced angles F is sampled at, 8 to 4096.

        Returns
        -------
        numpy.ndarray, shape (N, samples // 2 + 1), complex
            c_0 .. c_{samples // 2}, with F(alpha) = c_0 + 2 Re sum_k c_k e^{ik alpha} for
            elbows measured in units of L about their mean.

        Raises
        ------
        ValueError
            For a bad ``theta``, ``samples`` out of range, or more than
            :data:`lib._checks.MAX_VALUES` values in all.
        TypeError
            If ``samples`` is not an integer.

        Examples
        --------
        >>> c = np.abs(Planar3RRR().eliminant_terms([[0.1, 0.2, 0.3]], samples=16))
        >>> c.shape, bool(c[0, 4:].max() < 1e-11 * c.max())
        ((1, 9), True)
        """
        theta = _array(theta, "theta", shape=("N", 3))
        samples = count(samples, "samples", minimum=8, maximum=4096)
        within_budget(theta.shape[0] * samples * 12, "theta", "values (12 a row and sample)")
        elbows = self.elbows(theta)
        M = (elbows - elbows.mean(axis=1, keepdims=True)) / self.L
        return self._closure_coefficients(M, samples)

    def _circle_centres(self, M, alpha):
        """q_i(alpha) = M_i + r u_i(alpha) (..., 3, 2), in units of L: the centre of the
        circle of radius L (1 here) on which the platform's centre must lie for leg i."""
        phi = np.asarray(alpha)[..., None] + PHI_OFFSETS
        return M + (self.r / self.L) * np.stack([np.cos(phi), np.sin(phi)], axis=-1)

    def _eliminant(self, M, alpha):
        """F(alpha) = |N - D q_0|^2 - D^2 for elbows M (N, 3, 2) [L] at angles alpha (N, K).

        Subtracting the loop equation |P - q_0|^2 = 1 of leg A from those of legs B and C
        leaves two equations linear in the centre P, 2 (q_0 - q_i) . P = |q_0|^2 - |q_i|^2;
        Cramer's rule gives P = N / D, and leg A's equation times D^2 is F = 0.
        """
        q = self._circle_centres(M[:, None], alpha)  # (N, K, 3, 2)
        A = 2 * (q[..., :1, :] - q[..., 1:, :])  # (N, K, 2, 2)
        n2 = np.sum(q**2, axis=-1)
        b = n2[..., :1] - n2[..., 1:]  # (N, K, 2)
        D = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
        nx = b[..., 0] * A[..., 1, 1] - A[..., 0, 1] * b[..., 1]
        ny = A[..., 0, 0] * b[..., 1] - b[..., 0] * A[..., 1, 0]
        return (nx - D * q[..., 0, 0]) ** 2 + (ny - D * q[..., 0, 1]) ** 2 - D**2

    def fk_batch(self, theta):
        """Every assembly mode of many sets of active angles at once, in six slots each.

        Parameters
        ----------
        theta : array_like, shape (N, 3)
            Active angles [rad] of legs A, B, C.

        Returns
        -------
        AssemblyModes
            ``poses`` (N, 6, 3) (x [mm], y [mm], alpha [rad]) with NaN in an empty slot, and
            ``ok`` (N, 6), which slots hold a pose; filled slots come first, sorted by alpha.

        Raises
        ------
        ValueError
            For a bad ``theta``, more rows than :data:`lib._checks.MAX_VALUES` / 1000, or
            angles that admit a continuum of poses (the platform then moves with the
            actuators locked; the message names the row): the elbows form a translate of
            the platform's joint triangle, within 1e-9 L (:meth:`pose_circles`).

        Notes
        -----
        Exact elimination (Gosselin's direct kinematics of the 3-RPR loop, here with the
        elbows M_i as its base joints and L as its leg lengths). Each leg holds the platform's
        centre on a circle of radius L about q_i(alpha) = M_i + r (cos phi_i, sin phi_i).
        Subtracting leg A's circle equation from those of legs B and C gives two equations
        linear in the centre; Cramer's rule solves them, and leg A's equation becomes one
        equation F(alpha) = 0, a trigonometric polynomial of order 3 (the sextic of Gosselin in
        tan(alpha / 2)). Its seven coefficients come exactly from eight samples (a discrete
        Fourier transform), its six complex roots z = e^{i alpha} from the eigenvalues of the
        companion matrix; a root near the unit circle gives alpha, each of the two centres
        where the best separated pair of circles meet at that alpha is refined by Newton's
        method on the three loop equations, and a pose is kept when every loop residual is
        below :attr:`fk_tol` (:data:`FK_RTOL` L). A pose found twice (a double root, where two
        assembly modes merge) is kept once: two poses within :data:`REPEAT_RTOL` L and
        :data:`REPEAT_ANGLE` rad of each other count as one. Every tolerance is relative to L,
        so the robot in other units (every length times 10^k) finds the same poses, scaled.
        Near a singularity of ``A`` the pose is only as well determined as the loops allow
        (about 1e-7 mm where the smallest singular value of ``A`` is 1e-5 of its largest).
        Where two circles coincide (both joints' circles the same at one alpha) the other
        pairs give the centres, so no assembly mode is lost there; where all three coincide
        the angles admit a continuum of poses (:meth:`pose_circles`), which is refused.
        """
        theta = _array(theta, "theta", shape=("N", 3))
        within_budget(1000 * theta.shape[0], "theta", "values (about 1000 a row)")
        n = theta.shape[0]
        elbows = self.elbows(theta)
        middle = elbows.mean(axis=1, keepdims=True)  # (N, 1, 2): F is the same about any origin
        M = (elbows - middle) / self.L  # lengths in units of L from here on
        c = self._closure_coefficients(M)[:, :4]  # (N, 4): c_0 .. c_3
        scale = np.abs(c).max(axis=1)
        size = np.max(np.abs(M), axis=(1, 2)) + self.r / self.L + 1.0
        flat = (scale <= 1e-12 * size**6) | _continuum(M, self.r / self.L)
        if flat.any():
            k = int(np.flatnonzero(flat)[0])
            raise ValueError(
                f"theta (row {k}) {theta[k].tolist()} admits a continuum of poses: "
                "the platform moves with the actuators locked (pose_circles describes "
                "where the three circles coincide)"
            )
        c = c / scale[:, None]
        # z^3 F(alpha) = sum_m c_{m-3} z^m, c_{-k} = conj(c_k): degree 6 in z = e^{i alpha}
        coeffs = np.concatenate([np.conj(c[:, :0:-1]), c], axis=1)  # z^0 .. z^6
        alphas = np.full((n, 6), np.nan)
        full = np.abs(coeffs[:, 6]) > 1e-12
        if full.any():
            monic = coeffs[full, :6] / coeffs[full, 6:]
            companion = np.zeros((int(full.sum()), 6, 6), complex)
            companion[:, 1:, :-1] = np.eye(5)
            companion[:, :, -1] = -monic
            z = np.linalg.eigvals(companion)
            alphas[full] = np.where(np.abs(np.abs(z) - 1) < 1e-3, np.angle(z), np.nan)
        for k in np.flatnonzero(~full):  # the sextic's order drops (rare): roots one by one
            z = np.roots(coeffs[k, ::-1])
            near = np.angle(z[np.abs(np.abs(z) - 1) < 1e-3])
            alphas[k, : len(near)] = near
        poses = self._refine(M, alphas)  # (N, 12, 3) in units of L, NaN where none
        poses[..., :2] = poses[..., :2] * self.L + middle
        found = np.isfinite(poses[..., 0])
        residual = self.loop_residuals(np.where(found[..., None], poses, 0.0), theta[:, None])
        found &= residual.max(axis=-1) < self.fk_tol
        found &= ~_repeats(poses, found, REPEAT_RTOL * self.L)
        if np.any(found.sum(axis=1) > 6):
            k = int(np.flatnonzero(found.sum(axis=1) > 6)[0])
            raise ValueError(
                f"theta (row {k}) {theta[k].tolist()} admits a continuum of poses: "
                "more than six close every loop"
            )
        poses[..., 2] = dh.wrap(np.where(found, poses[..., 2], 0.0))
        order = np.lexsort((poses[..., 2], ~found), axis=1)[:, :6]
        poses = np.take_along_axis(poses, order[..., None], axis=1)
        found = np.take_along_axis(found, order, axis=1)
        poses[~found] = np.nan
        return AssemblyModes(poses, found)

    def _refine(self, M, alphas, iterations=8):
        """Centres at each candidate alpha (N, 6), refined by Newton on the loop equations.

        At each alpha the pair of circles whose centres lie farthest apart gives two
        candidate centres (the circles' intersections, or the point between them where they
        miss); Newton's method then solves |P - q_i(alpha)|^2 = 1 (i = A, B, C) for
        (x, y, alpha) from there. Returns (N, 12, 3), NaN where a candidate is missing.
        """
        n = M.shape[0]
        alpha = np.repeat(alphas, 2, axis=1)  # (N, 12)
        valid = np.isfinite(alpha)
        alpha = np.where(valid, alpha, 0.0)
        q = self._circle_centres(M[:, None], alpha)  # (N, 12, 3, 2)
        pairs = np.array([[0, 1], [0, 2], [1, 2]])
        span = np.linalg.norm(q[..., pairs[:, 0], :] - q[..., pairs[:, 1], :], axis=-1)
        best = pairs[np.argmax(span, axis=-1)]  # (N, 12, 2)
        qa = np.take_along_axis(q, best[..., :1, None], axis=-2)[..., 0, :]
        qb = np.take_along_axis(q, best[..., 1:, None], axis=-2)[..., 0, :]
        d = qb - qa
        dist = np.maximum(np.linalg.norm(d, axis=-1), 1e-300)
        unit = d / dist[..., None]
        h = np.sqrt(np.clip(1.0 - (dist / 2) ** 2, 0.0, None))
        side = np.where(np.arange(12) % 2 == 0, 1.0, -1.0)
        perp = np.stack([-unit[..., 1], unit[..., 0]], axis=-1)
        P = (qa + qb) / 2 + (side * h)[..., None] * perp
        x = np.concatenate([P, alpha[..., None]], axis=-1)  # (N, 12, 3)
        offsets = self.r / self.L
        for _ in range(iterations):
            q = self._circle_centres(M[:, None], x[..., 2])
            w = x[..., None, :2] - q  # (N, 12, 3, 2)
            g = np.sum(w**2, axis=-1) - 1.0  # (N, 12, 3)
            phi = x[..., 2, None] + PHI_OFFSETS
            dq = offsets * np.stack([-np.sin(phi), np.cos(phi)], axis=-1)
            J = np.concatenate([2 * w, -2 * np.sum(w * dq, axis=-1)[..., None]], axis=-1)
            x = x - _solve3(J, g)
        x[~valid] = np.nan
        return x.reshape(n, 12, 3)

    def fk(self, theta, mode=None):
        """Every platform pose (x, y, alpha) that closes the three loops for angles ``theta``.

        Parameters
        ----------
        theta : array_like, shape (3,)
            Active angles [rad].
        mode : str or sequence of three 0/1, optional
            Keep only the poses in this working mode.

        Returns
        -------
        ndarray, shape (n, 3)
            The poses (x [mm], y [mm], alpha [rad]), sorted by alpha; n (0 to 6) is the number
            of real assembly modes, 0 when the angles admit none.

        Raises
        ------
        ValueError
            For a bad ``theta`` or ``mode``, or angles that admit a continuum of poses.

        Notes
        -----
        The exact elimination of :meth:`fk_batch` (Gosselin's sextic), for one set of angles.

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> pose = np.array([*robot.centroid, 0.0])
        >>> poses = robot.fk(robot.ik(pose, mode="+++").theta, mode="+++")
        >>> bool(np.abs(poses - pose).max(axis=1).min() < 1e-9)
        True
        """
        theta = _array(theta, "theta", shape=(3,))
        if mode is not None:
            mode = _check_mode(mode)
        found = self.fk_batch(theta[None])
        poses = found.poses[0][found.ok[0]]
        if mode is not None and len(poses):
            keep = [self.working_mode(p, theta) == mode for p in poses]
            poses = poses[np.array(keep, dtype=bool)]
        return poses

    def pose_circles(self, samples=3600):
        """The actuated angles at which the forward kinematics has a continuum of poses, and
        the circle of poses of each (:class:`PoseCircle`).

        Each leg holds the platform's centre on the circle of radius L about q_i(alpha) =
        M_i + r (cos phi_i, sin phi_i). When the three q_i coincide at one alpha (a point
        Q), every centre at distance L from Q closes all three loops: the platform translates
        on that circle at the fixed orientation alpha, its distal links parallel, and
        :meth:`fk_batch` refuses these angles. The elbows are then M_i = Q - r u_i(alpha), so
        Q lies at distance S_i from c_i(alpha) = PB_i + r u_i(alpha) for every leg: Q is where
        the circles (c_A, S_A) and (c_B, S_B) meet, and alpha a root of
        ``f(alpha) = |Q(alpha) - c_C(alpha)| - S_C``. The roots are bracketed on ``samples``
        orientations over a full turn (each of the two intersections Q) and refined with
        Brent's method to 1e-14 rad. Equivalently, the elbows form a translate of the
        platform's joint triangle, M_i = Q - r u_i(alpha). A root where f only touches zero
        without changing sign is not found. The work is in units of L, so the robot in other
        units gives the same angles and the circles scaled.

        Parameters
        ----------
        samples : int
            Orientations sampled, 36 to 10^6.

        Returns
        -------
        list of PoseCircle
            Sorted by alpha; empty when the robot has no such angles.

        Raises
        ------
        ValueError, TypeError
            For ``samples`` out of range or not an integer.

        Examples
        --------
        >>> circles = Planar3RRR().pose_circles()
        >>> [round(float(np.degrees(c.alpha)), 2) for c in circles]
        [-17.01, 17.01]
        """
        from scipy.optimize import brentq

        samples = count(samples, "samples", minimum=36, maximum=1_000_000)
        L = self.L
        base, S, r = self.base / L, np.asarray(self.S) / L, self.r / L

        def centres(alpha):
            phi = np.asarray(alpha)[..., None] + PHI_OFFSETS
            return base + r * np.stack([np.cos(phi), np.sin(phi)], axis=-1)  # (..., 3, 2)

        def meet(alpha, side):
            c = centres(alpha)
            d = c[..., 1, :] - c[..., 0, :]
            dist = np.hypot(d[..., 0], d[..., 1])
            along = (dist**2 + S[0] ** 2 - S[1] ** 2) / (2 * np.maximum(dist, 1e-300))
            h2 = S[0] ** 2 - along**2
            h = np.sqrt(np.where(h2 >= 0, h2, np.nan))
            unit = d / np.maximum(dist, 1e-300)[..., None]
            perp = np.stack([-unit[..., 1], unit[..., 0]], axis=-1)
            Q = c[..., 0, :] + along[..., None] * unit + (side * h)[..., None] * perp
            gap = Q - c[..., 2, :]
            return np.hypot(gap[..., 0], gap[..., 1]) - S[2], Q

        grid = -np.pi + 2 * np.pi * np.arange(samples + 1) / samples
        found = []
        for side in (1.0, -1.0):
            f, _ = meet(grid, side)
            change = np.isfinite(f[:-1]) & np.isfinite(f[1:]) & (np.sign(f[:-1]) != np.sign(f[1:]))
            for k in np.flatnonzero(change):
                a = brentq(
                    lambda x, side=side: float(meet(x, side)[0]), grid[k], grid[k + 1], xtol=1e-14
                )
                found.append((float(dh.wrap(a)), side))
        circles = []
        for alpha, side in sorted(found):
            if any(abs(dh.wrap(alpha - c.alpha)) < 1e-9 for c in circles):
                continue  # one root seen from both ends of the turn
            _, Q = meet(alpha, side)
            phi = alpha + PHI_OFFSETS
            M = Q - r * np.stack([np.cos(phi), np.sin(phi)], axis=-1)  # elbows, units of L
            v = M - base
            theta = np.arctan2(v[:, 1], v[:, 0])
            circles.append(PoseCircle(theta, Q * L, L, alpha))
        return circles

    def loop_residuals(self, poses, theta):
        """How far each leg's loop is from closing: ``| |PP_i - M_i| - L |``.

        Parameters
        ----------
        poses : array_like, shape (..., 3)
            Platform poses (x [mm], y [mm], alpha [rad]).
        theta : array_like, shape (..., 3)
            Active angles [rad], broadcast against the poses' leading dimensions.

        Returns
        -------
        ndarray, shape (..., 3)
            The residual of each leg [mm]; 0 where the pose closes that loop.

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> pose = [*robot.centroid, 0.0]
        >>> bool(robot.loop_residuals(pose, robot.ik(pose, mode="+++").theta).max() < 1e-9)
        True
        """
        poses = _array(poses, "poses", last=3)
        P = self.platform(poses)
        w = P - self.elbows(_array(theta, "theta", last=3))
        return np.abs(np.hypot(w[..., 0], w[..., 1]) - self.L)


def _check_mode(mode):
    if isinstance(mode, str):
        if len(mode) != 3 or set(mode) - {"+", "-"}:
            raise ValueError(f"mode must be three signs such as '+-+', got {mode!r}")
        return tuple(int(ch == "-") for ch in mode)
    try:
        branches = tuple(mode)
    except TypeError as exc:
        raise TypeError(
            f"mode must be a string such as '+-+' or three branches 0 or 1, got {mode!r}"
        ) from exc
    if len(branches) != 3 or not all(
        isinstance(b, (int, np.integer)) and not isinstance(b, bool) and b in (0, 1)
        for b in branches
    ):
        raise ValueError(f"mode must be three branches 0 or 1, got {mode!r}")
    return tuple(int(b) for b in branches)


def _continuum(M, r, tol=1e-9):
    """(N,) bool: rows of elbows M (N, 3, 2) [units of L] that form a translate of the
    platform's joint triangle, M_i = Q - r u_i(alpha) for one Q and alpha (within ``tol``):
    the three circles that hold the platform's centre then coincide at that alpha, and every
    centre at distance L from Q closes the loops (see ``Planar3RRR.pose_circles``)."""
    z = (M[..., 0] - M[..., 0].mean(axis=-1, keepdims=True)) + 1j * (
        M[..., 1] - M[..., 1].mean(axis=-1, keepdims=True)
    )  # elbows about their mean, as complex numbers
    shape = -r * np.exp(1j * PHI_OFFSETS)  # -r u_i(0)
    turn = (z * np.conj(shape)).sum(axis=-1) / (3 * r * r)  # best e^{i alpha}, least squares
    turn = turn / np.maximum(np.abs(turn), 1e-300)
    return np.abs(z - turn[..., None] * shape).max(axis=-1) <= tol


def _repeats(poses, found, tol):
    """(N, K) bool: slots whose pose lies within ``tol`` (mm) and ``REPEAT_ANGLE`` (rad) of a
    found pose in an earlier slot of its row (a root found twice)."""
    dxy = np.linalg.norm(poses[:, :, None, :2] - poses[:, None, :, :2], axis=-1)
    with np.errstate(invalid="ignore"):
        dalpha = np.abs(np.angle(np.exp(1j * (poses[:, :, None, 2] - poses[:, None, :, 2]))))
    close = (dxy < tol) & (dalpha < REPEAT_ANGLE) & found[:, None, :] & found[:, :, None]
    earlier = np.tril(np.ones(close.shape[1:], bool), k=-1)  # [j, i]: i < j
    return np.any(close & earlier, axis=-1)


def _solve3(J, g):
    """x with J x = g for stacks of 3 x 3 systems (adjugate); 0 where J is singular."""
    cof = np.stack(
        [
            np.cross(J[..., 1, :], J[..., 2, :]),
            np.cross(J[..., 2, :], J[..., 0, :]),
            np.cross(J[..., 0, :], J[..., 1, :]),
        ],
        axis=-1,
    )  # adj(J) = cof
    det = np.sum(J[..., 0, :] * cof[..., :, 0], axis=-1)
    ok = np.abs(det) > 1e-14 * np.prod(np.linalg.norm(J, axis=-1), axis=-1)
    x = np.einsum("...ij,...j->...i", cof, g) / np.where(ok, det, 1.0)[..., None]
    return np.where(ok[..., None], x, 0.0)


def table_2_1(robot):
    """Table 2.1 of the report, rendered from ``robot``'s parameters, as a Markdown table.

    One row per design parameter: proximal links ``S``, distal link ``L``, platform joint
    circle radius ``r`` and base side ``R``, in mm. ``R`` is also written as a multiple of
    sqrt(3) when it is one (the report gives ``290 sqrt 3``). Raises ``TypeError`` when
    ``robot`` is not a ``Planar3RRR``.

    >>> print(table_2_1(Planar3RRR()).splitlines()[2])
    | proximal links | $S_A, S_B, S_C$ | 170, 170, 170 mm |
    """
    if not isinstance(robot, Planar3RRR):
        raise TypeError(f"robot must be a Planar3RRR, got {type(robot).__name__}")
    root3 = robot.R / np.sqrt(3.0)
    side = f"{robot.R:.1f} mm"
    if abs(root3 - round(root3)) < 1e-9:
        side = f"${round(root3)}\\sqrt{{3}} \\approx {robot.R:.1f}$ mm"
    rows = [
        "| parameter | symbol | value |",
        "| --- | --- | --- |",
        "| proximal links | $S_A, S_B, S_C$ | " + ", ".join(f"{s:g}" for s in robot.S) + " mm |",
        f"| distal links | $L$ | {robot.L:g} mm |",
        f"| radius of the platform joints' circle | $r$ | {robot.r:g} mm |",
        f"| side of the base triangle | $R$ | {side} |",
    ]
    return "\n".join(rows)
