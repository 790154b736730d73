"""Can the system fly a payload reference? The quasi-static feasibility envelope (design §13).

Along the whole path, sampled at ``check_rate_hz``, the reference is flown by the
quasi-static formation of design §5.4 (``slung_env.scenarios.formation``): cables along the
hover formation rotated onto ``F = m_L (a_ref + g e3)``, equal tensions
``T = |F| / |q_1 + q_2|`` (the payload's force balance ``T (q_1 + q_2) = F``), and each UAV at
``P_i = P_L + L_i q_i``, hence with thrust (UAV i's own balance, design §2)

    u_i = m_i (a_ref + L_i ddq_i + g e3) + T q_i.

A reference is feasible if at every sample

    |u_i| <= thrust_fraction * thrust_max_n,  |u_i| >= thrust_min_n,
    angle(u_i, e3) <= tilt_max_deg,
    cable_angle_min_deg + margin <= angle(q_i, e3) <= cable_angle_max_deg - margin,
    tension_min_n <= T <= tension_max_n,

with the limits of ``params.limits``. ``FeasibilityEnvelope.configured()`` checks the
configured limits themselves (scripted scenarios); ``FeasibilityEnvelope.tracking()`` the
tighter envelope of the tracking distribution (85 % thrust, 35 deg tilt, 3 deg band margin).
Where ``F`` has no direction (free fall) or points down the formation is undefined: that is
reported as the limit ``formation``.

The whole path is evaluated in one compiled pass that calls the formation's compiled kernel
at every sample (about 1 ms for a 20 s path at 50 Hz).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
from numba import njit

from slung_env.model.kernels import FREE_FALL_TOL, angle_from_cos_deg, formation, thrust_and_tilt
from slung_env.model.params import SystemParams
from slung_env.scenarios.references import PayloadReference

__all__ = [
    "MIN_CHECK_RATE_HZ",
    "FeasibilityEnvelope",
    "Violation",
    "FeasibilityReport",
    "InfeasibleReferenceError",
    "check_reference",
    "check_times",
    "require_feasible",
]

#: Lowest sampling rate of the check (Hz); design §13 asks for >= 50 Hz along the whole path.
MIN_CHECK_RATE_HZ = 50.0


def _real(x: Any) -> bool:
    return (isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool)
            and math.isfinite(float(x)))


@dataclasses.dataclass(frozen=True)
class FeasibilityEnvelope:
    """How much of the configured limits a reference may use.

    Attributes:
        thrust_fraction: |u_i| <= thrust_fraction * limits.thrust_max_n, in (0, 1].
        tilt_max_deg: tilt cone (deg), in (0, 90); None = limits.tilt_max_deg.
        cable_angle_margin_deg: the cable-angle band shrinks by this on both sides (deg), >= 0.
        check_rate_hz: samples per second along the path (Hz), >= MIN_CHECK_RATE_HZ.
    """

    thrust_fraction: float = 1.0
    tilt_max_deg: float | None = None
    cable_angle_margin_deg: float = 0.0
    check_rate_hz: float = MIN_CHECK_RATE_HZ

    def __post_init__(self) -> None:
        o = "FeasibilityEnvelope"
        f = self.thrust_fraction
        if not (_real(f) and 0.0 < f <= 1.0):
            raise ValueError(f"{o}.thrust_fraction must be in (0, 1]; got {f!r}")
        t = self.tilt_max_deg
        if t is not None and not (_real(t) and 0.0 < t < 90.0):
            raise ValueError(f"{o}.tilt_max_deg must be None or in (0, 90) deg; got {t!r}")
        m = self.cable_angle_margin_deg
        if not (_real(m) and 0.0 <= m < 45.0):
            raise ValueError(f"{o}.cable_angle_margin_deg must be in [0, 45) deg; got {m!r}")
        r = self.check_rate_hz
        if not (_real(r) and MIN_CHECK_RATE_HZ <= r <= 1e4):
            raise ValueError(f"{o}.check_rate_hz must be in [{MIN_CHECK_RATE_HZ:g}, 10000] Hz; "
                             f"got {r!r}")

    @classmethod
    def configured(cls) -> FeasibilityEnvelope:
        """The configured limits themselves (what a scripted scenario must respect)."""
        return cls()

    @classmethod
    def tracking(cls) -> FeasibilityEnvelope:
        """design §13's envelope for the random tracking references."""
        return cls(thrust_fraction=0.85, tilt_max_deg=35.0, cable_angle_margin_deg=3.0,
                   check_rate_hz=MIN_CHECK_RATE_HZ)


@dataclasses.dataclass(frozen=True)
class Violation:
    """The worst breach of one limit along a path.

    Attributes:
        limit: the ``LimitParams`` field broken (e.g. ``tilt_max_deg``), or ``formation``.
        what: the quantity, e.g. ``tilt of UAV 1``.
        peak: its worst value, in ``unit``.
        unit: ``N`` or ``deg`` ("" for ``formation``).
        time_s: when the worst value occurs (s).
        allowed: the allowed range, as text.
    """

    limit: str
    what: str
    peak: float
    unit: str
    time_s: float
    allowed: str

    def __str__(self) -> str:
        if self.limit == "formation":
            return f"formation: {self.what} at t = {self.time_s:.2f} s ({self.allowed})"
        return (f"{self.limit}: {self.what} reaches {self.peak:.4g} {self.unit} at "
                f"t = {self.time_s:.2f} s (allowed {self.allowed})")


@dataclasses.dataclass(frozen=True)
class FeasibilityReport:
    """The check of one reference.

    Attributes:
        violations: worst breach of every limit broken, in the order of the checks.
        samples: number of time samples checked.
        thrust_max_n: largest |u_i| (N); nan if the formation is undefined somewhere.
        tilt_max_deg: largest angle(u_i, e3) (deg).
        cable_angle_range_deg: (min, max) angle(q_i, e3) over both cables (deg).
        tension_range_n: (min, max) quasi-static tension (N).
        acceleration_max_m_s2: largest |a_ref| (m/s^2).
    """

    violations: tuple[Violation, ...]
    samples: int
    thrust_max_n: float
    tilt_max_deg: float
    cable_angle_range_deg: tuple[float, float]
    tension_range_n: tuple[float, float]
    acceleration_max_m_s2: float

    @property
    def feasible(self) -> bool:
        return not self.violations

    def describe(self) -> str:
        """One line per violation ("feasible" if none)."""
        return "; ".join(str(v) for v in self.violations) or "feasible"


class InfeasibleReferenceError(ValueError):
    """A reference breaks the feasibility envelope; ``report`` holds the details."""

    def __init__(self, message: str, report: FeasibilityReport) -> None:
        super().__init__(message)
        self.report = report


def check_times(duration_s: float, rate_hz: float) -> np.ndarray:
    """(N,) sample times (s): every 1 / rate_hz from 0, and the end time itself."""
    n = int(math.floor(duration_s * rate_hz + 1e-9))
    times = np.arange(n + 1) / rate_hz
    if times[-1] < duration_s - 1e-12:
        times = np.append(times, duration_s)
    return times


@njit(cache=True)
def _envelope_path(derivs: np.ndarray, g: float, q_hover: np.ndarray, m_uav: np.ndarray,
                   length: np.ndarray, m_payload: float
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """The quasi-static flight of an (N, 5, 3) sampled path, one compiled pass.

    Returns:
        (thrust |u_i| (N, 2) N, tilt angle(u_i, e3) (N, 2) deg, cable angle(q_i, e3) (N, 2)
        deg, tension (N,) N, first index where the formation is undefined or -1); from that
        index on every value is nan.
    """
    n = derivs.shape[0]
    thrust = np.full((n, 2), np.nan)
    tilt = np.full((n, 2), np.nan)
    cable = np.full((n, 2), np.nan)
    tension = np.full(n, np.nan)
    u = np.empty(3)
    for k in range(n):
        # The formation's compiled kernel (the one formation_reference calls), per sample.
        status, q, _, ddq = formation(derivs[k, 2], derivs[k, 3], derivs[k, 4], q_hover, g,
                                      FREE_FALL_TOL * g)
        if status != 0:
            return thrust, tilt, cable, tension, k
        fx = derivs[k, 2, 0]
        fy = derivs[k, 2, 1]
        fz = derivs[k, 2, 2] + g
        sx = q[0, 0] + q[1, 0]
        sy = q[0, 1] + q[1, 1]
        sz = q[0, 2] + q[1, 2]
        # The payload's balance T (q_1 + q_2) = m_L (a + g e3), with T equal on both cables.
        t = m_payload * math.sqrt(fx * fx + fy * fy + fz * fz) / math.sqrt(sx * sx + sy * sy
                                                                             + sz * sz)
        tension[k] = t
        for i in range(2):
            # UAV i at P_L + L_i q_i: u_i = m_i (a + L_i ddq_i + g e3) + T q_i.
            u[0] = m_uav[i] * (fx + length[i] * ddq[i, 0]) + t * q[i, 0]
            u[1] = m_uav[i] * (fy + length[i] * ddq[i, 1]) + t * q[i, 1]
            u[2] = m_uav[i] * (fz + length[i] * ddq[i, 2]) + t * q[i, 2]
            thrust[k, i], tilt[k, i] = thrust_and_tilt(u)
            cable[k, i] = angle_from_cos_deg(q[i, 2])
    return thrust, tilt, cable, tension, -1


def _worst(values: np.ndarray, times: np.ndarray, bad: np.ndarray, high: bool,
           names: tuple[str, ...]) -> tuple[float, float, str]:
    """(peak, time, name of the body) of the worst bad sample of values (N, B)."""
    masked = np.where(bad, values, -np.inf if high else np.inf)
    flat = int(np.argmax(masked) if high else np.argmin(masked))
    k, b = np.unravel_index(flat, values.shape)
    return float(values[k, b]), float(times[k]), names[b]


def check_reference(reference: PayloadReference, params: SystemParams,
                    envelope: FeasibilityEnvelope | None = None) -> FeasibilityReport:
    """Check ``reference`` over ``[0, duration_s]`` against the envelope.

    Args:
        reference: the payload reference.
        params: the true system (masses, cable lengths, g, formation angle, limits).
        envelope: how much of the limits may be used; ``configured()`` if None.

    Returns:
        The report; ``report.feasible`` tells the verdict.
    """
    env = envelope or FeasibilityEnvelope.configured()
    lim = params.limits
    times = check_times(reference.duration_s, env.check_rate_hz)
    derivs = reference.sample_many(times)
    acc = derivs[:, 2]
    thrust, tilt, cable, tension, undefined_at = _envelope_path(
        np.ascontiguousarray(derivs), params.gravity_m_s2, params.hover_cable_dirs,
        params.uav_mass_kg, params.cable_length_m, params.payload.mass_kg)

    uavs = ("UAV 1", "UAV 2")
    cables = ("cable 1", "cable 2")
    thrust_hi = env.thrust_fraction * lim.thrust_max_n
    tilt_hi = lim.tilt_max_deg if env.tilt_max_deg is None else env.tilt_max_deg
    band = (lim.cable_angle_min_deg + env.cable_angle_margin_deg,
            lim.cable_angle_max_deg - env.cable_angle_margin_deg)
    frac = "" if env.thrust_fraction == 1.0 else f" = {env.thrust_fraction:g} thrust_max_n"
    checks = (  # (limit, quantity, values (N, B), bound, upper?, body names, unit, allowed)
        ("thrust_max_n", "thrust of", thrust, thrust_hi, True, uavs, "N",
         f"<= {thrust_hi:.4g} N{frac}"),
        ("thrust_min_n", "thrust of", thrust, lim.thrust_min_n, False, uavs, "N",
         f">= {lim.thrust_min_n:g} N"),
        ("tilt_max_deg", "tilt of", tilt, tilt_hi, True, uavs, "deg", f"<= {tilt_hi:g} deg"),
        ("cable_angle_min_deg", "angle from vertical of", cable, band[0], False, cables, "deg",
         f"[{band[0]:g}, {band[1]:g}] deg"),
        ("cable_angle_max_deg", "angle from vertical of", cable, band[1], True, cables, "deg",
         f"[{band[0]:g}, {band[1]:g}] deg"),
        ("tension_min_n", "tension of", tension[:, None], lim.tension_min_n, False,
         ("the cables",), "N", f"[{lim.tension_min_n:g}, {lim.tension_max_n:g}] N"),
        ("tension_max_n", "tension of", tension[:, None], lim.tension_max_n, True,
         ("the cables",), "N", f"[{lim.tension_min_n:g}, {lim.tension_max_n:g}] N"),
    )
    violations = []
    if undefined_at >= 0:
        a = acc[undefined_at]
        violations.append(Violation(
            "formation", f"acceleration {np.round(a, 3).tolist()} m/s^2 leaves the cables no "
            "quasi-static formation", math.nan, "", float(times[undefined_at]),
            "|a + g e3| > 0 and not pointing down"))
    for limit, what, values, bound, upper, names, unit, allowed in checks:
        with np.errstate(invalid="ignore"):
            bad = values > bound if upper else values < bound
        if bad.any():
            peak, t, body = _worst(values, times, bad, upper, names)
            violations.append(Violation(limit, f"{what} {body}", peak, unit, t, allowed))

    def nan_max(x: np.ndarray) -> float:
        return float(np.nanmax(x)) if np.isfinite(x).any() else math.nan

    def nan_min(x: np.ndarray) -> float:
        return float(np.nanmin(x)) if np.isfinite(x).any() else math.nan

    return FeasibilityReport(
        violations=tuple(violations),
        samples=int(times.size),
        thrust_max_n=nan_max(thrust),
        tilt_max_deg=nan_max(tilt),
        cable_angle_range_deg=(nan_min(cable), nan_max(cable)),
        tension_range_n=(nan_min(tension), nan_max(tension)),
        acceleration_max_m_s2=float(np.linalg.norm(acc, axis=1).max()),
    )


def require_feasible(reference: PayloadReference, params: SystemParams,
                     envelope: FeasibilityEnvelope | None = None, where: str = "reference"
                     ) -> FeasibilityReport:
    """``check_reference``, raising ``InfeasibleReferenceError`` if any limit is broken.

    The message starts with ``where``, names every limit broken with its peak value and
    time, and says how to load the scenario anyway (``allow_infeasible: true``).
    """
    report = check_reference(reference, params, envelope)
    if not report.feasible:
        raise InfeasibleReferenceError(
            f"{where}: the {reference.name} reference is infeasible for the quasi-static "
            f"formation: {report.describe()}. Fix the reference, or set "
            "'allow_infeasible: true' for a stress test.", report)
    return report
