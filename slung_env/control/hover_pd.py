"""A simple feed-forward + PD thrust-vector law that holds the hover formation.

Each UAV tracks its formation point ``P_L,ref + L_i q_i*`` with a position PD, on
top of the static hover thrust ``m_i g e3 + T_i* q_i*``; a payload term shifts
both formation points by ``payload_kp (P_L,ref - P_L)``. A *negative* gain moves the
UAVs along with the payload's swing, which damps the pendulum mode (a positive one
was measured to destabilise the swing across the formation plane); the static
payload position is still the target. It is the demo and test
controller of the simulation core, not the PD baseline of the paper (that one is
``slung_env.control.pd``).
"""

from __future__ import annotations

import numpy as np

from slung_env.control.base import ControlOutput
from slung_env.model.params import SystemParams
from slung_env.sim.state import SystemState

__all__ = ["HoverPD"]


class HoverPD:
    """Hold the hover formation around a fixed payload position.

    Args:
        params: system parameters (masses, cable lengths, formation).
        payload_target_w: (3,) payload position to hold (m).
        kp_n_m, kd_n_s_m: UAV position PD gains (N/m, N s/m).
        payload_kp: gain (m/m) of the payload-error shift of the formation points.
    """

    name = "hover-pd"

    def __init__(self, params: SystemParams, payload_target_w=(0.0, 0.0, 1.5),
                 kp_n_m: float = 12.0, kd_n_s_m: float = 8.0, payload_kp: float = -0.3) -> None:
        self.params = params
        self.target = np.asarray(payload_target_w, dtype=float)
        self.kp = kp_n_m
        self.kd = kd_n_s_m
        self.payload_kp = payload_kp
        self._u_hover = params.hover_thrusts_w()
        self._offsets = params.cable_length_m[:, None] * params.hover_cable_dirs

    def reset(self, state: SystemState | None = None) -> None:
        """Stateless; nothing to clear."""

    def compute(self, t: float, state: SystemState, reference=None) -> ControlOutput:
        target = self.target if reference is None else reference.sample(t)[0]
        shift = self.payload_kp * (target - state.payload_pos_w)
        goal = target + shift + self._offsets
        u = (self._u_hover + self.kp * (goal - state.uav_pos_w)
             - self.kd * state.uav_vel_w)
        return ControlOutput(thrust_w=u, nominal_thrust_w=u)
