"""Reward terms of the slung-load task (true state; returned by name in ``info``).

=============  ==========================================================================
term           value (weights from ``RewardWeights``)
=============  ==========================================================================
tracking       -(tracking_per_m |P_L - P_ref| + tracking_per_m_s |dP_L - dP_ref|)
swing          -swing_per_rad * sum_i angle(q_i, q_ref,i) (quasi-static formation, design §5.4)
effort         -effort * |a|^2 / 6
smoothness     -smoothness * |(a - a_prev) / 2|^2 / 6
alive          +alive per surviving step (0 on the terminating step)
=============  ==========================================================================
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from slung_env.envs.config import RewardWeights
from slung_env.envs.layout import FlatLayout
from slung_env.model.kernels import angle_from_cos_deg, dot3

__all__ = ["REWARD_TERMS", "REWARD_CONSTANTS", "reward_constants", "reward_terms"]

REWARD_TERMS = ("tracking", "swing", "effort", "smoothness", "alive")
REWARD_CONSTANTS = FlatLayout([("tracking_per_m", 1), ("tracking_per_m_s", 1),
                               ("swing_per_rad", 1), ("effort", 1), ("smoothness", 1),
                               ("alive", 1)])
_W_POS, _W_VEL, _W_SWING = (REWARD_CONSTANTS.tracking_per_m, REWARD_CONSTANTS.tracking_per_m_s,
                            REWARD_CONSTANTS.swing_per_rad)
_W_EFFORT, _W_SMOOTH = REWARD_CONSTANTS.effort, REWARD_CONSTANTS.smoothness


def reward_constants(weights: RewardWeights) -> np.ndarray:
    """(REWARD_CONSTANTS.size,) weights in layout order."""
    return np.array([getattr(weights, name) for name in REWARD_CONSTANTS.names()], dtype=float)


@njit(cache=True)
def reward_terms(t_pos, t_vel, t_q, q_ref, ref, a, a_prev, c):  # pragma: no cover - numba
    """(tracking, swing, effort, smoothness, |P_L - P_ref| (m), max_i angle(q_i, q_ref,i)
    (deg)) for the true payload pos/vel (3,), cables (2, 3), formation q_ref (2, 3),
    reference (5, 3), actions (6,) and weights ``c`` (``REWARD_CONSTANTS``); the alive
    bonus is added by the caller once termination is known."""
    ep = 0.0
    ev = 0.0
    for j in range(3):
        ep += (t_pos[j] - ref[0, j]) ** 2
        ev += (t_vel[j] - ref[1, j]) ** 2
    ep = math.sqrt(ep)
    ev = math.sqrt(ev)
    swing = 0.0
    swing_max = 0.0
    for i in range(2):
        ang = angle_from_cos_deg(dot3(t_q[i], q_ref[i]))
        swing += math.radians(ang)
        if ang > swing_max:
            swing_max = ang
    eff = 0.0
    smo = 0.0
    for j in range(6):
        eff += a[j] * a[j]
        d = 0.5 * (a[j] - a_prev[j])
        smo += d * d
    return (-(c[_W_POS] * ep + c[_W_VEL] * ev), -c[_W_SWING] * swing,
            -c[_W_EFFORT] * eff / 6.0, -c[_W_SMOOTH] * smo / 6.0, ep, swing_max)
