"""Spherical obstacles, the clearance of a whole arm from them, and detours around them.

The arm is a chain of segments between consecutive frame origins (base column, upper arm,
forearm, wrist to gripper point). Its clearance is the smallest distance from any point of any
segment to any sphere's surface: negative means a collision. Lengths in metres.
"""

from dataclasses import dataclass

import numpy as np

from lib import lynxmotion
from lib._checks import finite_array


@dataclass(frozen=True)
class Sphere:
    """A sphere of ``radius`` [m] about ``centre`` (3,) [m]."""

    centre: tuple
    radius: float

    def __post_init__(self):
        centre = finite_array(self.centre, "centre")
        if centre.shape != (3,):
            raise ValueError(f"centre must have shape (3,), got {centre.shape}")
        radius = float(finite_array(self.radius, "radius"))
        if radius <= 0:
            raise ValueError(f"radius must be positive, got {radius}")
        object.__setattr__(self, "centre", tuple(centre.tolist()))
        object.__setattr__(self, "radius", radius)


def segment_distance(a, b, c):
    """Distance from point(s) ``c`` (..., 3) to the segments from ``a`` to ``b`` (..., 3)."""
    ab = b - a
    length2 = np.sum(ab * ab, axis=-1)
    safe = np.where(length2 > 0, length2, 1.0)
    t = np.clip(np.sum((c - a) * ab, axis=-1) / safe, 0.0, 1.0)
    t = np.where(length2 > 0, t, 0.0)  # a zero-length segment is a point
    return np.linalg.norm(a + t[..., None] * ab - c, axis=-1)


def path_deviation(points, corners, corner_index):
    """Largest distance [m] of path samples from the straight segments between corners.

    ``points`` (M, 3) are the samples, ``corners`` (K, 3) the corners, and ``corner_index``
    (K,) the sample at which each corner is reached; sample ``i`` belongs to the segment that
    starts at the last corner reached at or before it.
    """
    points, corners = finite_array(points, "points"), finite_array(corners, "corners")
    corner_index = np.asarray(corner_index)
    if corner_index.shape != (len(corners),) or len(corners) < 2:
        raise ValueError("corner_index must give one sample index per corner, for 2+ corners")
    segment = np.searchsorted(corner_index, np.arange(len(points)), side="right") - 1
    segment = np.clip(segment, 0, len(corners) - 2)
    return segment_distance(corners[segment], corners[segment + 1], points).max()


def link_clearance(joints, spheres):
    """Clearance of a chain of segments from every sphere, for every sample.

    Parameters
    ----------
    joints : array_like, shape (M, J, 3)
        The chain's joint points per sample; segments join consecutive points.
    spheres : sequence of Sphere

    Returns
    -------
    ndarray, shape (M,)
        Smallest distance [m] from the chain to a sphere's surface; below 0 in collision.
    """
    joints = finite_array(joints, "joints")
    if joints.ndim != 3 or joints.shape[2] != 3 or joints.shape[1] < 2:
        raise ValueError(f"joints must have shape (M, J, 3) with J >= 2, got {joints.shape}")
    if not spheres:
        return np.full(joints.shape[0], np.inf)
    centres = np.array([s.centre for s in spheres])  # (S, 3)
    radii = np.array([s.radius for s in spheres])
    a = joints[:, :-1, None, :]  # (M, J-1, 1, 3)
    b = joints[:, 1:, None, :]
    d = segment_distance(a, b, centres[None, None]) - radii  # (M, J-1, S)
    return d.min(axis=(1, 2))


def arm_clearance(q, spheres):
    """Clearance [m] of the whole AL5B at joint vectors ``q`` (M, 5) from the spheres."""
    return link_clearance(lynxmotion.frames(q)[..., :3, 3], spheres)


def plan_around(points, spheres, pitch, *, u, r, margin=0.01, lift=0.01, max_lift=0.2,
                roll=0.0):
    """Corner points for a straight-line path whose whole arm keeps ``margin`` from the spheres.

    Each segment between consecutive ``points`` is tried as it is; while the arm's clearance
    along it falls below ``margin``, a detour corner is put beside the segment's midpoint,
    moved by ``lift``, ``2 lift``, ... up to ``max_lift`` in each of four directions in turn
    (up, down, toward the base axis, away from it); the first detour that the arm can follow
    within its limits with the margin kept is taken. The search is bounded:
    ``4 max_lift / lift`` trials per segment at most.

    Returns
    -------
    ndarray, shape (K', 3)
        The corners, detours included.

    Raises
    ------
    ValueError
        If a segment cannot be cleared within ``max_lift``, or for bad arguments.
    """
    points = finite_array(points, "points")
    if margin < 0 or lift <= 0 or max_lift <= 0:
        raise ValueError("margin must be >= 0, and lift and max_lift positive")
    corners = [points[0]]
    for a, b in zip(points[:-1], points[1:], strict=True):
        middle = (a + b) / 2
        outward = np.array([middle[0], middle[1], 0.0])
        outward = outward / max(np.linalg.norm(outward), 1e-12)
        directions = [np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, -1.0]), -outward, outward]
        trials = [[a, b]] + [[a, middle + k * lift * d, b]
                             for k in range(1, int(round(max_lift / lift)) + 1)
                             for d in directions]
        for trial in trials:
            try:
                path = lynxmotion.line_trajectory(trial, pitch, u=u, r=r, roll=roll)
            except ValueError:  # the detour leaves the reachable or allowed space
                continue
            if arm_clearance(path.q, spheres).min() >= margin:
                corners.extend(trial[1:])
                break
        else:
            raise ValueError(
                f"no detour up to {max_lift} m from the segment {a} -> {b} keeps the whole arm "
                f"{margin} m from the obstacles")
    return np.array(corners)
