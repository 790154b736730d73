"""Quasi-static cable formation reference (design §5.4).

Holding the cables at their hover directions while the payload accelerates drives a
cable towards the horizontal. Instead the reference formation is the hover formation
``q_i*`` (``SystemParams.hover_cable_dirs``: ``(-s, 0, c)`` and ``(s, 0, c)``) rotated by
the minimal rotation ``R(n)`` taking ``e3`` onto

    n = F / |F|,   F = m_L (a_ref + g e3),

the net cable force a point-mass payload needs to follow ``a_ref``. ``q_1* + q_2*`` is
along ``e3``, so ``q_1 + q_2 = 2 c n``: equal tensions ``T = |F| / (2 c)`` give exactly
``T (q_1 + q_2) = F``, the quasi-static force balance.

With ``n = (a, b, c_n)`` and ``w = 1 + c_n`` (Rodrigues' formula about ``e3 x n``),

    R(n) e1 = (1 - a^2 / w, -a b / w, -a),   R(n) e3 = n,
    q_i = cos(alpha) n -/+ sin(alpha) R(n) e1        (- for cable 1, + for cable 2),

and the time derivatives follow from ``n``'s, which follow from ``dF = m_L jerk`` and
``ddF = m_L snap`` by the quotient rule. ``m_L`` cancels in ``n``, so only ``g`` and the
hover formation enter. ``R(n)`` is singular only at ``n = -e3`` and ``n`` is undefined at
``F = 0`` (free fall); both raise ``ValueError`` instead of returning NaN.

The arithmetic is ``slung_env.model.kernels.formation`` (the compiled function the DEA,
the PD baseline and the env task share); this module is its validated Python entry point.
"""

from __future__ import annotations

import math

import numpy as np

from slung_env.model.kernels import ANTIPODAL_TOL, FREE_FALL_TOL, FormationStatus, formation
from slung_env.model.params import SystemParams

__all__ = [
    "FREE_FALL_TOL",
    "ANTIPODAL_TOL",
    "formation_reference",
    "formation_tension_n",
]


def _as_derivs(derivs: np.ndarray) -> np.ndarray:
    d = np.ascontiguousarray(derivs, dtype=np.float64)
    if d.shape != (5, 3):
        raise ValueError(f"derivs must have shape (5, 3) (position and 4 derivatives); "
                         f"got shape {d.shape}")
    return d


def _raise_for(status: FormationStatus, d: np.ndarray, g: float) -> None:
    f = d[2] + np.array([0.0, 0.0, g])
    fn = float(np.linalg.norm(f))
    if status == FormationStatus.NOT_FINITE:
        raise ValueError("derivs rows 2..4 (acceleration, jerk, snap) must be finite; "
                         f"got {d[2:].tolist()!r}")
    if status == FormationStatus.FREE_FALL:
        raise ValueError(
            f"derivs acceleration {d[2].tolist()} gives |acc + g e3| = {fn:.3g} m/s^2: free "
            f"fall, F = m_L (acc + g e3) has no direction; allowed: |acc + g e3| >= "
            f"{FREE_FALL_TOL:g} g")
    raise ValueError(
        f"derivs acceleration {d[2].tolist()} makes F = m_L (acc + g e3) point straight down "
        f"(1 + n_z = {1.0 + f[2] / fn:.3g}); the rotation of the formation from e3 is "
        f"undefined; allowed: 1 + n_z > {ANTIPODAL_TOL:g}")


def formation_reference(derivs: np.ndarray, params: SystemParams) -> np.ndarray:
    """Quasi-static cable formation and its first two time derivatives.

    Args:
        derivs: (5, 3) payload reference from ``PayloadReference.sample``: position (m),
            velocity, acceleration (m/s^2), jerk (m/s^3), snap (m/s^4). Only rows 2..4 are
            used.
        params: system parameters (``gravity_m_s2``, ``hover_cable_dirs``).

    Returns:
        (3, 2, 3) array ``[q_ref, dq_ref, ddq_ref]``; ``[k, i]`` is the k-th time derivative
        (1/s^k) of the unit vector from the payload to UAV i (i = 0, 1), world frame.

    Raises:
        ValueError: ``derivs`` of the wrong shape or not finite; free fall
            (``|acc + g e3| < FREE_FALL_TOL g``); or ``F`` pointing straight down
            (``1 + n_z <= ANTIPODAL_TOL``).
    """
    d = _as_derivs(derivs)
    g = params.gravity_m_s2
    status, q, dq, ddq = formation(d[2], d[3], d[4], params.hover_cable_dirs, g,
                                   FREE_FALL_TOL * g)
    if status != FormationStatus.OK:
        _raise_for(FormationStatus(status), d, g)
    return np.stack([q, dq, ddq])


def formation_tension_n(derivs: np.ndarray, params: SystemParams) -> float:
    """Equal cable tension T (N) of the quasi-static formation: ``T (q_1 + q_2) = F``.

    ``T = m_L |acc + g e3| / (2 cos(half angle))``; at hover it is
    ``params.hover_tension_n``. Same ``derivs`` as ``formation_reference``; no checks on
    the direction of F (the magnitude is defined everywhere).
    """
    d = _as_derivs(derivs)
    f = math.hypot(d[2, 0], d[2, 1], d[2, 2] + params.gravity_m_s2)
    return params.payload.mass_kg * f / (2.0 * math.cos(math.radians(
        params.formation_half_angle_deg)))
