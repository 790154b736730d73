"""The one-pass task kernel: observation, reward terms, violations, cost and termination.

``evaluate`` runs once per env step (and at reset). It calls the per-concern kernels of
``observation``, ``rewards``, ``costs`` and ``termination`` and the formation of the
compiled model, all module-level and cached, so one numba dispatch does the whole task.
Its constants are one flat vector (layout ``TASK_CONSTANTS``, one block per concern) and it
writes one flat output vector (layout ``TASK_OUT``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from slung_env.envs.config import (
    OBSERVATION_SCALES,
    CostWeights,
    RewardWeights,
    TerminationConfig,
)
from slung_env.envs.costs import (
    COST_CONSTANTS,
    LIMIT_CONSTANTS,
    VIOLATION_NAMES,
    constraint_cost,
    constraint_violations,
    cost_constants,
    limit_constants,
)
from slung_env.envs.layout import FlatLayout
from slung_env.envs.observation import OBS_CONSTANTS, observation_constants, write_observation
from slung_env.envs.rewards import REWARD_CONSTANTS, REWARD_TERMS, reward_constants, reward_terms
from slung_env.envs.termination import (
    TERMINATION_CONSTANTS,
    TerminationReason,
    termination_code,
    termination_constants,
)
from slung_env.model.kernels import (
    FREE_FALL_TOL,
    angle_from_cos_deg,
    formation_directions,
)
from slung_env.model.params import SystemParams

__all__ = ["TASK_CONSTANTS", "TASK_OUT", "FORMATION_CONSTANTS", "pack_task_constants",
           "evaluate"]

#: g (m/s^2) and the (2, 3) hover cable directions, row-major.
FORMATION_CONSTANTS = FlatLayout([("gravity_m_s2", 1), ("hover_cable_dirs", 6)])
TASK_CONSTANTS = FlatLayout([
    ("observation", OBS_CONSTANTS.size),
    ("reward", REWARD_CONSTANTS.size),
    ("limits", LIMIT_CONSTANTS.size),
    ("cost", COST_CONSTANTS.size),
    ("termination", TERMINATION_CONSTANTS.size),
    ("formation", FORMATION_CONSTANTS.size),
])
TASK_OUT = FlatLayout([
    ("reward_terms", len(REWARD_TERMS)),  # REWARD_TERMS order
    ("violations", len(VIOLATION_NAMES)),  # VIOLATION_NAMES order
    ("cost", 1),
    ("position_error_m", 1),  # |P_L - P_ref| (m)
    ("swing_max_deg", 1),  # max angle(q_i, q_ref_i) (deg)
    ("uav_distance_m", 1),  # 3-D UAV-UAV distance (m)
    ("body_tilt_max_deg", 1),  # max UAV body tilt (deg)
])

_K = TASK_CONSTANTS
_K_OBS, _K_OBS_END = _K.observation, _K.observation + OBS_CONSTANTS.size
_K_REW, _K_REW_END = _K.reward, _K.reward + REWARD_CONSTANTS.size
_K_LIM, _K_LIM_END = _K.limits, _K.limits + LIMIT_CONSTANTS.size
_K_COST, _K_COST_END = _K.cost, _K.cost + COST_CONSTANTS.size
_K_TERM, _K_TERM_END = _K.termination, _K.termination + TERMINATION_CONSTANTS.size
_K_G = _K.formation + FORMATION_CONSTANTS.gravity_m_s2
_K_QH = _K.formation + FORMATION_CONSTANTS.hover_cable_dirs
# Offsets into the kernel's output vector (``TASK_OUT``) as plain ints, which numba freezes as
# constants; the env fronts read their results at the same offsets.
O_TERMS = TASK_OUT.reward_terms
O_ALIVE = O_TERMS + REWARD_TERMS.index("alive")
O_VIOL = TASK_OUT.violations
O_COST = TASK_OUT.cost
O_POS_ERR = TASK_OUT.position_error_m
O_SWING = TASK_OUT.swing_max_deg
O_UAV_DIST = TASK_OUT.uav_distance_m
O_TILT = TASK_OUT.body_tilt_max_deg
N_OUT = TASK_OUT.size
_W_ALIVE = _K.reward + REWARD_CONSTANTS.alive
_T_NONE = int(TerminationReason.NONE)
_T_NON_FINITE = int(TerminationReason.NON_FINITE_STATE)


def pack_task_constants(params: SystemParams, reward_weights: RewardWeights,
                        cost_weights: CostWeights, termination: TerminationConfig) -> np.ndarray:
    """(TASK_CONSTANTS.size,) constants of ``evaluate``."""
    k = np.zeros(_K.size)
    k[_K.slice("observation")] = observation_constants(params, OBSERVATION_SCALES)
    k[_K.slice("reward")] = reward_constants(reward_weights)
    k[_K.slice("limits")] = limit_constants(params.limits)
    k[_K.slice("cost")] = cost_constants(cost_weights)
    k[_K.slice("termination")] = termination_constants(termination)
    k[_K_G] = params.gravity_m_s2
    k[_K_QH:_K_QH + 6] = params.hover_cable_dirs.ravel()
    return k


@njit(cache=True)
def evaluate(m_pos, m_vel, m_q, m_w, m_rot, m_omb, m_ten,
             t_pos, t_vel, t_q, t_uav, t_rot, t_ten,
             ref, u, a, a_prev, k, obs, out):  # pragma: no cover - numba
    """Observation (measured state), reward terms, violations, cost and termination (true).

    Args:
        m_*: measured payload pos/vel (3,), cable dirs/rates (2, 3), UAV rotations
            (2, 3, 3), body rates (2, 3), tensions (2,).
        t_*: true payload pos/vel, cable dirs, UAV positions, rotations, tensions.
        ref: (5, 3) reference derivatives at the state's time.
        u: (2, 3) thrust command that was applied (N).
        a, a_prev: (6,) clipped action of this and the previous step.
        k: (TASK_CONSTANTS.size,) constants (``pack_task_constants``).
        obs: (OBS_SIZE,) float32 output; out: (TASK_OUT.size,) float64 output.

    Returns:
        ``TerminationReason`` as an int (0 if none).
    """
    code = _T_NONE
    if not write_observation(m_pos, m_vel, m_q, m_w, m_rot, m_omb, m_ten, ref, a,
                             k[_K_OBS:_K_OBS_END], obs):
        code = _T_NON_FINITE

    # reference formation (design §5.4, zeroth order); the hover formation where undefined
    q_hover = k[_K_QH:_K_QH + 6].reshape(2, 3)
    f_status, q_ref = formation_directions(ref[2], q_hover, k[_K_G], FREE_FALL_TOL * k[_K_G])
    if f_status != 0:
        q_ref = q_hover

    tracking, swing, effort, smooth, ep, swing_max = reward_terms(
        t_pos, t_vel, t_q, q_ref, ref, a, a_prev, k[_K_REW:_K_REW_END])
    out[O_TERMS + 0] = tracking
    out[O_TERMS + 1] = swing
    out[O_TERMS + 2] = effort
    out[O_TERMS + 3] = smooth
    out[O_POS_ERR] = ep
    out[O_SWING] = swing_max

    # vehicle geometry (true state)
    tilt_body = 0.0
    low_z = t_pos[2]
    for i in range(2):
        tb = angle_from_cos_deg(t_rot[i, 2, 2])
        if tb > tilt_body:
            tilt_body = tb
        if t_uav[i, 2] < low_z:
            low_z = t_uav[i, 2]
    dx = t_uav[0, 0] - t_uav[1, 0]
    dy = t_uav[0, 1] - t_uav[1, 1]
    dz = t_uav[0, 2] - t_uav[1, 2]
    horiz = math.sqrt(dx * dx + dy * dy)
    dist = math.sqrt(horiz * horiz + dz * dz)

    v_ten, v_tilt, v_thr, v_clr, v_ang = constraint_violations(t_q, t_ten, u, horiz,
                                                               k[_K_LIM:_K_LIM_END])
    out[O_VIOL + 0] = v_ten
    out[O_VIOL + 1] = v_tilt
    out[O_VIOL + 2] = v_thr
    out[O_VIOL + 3] = v_clr
    out[O_VIOL + 4] = v_ang
    out[O_COST] = constraint_cost(v_ten, v_tilt, v_thr, v_clr, v_ang, k[_K_COST:_K_COST_END])
    out[O_UAV_DIST] = dist
    out[O_TILT] = tilt_body

    if code == _T_NONE:
        code = termination_code(ep, dist, tilt_body, low_z, k[_K_TERM:_K_TERM_END])
    out[O_ALIVE] = k[_W_ALIVE] if code == _T_NONE else 0.0
    for j in range(N_OUT):
        if not math.isfinite(out[j]):
            out[j] = 0.0
    return code
