"""Constraint violations and cost of the slung-load task (true state, applied command).

Each violation is the distance outside its limit (>= 0, 0 when satisfied), summed over
the two UAVs / cables; the limits are ``params.limits``:

===========  ======  ====================================================================
name         unit    violation
===========  ======  ====================================================================
tension      N       T_i (true state) outside [tension_min_n, tension_max_n]
tilt         deg     angle(u_i, e3) above tilt_max_deg
thrust       N       |u_i| outside [thrust_min_n, thrust_max_n]
clearance    m       horizontal UAV-UAV distance below clearance_m
cable_angle  deg     angle(q_i, e3) outside [cable_angle_min_deg, cable_angle_max_deg]
===========  ======  ====================================================================

``cost = sum_k weight_k violation_k`` with the weights of ``CostWeights``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from slung_env.envs.config import CostWeights
from slung_env.envs.layout import FlatLayout
from slung_env.model.kernels import angle_from_cos_deg, band_violation, thrust_and_tilt
from slung_env.model.params import LimitParams

__all__ = ["VIOLATION_NAMES", "LIMIT_CONSTANTS", "COST_CONSTANTS", "limit_constants",
           "cost_constants", "constraint_violations", "constraint_cost"]

VIOLATION_NAMES = ("tension", "tilt", "thrust", "clearance", "cable_angle")
LIMIT_CONSTANTS = FlatLayout([("tension_min_n", 1), ("tension_max_n", 1), ("tilt_max_deg", 1),
                              ("thrust_min_n", 1), ("thrust_max_n", 1), ("clearance_m", 1),
                              ("cable_angle_min_deg", 1), ("cable_angle_max_deg", 1)])
#: Cost weight per violation, in ``VIOLATION_NAMES`` order.
COST_CONSTANTS = FlatLayout([("tension_per_n", 1), ("tilt_per_deg", 1), ("thrust_per_n", 1),
                             ("clearance_per_m", 1), ("cable_angle_per_deg", 1)])
_L = LIMIT_CONSTANTS
_T_MIN, _T_MAX, _TILT_MAX = _L.tension_min_n, _L.tension_max_n, _L.tilt_max_deg
_F_MIN, _F_MAX, _CLEAR = _L.thrust_min_n, _L.thrust_max_n, _L.clearance_m
_ANG_MIN, _ANG_MAX = _L.cable_angle_min_deg, _L.cable_angle_max_deg


def limit_constants(limits: LimitParams) -> np.ndarray:
    """(LIMIT_CONSTANTS.size,) limits in layout order."""
    return np.array([getattr(limits, name) for name in LIMIT_CONSTANTS.names()], dtype=float)


def cost_constants(weights: CostWeights) -> np.ndarray:
    """(COST_CONSTANTS.size,) cost weights in ``VIOLATION_NAMES`` order."""
    return np.array([getattr(weights, name) for name in COST_CONSTANTS.names()], dtype=float)


@njit(cache=True)
def constraint_violations(t_q, t_ten, u, horizontal_distance_m, c):  # pragma: no cover
    """(tension, tilt, thrust, clearance, cable_angle) violations (module table) for true
    cables (2, 3), tensions (2,) N, applied thrusts u (2, 3) N, the horizontal UAV distance
    (m) and limits ``c`` (``LIMIT_CONSTANTS``)."""
    v_ten = 0.0
    v_tilt = 0.0
    v_thr = 0.0
    v_ang = 0.0
    for i in range(2):
        v_ten += band_violation(t_ten[i], c[_T_MIN], c[_T_MAX])
        mag, tilt = thrust_and_tilt(u[i])
        v_tilt += band_violation(tilt, -math.inf, c[_TILT_MAX])
        v_thr += band_violation(mag, c[_F_MIN], c[_F_MAX])
        v_ang += band_violation(angle_from_cos_deg(t_q[i, 2]), c[_ANG_MIN], c[_ANG_MAX])
    v_clr = max(c[_CLEAR] - horizontal_distance_m, 0.0)
    return v_ten, v_tilt, v_thr, v_clr, v_ang


@njit(cache=True)
def constraint_cost(v_ten, v_tilt, v_thr, v_clr, v_ang, w):  # pragma: no cover - numba
    """Weighted sum of the violations (weights ``w`` in ``COST_CONSTANTS`` order)."""
    return w[0] * v_ten + w[1] * v_tilt + w[2] * v_thr + w[3] * v_clr + w[4] * v_ang
