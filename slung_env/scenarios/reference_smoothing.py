"""A payload reference passed through a centred moving average (one more derivative).

``MovingAverageReference(ref, h)`` is the mean of ``ref`` over the window [t - h, t + h]:

    r_h(t) = 1 / (2h) * integral_{t-h}^{t+h} r(s) ds.

Its derivatives follow from the fundamental theorem of calculus, exactly, from the two
window ends: ``r_h^(k)(t) = (r^(k-1)(t + h) - r^(k-1)(t - h)) / (2h)`` for k = 1..4, so
the derivative table (velocity to snap) needs only ``ref.sample`` at t - h and t + h. The
position itself is the window mean of r, by the Euler-Maclaurin formula on the two ends
(L = 2h):

    r_h = (r(t-h) + r(t+h)) / 2 - L / 12 (v(t+h) - v(t-h)) + L^3 / 720 (j(t+h) - j(t-h)),

exact for polynomials of degree <= 5 and otherwise off by O(L^7 r^(6)); a move onset
inside the window, where r^(5) steps, adds O(L^5 |step|). For the built-in references at
h = 0.1 s that is at most 2e-6 m (figure-eight) and 6e-6 m (staircase).

Why: the DEA's thrust-rate feed-forward is the derivative of its command along the
model flow, so it contains the reference's 5th derivative. A C4 rest-to-rest move
(``StaircaseReference``, the tracking task's waypoints) has a step in its 5th
derivative at each move onset, so the feed-forward steps too, and the inner loop turns
that into a torque burst that saturates the rotors for 20-30 ms (docs/robustness.md
section 6). The averaged reference is C5: the same step becomes a ramp over 2h, and the
cost is the window's own deviation from r, ~ h^2 / 6 * acceleration (1.7 mm per m/s^2
at h = 0.1 s). Before t = 0 the reference is continued by its Taylor polynomial at 0
(constant for the built-ins, which start at rest), so the window is always full.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from slung_env.scenarios.references import NUM_DERIVATIVES, PayloadReference

__all__ = ["MovingAverageReference", "smoothed"]

_SHAPE = (NUM_DERIVATIVES, 3)


@njit("float64[:, ::1](float64[:, ::1], float64[:, ::1], float64)", cache=True)
def _window_mean(lo: np.ndarray, hi: np.ndarray, h: float) -> np.ndarray:  # pragma: no cover
    """(5, 3) window mean over [t - h, t + h] from the (5, 3) samples at its two ends."""
    out = np.empty((5, 3))
    span = 2.0 * h
    for c in range(3):
        for k in range(1, 5):
            out[k, c] = (hi[k - 1, c] - lo[k - 1, c]) / span
        out[0, c] = (0.5 * (lo[0, c] + hi[0, c]) - span / 12.0 * (hi[1, c] - lo[1, c])
                     + span**3 / 720.0 * (hi[3, c] - lo[3, c]))
    return out


@njit("float64[:, ::1](float64[:, ::1], float64)", cache=True)
def _taylor_before_start(at_zero: np.ndarray, t: float) -> np.ndarray:  # pragma: no cover
    """(5, 3) Taylor continuation to time t < 0 of the (5, 3) derivative table at 0."""
    out = np.zeros((5, 3))
    for k in range(5):
        term = 1.0
        for j in range(5 - k):  # derivative k at t: sum_j d^(k+j)(0) t^j / j!
            for c in range(3):
                out[k, c] += at_zero[k + j, c] * term
            term *= t / (j + 1)
    return out


class MovingAverageReference(PayloadReference):
    """``reference`` averaged over a centred window of half-width ``half_width_s``.

    Args:
        reference: the payload reference to smooth (any ``PayloadReference``).
        half_width_s: h (s), > 0 and <= 1.

    Attributes ``name``, ``duration_s`` and ``metrics_start_s`` are the wrapped
    reference's (the smoothing belongs to the controller that uses it, not the scenario).
    """

    def __init__(self, reference: PayloadReference, half_width_s: float) -> None:
        if not callable(getattr(reference, "sample", None)):
            raise ValueError("MovingAverageReference: reference must have sample(t) -> (5, 3); "
                             f"got {type(reference).__name__}")
        h = half_width_s
        if not (isinstance(h, (int, float)) and math.isfinite(h) and 0.0 < h <= 1.0):
            raise ValueError("MovingAverageReference.half_width_s must be a number in (0, 1] s; "
                             f"got {h!r}")
        self.reference = reference
        self.half_width_s = float(h)
        self._at_zero = self._checked(reference.sample(0.0))

    @property
    def name(self) -> str:  # type: ignore[override]
        return self.reference.name

    @property
    def duration_s(self) -> float:  # type: ignore[override]
        return self.reference.duration_s

    @property
    def metrics_start_s(self) -> float:  # type: ignore[override]
        return self.reference.metrics_start_s

    def _checked(self, table: Any) -> np.ndarray:
        table = np.ascontiguousarray(table, dtype=np.float64)
        if table.shape != _SHAPE:
            raise ValueError(f"reference.sample(t) must have shape (5, 3); got {table.shape}")
        return table

    def sample(self, t: float) -> np.ndarray:
        """(5, 3) window mean of the reference's position .. snap at ``t`` (s)."""
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"t must be a finite time in s; got {t!r}")
        h = self.half_width_s
        lo = t - h
        a = self.reference.sample(lo) if lo >= 0.0 else _taylor_before_start(self._at_zero, lo)
        b = self.reference.sample(t + h)
        # Fast path for the built-ins' C-contiguous float64 (5, 3) tables (a conversion costs
        # a few us, and this runs four times per control cycle); anything else is converted.
        if type(a) is np.ndarray and type(b) is np.ndarray and a.shape == b.shape == _SHAPE:
            try:
                return _window_mean(a, b, h)
            except TypeError:  # another dtype or layout
                pass
        return _window_mean(self._checked(a), self._checked(b), h)

    def __repr__(self) -> str:
        return f"MovingAverageReference({self.reference!r}, half_width_s={self.half_width_s})"


def smoothed(reference: Any, half_width_s: float) -> Any:
    """``reference`` behind a ``MovingAverageReference`` (unchanged if ``half_width_s`` is 0
    or ``reference`` is an already sampled (5, 3) array, which has no window to average)."""
    if half_width_s == 0.0 or isinstance(reference, np.ndarray):
        return reference
    return MovingAverageReference(reference, half_width_s)
