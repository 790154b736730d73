"""Disturbance models against their definitions (sim/disturbances.py, sim/simulator.py).

Wind: body j feels ``c_j (mean + gust)``; gusts are OU processes with the configured
standard deviation and correlation time. Rotor efficiency: a rotor driven to thrust t
delivers ``eta t``. Noise: zero-mean Gaussian with the configured standard deviations.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from slung_env.model.params import SystemParams
from slung_env.sim.disturbances import DisturbanceConfig, NoiseConfig, WindConfig, WindProcess
from slung_env.sim.simulator import Simulator

BODIES = ("payload", "uav0", "uav1")


@pytest.fixture(scope="module")
def params() -> SystemParams:
    return SystemParams()


def _body_ids(sim: Simulator) -> list[int]:
    return [sim.model.body(n).id for n in BODIES]


def test_steady_wind_force_on_each_body(params):
    mean = (2.0, -1.0, 0.5)
    drag = (0.05, 0.15, 0.2)
    wind = WindConfig(mean_m_s=mean, drag_n_s_m=drag)
    sim = Simulator(params, DisturbanceConfig(wind=wind))
    calm = Simulator(params)
    sim.reset(rng=np.random.default_rng(0))
    calm.reset(rng=np.random.default_rng(0))
    u = params.hover_thrusts_w()
    sim.step(u)
    calm.step(u)
    expected = np.array(drag)[:, None] * np.array(mean)[None, :]
    # 1. The force MuJoCo applies to each body, world frame.
    np.testing.assert_allclose(sim.data.xfrc_applied[_body_ids(sim), :3], expected, atol=1e-12)
    np.testing.assert_allclose(sim.data.xfrc_applied[_body_ids(sim), 3:], 0.0, atol=1e-12)
    # 2. Its effect on the accelerations: from one identical state, the wind's share of
    # sum_j m_j a_j (cable forces are internal and cancel) is the total wind force.
    d_wind = sim.data
    d_calm = mujoco.MjData(sim.model)
    d_calm.qpos[:] = d_wind.qpos
    d_calm.qvel[:] = d_wind.qvel
    d_calm.act[:] = d_wind.act
    d_calm.ctrl[:] = d_wind.ctrl
    mujoco.mj_forward(sim.model, d_wind)
    mujoco.mj_forward(sim.model, d_calm)
    masses = sim.model.body_mass[_body_ids(sim)]
    dofs = [sim.model.jnt_dofadr[sim.model.body_jntadr[b]] for b in _body_ids(sim)]
    dp = sum(m * (d_wind.qacc[a:a + 3] - d_calm.qacc[a:a + 3])
             for m, a in zip(masses, dofs, strict=True))
    np.testing.assert_allclose(dp, expected.sum(axis=0), rtol=1e-3, atol=1e-6)


def test_steady_wind_accelerates_free_bodies(params):
    """Without cables (slack: the payload placed next to the UAVs) each body's acceleration
    change is its own wind force over its mass."""
    mean = (1.5, 0.5, 0.0)
    drag = (0.05, 0.15, 0.15)
    sim = Simulator(params, DisturbanceConfig(wind=WindConfig(mean_m_s=mean, drag_n_s_m=drag)))
    sim.reset(rng=np.random.default_rng(0))
    sim.step(params.hover_thrusts_w())
    m, d = sim.model, sim.data
    pq = m.joint("payload").qposadr[0]
    d.qpos[pq:pq + 3] += np.array([0.0, 0.0, 0.5])  # cables now shorter than L: slack
    d_calm = mujoco.MjData(m)
    for name in ("qpos", "qvel", "act", "ctrl"):
        getattr(d_calm, name)[:] = getattr(d, name)
    mujoco.mj_forward(m, d)
    mujoco.mj_forward(m, d_calm)
    assert d.nefc == 0, "cables should be slack in this configuration"
    for j, b in enumerate(_body_ids(sim)):
        a = m.jnt_dofadr[m.body_jntadr[b]]
        np.testing.assert_allclose(d.qacc[a:a + 3] - d_calm.qacc[a:a + 3],
                                   drag[j] * np.array(mean) / m.body_mass[b], rtol=1e-9,
                                   atol=1e-12)


@pytest.mark.parametrize("std, tau, dt", [(1.0, 0.5, 0.005), (0.4, 0.05, 0.005)])
def test_gust_std_and_correlation_time(std, tau, dt):
    proc = WindProcess(WindConfig(gust_std_m_s=std, gust_time_constant_s=tau,
                                  drag_n_s_m=(1.0, 1.0, 1.0)), dt, np.random.default_rng(1))
    n = int(4000 * tau / dt)  # 4000 correlation times
    g = np.empty((n, 3))
    for k in range(n):
        g[k] = proc.step()[0]  # drag 1: force == wind velocity
    # Sampling error of the std over 4000 correlation times per axis: ~1.1 %.
    np.testing.assert_allclose(g.std(axis=0), std, rtol=0.05)
    np.testing.assert_allclose(g.mean(axis=0), 0.0, atol=0.1 * std)
    # AR(1) least-squares fit over the three axes (the mean is known to be 0): phi =
    # exp(-dt / tau); its sampling error here is ~1.3 % of tau.
    phi = float(np.sum(g[:-1] * g[1:]) / np.sum(g[:-1] ** 2))
    assert -dt / math.log(phi) == pytest.approx(tau, rel=0.05)
    # the OU autocorrelation exp(-t / tau) at t = tau
    lag = max(1, int(round(tau / dt)))
    rho = float(np.sum(g[:-lag] * g[lag:]) / np.sum(g * g))
    assert rho == pytest.approx(math.exp(-lag * dt / tau), abs=0.03)


def test_simulator_wind_follows_the_process(params):
    """The simulator applies drag * (mean + OU gust) advanced once per control period."""
    wind = WindConfig(mean_m_s=(1.0, 0.0, 0.0), gust_std_m_s=0.8, gust_time_constant_s=0.3)
    sim = Simulator(params, DisturbanceConfig(wind=wind))
    sim.reset(rng=np.random.default_rng(7))
    oracle = WindProcess(wind, params.rates.control_dt_s, np.random.default_rng(7))
    u = params.hover_thrusts_w()
    np.testing.assert_array_equal(sim.wind_force_n, 0.0)  # nothing applied before a step
    for _ in range(20):
        sim.step(u)
        force = oracle.step()
        np.testing.assert_allclose(sim.data.xfrc_applied[_body_ids(sim), :3], force,
                                   atol=1e-12)
        # the public view of the last step's force: (payload, uav0, uav1) rows, a copy
        np.testing.assert_allclose(sim.wind_force_n, force, atol=1e-12)
        sim.wind_force_n[:] = 0.0
        np.testing.assert_allclose(sim.wind_force_n, force, atol=1e-12)
    sim.reset(rng=np.random.default_rng(7))
    np.testing.assert_array_equal(sim.wind_force_n, 0.0)


def test_rotor_efficiency_scales_delivered_thrust(params):
    sim = Simulator(params, DisturbanceConfig(rotor_efficiency=(0.8, 0.65)))
    sim.reset(rng=np.random.default_rng(0))
    state = sim.step(params.hover_thrusts_w())
    eff = np.repeat([0.8, 0.65], 4)
    # MuJoCo's actuator force = efficiency x motor state (rotor_thrust_n), at one state
    d = mujoco.MjData(sim.model)
    d.qpos[:], d.qvel[:], d.act[:], d.ctrl[:] = (sim.data.qpos, sim.data.qvel, sim.data.act,
                                                 sim.data.ctrl)
    mujoco.mj_forward(sim.model, d)
    np.testing.assert_allclose(d.actuator_force, eff * d.act, rtol=1e-12)
    np.testing.assert_allclose(state.rotor_thrust_n.ravel(), sim.data.act, rtol=1e-12)
    # ... and the accelerometer sees it: m s_z + T q.b3 = eta * sum(motor thrusts).
    # (sensor and tension are one physics step older than the motor state: ~1e-3 relative)
    b3 = state.uav_rot_w[:, :, 2]
    y = (params.uav_mass_kg * state.uav_specific_force_b[:, 2]
         + state.tension_n * np.sum(state.cable_dir * b3, axis=1))
    np.testing.assert_allclose(y, [0.8, 0.65] * state.rotor_thrust_n.sum(axis=1), rtol=5e-3)


def test_set_rotor_efficiency_and_reset(params):
    sim = Simulator(params, DisturbanceConfig(rotor_efficiency=(0.9, 1.0)))
    sim.set_rotor_efficiency((0.5, 0.7))
    np.testing.assert_allclose(sim.model.actuator_gainprm[:, 0], np.repeat([0.5, 0.7], 4))
    sim.reset()
    np.testing.assert_allclose(sim.model.actuator_gainprm[:, 0], np.repeat([0.9, 1.0], 4))
    with pytest.raises(ValueError, match="efficiency"):
        sim.set_rotor_efficiency((0.0, 1.0))


def test_accelerometer_is_specific_force(params):
    """Reading = R^T (a - g) of the UAV body, from MuJoCo's own accelerations."""
    sim = Simulator(params)
    sim.reset(rng=np.random.default_rng(0))
    u = params.hover_thrusts_w() + np.array([[1.0, 0.5, 2.0], [-0.5, 0.0, -1.0]])
    for _ in range(10):
        state = sim.step(u)
    m, d = sim.model, sim.data
    # The sensor was computed in the last step's forward pass; recompute at this state.
    mujoco.mj_forward(m, d)
    mujoco.mj_rnePostConstraint(m, d)
    g = np.array([0.0, 0.0, -params.gravity_m_s2])
    for i in range(2):
        b = m.body(f"uav{i}").id
        a = m.jnt_dofadr[m.body_jntadr[b]]
        lin_w = d.qacc[a:a + 3]  # free joint: world-frame acceleration of the body origin
        expected = d.xmat[b].reshape(3, 3).T @ (lin_w - g)
        adr = m.sensor(f"uav{i}/accel").adr[0]
        np.testing.assert_allclose(d.sensordata[adr:adr + 3], expected, rtol=1e-6, atol=1e-6)
    # and the state reports the body-frame reading (one physics step older: ~1e-2 m/s^2)
    np.testing.assert_allclose(state.uav_specific_force_b[:, 2], np.linalg.norm(
        state.uav_specific_force_b, axis=1), rtol=0.2)


@pytest.mark.parametrize("field, attr", [
    ("position_m", "payload_pos_w"), ("velocity_m_s", "uav_vel_w"),
    ("cable_rate_rad_s", "cable_omega_w"), ("body_rate_rad_s", "uav_omega_b"),
    ("accelerometer_m_s2", "uav_specific_force_b")])
def test_noise_std_matches_config(params, field, attr):
    std = 0.05
    sim = Simulator(params, DisturbanceConfig(noise=NoiseConfig(**{field: std})))
    state = sim.reset(rng=np.random.default_rng(3))
    err = np.array([getattr(sim.measured_state(state), attr) - getattr(state, attr)
                    for _ in range(4000)]).reshape(4000, -1)
    np.testing.assert_allclose(err.std(axis=0), std, rtol=0.06)
    np.testing.assert_allclose(err.mean(axis=0), 0.0, atol=4 * std / math.sqrt(4000))
    # every other field is exact
    other = sim.measured_state(state)
    for name in ("tension_n", "cable_dir"):
        np.testing.assert_array_equal(getattr(other, name), getattr(state, name))


def test_tension_noise_std_and_clip(params):
    sim = Simulator(params, DisturbanceConfig(noise=NoiseConfig(tension_n=0.3)))
    state = sim.reset(rng=np.random.default_rng(4))
    ten = np.array([sim.measured_state(state).tension_n for _ in range(4000)])
    np.testing.assert_allclose((ten - state.tension_n).std(axis=0), 0.3, rtol=0.06)
    assert ten.min() >= 0.0


def test_accelerometer_noise_leaves_other_noise_unchanged(params):
    base = NoiseConfig(position_m=0.01, tension_n=0.05)
    with_acc = NoiseConfig(position_m=0.01, tension_n=0.05, accelerometer_m_s2=0.1)
    a = Simulator(params, DisturbanceConfig(noise=base))
    b = Simulator(params, DisturbanceConfig(noise=with_acc))
    sa = a.reset(rng=np.random.default_rng(5))
    sb = b.reset(rng=np.random.default_rng(5))
    for _ in range(5):
        ma, mb = a.measured_state(sa), b.measured_state(sb)
        np.testing.assert_array_equal(ma.payload_pos_w, mb.payload_pos_w)
        np.testing.assert_array_equal(ma.tension_n, mb.tension_n)
        assert not np.array_equal(ma.uav_specific_force_b, mb.uav_specific_force_b)


def test_thrust_gain_makes_a_weak_vehicle_fly_like_a_healthy_one(params):
    """With efficiency eta, commanding u / eta with thrust_gain = eta scales every rotor
    command by 1 / eta (collective by the caller, torques by the inner loop): the delivered
    forces and torques, hence the trajectory, are those of the healthy vehicle."""
    eta = np.array([0.7, 0.85])
    weak = Simulator(params, DisturbanceConfig(rotor_efficiency=tuple(eta)))
    healthy = Simulator(params)
    sw = weak.reset(rng=np.random.default_rng(0))
    sh = healthy.reset(rng=np.random.default_rng(0))
    # hover rotor states are the healthy ones: start the weak one's motors at 1 / eta
    weak.data.act[:] = healthy.data.act / np.repeat(eta, 4)
    u = params.hover_thrusts_w() + np.array([[0.3, -0.2, 0.5], [0.0, 0.3, -0.5]])
    for _ in range(40):
        assert weak.data.ctrl.max() < params.uavs[0].rotor_thrust_max_n  # no saturation
        sw = weak.step(u / eta[:, None], thrust_gain=eta)
        sh = healthy.step(u)
    np.testing.assert_allclose(sw.uav_pos_w, sh.uav_pos_w, atol=1e-9)
    np.testing.assert_allclose(sw.uav_rot_w, sh.uav_rot_w, atol=1e-9)
    np.testing.assert_allclose(sw.payload_pos_w, sh.payload_pos_w, atol=1e-9)
    # without the torque compensation the weak vehicle's attitude lags
    weak.reset(rng=np.random.default_rng(0))
    weak.data.act[:] = healthy.data.act / np.repeat(eta, 4)
    healthy.reset(rng=np.random.default_rng(0))
    for _ in range(40):
        sw = weak.step(u / eta[:, None])
        sh = healthy.step(u)
    assert np.abs(sw.uav_rot_w - sh.uav_rot_w).max() > 1e-6
    with pytest.raises(ValueError, match="thrust_gain"):
        weak.step(u, thrust_gain=np.array([0.0, 1.0]))
