"""Task difficulty: the tracking task's distribution scaled between an easy start and itself.

A curriculum (``agents.curriculum``) trains on the task at a *level* in [0, 1] and raises it
as the policy succeeds; level 1 is the task exactly as configured, so what a policy is
finally trained and validated on is the task itself. Two functions map a level to the
configs the env draws from, ``TrackingTask.set_level`` installs them for the next episodes:

=========================  ====================================================================
reference (``tracking``)   at level l
=========================  ====================================================================
Lissajous period           ``[hi - l (hi - lo), hi]``: from the slowest period to the full range
Lissajous amplitude (xy)   upper bound ``lo + (f + (1 - f) l) (hi - lo)``, ``f`` = 0.25
waypoint acceleration      upper bound ``lo + l (hi - lo)``: every move at ``lo`` at level 0
=========================  ====================================================================

The domain randomisation (``DomainRandomization``): every range ``[lo, hi]`` moves from its
nominal value ``n`` (clipped into the range) to itself, ``[n + l (lo - n), n + l (hi - n)]``,
with ``n`` the model's payload mass, cable factor 1, no wind, no gusts, no sensor noise and
healthy rotors (efficiency 1). The gust time constant is not a difficulty and keeps its
range, and the initial offset keeps its half-widths at every level: recovering from it is
what shows a policy that feedback pays while the references are still slow (at level 0 with
no offset, a policy that ignores the error drifts for seconds before the error shows; the
first run of ``configs/training/ppo_track.yaml`` learnt no altitude feedback in 1M steps that
way). Family weights, the envelope and the held-out exclusion are unchanged at every level
(every draw stays feasible and away from the scripted scenarios).
"""

from __future__ import annotations

import dataclasses
import math

from slung_env.scenarios.randomization import DomainRandomization
from slung_env.scenarios.tracking_config import TrackingConfig

__all__ = ["check_level", "tracking_at_level", "randomization_at_level",
           "AMPLITUDE_FLOOR"]

#: Share of the Lissajous amplitude range open at level 0.
AMPLITUDE_FLOOR = 0.25


def check_level(level: float) -> float:
    """``level`` as a float; ``ValueError`` naming the field unless it is in [0, 1]."""
    if not (isinstance(level, (int, float)) and not isinstance(level, bool)
            and math.isfinite(level) and 0.0 <= level <= 1.0):
        raise ValueError(f"curriculum level must be a number in [0, 1]; got {level!r}")
    return float(level)


def _toward(nominal: float, bounds: tuple[float, float], level: float) -> tuple[float, float]:
    lo, hi = float(bounds[0]), float(bounds[1])
    n = min(max(nominal, lo), hi)
    return (n + level * (lo - n), n + level * (hi - n))


def tracking_at_level(full: TrackingConfig, level: float) -> TrackingConfig:
    """The reference distribution at ``level`` (module docstring); ``full`` at level 1."""
    level = check_level(level)
    liss, way = full.lissajous, full.waypoints
    p_lo, p_hi = liss.period_s
    a_lo, a_hi = liss.amplitude_xy_m
    w_lo, w_hi = way.peak_acceleration_m_s2
    share = AMPLITUDE_FLOOR + (1.0 - AMPLITUDE_FLOOR) * level
    return dataclasses.replace(
        full,
        lissajous=dataclasses.replace(
            liss, period_s=(p_hi - level * (p_hi - p_lo), p_hi),
            amplitude_xy_m=(a_lo, a_lo + share * (a_hi - a_lo))),
        waypoints=dataclasses.replace(
            way, peak_acceleration_m_s2=(w_lo, w_lo + level * (w_hi - w_lo))))


def randomization_at_level(full: DomainRandomization, level: float,
                           model_payload_mass_kg: float) -> DomainRandomization:
    """The domain randomisation at ``level`` (module docstring); ``full`` at level 1.

    Args:
        full: the task's randomisation; level: in [0, 1];
        model_payload_mass_kg: the nominal payload mass (kg), the start of its range.
    """
    level = check_level(level)
    nominal = {"payload_mass_kg": model_payload_mass_kg, "cable_length_scale": 1.0,
               "wind_speed_m_s": 0.0, "gust_std_m_s": 0.0, "noise_scale": 0.0,
               "rotor_efficiency": 1.0}
    changes: dict[str, object] = {}
    for name, n in nominal.items():
        bounds = getattr(full, name)
        if bounds is not None:
            changes[name] = _toward(n, bounds, level)
    return dataclasses.replace(full, **changes)
