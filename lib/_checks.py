"""Input checks shared by the math modules: one clear ``ValueError`` at the public edge."""

import numpy as np


def finite_array(value, name, *, last=None, ndim_min=0):
    """Return ``value`` as a float array, or raise ``ValueError`` naming ``name``.

    ``last`` is the required length of the last axis (``None`` for any shape);
    ``ndim_min`` the smallest number of dimensions accepted.
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an array of numbers, got {value!r}") from exc
    if arr.ndim < ndim_min:
        raise ValueError(
            f"{name} must have at least {ndim_min} dimension(s), got shape {arr.shape}"
        )
    if last is not None and (arr.ndim == 0 or arr.shape[-1] != last):
        raise ValueError(f"{name} must have shape (..., {last}), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got non-finite values (NaN or inf)")
    return arr
