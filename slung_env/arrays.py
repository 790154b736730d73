"""Cheap argument conversion for the per-cycle paths (controllers, projection).

``np.ascontiguousarray(x, dtype=float)`` costs ~1 us per call even when it returns ``x``
itself; a control cycle converts a dozen small state arrays, so the already-right case
is tested first.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit

__all__ = ["float_array", "same_values"]

_F64 = np.dtype(np.float64)


def float_array(x: Any) -> np.ndarray:
    """x itself if it is a C-contiguous float64 ndarray, else ``np.ascontiguousarray(x,
    dtype=float)`` (the same result either way). ``dtype is`` tests the builtin descriptor;
    an equal but distinct one just takes the conversion path."""
    if type(x) is np.ndarray and x.dtype is _F64 and x.flags.c_contiguous:
        return x
    return np.ascontiguousarray(x, dtype=float)


@njit(cache=True)
def same_values(a, b):  # pragma: no cover - numba
    """``np.array_equal`` for two 2-d float arrays of equal shape (NaN never equal),
    compiled (~0.3 us instead of ~3 us)."""
    for i in range(a.shape[0]):
        for j in range(a.shape[1]):
            if not a[i, j] == b[i, j]:
                return False
    return True
