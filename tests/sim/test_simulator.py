"""Simulator behaviour: hover equilibrium, slack cables, determinism, input errors."""

import math

import numpy as np
import pytest

from slung_env.control.hover_pd import HoverPD
from slung_env.model.params import SystemParams
from slung_env.sim.disturbances import DisturbanceConfig, NoiseConfig, WindConfig
from slung_env.sim.simulator import Simulator, SimulatorError


def test_hover_keyframe_holds_with_hover_thrusts():
    params = SystemParams()
    sim = Simulator(params)
    s0 = sim.reset()
    u = params.hover_thrusts_w()
    tensions = []
    for _ in range(10 * params.rates.control_hz):
        s = sim.step(u)
        tensions.append(s.tension_n.copy())
    assert sim.warning is None
    assert np.linalg.norm(s.payload_pos_w - s0.payload_pos_w) < 0.01
    expected = params.payload.mass_kg * params.gravity_m_s2 / (2 * math.cos(math.radians(45)))
    assert expected == pytest.approx(2.22, abs=0.005)
    # The keyframe starts taut: tension is at its static value from t = 0.
    np.testing.assert_allclose(np.array([s0.tension_n, *tensions]), expected, rtol=0.02)
    assert not s.slack.any()


def test_cable_goes_slack_and_retightens_without_warning():
    params = SystemParams()
    sim = Simulator(params)
    ctrl = HoverPD(params)
    s = sim.reset()
    # Drive UAV 0 toward the payload for 0.3 s.
    u_drop = params.hover_thrusts_w()
    u_drop[0] = [6.0, 0.0, 2.0]  # mostly toward the payload, far below the weight
    slack_seen = False
    for _ in range(60):
        s = sim.step(u_drop)
        if s.slack[0]:
            slack_seen = True
            assert s.tension_n[0] == 0.0
            length = np.linalg.norm(s.uav_pos_w[0] - s.payload_pos_w)
            assert length < params.cable_length_m[0]
    assert slack_seen
    # Recover with the hover law: the cable becomes taut again.
    retaut = False
    for _ in range(600):
        s = sim.step(ctrl.compute(s.time_s, s).thrust_w)
        retaut |= bool(slack_seen and not s.slack[0] and s.tension_n[0] > 0.5)
    assert retaut
    assert sim.warning is None
    assert sim.state_valid


def _random_run(seed: int, seconds: float = 10.0):
    params = SystemParams()
    disturbances = DisturbanceConfig(
        wind=WindConfig(mean_m_s=(1.0, 0.5, 0.0), gust_std_m_s=1.0),
        noise=NoiseConfig(position_m=0.01),
    )
    sim = Simulator(params, disturbances)
    ctrl = HoverPD(params)
    rng = np.random.default_rng(seed)
    s = sim.reset(rng=rng)
    log = []
    for _ in range(int(seconds * params.rates.control_hz)):
        u = ctrl.compute(s.time_s, sim.measured_state(s)).thrust_w + rng.uniform(-3, 3, (2, 3))
        s = sim.step(u)
        log.append(sim.data.qpos.copy())
    return sim, np.array(log)


def test_random_bounded_commands_no_warning_and_bitwise_deterministic():
    sim_a, log_a = _random_run(seed=11)
    sim_b, log_b = _random_run(seed=11)
    _, log_c = _random_run(seed=12, seconds=1.0)
    assert sim_a.warning is None and sim_b.warning is None
    assert np.array_equal(log_a, log_b)          # bitwise
    assert not np.array_equal(log_a[:len(log_c)], log_c)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_command_raises_naming_field(bad):
    params = SystemParams()
    sim = Simulator(params)
    u = params.hover_thrusts_w()
    u[1, 2] = bad
    before = sim.data.qpos.copy()
    with pytest.raises(SimulatorError, match=r"thrust_w\[1, 2\]"):
        sim.step(u)
    assert np.array_equal(before, sim.data.qpos)  # nothing was stepped
    with pytest.raises(ValueError, match="shape"):
        sim.step(np.zeros(6))


def test_warning_is_detected_when_the_physics_blows_up():
    params = SystemParams()
    sim = Simulator(params)
    sim.reset()
    sim.data.qvel[:] = 1e12  # MuJoCo flags this and resets the state silently
    sim.step(params.hover_thrusts_w())
    assert sim.warning is not None and "MuJoCo warning" in sim.warning
    assert not sim.state_valid


def test_rotor_efficiency_loss_reduces_thrust():
    params = SystemParams()
    sim = Simulator(params, DisturbanceConfig(rotor_efficiency=(0.8, 1.0)))
    sim.reset()
    sim.step(params.hover_thrusts_w())
    force = sim.data.actuator_force.reshape(2, 4).sum(axis=1)
    assert force[0] == pytest.approx(0.8 * force[1], rel=1e-6)


def test_wind_pushes_downwind():
    params = SystemParams()
    sim = Simulator(params, DisturbanceConfig(wind=WindConfig(mean_m_s=(5.0, 0.0, 0.0))))
    s = sim.reset(rng=np.random.default_rng(0))
    u = params.hover_thrusts_w()
    for _ in range(200):
        s = sim.step(u)
    assert s.payload_pos_w[0] > 0.05


@pytest.mark.parametrize("factory, field", [
    (lambda: DisturbanceConfig(rotor_efficiency=(0.0, 1.0)), "rotor_efficiency"),
    (lambda: WindConfig(gust_std_m_s=-1.0), "WindConfig.gust_std_m_s"),
    (lambda: NoiseConfig(position_m=float("nan")), "NoiseConfig.position_m"),
])
def test_invalid_disturbance_config_names_field(factory, field):
    with pytest.raises(ValueError, match=field):
        factory()
