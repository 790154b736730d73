"""Quasi-static cable formation reference (SPEC 5.4).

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
half angle enter. ``R(n)`` is singular only at ``n = -e3`` and ``n`` is undefined at
``F = 0`` (free fall); both raise ``ValueError`` instead of returning NaN.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from slung_env.model.params import SystemParams

__all__ = [
    "FREE_FALL_TOL",
    "ANTIPODAL_TOL",
    "formation_reference",
    "formation_tension_n",
]

#: ``|a_ref + g e3|`` below ``FREE_FALL_TOL * g`` is treated as free fall (n undefined).
FREE_FALL_TOL = 1e-6
#: ``1 + n_z`` below this is treated as ``n = -e3``, where the minimal rotation is undefined.
ANTIPODAL_TOL = 1e-6

_OK, _NOT_FINITE, _FREE_FALL, _ANTIPODAL = 0, 1, 2, 3


@njit("Tuple((float64[:, :, ::1], int64))(float64[:, ::1], float64, float64, float64)",
      cache=True)
def _formation_kernel(d: np.ndarray, g: float, sin_a: float,
                      cos_a: float) -> tuple[np.ndarray, int]:
    """(3, 2, 3) [q, dq, ddq] of both cables from (5, 3) payload derivatives, and a status."""
    out = np.zeros((3, 2, 3))
    for k in range(2, 5):
        for j in range(3):
            if not math.isfinite(d[k, j]):
                return out, _NOT_FINITE
    # Specific force f = F / m_L and its derivatives (jerk, snap).
    fx = d[2, 0]
    fy = d[2, 1]
    fz = d[2, 2] + g
    jx = d[3, 0]
    jy = d[3, 1]
    jz = d[3, 2]
    sx = d[4, 0]
    sy = d[4, 1]
    sz = d[4, 2]
    fn = math.sqrt(fx * fx + fy * fy + fz * fz)
    if fn < FREE_FALL_TOL * g:
        return out, _FREE_FALL
    inv = 1.0 / fn
    a = fx * inv
    b = fy * inv
    c = fz * inv
    w = 1.0 + c
    if w < ANTIPODAL_TOL:
        return out, _ANTIPODAL
    # n' = (f' - n (n.f')) / |f|,  n'' = (f'' - 2 |f|' n' - |f|'' n) / |f|  (from n |f| = f).
    fd = a * jx + b * jy + c * jz
    a1 = (jx - a * fd) * inv
    b1 = (jy - b * fd) * inv
    c1 = (jz - c * fd) * inv
    fdd = a1 * jx + b1 * jy + c1 * jz + a * sx + b * sy + c * sz
    a2 = (sx - 2.0 * fd * a1 - fdd * a) * inv
    b2 = (sy - 2.0 * fd * b1 - fdd * b) * inv
    c2 = (sz - 2.0 * fd * c1 - fdd * c) * inv
    # h = N / w with w' = c', w'' = c'': h' = (N' - h w') / w, h'' = (N'' - 2 h' w' - h w'') / w.
    iw = 1.0 / w
    h1 = a * a * iw
    h1d = (2.0 * a * a1 - h1 * c1) * iw
    h1dd = (2.0 * (a1 * a1 + a * a2) - 2.0 * h1d * c1 - h1 * c2) * iw
    h2 = a * b * iw
    h2d = (a1 * b + a * b1 - h2 * c1) * iw
    h2dd = (a2 * b + 2.0 * a1 * b1 + a * b2 - 2.0 * h2d * c1 - h2 * c2) * iw
    # e = R(n) e1 and its derivatives.
    e0 = (1.0 - h1, -h2, -a)
    e1 = (-h1d, -h2d, -a1)
    e2 = (-h1dd, -h2dd, -a2)
    n0 = (a, b, c)
    n1 = (a1, b1, c1)
    n2 = (a2, b2, c2)
    for i in range(2):
        sg = -sin_a if i == 0 else sin_a
        for j in range(3):
            out[0, i, j] = cos_a * n0[j] + sg * e0[j]
            out[1, i, j] = cos_a * n1[j] + sg * e1[j]
            out[2, i, j] = cos_a * n2[j] + sg * e2[j]
    return out, _OK


def _as_derivs(derivs: np.ndarray) -> np.ndarray:
    d = np.ascontiguousarray(derivs, dtype=np.float64)
    if d.shape != (5, 3):
        raise ValueError(f"derivs must have shape (5, 3) (position and 4 derivatives); "
                         f"got shape {d.shape}")
    return d


def _raise_for(status: int, d: np.ndarray, g: float) -> None:
    f = d[2] + np.array([0.0, 0.0, g])
    fn = float(np.linalg.norm(f))
    if status == _NOT_FINITE:
        raise ValueError("derivs rows 2..4 (acceleration, jerk, snap) must be finite; "
                         f"got {d[2:].tolist()!r}")
    if status == _FREE_FALL:
        raise ValueError(
            f"derivs acceleration {d[2].tolist()} gives |acc + g e3| = {fn:.3g} m/s^2: free "
            f"fall, F = m_L (acc + g e3) has no direction; allowed: |acc + g e3| >= "
            f"{FREE_FALL_TOL:g} g")
    raise ValueError(
        f"derivs acceleration {d[2].tolist()} makes F = m_L (acc + g e3) point straight down "
        f"(1 + n_z = {1.0 + f[2] / fn:.3g}); the rotation of the formation from e3 is "
        f"undefined; allowed: 1 + n_z >= {ANTIPODAL_TOL:g}")


def formation_reference(derivs: np.ndarray, params: SystemParams) -> np.ndarray:
    """Quasi-static cable formation and its first two time derivatives.

    Args:
        derivs: (5, 3) payload reference from ``PayloadReference.sample``: position (m),
            velocity, acceleration (m/s^2), jerk (m/s^3), snap (m/s^4). Only rows 2..4 are
            used.
        params: system parameters (``gravity_m_s2``, ``formation_half_angle_deg``).

    Returns:
        (3, 2, 3) array ``[q_ref, dq_ref, ddq_ref]``; ``[k, i]`` is the k-th time derivative
        (1/s^k) of the unit vector from the payload to UAV i (i = 0, 1), world frame.

    Raises:
        ValueError: ``derivs`` of the wrong shape or not finite; free fall
            (``|acc + g e3| < FREE_FALL_TOL g``); or ``F`` pointing straight down
            (``1 + n_z < ANTIPODAL_TOL``).
    """
    d = _as_derivs(derivs)
    g = params.gravity_m_s2
    half = math.radians(params.formation_half_angle_deg)  # same formula as hover_cable_dirs
    out, status = _formation_kernel(d, g, math.sin(half), math.cos(half))
    if status != _OK:
        _raise_for(status, d, g)
    return out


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
