"""Sensor noise: ``Simulator.measured_state`` (``slung_env.sim.sensor_noise`` with N = 1)
against a plain numpy statement of the noise model, and the vector env's N-row version
(``slung_env.vector.noise``) against ``measured_state``, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from slung_env.model.params import SystemParams
from slung_env.sim.disturbances import DisturbanceConfig, NoiseConfig
from slung_env.sim.simulator import Simulator
from slung_env.vector.buffers import write_state
from slung_env.vector.noise import NoiseRows

NOISES = [NoiseConfig(position_m=0.01, velocity_m_s=0.02, cable_dir=0.03,
                      cable_rate_rad_s=0.04, body_rate_rad_s=0.05, tension_n=0.3),
          NoiseConfig(position_m=0.01, velocity_m_s=0.02, cable_rate_rad_s=0.04,
                      tension_n=5.0),  # no cable-direction draws; tensions clipped at 0
          NoiseConfig(accelerometer_m_s2=0.1)]  # active: every other draw has scale 0


def _oracle(s, rng, nz):
    """The noise model in numpy calls (``NoiseConfig``'s deviations, one ``normal`` call per
    quantity in the documented order)."""
    q = s.cable_dir + rng.normal(0.0, nz.cable_dir, (2, 3)) if nz.cable_dir else s.cable_dir
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    return dict(payload_pos_w=s.payload_pos_w + rng.normal(0.0, nz.position_m, 3),
                payload_vel_w=s.payload_vel_w + rng.normal(0.0, nz.velocity_m_s, 3),
                cable_dir=q,
                cable_omega_w=s.cable_omega_w + rng.normal(0.0, nz.cable_rate_rad_s, (2, 3)),
                uav_pos_w=s.uav_pos_w + rng.normal(0.0, nz.position_m, (2, 3)),
                uav_vel_w=s.uav_vel_w + rng.normal(0.0, nz.velocity_m_s, (2, 3)),
                uav_omega_b=s.uav_omega_b + rng.normal(0.0, nz.body_rate_rad_s, (2, 3)),
                tension_n=np.maximum(s.tension_n + rng.normal(0.0, nz.tension_n, 2), 0.0))


def _states(sim, n):
    rng = np.random.default_rng(0)
    state = sim.reset(rng=np.random.default_rng(1))
    out = []
    for _ in range(n):
        state = sim.step(sim.params.hover_thrusts_w() + rng.normal(0.0, 0.5, (2, 3)))
        out.append(state)
    return out


@pytest.mark.parametrize("noise", NOISES, ids=["all", "no_cable_dir", "accel_only"])
def test_measured_state_is_the_noise_model_bit_for_bit(noise):
    sim = Simulator(SystemParams(), disturbances=DisturbanceConfig(noise=noise))
    for seed, state in enumerate(_states(sim, 30)):
        sim._rng = np.random.default_rng(seed)
        got = sim.measured_state(state)
        want = _oracle(state, np.random.default_rng(seed), noise)
        for key, value in want.items():
            np.testing.assert_array_equal(getattr(got, key), value, err_msg=key)
        np.testing.assert_array_equal(got.slack, state.slack)


def test_vector_noise_rows_are_measured_state_bit_for_bit():
    sim = Simulator(SystemParams(), disturbances=DisturbanceConfig(noise=NOISES[0]))
    states = _states(sim, 4)
    rows = NoiseRows(4)
    for k in range(4):
        rows.set_episode(k, NOISES[k % 2])
    buf = np.zeros((4, 64))
    for k, s in enumerate(states):
        write_state(buf[k], s)
    stepped = np.array([True, True, False, True])
    rows.apply(buf, [np.random.default_rng(10 + k) for k in range(4)], stepped)
    for k, s in enumerate(states):
        sim.disturbances = DisturbanceConfig(noise=NOISES[k % 2])
        sim._rng = np.random.default_rng(10 + k)
        want = sim.measured_state(s) if stepped[k] else s
        expected = np.zeros(64)
        write_state(expected, want)
        np.testing.assert_array_equal(buf[k, :56], expected[:56], err_msg=f"row {k}")
