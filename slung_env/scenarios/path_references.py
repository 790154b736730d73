"""Payload references of the tracking task (design §13): waypoint sequences and Lissajous paths.

Same contract as ``slung_env.scenarios.references``: ``sample(t)`` returns a ``(5, 3)`` array
of position (m), velocity, acceleration, jerk and snap, world frame, z up, all analytic;
``sample_many(times)`` the ``(N, 5, 3)`` stack in one compiled call. Both start at rest.

- ``WaypointsReference``: rest-to-rest C4 moves (the staircase's degree-9 polynomial) of
  individual durations between waypoints, each followed by its own hold. The staircase is
  the special case of equal moves and holds.
- ``LissajousReference``: ``x = cx + Ax sin(w s + px)``, ``y = cy + Ay sin(k w s + py)``,
  ``z = cz + Az sin(w s + pz)`` with ``w = 2 pi / period_s`` and phase ``s = phi(t)``, the
  C4 time warp of ``Figure8Reference`` (``phi' = sigma(t / T_r)``, ``phi(0) = T_r / 2``, so
  ``phi(t) = t`` after the ramp). ``k = 2``, zero phases and ``Az = 0`` is the figure-eight;
  ``k = 1`` draws ellipses (a circle for equal amplitudes and a quarter-period phase).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import ClassVar

import numpy as np

from slung_env.scenarios.polynomials import SIGMA_COEFS
from slung_env.scenarios.references import (
    MAX_AMPLITUDE_M,
    MIN_TIME_SCALE_S,
    PayloadReference,
    WarpedPath,
    checked_points,
    checked_time,
    checked_times,
    finite_number,
    piecewise_sample,
    piecewise_sample_many,
    require,
)

__all__ = ["WaypointsReference", "LissajousReference", "SIGMA_PEAK_ACCELERATION"]


def _sigma_peak_acceleration() -> float:
    """max |d^2 sigma / d tau^2| on [0, 1], found at a root of the third derivative."""
    poly = np.polynomial.Polynomial(SIGMA_COEFS)
    roots = poly.deriv(3).roots()
    tau = roots.real[(abs(roots.imag) < 1e-12) & (roots.real > 0.0) & (roots.real < 1.0)]
    return float(np.max(np.abs(poly.deriv(2)(tau))))


#: Peak |sigma''| of the rest-to-rest C4 polynomial: a move of length D (m) and duration T (s)
#: peaks at acceleration D * SIGMA_PEAK_ACCELERATION / T^2 (m/s^2).
SIGMA_PEAK_ACCELERATION: float = _sigma_peak_acceleration()


# --------------------------------------------------------------------------- kernels
def _durations(owner: str, name: str, value: object, count: int, lower: float) -> tuple:
    """Validate ``count`` finite durations >= lower (s); return a float tuple."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        arr = None
    ok = (arr is not None and arr.shape == (count,) and bool(np.all(np.isfinite(arr)))
          and bool(np.all(arr >= lower)))
    require(ok, f"{owner}.{name}", f"{count} finite durations >= {lower:g} s", value)
    return tuple(float(v) for v in arr)


# --------------------------------------------------------------------------- references
@dataclasses.dataclass(frozen=True, kw_only=True)
class WaypointsReference(PayloadReference):
    """Waypoints joined by rest-to-rest C4 moves of individual durations, with holds.

    Timeline: ``hold_s[0]`` at waypoint 0, then for each i >= 1 a move of ``move_s[i - 1]``
    to waypoint i and a hold of ``hold_s[i]`` there. Position and four derivatives are
    continuous, and the payload is exactly at rest during holds. A move of duration ``T``
    and length ``D`` peaks at acceleration ``D * SIGMA_PEAK_ACCELERATION / T^2``.

    Args:
        waypoints_m: (N, 3) waypoints, N >= 1, world frame (m).
        move_s: (N - 1,) move durations (s), each >= MIN_TIME_SCALE_S.
        hold_s: (N,) hold after reaching each waypoint (s), each >= 0; the total duration
            must be > 0.
    """

    name: ClassVar[str] = "waypoints"
    waypoints_m: tuple[tuple[float, float, float], ...]
    move_s: tuple[float, ...]
    hold_s: tuple[float, ...]

    def __post_init__(self) -> None:
        o = type(self).__name__
        wps = checked_points(o, "waypoints_m", self.waypoints_m, single=False)
        moves = _durations(o, "move_s", self.move_s, len(wps) - 1, MIN_TIME_SCALE_S)
        holds = _durations(o, "hold_s", self.hold_s, len(wps), 0.0)
        for f, v in (("waypoints_m", wps), ("move_s", moves), ("hold_s", holds)):
            object.__setattr__(self, f, v)
        rows: list[list[float]] = []
        t = 0.0
        for i, point in enumerate(wps):
            if i > 0:
                prev = wps[i - 1]
                rows.append([t, moves[i - 1], *prev, *(e - s for s, e in zip(prev, point,
                                                                             strict=True))])
                t += moves[i - 1]
            if holds[i] > 0.0:  # zero-length segments would divide by zero in the kernel
                rows.append([t, holds[i], *point, 0.0, 0.0, 0.0])
                t += holds[i]
        require(t > 0.0, f"{o}.hold_s", "> 0 in total when there is a single waypoint", holds)
        object.__setattr__(self, "_table", np.ascontiguousarray(rows, dtype=float))
        object.__setattr__(self, "_duration", t)

    @property
    def duration_s(self) -> float:  # type: ignore[override]
        return self._duration

    @property
    def metrics_start_s(self) -> float:
        return 0.0

    def sample(self, t: float) -> np.ndarray:
        return piecewise_sample(checked_time(t), self._table)

    def sample_many(self, times_s: Sequence[float] | np.ndarray) -> np.ndarray:
        return piecewise_sample_many(checked_times(times_s), self._table)


@dataclasses.dataclass(frozen=True, kw_only=True)
class LissajousReference(WarpedPath, PayloadReference):
    """Lissajous path entered from rest through the figure-eight's C4 time warp.

    Args:
        amplitude_m: (Ax, Ay, Az) in [0, MAX_AMPLITUDE_M] (m).
        phase_rad: (px, py, pz) phases (rad), finite.
        center_m: (3,) centre (cx, cy, cz), world frame (m).
        period_s: period of the x and z motion (s), >= MIN_TIME_SCALE_S.
        frequency_ratio: k, y runs at k times the x frequency, > 0 (1: ellipse, 2:
            figure-eight).
        num_periods: periods after the ramp, > 0 (need not be whole).
        ramp_s: time-warp ramp length (s), 0 or >= MIN_TIME_SCALE_S.
    """

    name: ClassVar[str] = "lissajous"
    amplitude_m: tuple[float, float, float]
    phase_rad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    center_m: tuple[float, float, float] = (0.0, 0.0, 1.5)
    period_s: float
    frequency_ratio: float = 2.0
    num_periods: float
    ramp_s: float

    def __post_init__(self) -> None:
        o = type(self).__name__
        amp = checked_points(o, "amplitude_m", self.amplitude_m, single=True)
        require(all(0.0 <= a <= MAX_AMPLITUDE_M for a in amp), f"{o}.amplitude_m",
                f"three amplitudes in [0, {MAX_AMPLITUDE_M:g}] m", self.amplitude_m)
        object.__setattr__(self, "amplitude_m", amp)
        object.__setattr__(self, "phase_rad", checked_points(o, "phase_rad", self.phase_rad,
                                                             single=True))
        object.__setattr__(self, "center_m", checked_points(o, "center_m", self.center_m,
                                                            single=True))
        checked = {
            "period_s": finite_number(o, "period_s", self.period_s, MIN_TIME_SCALE_S),
            "frequency_ratio": finite_number(o, "frequency_ratio", self.frequency_ratio, 0.0,
                                             strict=True, upper=1e3),
            "num_periods": finite_number(o, "num_periods", self.num_periods, 0.0, strict=True),
            "ramp_s": finite_number(o, "ramp_s", self.ramp_s, MIN_TIME_SCALE_S, zero_ok=True),
        }
        for f, v in checked.items():
            object.__setattr__(self, f, v)
        w = 2.0 * math.pi / self.period_s
        coefs = np.array([*amp, w, self.frequency_ratio * w, w, *self.phase_rad,
                          *self.center_m, self.ramp_s])
        object.__setattr__(self, "_coefs", coefs)
