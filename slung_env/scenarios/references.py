"""Payload position references with analytic derivatives to 4th order (design §9).

Every reference returns, from ``sample(t)``, a ``(5, 3)`` float64 array whose rows are
the payload position (m), velocity (m/s), acceleration (m/s^2), jerk (m/s^3) and snap
(m/s^4), world frame, z up. The DEA controller needs all five (relative degree 4,
design §5.3), and they are exact: no finite differences anywhere.

========== ============================================ ============ ===============
name       path                                         duration (s) metrics from (s)
========== ============================================ ============ ===============
hover      hold ``position_m`` = (0, 0, 1.5)            20           0
staircase  8 waypoints, rest-to-rest C4 moves of 2 s,   65           0
           4 s initial hold, 6 s holds, 5 s extra end
figure8    x = 1.5 sin(0.5 pi s), y = 0.7 sin(pi s),    20           4 (after ramp)
           z = 1.5, s = phi(t) ramps from rest in 4 s
========== ============================================ ============ ===============

Outside ``[0, duration_s]`` the references stay smooth: before 0 they hold the start
(at rest), after the end hover and staircase hold the last point and figure8 keeps
flying its closed form, so a controller running a few cycles long sees no jump.

The hot path (``sample``) is one call into a numba kernel compiled at import with an
explicit signature: about a microsecond per call (``benchmarks/bench_references.py``).
"""

from __future__ import annotations

import abc
import dataclasses
import math
from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
from numba import njit

from slung_env.scenarios.polynomials import sigma_derivatives, sigma_integral

__all__ = [
    "PayloadReference",
    "HoverReference",
    "StaircaseReference",
    "Figure8Reference",
    "REFERENCE_NAMES",
    "make_reference",
]

#: Number of rows of ``sample(t)``: position and its first four time derivatives.
NUM_DERIVATIVES = 5
#: Shortest move, ramp or period accepted (s). The snap grows as 1 / T^4; shorter ones
#: are no payload manoeuvre and only overflow to inf.
MIN_TIME_SCALE_S = 1e-3
#: Largest figure-eight amplitude accepted (m), for the same reason.
MAX_AMPLITUDE_M = 1e3

_STAIRCASE_WAYPOINTS_M = (
    (0.0, 0.0, 1.5), (1.0, 0.0, 1.5), (1.0, 1.0, 1.5), (0.0, 1.0, 1.5),
    (0.0, 0.0, 2.0), (1.0, 0.0, 2.0), (1.0, 1.0, 2.0), (0.0, 1.0, 2.0),
)


# --------------------------------------------------------------------------- validation
def require(cond: bool, field: str, allowed: str, value: Any) -> None:
    """Raise ``ValueError("<field> must be <allowed>; got <value>")`` unless ``cond``."""
    if not cond:
        raise ValueError(f"{field} must be {allowed}; got {value!r}")


def _is_real(x: Any) -> bool:
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool)


def finite_number(owner: str, name: str, value: Any, lower: float, *, strict: bool = False,
                  upper: float = math.inf, zero_ok: bool = False) -> float:
    """Validate a real number in [lower, upper] (or (lower, upper] if strict; or exactly 0)."""
    ok = _is_real(value) and math.isfinite(float(value))
    if ok:
        v = float(value)
        ok = (v > lower if strict else v >= lower) and v <= upper
        ok = ok or (zero_ok and v == 0.0)
    allowed = f"a finite number {'>' if strict else '>='} {lower:g}"
    if upper < math.inf:
        allowed += f" and <= {upper:g}"
    if zero_ok:
        allowed = f"0 or {allowed}"
    require(ok, f"{owner}.{name}", allowed, value)
    return float(value)


def checked_points(owner: str, name: str, value: Any, *, single: bool) -> tuple:
    """Validate a point (3,) or a list of points (N >= 1, 3); return nested float tuples."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        arr = None
    if single:
        ok = arr is not None and arr.shape == (3,) and bool(np.all(np.isfinite(arr)))
        require(ok, f"{owner}.{name}", "3 finite numbers (x, y, z) in m", value)
        return tuple(float(v) for v in arr)
    ok = (arr is not None and arr.ndim == 2 and arr.shape[0] >= 1 and arr.shape[1] == 3
          and bool(np.all(np.isfinite(arr))))
    require(ok, f"{owner}.{name}", "a list of N >= 1 finite (x, y, z) points in m", value)
    return tuple(tuple(float(v) for v in row) for row in arr)


def checked_time(t: Any) -> float:
    """``t`` (s) as a float; ``ValueError`` if it is not finite."""
    t = float(t)
    if not math.isfinite(t):
        raise ValueError(f"t must be a finite time in s; got {t!r}")
    return t


# --------------------------------------------------------------------------- kernels
@njit("float64[:, ::1](float64, float64[:, ::1])", cache=True)
def piecewise_sample(t: float, table: np.ndarray) -> np.ndarray:
    """Sample a chain of rest-to-rest segments.

    Args:
        t: time (s).
        table: (n, 8) rows [t_start, duration, p0 (3), delta (3)], sorted by t_start,
            contiguous (row i ends where row i+1 starts). A hold has delta = 0.

    Returns:
        (5, 3) position and derivatives p0 + delta sigma(tau), delta sigma^(k)(tau) / T^k.
    """
    n = table.shape[0]
    # Last row with t_start <= t (row 0 also takes t < 0, clipped to tau = 0 below).
    lo = 0
    hi = n - 1
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if table[mid, 0] <= t:
            lo = mid
        else:
            hi = mid - 1
    out = np.zeros((5, 3))
    if table[lo, 5] == 0.0 and table[lo, 6] == 0.0 and table[lo, 7] == 0.0:
        # A hold: exactly at rest, and no division by its (possibly tiny) duration.
        for j in range(3):
            out[0, j] = table[lo, 2 + j]
        return out
    dur = table[lo, 1]
    s0, s1, s2, s3, s4 = sigma_derivatives((t - table[lo, 0]) / dur)
    inv = 1.0 / dur
    k1 = s1 * inv
    k2 = s2 * inv * inv
    k3 = s3 * inv * inv * inv
    k4 = s4 * inv * inv * inv * inv
    for j in range(3):
        dp = table[lo, 5 + j]
        out[0, j] = table[lo, 2 + j] + dp * s0
        out[1, j] = dp * k1
        out[2, j] = dp * k2
        out[3, j] = dp * k3
        out[4, j] = dp * k4
    return out


@njit("float64[:, ::1](float64, float64[::1])", cache=True)
def _lissajous_sample(t: float, c: np.ndarray) -> np.ndarray:
    """Sample the warped Lissajous path.

    Args:
        t: time (s).
        c: (13,) [amplitude (3) m, angular frequency (3) rad/s, phase (3) rad, centre (3) m,
            ramp_s].

    Returns:
        (5, 3) position and derivatives.
    """
    ramp = c[12]
    # Phase s = phi(t) and its derivatives p1..p4 (the figure-eight's warp).
    if t >= ramp or ramp <= 0.0:
        p0 = t
        p1 = 1.0
        p2 = 0.0
        p3 = 0.0
        p4 = 0.0
    else:
        tau = t / ramp
        s0, s1, s2, s3, _ = sigma_derivatives(tau)
        inv = 1.0 / ramp
        p0 = ramp * (0.5 + sigma_integral(tau))
        p1 = s0
        p2 = s1 * inv
        p3 = s2 * inv * inv
        p4 = s3 * inv * inv * inv
    out = np.zeros((5, 3))
    # Faa di Bruno for g(phi(t)) up to 4th order (Bell-polynomial weights (1), (1, 1),
    # (1, 3, 1), (1, 6, 3, 4, 1)), g = A sin(W s + phase).
    p1s = p1 * p1
    b3 = p1s * p1
    b4 = b3 * p1
    for j in range(3):
        amp = c[j]
        om = c[3 + j]
        arg = om * p0 + c[6 + j]
        sn = math.sin(arg)
        cs = math.cos(arg)
        g1 = amp * om * cs
        g2 = -amp * om * om * sn
        g3 = -amp * om * om * om * cs
        g4 = amp * om * om * om * om * sn
        out[0, j] = c[9 + j] + amp * sn
        out[1, j] = g1 * p1
        out[2, j] = g2 * p1s + g1 * p2
        out[3, j] = g3 * b3 + 3.0 * g2 * p1 * p2 + g1 * p3
        out[4, j] = g4 * b4 + 6.0 * g3 * p1s * p2 + g2 * (3.0 * p2 * p2 + 4.0 * p1 * p3) + g1 * p4
    return out


@njit("float64[:, :, ::1](float64[::1], float64[::1])", cache=True)
def _lissajous_sample_many(times: np.ndarray, c: np.ndarray) -> np.ndarray:
    """(N, 5, 3) ``_lissajous_sample`` at each of the N times (s)."""
    out = np.empty((times.size, 5, 3))
    for k in range(times.size):
        out[k] = _lissajous_sample(times[k], c)
    return out


@njit("float64[:, :, ::1](float64[::1], float64[:, ::1])", cache=True)
def piecewise_sample_many(times: np.ndarray, table: np.ndarray) -> np.ndarray:
    """(N, 5, 3) ``piecewise_sample`` at each of the N times (s); one call for a whole path."""
    out = np.empty((times.size, 5, 3))
    for k in range(times.size):
        out[k] = piecewise_sample(times[k], table)
    return out


def checked_times(times_s: Sequence[float] | np.ndarray) -> np.ndarray:
    """``times_s`` (s) as a contiguous (N,) float64 array; ``ValueError`` unless 1-D, finite."""
    times = np.ascontiguousarray(times_s, dtype=np.float64)
    if times.ndim != 1 or not bool(np.all(np.isfinite(times))):
        raise ValueError(f"times_s must be a 1-D sequence of finite times in s; got {times_s!r}")
    return times


# --------------------------------------------------------------------------- interface
class PayloadReference(abc.ABC):
    """A payload position reference with analytic derivatives.

    Attributes:
        name: scenario name (one of ``REFERENCE_NAMES`` for the built-ins).
        duration_s: total length of the scenario (s).
        metrics_start_s: metrics are computed for t >= this (s); skips entry ramps.
    """

    name: ClassVar[str]
    duration_s: float
    metrics_start_s: float

    @abc.abstractmethod
    def sample(self, t: float) -> np.ndarray:
        """(5, 3) rows: position (m), velocity (m/s), acceleration (m/s^2), jerk (m/s^3),
        snap (m/s^4), world frame, z up, at time ``t`` (s). A new array on every call."""

    def sample_many(self, times_s: Sequence[float] | np.ndarray) -> np.ndarray:
        """(N, 5, 3) ``sample`` at each of N times (s), for plots, metrics and whole-path
        checks. The built-in references override it with one compiled call."""
        return np.stack([self.sample(float(t)) for t in checked_times(times_s)])


@dataclasses.dataclass(frozen=True, kw_only=True)
class HoverReference(PayloadReference):
    """Hold one point.

    Args:
        position_m: (3,) point to hold, world frame (m).
        duration_s: scenario length (s), > 0.
    """

    name: ClassVar[str] = "hover"
    position_m: tuple[float, float, float] = (0.0, 0.0, 1.5)
    duration_s: float = 20.0

    def __post_init__(self) -> None:
        o = type(self).__name__
        object.__setattr__(self, "position_m", checked_points(o, "position_m", self.position_m,
                                                              single=True))
        object.__setattr__(self, "duration_s",
                           finite_number(o, "duration_s", self.duration_s, 0.0, strict=True))
        table = np.zeros((NUM_DERIVATIVES, 3))
        table[0] = self.position_m
        object.__setattr__(self, "_table", table)

    @property
    def metrics_start_s(self) -> float:
        return 0.0

    def sample(self, t: float) -> np.ndarray:
        checked_time(t)
        return self._table.copy()

    def sample_many(self, times_s: Sequence[float] | np.ndarray) -> np.ndarray:
        return np.repeat(self._table[None], checked_times(times_s).size, axis=0)


@dataclasses.dataclass(frozen=True, kw_only=True)
class StaircaseReference(PayloadReference):
    """Waypoint staircase: holds joined by rest-to-rest C4 moves (9th-order polynomial).

    Timeline: ``initial_hold_s`` at waypoint 0; then for each transition a move of
    ``move_s`` and a hold of ``hold_s`` at the new waypoint; then ``final_hold_s`` more at
    the last one. Defaults (design §9): 4 + 7 (2 + 6) + 5 = 65 s, 13,000 cycles at 200 Hz.
    Position and its first four derivatives are continuous everywhere, and the payload
    is exactly at rest (all derivatives 0) during holds.

    Args:
        waypoints_m: (N, 3) waypoints, N >= 1, world frame (m).
        initial_hold_s: hold at the first waypoint (s), >= 0.
        move_s: duration of each move (s), >= MIN_TIME_SCALE_S (1 ms).
        hold_s: hold after each move (s), >= 0.
        final_hold_s: extra hold at the end (s), >= 0.
    """

    name: ClassVar[str] = "staircase"
    waypoints_m: tuple[tuple[float, float, float], ...] = _STAIRCASE_WAYPOINTS_M
    initial_hold_s: float = 4.0
    move_s: float = 2.0
    hold_s: float = 6.0
    final_hold_s: float = 5.0

    def __post_init__(self) -> None:
        o = type(self).__name__
        wps = checked_points(o, "waypoints_m", self.waypoints_m, single=False)
        object.__setattr__(self, "waypoints_m", wps)
        for f in ("initial_hold_s", "hold_s", "final_hold_s"):
            object.__setattr__(self, f, finite_number(o, f, getattr(self, f), 0.0))
        # Snap scales as 1 / move_s^4: below a millisecond it only produces overflow.
        object.__setattr__(self, "move_s",
                           finite_number(o, "move_s", self.move_s, MIN_TIME_SCALE_S))
        rows: list[list[float]] = []
        t = 0.0

        def add(duration: float, start: Sequence[float], end: Sequence[float]) -> None:
            nonlocal t
            if duration <= 0.0:  # zero-length segments would divide by zero in the kernel
                return
            delta = [e - s for s, e in zip(start, end, strict=True)]
            if rows and not any(delta) and not any(rows[-1][5:]) and rows[-1][2:5] == list(start):
                rows[-1][1] += duration  # hold after hold at the same point: one segment
            else:
                rows.append([t, duration, *start, *delta])
            t += duration

        add(self.initial_hold_s, wps[0], wps[0])
        for prev, nxt in zip(wps[:-1], wps[1:], strict=True):
            add(self.move_s, prev, nxt)
            add(self.hold_s, nxt, nxt)
        add(self.final_hold_s, wps[-1], wps[-1])
        require(bool(rows), f"{o}.final_hold_s",
                "> 0 when there is a single waypoint and no initial hold (duration would be 0)",
               self.final_hold_s)
        table = np.ascontiguousarray(rows, dtype=float)
        object.__setattr__(self, "_table", table)
        object.__setattr__(self, "_bounds", (*(float(r[0]) for r in rows), t))

    @property
    def duration_s(self) -> float:  # type: ignore[override]
        return self._bounds[-1]

    @property
    def metrics_start_s(self) -> float:
        return 0.0

    @property
    def segment_bounds_s(self) -> tuple[float, ...]:
        """Start time of every hold/move segment, then the end time (s)."""
        return self._bounds

    def sample(self, t: float) -> np.ndarray:
        return piecewise_sample(checked_time(t), self._table)

    def sample_many(self, times_s: Sequence[float] | np.ndarray) -> np.ndarray:
        return piecewise_sample_many(checked_times(times_s), self._table)


class WarpedPath:
    """Sampling of a path through the warped Lissajous kernel, shared by ``Figure8Reference``
    and ``path_references.LissajousReference``: the class packs its (13,) ``_coefs`` and has
    ``ramp_s``, ``period_s`` and ``num_periods`` (s); metrics start after the ramp."""

    @property
    def duration_s(self) -> float:  # type: ignore[override]
        return self.ramp_s + self.num_periods * self.period_s

    @property
    def metrics_start_s(self) -> float:
        return self.ramp_s

    def sample(self, t: float) -> np.ndarray:
        return _lissajous_sample(checked_time(t), self._coefs)

    def sample_many(self, times_s: Sequence[float] | np.ndarray) -> np.ndarray:
        return _lissajous_sample_many(checked_times(times_s), self._coefs)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Figure8Reference(WarpedPath, PayloadReference):
    """Figure-eight entered from rest through a smooth time warp (paper 5.2.2, design §9).

    ``x = cx + A_x sin(w s)``, ``y = cy + A_y sin(2 w s)``, ``z = cz``, with
    ``w = 2 pi / period_s`` and phase ``s = phi(t)``. The phase rate ``phi'`` rises from 0
    to 1 over ``ramp_s`` along the C4 rest-to-rest polynomial, so at t = 0 velocity,
    acceleration, jerk and snap are all 0; ``phi`` starts at ``ramp_s / 2`` so that
    ``phi(t) = t`` exactly for ``t >= ramp_s``, where the path is the paper's closed form
    in t. With the defaults (ramp 4 s = one period) the start is the centre (0, 0, 1.5),
    the hover point. Then ``num_periods`` periods; metrics start after the ramp.

    Args:
        amplitude_x_m, amplitude_y_m: A_x, A_y (m), in [0, MAX_AMPLITUDE_M].
        center_m: (3,) centre (cx, cy, cz), world frame (m).
        period_s: period of the x motion (s), >= MIN_TIME_SCALE_S; y runs at twice the
            frequency.
        num_periods: number of periods after the ramp, > 0 (need not be whole).
        ramp_s: time-warp ramp length (s), 0 (no ramp: the path starts moving) or
            >= MIN_TIME_SCALE_S.
    """

    name: ClassVar[str] = "figure8"
    amplitude_x_m: float = 1.5
    amplitude_y_m: float = 0.7
    center_m: tuple[float, float, float] = (0.0, 0.0, 1.5)
    period_s: float = 4.0
    num_periods: float = 4.0
    ramp_s: float = 4.0

    def __post_init__(self) -> None:
        o = type(self).__name__
        checked = {
            "amplitude_x_m": finite_number(o, "amplitude_x_m", self.amplitude_x_m, 0.0,
                                           upper=MAX_AMPLITUDE_M),
            "amplitude_y_m": finite_number(o, "amplitude_y_m", self.amplitude_y_m, 0.0,
                                           upper=MAX_AMPLITUDE_M),
            # Derivatives scale as 1 / period^4 and 1 / ramp^4 (see MIN_TIME_SCALE_S).
            "period_s": finite_number(o, "period_s", self.period_s, MIN_TIME_SCALE_S),
            "num_periods": finite_number(o, "num_periods", self.num_periods, 0.0,
                                         strict=True),
            "ramp_s": finite_number(o, "ramp_s", self.ramp_s, MIN_TIME_SCALE_S, zero_ok=True),
        }
        for f, v in checked.items():
            object.__setattr__(self, f, v)
        object.__setattr__(self, "center_m", checked_points(o, "center_m", self.center_m,
                                                            single=True))
        # The Lissajous kernel with y at twice the x frequency and z still.
        w = 2.0 * math.pi / self.period_s
        coefs = np.array([self.amplitude_x_m, self.amplitude_y_m, 0.0, w, 2.0 * w, w,
                          0.0, 0.0, 0.0, *self.center_m, self.ramp_s])
        object.__setattr__(self, "_coefs", coefs)


# --------------------------------------------------------------------------- factory
_REGISTRY: dict[str, type[PayloadReference]] = {
    cls.name: cls for cls in (HoverReference, StaircaseReference, Figure8Reference)
}

#: Names accepted by ``make_reference`` (design §9).
REFERENCE_NAMES: tuple[str, ...] = tuple(_REGISTRY)


def make_reference(name: str, **overrides: Any) -> PayloadReference:
    """Build a named reference, with constructor arguments overridden.

    Args:
        name: one of ``REFERENCE_NAMES``.
        **overrides: fields of the reference class (e.g. ``ramp_s=2.0`` for figure8).

    Raises:
        ValueError: unknown name or override key (the message lists the allowed ones), or
            an override out of its allowed range (the message names the field).
    """
    cls = _REGISTRY.get(name) if isinstance(name, str) else None
    if cls is None:
        raise ValueError(f"unknown reference name {name!r}; allowed: {list(REFERENCE_NAMES)}")
    allowed = sorted(f.name for f in dataclasses.fields(cls))
    unknown = sorted(set(overrides) - set(allowed))
    if unknown:
        raise ValueError(f"{name} reference: unknown override(s) {unknown}; allowed: {allowed}")
    return cls(**overrides)
