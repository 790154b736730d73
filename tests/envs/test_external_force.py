"""``external_force=True``: the appended estimate of the force the nominal model does not
explain is, per body, the wind force minus what a weak rotor fails to deliver (UAVs) and
the wind plus the mass mismatch's share (payload), low-passed by its stated filter; it is
mirrored for ``uav_1``, and bad values are refused (the policy adapter's estimate is the
env's: tests/agents/test_policies_v1.py)."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

import slung_env  # noqa: F401
from slung_env.envs.external_force import (
    FORCE_FILTER_S,
    ExternalForceEstimate,
    raw_external_force_n,
    tracking_layout,
)
from slung_env.envs.multi_agent import MIRROR_ACTION
from slung_env.envs.tracking_multi_agent import tracking_parallel_env
from slung_env.model.params import SystemParams
from slung_env.sim.state import SystemState

LAYOUT = tracking_layout(error_integral=True, external_force=True)
F = slice(LAYOUT.external_force_payload, LAYOUT.size)
# a heavy load, steady wind, one weak rotor set, no sensor noise
DOMAIN = {"payload_mass_kg": [0.45, 0.45], "wind_speed_m_s": [1.8, 1.8],
          "gust_std_m_s": [0.0, 0.0], "rotor_efficiency": [0.8, 0.8],
          "noise_scale": [0.0, 0.0], "initial_offset_m": [0.0, 0.0, 0.0]}


def _env(**kw):
    kw = {"action_mode": "residual", "base_controller": "at-dea", "error_integral": True,
          "external_force": True, "tracking": {"weights": {"hover": 1.0}},
          "domain_randomization": DOMAIN, "episode_length_s": 5.0, **kw}
    return gymnasium.make("SlungLoad-v1", **kw).unwrapped


def test_the_layouts_and_sizes():
    assert [tracking_layout(i, f).size for i in (False, True) for f in (False, True)] == [
        62, 71, 65, 74]
    assert _env().observation_space.shape == (74,)
    assert LAYOUT.names()[-3:] == ("external_force_payload", "external_force_uav_0",
                                   "external_force_uav_1")


def test_each_uavs_entry_is_its_wind_force_minus_the_thrust_its_rotors_fail_to_deliver():
    env = _env()
    env.reset(seed=3)
    core = env.core
    eff = np.asarray(core.sim.rotor_efficiency)
    assert sorted(eff) == pytest.approx([0.8, 1.0])
    mass = core.sim_params.payload.mass_kg
    errs, payload, want = [], [], []
    vel = np.asarray(core.measured.payload_vel_w).copy()
    dm = core.params.payload.mass_kg - mass
    for _ in range(800):
        obs, _, term, _, _ = env.step(np.zeros(6, np.float32))
        assert not term
        s = core.measured
        acc = (s.payload_vel_w - vel) / core.dt + [0.0, 0.0, core.params.gravity_m_s2]
        vel = np.asarray(s.payload_vel_w).copy()
        # the payload: its wind plus (m_nominal - m_true) (a + g e3)
        want.append(core.sim.wind_force_n[0] + dm * acc)
        raw = raw_external_force_n(s, core.params, np.zeros(3))
        b3 = np.asarray(s.uav_rot_w)[:, :, 2]
        lost = (1.0 - eff)[:, None] * np.asarray(s.rotor_thrust_n).sum(axis=1)[:, None] * b3
        errs.append(raw[1:] - (core.sim.wind_force_n[1:] - lost))
        payload.append(obs[F][:3])
    # the accelerometer and the tensions are one physics step (1 ms) older than the rest
    assert np.abs(np.asarray(errs)[100:]).max() < 0.05
    assert np.abs(core.sim.wind_force_n[1:]).max() > 0.2   # the wind was there
    np.testing.assert_allclose(np.mean(payload[400:], axis=0), np.mean(want[400:], axis=0),
                               atol=0.02)
    assert np.mean(want, axis=0)[2] < -1.0   # a heavier load: a force the model misses


def _state(params, accel_z=9.81, vel=(0.0, 0.0, 0.0), tension=None):
    hover = params.hover_thrusts_w()
    rot = np.stack([np.eye(3)] * 2)
    t = params.hover_tension_n if tension is None else tension
    q = np.array([[-0.5, 0.0, 0.866], [0.5, 0.0, 0.866]])
    return SystemState(
        time_s=0.0, payload_pos_w=np.zeros(3), payload_vel_w=np.asarray(vel, float),
        cable_dir=q, cable_omega_w=np.zeros((2, 3)), uav_pos_w=np.zeros((2, 3)),
        uav_vel_w=np.zeros((2, 3)), uav_rot_w=rot, uav_omega_b=np.zeros((2, 3)),
        tension_n=np.asarray(t, float), slack=np.zeros(2, bool),
        rotor_thrust_n=np.tile(np.linalg.norm(hover, axis=1)[:, None] / 4, (1, 4)),
        uav_specific_force_b=np.array([[0.0, 0.0, accel_z]] * 2))


def test_the_raw_value_is_its_formula_and_the_filter_is_its_first_order_low_pass():
    params = SystemParams()
    dt = params.rates.control_dt_s
    s0 = _state(params)
    raw0 = raw_external_force_n(s0, params, np.zeros(3))
    m, g = params.uav_mass_kg, params.gravity_m_s2
    pull = np.asarray(s0.tension_n)[:, None] * s0.cable_dir
    thrust = np.asarray(s0.rotor_thrust_n).sum(axis=1)
    np.testing.assert_allclose(raw0[1:, 2], m * g - thrust + pull[:, 2])
    np.testing.assert_allclose(raw0[1:, :2], pull[:, :2])
    np.testing.assert_allclose(raw0[0], [0.0, 0.0, params.payload.mass_kg * g]
                               - pull.sum(axis=0))
    est = ExternalForceEstimate(params, dt)
    np.testing.assert_array_equal(est.reset(s0), raw0)   # y_0 = raw_0
    # a step of +1 m/s^2 on both accelerometers and a payload speeding up at 2 m/s^2
    gain = 1.0 - np.exp(-dt / FORCE_FILTER_S)
    for k in range(1, 60):
        s = _state(params, accel_z=g + 1.0, vel=(2.0 * dt * k, 0.0, 0.0))
        y = est.advance(s).copy()
        left = (1.0 - gain) ** k
        np.testing.assert_allclose(y[1:, 2], raw0[1:, 2] + m * (1.0 - left), atol=1e-9)
        np.testing.assert_allclose(y[0, 0], raw0[0, 0] + params.payload.mass_kg * 2.0
                                   * (1.0 - left), atol=1e-9)
    # a terminal (non-finite) state holds the estimate
    bad = _state(params)._replace(tension_n=np.array([np.nan, 1.0]))
    np.testing.assert_array_equal(np.isfinite(est.advance(bad)), True)


def test_uav_1_sees_the_estimate_mirrored_with_the_vehicles_swapped():
    par = tracking_parallel_env(action_mode="feedforward", error_integral=True,
                                external_force=True, domain_randomization=DOMAIN,
                                episode_length_s=2.0)
    assert par.observation_space("uav_0").shape == (74,)
    par.reset(seed=5)
    for _ in range(60):
        obs, *_ = par.step({a: np.zeros(3, np.float32) for a in ("uav_0", "uav_1")})
    own, other = obs["uav_0"][F].reshape(3, 3), obs["uav_1"][F].reshape(3, 3)
    assert np.abs(own).max() > 0.2
    np.testing.assert_allclose(other, own[[0, 2, 1]] * MIRROR_ACTION, atol=1e-6)


def test_bad_values_are_refused_with_the_field_named():
    from agents.config import EnvConfig
    with pytest.raises(ValueError, match="external_force must be a bool"):
        gymnasium.make("SlungLoad-v1", external_force=1)
    with pytest.raises(ValueError, match="external_force.*SlungLoad-v1"):
        EnvConfig(env_id="SlungLoad-v0", external_force=True)
    with pytest.raises(ValueError, match="tau .* must be a finite number > 0"):
        ExternalForceEstimate(SystemParams(), 0.005, tau=0.0)
    params = SystemParams()
    with pytest.raises(ValueError, match="uav_specific_force_b"):
        raw_external_force_n(_state(params)._replace(uav_specific_force_b=None), params,
                             np.zeros(3))
