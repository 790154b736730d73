"""Typed state of the simulated system (what sensors, controllers and envs read)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["SystemState"]


class SystemState(NamedTuple):
    """A snapshot of the dual-quadrotor slung-load system, world frame (z up).

    Index 0 is UAV/cable 1, index 1 is UAV/cable 2.

    Attributes:
        time_s: simulation time (s).
        payload_pos_w: (3,) payload position P_L (m).
        payload_vel_w: (3,) payload velocity (m/s).
        cable_dir: (2, 3) unit cable directions q_i, payload -> UAV i.
        cable_omega_w: (2, 3) cable angular velocities w_i = q_i x dq_i (rad/s).
        uav_pos_w: (2, 3) UAV positions (m).
        uav_vel_w: (2, 3) UAV velocities (m/s).
        uav_rot_w: (2, 3, 3) UAV attitudes R_i (body -> world).
        uav_omega_b: (2, 3) UAV body rates (rad/s, body frame).
        tension_n: (2,) measured cable tensions (N), >= 0.
        slack: (2,) True where a cable is slack.
        rotor_thrust_n: (2, 4) rotor thrust commands after the motor lag (N): the motor
            state, i.e. what each rotor is driven to deliver; a rotor-efficiency loss
            (``DisturbanceConfig.rotor_efficiency``) scales the thrust actually produced.
        uav_specific_force_b: (2, 3) accelerometer reading of each UAV, body frame
            (m/s^2): ``R_i^T (ddP_i + g e3)``, i.e. (thrust + cable + wind force) / m_i;
            None where the source has no accelerometer.
    """

    time_s: float
    payload_pos_w: np.ndarray
    payload_vel_w: np.ndarray
    cable_dir: np.ndarray
    cable_omega_w: np.ndarray
    uav_pos_w: np.ndarray
    uav_vel_w: np.ndarray
    uav_rot_w: np.ndarray
    uav_omega_b: np.ndarray
    tension_n: np.ndarray
    slack: np.ndarray
    rotor_thrust_n: np.ndarray
    uav_specific_force_b: np.ndarray | None = None
