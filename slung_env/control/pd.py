"""Cascaded PD baseline (design §8): payload PD -> cable forces -> UAV position PD.

1. Payload layer: desired net cable force with gravity and reference feed-forward,
   ``F_d = m_L (a_ref + g e3 + kp_L e_p + kd_L e_v)``, ``e = ref - measured``.
2. Force distribution along the formation: the hover formation rotated so that its
   symmetry axis lies along ``F_d`` (the quasi-static formation of design §5.4, evaluated
   at the *commanded* force), giving desired directions ``q_d,i`` and equal tensions
   ``T_d = |F_d| / (2 cos(alpha))``.
3. UAV layer: each UAV holds its cable end at ``P_i,d = P_L + L_i q_d,i`` with a PD on
   its position and the feed-forward of its share of the load:
   ``u_i = m_i (a_ref + L_i ddq_ref,i + g e3) + T_d q_d,i + kp_u (P_i,d - P_i)
   + kd_u (v_L + L_i dq_ref,i - v_i)``.

The gains come from ``configs/controllers/pd.yaml``; ``experiments/pd_tuning`` documents
how they were chosen (a grid search on a tuning trajectory that is not one of the
evaluation scenarios).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from slung_env.config import dataclass_from_mapping
from slung_env.control.base import ControlOutput
from slung_env.model.params import SystemParams
from slung_env.scenarios import formation_reference, formation_tension_n
from slung_env.sim.state import SystemState

__all__ = ["PDGains", "CascadedPD"]


@dataclasses.dataclass(frozen=True)
class PDGains:
    """Gains of the cascaded PD.

    Attributes:
        payload_kp_per_s2: (x, y, z) payload position gains (1/s^2).
        payload_kd_per_s: (x, y, z) payload velocity gains (1/s).
        uav_kp_n_m: UAV position gain (N/m).
        uav_kd_n_s_m: UAV velocity gain (N s/m).
    """

    payload_kp_per_s2: tuple[float, float, float] = (6.0, 6.0, 8.0)
    payload_kd_per_s: tuple[float, float, float] = (4.0, 4.0, 5.0)
    uav_kp_n_m: float = 30.0
    uav_kd_n_s_m: float = 12.0

    def __post_init__(self) -> None:
        for name in ("payload_kp_per_s2", "payload_kd_per_s"):
            v = tuple(getattr(self, name))
            if len(v) != 3 or not all(math.isfinite(x) and x >= 0 for x in v):
                raise ValueError(f"PDGains.{name} must be three finite numbers >= 0; got {v!r}")
            object.__setattr__(self, name, v)
        for name in ("uav_kp_n_m", "uav_kd_n_s_m"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ValueError(f"PDGains.{name} must be a finite number >= 0; got {v!r}")

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> PDGains:
        return dataclass_from_mapping(cls, data, "PD gains")


class CascadedPD:
    """Cascaded PD controller behind the common ``Controller`` interface.

    Args:
        params: model parameters.
        gains: ``PDGains`` (defaults if None).
    """

    name = "pd"

    def __init__(self, params: SystemParams, gains: PDGains | None = None) -> None:
        self.params = params
        self.gains = gains or PDGains()
        self._m = params.uav_mass_kg
        self._len = params.cable_length_m
        self._g = params.gravity_m_s2
        self._kp_l = np.asarray(self.gains.payload_kp_per_s2)
        self._kd_l = np.asarray(self.gains.payload_kd_per_s)
        self._derivs = np.zeros((5, 3))
        self._last_u = params.hover_thrusts_w()

    def reset(self, state: SystemState | None = None) -> None:
        self._last_u = self.params.hover_thrusts_w()

    def compute(self, t: float, state: SystemState, reference: Any) -> ControlOutput:
        ref = reference.sample(t)
        e_p = ref[0] - state.payload_pos_w
        e_v = ref[1] - state.payload_vel_w
        acc_cmd = ref[2] + self._kp_l * e_p + self._kd_l * e_v
        # Quasi-static formation at the commanded acceleration (directions only).
        d = self._derivs
        d[2] = acc_cmd
        try:
            q_d = formation_reference(d, self.params)[0]
            q_ref = formation_reference(ref, self.params)
        except ValueError as err:  # commanded free fall or downward force: hold last command
            return ControlOutput(self._last_u.copy(), self._last_u.copy(), False, str(err))
        tension = formation_tension_n(d, self.params)
        g = self.gains
        m = self._m[:, None]
        length = self._len[:, None]
        uav_acc_ff = ref[2][None, :] + length * q_ref[2]
        uav_acc_ff[:, 2] += self._g
        goal = state.payload_pos_w[None, :] + length * q_d
        vel_goal = state.payload_vel_w[None, :] + length * q_ref[1]
        u = (m * uav_acc_ff + tension * q_d + g.uav_kp_n_m * (goal - state.uav_pos_w)
             + g.uav_kd_n_s_m * (vel_goal - state.uav_vel_w))
        self._last_u = u
        return ControlOutput(u, u.copy())
