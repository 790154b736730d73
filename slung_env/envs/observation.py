"""Observation of the slung-load envs: named layout, builder kernel, mirror permutation.

Layout (47 float32, world frame; ``kind`` says how an entry transforms under the x -> -x
mirror used for UAV 1's agent-relative view: "vector" ``M v``, "axial" ``-M v`` (cross
products, angular velocities, the body x axis), "scalar" unchanged):

=====================  =====  ======  ==================================================
name                   size   kind    value (scale from ``ObservationScales``)
=====================  =====  ======  ==================================================
payload_pos_error      3      vector  (P_L - P_ref) / position_m
payload_vel_error      3      vector  (dP_L - dP_ref) / velocity_m_s
reference_acc          3      vector  a_ref / acceleration_m_s2 (g by default)
cable_dir_0, _1        3 + 3  vector  q_i (unit)
cable_rate_0, _1       3 + 3  axial   w_i / cable_rate_rad_s
uav_z_axis_0           3      vector  R_0 e3
uav_x_axis_0           3      axial   R_0 e1
uav_z_axis_1           3      vector  R_1 e3
uav_x_axis_1           3      axial   R_1 e1
uav_body_rate_0, _1    3 + 3  axial   omega_i (body) / body_rate_rad_s
tension_0, _1          1 + 1  scalar  T_i / hover tension
last_action_0, _1      3 + 3  vector  this step's clipped action per UAV
=====================  =====  ======  ==================================================

``ObservationBuilder`` computes it from a ``SystemState`` without a simulator (the policy
adapters use it); the envs call the same kernel inside their one-pass task kernel.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numba import njit

from slung_env.envs.config import OBSERVATION_SCALES, ObservationScales
from slung_env.envs.layout import Field, FlatLayout
from slung_env.model.params import SystemParams
from slung_env.sim.state import SystemState

__all__ = ["OBS", "OBS_LAYOUT", "OBS_SIZE", "OBS_CONSTANTS", "observation_constants",
           "write_observation", "mirror_permutation", "ObservationBuilder"]

OBS = FlatLayout([
    ("payload_pos_error", 3, "vector"),
    ("payload_vel_error", 3, "vector"),
    ("reference_acc", 3, "vector"),
    ("cable_dir_0", 3, "vector"),
    ("cable_dir_1", 3, "vector"),
    ("cable_rate_0", 3, "axial"),
    ("cable_rate_1", 3, "axial"),
    ("uav_z_axis_0", 3, "vector"),
    ("uav_x_axis_0", 3, "axial"),
    ("uav_z_axis_1", 3, "vector"),
    ("uav_x_axis_1", 3, "axial"),
    ("uav_body_rate_0", 3, "axial"),
    ("uav_body_rate_1", 3, "axial"),
    ("tension_0", 1, "scalar"),
    ("tension_1", 1, "scalar"),
    ("last_action_0", 3, "vector"),
    ("last_action_1", 3, "vector"),
])
#: (start, stop, name, kind) per entry, in order (the historical public form).
OBS_LAYOUT: tuple[tuple[int, int, str, str], ...] = tuple(
    (f.start, f.stop, f.name, f.kind) for f in OBS.fields)
OBS_SIZE = OBS.size

#: Constants of ``write_observation`` (divisors of each block).
OBS_CONSTANTS = FlatLayout([("position_m", 1), ("velocity_m_s", 1), ("acceleration_m_s2", 1),
                            ("cable_rate_rad_s", 1), ("body_rate_rad_s", 1), ("tension_n", 2)])

# Block starts as plain module constants (numba reads them as compile-time constants).
_POS, _VEL, _ACC = OBS.payload_pos_error, OBS.payload_vel_error, OBS.reference_acc
_QDIR = (OBS.cable_dir_0, OBS.cable_dir_1)
_QRATE = (OBS.cable_rate_0, OBS.cable_rate_1)
_ZAX = (OBS.uav_z_axis_0, OBS.uav_z_axis_1)
_XAX = (OBS.uav_x_axis_0, OBS.uav_x_axis_1)
_BRATE = (OBS.uav_body_rate_0, OBS.uav_body_rate_1)
_TEN = (OBS.tension_0, OBS.tension_1)
_ACT = OBS.last_action_0  # both UAVs' actions, consecutive
_C_POS, _C_VEL, _C_ACC = (OBS_CONSTANTS.position_m, OBS_CONSTANTS.velocity_m_s,
                          OBS_CONSTANTS.acceleration_m_s2)
_C_WRATE, _C_BRATE, _C_TEN = (OBS_CONSTANTS.cable_rate_rad_s, OBS_CONSTANTS.body_rate_rad_s,
                              OBS_CONSTANTS.tension_n)


def observation_constants(params: SystemParams,
                          scales: ObservationScales = OBSERVATION_SCALES) -> np.ndarray:
    """(OBS_CONSTANTS.size,) divisors for ``write_observation`` (layout ``OBS_CONSTANTS``)."""
    c = np.zeros(OBS_CONSTANTS.size)
    c[_C_POS] = scales.position_m
    c[_C_VEL] = scales.velocity_m_s
    c[_C_ACC] = (params.gravity_m_s2 if scales.acceleration_m_s2 is None
                 else scales.acceleration_m_s2)
    c[_C_WRATE] = scales.cable_rate_rad_s
    c[_C_BRATE] = scales.body_rate_rad_s
    c[_C_TEN:_C_TEN + 2] = params.hover_tension_n
    return c


@njit(cache=True)
def write_observation(m_pos, m_vel, m_q, m_w, m_rot, m_omb, m_ten, ref, a, c,
                      obs):  # pragma: no cover - numba
    """Fill ``obs`` (OBS_SIZE,) float32 from a measured state (layout ``OBS``).

    Args:
        m_pos, m_vel: (3,) payload position (m), velocity (m/s); m_q, m_w: (2, 3) cable
            directions and rates; m_rot: (2, 3, 3) UAV rotations; m_omb: (2, 3) body rates;
            m_ten: (2,) tensions (N).
        ref: (5, 3) reference derivatives; a: (6,) clipped action; c: ``OBS_CONSTANTS``.

    Returns:
        True if every entry was finite; non-finite entries are written as 0 (so a terminal
        observation stays inside the space).
    """
    for j in range(3):
        obs[_POS + j] = (m_pos[j] - ref[0, j]) / c[_C_POS]
        obs[_VEL + j] = (m_vel[j] - ref[1, j]) / c[_C_VEL]
        obs[_ACC + j] = ref[2, j] / c[_C_ACC]
    for i in range(2):
        for j in range(3):
            obs[_QDIR[i] + j] = m_q[i, j]
            obs[_QRATE[i] + j] = m_w[i, j] / c[_C_WRATE]
            obs[_ZAX[i] + j] = m_rot[i, j, 2]
            obs[_XAX[i] + j] = m_rot[i, j, 0]
            obs[_BRATE[i] + j] = m_omb[i, j] / c[_C_BRATE]
        obs[_TEN[i]] = m_ten[i] / c[_C_TEN + i]
    for j in range(6):
        obs[_ACT + j] = a[j]
    finite = True
    for j in range(obs.shape[0]):
        if not math.isfinite(obs[j]):
            finite = False
            obs[j] = 0.0
    return finite


def mirror_permutation(layout: FlatLayout | Sequence[tuple[int, int, str, str]] = OBS
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Index and sign arrays that turn the world-frame observation into UAV 1's view.

    UAV 1 sees the system reflected through the y-z plane (``M = diag(-1, 1, 1)``), which
    maps the hover formation onto itself with the two vehicles swapped: vectors become
    ``M v``, axial quantities (angular velocities, and the body x axis, because the
    reflected attitude is ``M R M``) ``-M v``, and the index-0 / index-1 blocks swap so that
    "own" always comes first. ``obs_1 = obs[perm] * sign``.

    Args:
        layout: the observation layout, a ``FlatLayout`` or ``(start, stop, name, kind)``
            tuples (default: v0's ``OBS``; ``SlungLoad-v1`` passes its longer layout).

    Returns:
        (perm (n,) int, sign (n,) float32), n = the layout's size.
    """
    fields = (layout.fields if isinstance(layout, FlatLayout)
              else tuple(Field(name, lo, hi, kind) for lo, hi, name, kind in layout))
    size = max(f.stop for f in fields)
    by_name = {f.name: f for f in fields}
    perm = np.arange(size)
    sign = np.ones(size, dtype=np.float32)
    for f in fields:
        if f.name.endswith(("_0", "_1")):
            other = by_name[f.name[:-1] + ("1" if f.name.endswith("_0") else "0")]
            perm[f.start:f.stop] = np.arange(other.start, other.stop)
        if f.kind == "vector":
            sign[f.start] = -1.0
        elif f.kind == "axial":
            sign[f.start + 1:f.stop] = -1.0
    return perm, sign


class ObservationBuilder:
    """The env's observation of a state, without a simulator (for policy adapters).

    Args:
        params: nominal parameters (g and the hover tension set two scales).
        scales: observation scales (the envs use ``OBSERVATION_SCALES``).
    """

    def __init__(self, params: SystemParams,
                 scales: ObservationScales = OBSERVATION_SCALES) -> None:
        self.constants = observation_constants(params, scales)

    def __call__(self, measured: SystemState, derivs: np.ndarray,
                 action: np.ndarray) -> np.ndarray:
        """(OBS_SIZE,) float32 observation of ``measured`` with the (5, 3) reference sample
        ``derivs`` and this step's (6,) action in [-1, 1]."""
        obs = np.empty(OBS_SIZE, dtype=np.float32)
        ms = measured
        write_observation(ms.payload_pos_w, ms.payload_vel_w, ms.cable_dir, ms.cable_omega_w,
                          ms.uav_rot_w, ms.uav_omega_b, ms.tension_n,
                          np.ascontiguousarray(derivs, dtype=np.float64),
                          np.ascontiguousarray(action, dtype=np.float64), self.constants, obs)
        return obs
