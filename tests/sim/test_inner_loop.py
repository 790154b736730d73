"""Inner attitude loop: step response and behaviour at hover."""

import math

import numpy as np

from slung_env.model.params import SystemParams
from slung_env.sim.simulator import Simulator

# Documented in slung_env/sim/inner_loop.py and the README: with the default gains
# (kR = 900 1/s^2, kOmega = 48 1/s, 20 ms motor lag) a 20 deg tilt step settles to
# within 1 deg of the commanded direction in about 0.2 s.
SETTLING_TIME_LIMIT_S = 0.25


def tilt_step_response(step_deg: float = 20.0):
    params = SystemParams()
    sim = Simulator(params)
    s = sim.reset()
    u = params.hover_thrusts_w()
    b3_0 = s.uav_rot_w[0][:, 2]
    # Rotate UAV 0's thrust direction by step_deg about the world y axis.
    a = math.radians(step_deg)
    rot_y = np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
    u[0] = np.linalg.norm(u[0]) * (rot_y @ b3_0)
    target = u[0] / np.linalg.norm(u[0])
    times, errors, rotors = [], [], []
    for _ in range(int(0.6 / params.rates.physics_dt_s / params.rates.substeps)):
        s = sim.step(u)
        b3 = s.uav_rot_w[0][:, 2]
        times.append(s.time_s)
        errors.append(math.degrees(math.acos(np.clip(b3 @ target, -1, 1))))
        rotors.append(s.rotor_thrust_n.copy())
    return np.array(times), np.array(errors), np.array(rotors), sim


def test_twenty_degree_step_settles():
    times, errors, _, sim = tilt_step_response()
    assert errors[0] > 10.0  # it really was a step
    outside = np.flatnonzero(errors > 1.0)
    settling = times[outside[-1] + 1] if len(outside) else times[0]
    assert settling <= SETTLING_TIME_LIMIT_S, settling
    assert errors.max() < 22.0  # no large overshoot beyond the initial error
    assert sim.warning is None


def test_no_rotor_limit_chatter_at_hover():
    params = SystemParams()
    sim = Simulator(params)
    sim.reset()
    u = params.hover_thrusts_w()
    ctrl = []
    for _ in range(400):
        sim.step(u)
        ctrl.append(sim.data.ctrl.copy())
    ctrl = np.array(ctrl)
    lo = params.uavs[0].rotor_thrust_min_n
    hi = params.uavs[0].rotor_thrust_max_n
    assert np.all(ctrl > lo + 1.0) and np.all(ctrl < hi - 1.0)
    assert np.ptp(ctrl[50:], axis=0).max() < 1e-3  # steady, not oscillating
