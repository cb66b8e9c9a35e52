"""Input checks of the bug package: lib's own checks (``lib._checks``) for numbers, counts
and points, and the two that only the bug worlds need, a sensing range (``inf`` allowed) and
polygon obstacles. Each raises at the public edge, naming the argument."""

import numbers

import numpy as np
from shapely.geometry import Polygon

from lib import _checks

__all__ = [
    "LIMIT",
    "MAX_ENTRIES",
    "MAX_OBSTACLES",
    "MAX_VERTICES",
    "array",
    "check_obstacles",
    "count",
    "entries",
    "fast_array",
    "fast_number",
    "fast_point",
    "fast_positive",
    "instance",
    "non_negative",
    "point",
    "points",
    "positive",
    "seed",
    "sensor_range",
    "world_array",
    "world_obstacles",
    "world_point",
    "world_positive",
    "world_range",
]

LIMIT = 1e6
"""Largest magnitude of a coordinate or a length of the sensor's functions (``scan``,
``sampled_scan``, ``endpoints``, ``clearance``) and of the planners' shared machinery, in
their units: beyond it the squares of the geometry would lose every digit or overflow. The
planners and ``shortest_path`` work in units of their safety distance instead (``setup``):
there the bound is ``SPAN`` safety distances, and a world of any size within lib's
``MAX_MAGNITUDE`` is planned when its safety distance is large enough."""


MAX_ENTRIES = _checks.MAX_VALUES // 8
"""Most numbers an array argument of the bug package may hold (2.5e6: 1.25e6 points), checked
before the argument is converted or broadcast: an array view (``np.broadcast_to``) of a
billion points is refused before it costs a byte."""


def entries(value, name):
    """The number of entries of the array argument ``value`` when it is one (a numpy array
    or view: its size, read from its shape), refused with a ``ValueError`` naming ``name``
    when above ``MAX_ENTRIES``; other values pass (their conversion is checked by size
    again before any broadcast)."""
    shape = getattr(value, "shape", None)
    if isinstance(value, np.ndarray) or (isinstance(shape, tuple) and hasattr(value, "dtype")):
        n = int(np.prod(shape, dtype=object)) if shape else 1
        if n > MAX_ENTRIES:
            raise ValueError(
                f"{name} must hold at most {MAX_ENTRIES} numbers, got shape {tuple(shape)}"
            )
        return n
    return 0


def _named(check, value, name, *args, limit=LIMIT, **kwargs):
    """Run one of lib's checks; a number too large for a float is a ValueError naming ``name``
    (not the ``OverflowError`` of the cast)."""
    try:
        return check(value, name, *args, **kwargs)
    except OverflowError as exc:
        raise ValueError(
            f"{name} must be within +-{limit:g}, got a number too large for a float"
        ) from exc


def _bounded(x, name, limit=LIMIT):
    if np.any(np.abs(x) > limit):
        raise ValueError(f"{name} must be within +-{limit:g}, got {np.max(np.abs(x)):g}")
    return x


def _no_bools(value, name):
    """``TypeError`` naming ``name`` when any entry of ``value`` is a boolean: True and False
    are no coordinates (lib's own check would read them as 1 and 0)."""
    if isinstance(value, bool | np.bool_):
        raise TypeError(f"{name} must hold real numbers, got the boolean {value!r}")
    if isinstance(value, np.ndarray):
        if value.dtype == bool:
            raise TypeError(f"{name} must hold real numbers, got a boolean array")
        if value.dtype != object:
            return
    if isinstance(value, str | bytes):
        return  # lib's own check refuses it
    try:
        items = list(value)
    except TypeError:
        return
    for item in items:
        _no_bools(item, name)


def _array(value, name, limit, **kwargs):
    """A finite float array within +-``limit`` (lib's own check, ``finite_array``); booleans
    are refused with a ``TypeError``."""
    entries(value, name)
    _no_bools(value, name)
    arr = _named(_checks.finite_array, value, name, limit=limit, **kwargs)
    entries(arr, name)  # a nested sequence, converted: the same bound
    return _bounded(arr, name, limit)


def count(value, name, **kwargs):
    """An integer within bounds (lib's own check)."""
    return _checks.count(value, name, **kwargs)


def _positive(value, name, limit, *, allow_zero=False):
    """A finite number > 0 (>= 0 with ``allow_zero``) and at most ``limit``."""
    x = _named(_checks.positive, value, name, allow_zero=allow_zero, limit=limit)
    return float(_bounded(x, name, limit))


def non_negative(value, name):
    """A finite number >= 0 and at most LIMIT."""
    return positive(value, name, allow_zero=True)


def _point(value, name, limit):
    """A finite point of shape (2,) within +-``limit``; booleans are refused with a
    ``TypeError``."""
    entries(value, name)
    _no_bools(value, name)
    return _bounded(_named(_checks.point, value, name, dim=2, limit=limit), name, limit)


def _number(value, name):
    """``value`` as a float, inf allowed; ``TypeError`` naming ``name`` for a non-number."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real | np.ndarray):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    if isinstance(value, np.ndarray):
        if value.ndim != 0 or not np.issubdtype(value.dtype, np.number):
            raise TypeError(f"{name} must be a real number, got {value!r}")
    try:
        return float(value)
    except OverflowError as exc:
        raise ValueError(
            f"{name} must be within +-{LIMIT:g} or inf, got a number too large for a float"
        ) from exc


def _sensor_range(value, limit):
    """A range R >= 0: at most ``limit``, or ``inf`` (unlimited sensor)."""
    x = _number(value, "sensor_range")
    if np.isnan(x) or x < 0 or (np.isfinite(x) and x > limit):
        raise ValueError(f"sensor_range must be >= 0 and at most {limit:g}, or inf, got {value!r}")
    return x


def seed(value):
    """A seed for ``numpy.random.default_rng``: None, an integer >= 0 or a Generator."""
    if value is None or isinstance(value, np.random.Generator):
        return value
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral):
        raise TypeError(f"seed must be None, an integer or a numpy Generator, got {value!r}")
    if value < 0:
        raise ValueError(f"seed must be >= 0, got {value}")
    return int(value)


MAX_OBSTACLES = 10_000
"""Most obstacles a world may hold (each is a shapely polygon: its own cost)."""

MAX_VERTICES = 1_000_000
"""Most obstacle vertices a world may hold in all."""


def _size(value):
    """The number of entries of ``value`` without converting it (an array's, or a nested
    sequence's, counted by its lengths), for a size check before any conversion; 0 when it
    is no sequence (the conversion then names it)."""
    if isinstance(value, np.ndarray):
        return int(value.size)
    if isinstance(value, str | bytes):
        return 0
    try:
        return sum(_size(item) if np.ndim(item) else 1 for item in value)
    except (TypeError, ValueError):
        return 0


def _obstacles(obstacles, limit):
    """The obstacles as a tuple of read-only ``(k, 2)`` float arrays.

    Each obstacle must be a simple polygon: ``k >= 3`` finite vertices within +-``limit``,
    an area above 1e-12 times the square of its own size (the diagonal of its bounding box:
    a sliver thinner than that has none), no self-intersection. At most ``MAX_OBSTACLES``
    obstacles of ``MAX_VERTICES`` vertices in all, counted before any is converted. The
    message of the ``ValueError`` names ``obstacles`` or ``obstacles[i]``.

    >>> [p.shape for p in _obstacles([[(0, 0), (1, 0), (0, 1)]], LIMIT)]
    [(3, 2)]
    """
    if isinstance(obstacles, np.ndarray) and obstacles.ndim == 2:
        raise ValueError("obstacles must be a sequence of (k, 2) vertex arrays, got one array")
    if isinstance(obstacles, str | bytes):
        raise TypeError(f"obstacles must be a sequence of polygons, got {obstacles!r}")
    try:
        items = list(obstacles)
    except TypeError as exc:
        raise TypeError(f"obstacles must be a sequence of polygons, got {obstacles!r}") from exc
    if len(items) > MAX_OBSTACLES:
        raise ValueError(f"obstacles must be at most {MAX_OBSTACLES}, got {len(items)}")
    total = sum(_size(v) for v in items)
    if total > 2 * MAX_VERTICES:
        raise ValueError(
            f"obstacles must have at most {MAX_VERTICES} vertices in all, got {total // 2}"
        )
    out = []
    for i, vertices in enumerate(items):
        name = f"obstacles[{i}]"
        v = _array(vertices, name, limit)
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
            raise ValueError(f"{name} must have shape (k, 2) with k >= 3, got shape {v.shape}")
        polygon = Polygon(v)
        size = float(np.hypot(*(v.max(axis=0) - v.min(axis=0))))
        if polygon.area <= 1e-12 * size * size:
            raise ValueError(f"{name} has zero area")
        if not polygon.is_valid:
            raise ValueError(f"{name} is not a simple polygon (its edges intersect)")
        v = v.copy()
        v.setflags(write=False)
        out.append(v)
    return tuple(out)


# ---------------------------------------------------------------- cheap checks of hot paths
# The planners' shared machinery (Geometry, Ring, Recorder, the step helpers, the ray casts)
# is public for the sibling modules of the bug package and called thousands of times a run:
# these checks accept the values the planners pass at once (a float, a finite float array)
# and fall back to the full checks above for anything else, so a bad value is still named.


def instance(value, cls, name):
    """``value`` if it is a ``cls``; ``TypeError`` naming ``name`` otherwise."""
    if not isinstance(cls, type):
        raise TypeError(f"cls must be a class, got {_checks._short(cls)}")
    if not isinstance(value, cls):
        raise TypeError(
            f"{name} must be a {cls.__name__}, got {_checks._short(value)} ({type(value).__name__})"
        )
    return value


def fast_number(value, name):
    """A finite number within +-LIMIT, as a float."""
    if type(value) is float and -LIMIT <= value <= LIMIT:  # NaN fails both comparisons
        return value
    return float(_bounded(_named(_checks.number, value, name), name))


def fast_positive(value, name, *, allow_zero=False):
    """A finite number > 0 (>= 0 with ``allow_zero``) within LIMIT, as a float."""
    if type(value) is float and (0.0 < value <= LIMIT or (allow_zero and value == 0.0)):
        return value
    return positive(value, name, allow_zero=allow_zero)


def fast_array(value, name, **kwargs):
    """A finite float array within +-LIMIT (``array``), quick for a float64 array."""
    if (
        type(value) is np.ndarray
        and value.dtype == np.float64
        and 0 < value.size <= MAX_ENTRIES
        and (
            not kwargs
            or (kwargs.keys() == {"last"} and value.shape[-1] == kwargs["last"])
            or (kwargs == {"shape": (None,)} and value.ndim == 1)
        )
    ):
        largest = np.abs(value).max()
        if largest <= LIMIT:  # NaN fails the comparison
            return value
    return array(value, name, **kwargs)


def fast_point(value, name):
    """A finite point of shape (2,) within +-LIMIT (``point``), quick for a float64 array."""
    if (
        type(value) is np.ndarray
        and value.shape == (2,)
        and value.dtype == np.float64
        and -LIMIT <= value[0] <= LIMIT
        and -LIMIT <= value[1] <= LIMIT
    ):
        return value
    return point(value, name)


def points(value, name):
    """An array of points, shape (k, 2) (a single point (2,) counts as k = 1)."""
    arr = fast_array(value, name)
    if arr.ndim == 1 and arr.shape == (2,):
        return arr[None]
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{name} must have shape (k, 2), got shape {arr.shape}")
    return arr


# ---------------------------------------------------------------- the public checks
# within LIMIT (the sensor's functions, the planners' shared machinery), and within lib's
# MAX_MAGNITUDE for the planners' own arguments (``setup`` scales them to units of the safety
# distance, where LIMIT holds again)


def array(value, name, **kwargs):
    """A finite float array within +-LIMIT (lib's own check, ``finite_array``); booleans are
    refused with a ``TypeError``."""
    return _array(value, name, LIMIT, **kwargs)


def positive(value, name, *, allow_zero=False):
    """A finite number > 0 (>= 0 with ``allow_zero``) and at most LIMIT."""
    return _positive(value, name, LIMIT, allow_zero=allow_zero)


def point(value, name):
    """A finite point of shape (2,) within +-LIMIT; booleans are refused with a
    ``TypeError``."""
    return _point(value, name, LIMIT)


def sensor_range(value):
    """A range R >= 0: at most LIMIT, or ``inf`` (unlimited sensor)."""
    return _sensor_range(value, LIMIT)


def check_obstacles(obstacles):
    """Return the obstacles as a tuple of read-only ``(k, 2)`` float arrays within +-LIMIT
    (``world_obstacles`` for the rules)."""
    return _obstacles(obstacles, LIMIT)


def world_array(value, name, **kwargs):
    """``array`` within lib's ``MAX_MAGNITUDE`` instead of LIMIT: a planner's argument."""
    return _array(value, name, _checks.MAX_MAGNITUDE, **kwargs)


def world_positive(value, name, *, allow_zero=False):
    """``positive`` within lib's ``MAX_MAGNITUDE``: a planner's length."""
    return _positive(value, name, _checks.MAX_MAGNITUDE, allow_zero=allow_zero)


def world_point(value, name):
    """``point`` within lib's ``MAX_MAGNITUDE``: a planner's start or goal."""
    return _point(value, name, _checks.MAX_MAGNITUDE)


def world_range(value):
    """``sensor_range`` within lib's ``MAX_MAGNITUDE``: a planner's range."""
    return _sensor_range(value, _checks.MAX_MAGNITUDE)


def world_obstacles(obstacles):
    """``check_obstacles`` within lib's ``MAX_MAGNITUDE``: a planner's obstacles."""
    return _obstacles(obstacles, _checks.MAX_MAGNITUDE)
