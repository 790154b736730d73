"""Thrust-gain estimation and the at-dea-robust controller against known truth."""

from __future__ import annotations

import numpy as np
import pytest

from slung_env.control.fusion import FusionController
from slung_env.control.registry import load_controller_config, make_controller
from slung_env.control.robust import RobustFusionController, ThrustCapScaler
from slung_env.control.thrust_estimation import (
    MissingSensorError,
    ThrustEstimationConfig,
    ThrustGainEstimator,
)
from slung_env.model.params import SystemParams
from slung_env.safety import SafetyProjector
from slung_env.scenarios.references import make_reference
from slung_env.scenarios.scenario import load_scenario
from slung_env.sim.disturbances import DisturbanceConfig
from slung_env.sim.simulator import Simulator


@pytest.fixture(scope="module")
def params() -> SystemParams:
    return SystemParams()


def _hover_run(params, disturbances, steps, on_step=None, controller="dea-nominal"):
    """Hover under ``controller`` with a passive estimator; returns (times, estimates)."""
    sim = Simulator(params, disturbances)
    ref = make_reference("hover")
    state = sim.reset(rng=np.random.default_rng(0), payload_pos_w=ref.sample(0.0)[0])
    ctrl = make_controller(controller, params)
    ctrl.reset(sim.measured_state(state))
    est = ThrustGainEstimator(params, ThrustEstimationConfig(enabled=True))
    dt = params.rates.control_dt_s
    times, gains = [], []
    for k in range(steps):
        if on_step is not None:
            on_step(k, sim)
        measured = sim.measured_state(state)
        gains.append(est.update(measured))
        times.append(k * dt)
        out = ctrl.compute(k * dt, measured, ref)
        state = sim.step(out.thrust_w, out.thrust_rate_w)
    return np.array(times), np.array(gains)


def test_efficiency_step_is_estimated_within_2_percent_in_1_s(params):
    """A step of UAV 1 to 80 % and UAV 2 to 90 % at t = 1 s, with the noise scenario's noise
    (accelerometer included): within 2 % of the truth 1 s after the step, and until the end."""
    noise = load_scenario("noise").disturbances.noise
    assert noise.accelerometer_m_s2 > 0 and noise.tension_n > 0
    truth = np.array([0.8, 0.9])

    def step_at_1s(k, sim):
        if k == 200:
            sim.set_rotor_efficiency(truth)

    t, g = _hover_run(params, DisturbanceConfig(noise=noise), 800, step_at_1s)
    before = (t > 0.5) & (t < 1.0)
    np.testing.assert_allclose(g[before], 1.0, rtol=0.02)
    err = np.max(np.abs(g / truth - 1.0), axis=1)
    outside = np.flatnonzero((t >= 1.0) & (err >= 0.02))
    settle_s = t[outside[-1]] + 0.005 - 1.0  # from the step until it stays within 2 %
    assert settle_s < 1.0, f"settles within 2 % only {settle_s:.3f} s after the step"
    assert err[t >= 2.0].max() < 0.02
    # it is the step, not the prior, that the estimate follows: halfway it has moved
    assert g[(t > 1.3) & (t < 1.35), 0].max() < 0.9


def test_estimator_is_unbiased_without_noise(params):
    _, g = _hover_run(params, DisturbanceConfig(rotor_efficiency=(0.7, 0.95)), 300)
    np.testing.assert_allclose(g[-100:], np.tile([0.7, 0.95], (100, 1)), rtol=2e-3)


def test_estimator_needs_an_accelerometer(params):
    sim = Simulator(params)
    state = sim.reset()._replace(uav_specific_force_b=None)
    with pytest.raises(MissingSensorError, match="uav_specific_force_b"):
        ThrustGainEstimator(params).update(state)


@pytest.mark.parametrize("kwargs, field", [
    ({"time_constant_s": 0.0}, "time_constant_s"), ({"gain_min": 1.5}, "gain_min"),
    ({"enabled": 1}, "enabled"), ({"min_thrust_n": -1.0}, "min_thrust_n")])
def test_config_errors_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        ThrustEstimationConfig(**kwargs)


def test_config_rejects_unknown_keys():
    with pytest.raises(ValueError, match="tau"):
        ThrustEstimationConfig.from_dict({"tau": 0.1})


def test_qp_thrust_cap_follows_the_scale(params):
    proj = SafetyProjector(params)
    cap = ThrustCapScaler(proj)
    q, w = params.hover_cable_dirs, np.zeros((2, 3))
    big = params.hover_thrusts_w() * 4.0  # far above the 34 N cap
    u0, _ = proj.project((q, w), big)
    cap.set(np.array([0.6, 1.0]))
    u1, _ = proj.project((q, w), big)
    f_max = params.limits.thrust_max_n
    assert np.linalg.norm(u0[0]) > 0.9 * f_max
    assert np.linalg.norm(u1[0]) <= 0.6 * f_max + 1e-6
    assert np.linalg.norm(u1[0]) > 0.5 * f_max
    assert np.linalg.norm(u1[1]) == pytest.approx(np.linalg.norm(u0[1]), rel=1e-3)
    cap.set(np.ones(2))
    u2, _ = proj.project((q, w), big)
    np.testing.assert_allclose(u2, u0, atol=1e-6)


def test_registry_builds_the_robust_variant_only_when_asked(params):
    assert isinstance(make_controller("at-dea-robust", params), RobustFusionController)
    assert make_controller("at-dea-robust", params).name == "at-dea-robust"
    assert isinstance(make_controller("at-dea", params), FusionController)
    assert isinstance(make_controller("dea", params), FusionController)
    cfg = load_controller_config("dea")
    cfg["thrust_estimation"] = {"enabled": True}
    assert isinstance(make_controller("dea", params, cfg), RobustFusionController)
    cfg["thrust_estimation"] = {"enabled": True, "bogus": 1}
    with pytest.raises(ValueError, match="bogus"):
        make_controller("dea", params, cfg)


def test_robust_command_is_the_fusion_command_over_the_gain(params):
    """Same state to a robust controller and to a plain AT-DEA: commands differ by 1/eta_hat
    per UAV, and the delivered thrust in the simulator then equals the planned one."""
    sim = Simulator(params, DisturbanceConfig(rotor_efficiency=(0.75, 1.0)))
    ref = make_reference("hover")
    state = sim.reset(rng=np.random.default_rng(0), payload_pos_w=ref.sample(0.0)[0])
    robust = make_controller("at-dea-robust", params)
    robust.reset(state)
    dt = params.rates.control_dt_s
    for k in range(200):
        out = robust.compute(k * dt, state, ref)
        state = sim.step(out.thrust_w, out.thrust_rate_w)
    gain = robust.thrust_gain
    np.testing.assert_allclose(gain, [0.75, 1.0], rtol=5e-3)
    plain = robust.fusion
    seen = state._replace(rotor_thrust_n=state.rotor_thrust_n * gain[:, None])
    before = plain.dea.extension_state
    u_plan = plain.compute(200 * dt, seen, ref).thrust_w
    plain.dea.set_extension_state(*before, plain.dea.integral_error)
    out = robust.compute(200 * dt, state, ref)
    np.testing.assert_allclose(out.thrust_w * robust.thrust_gain[:, None], u_plan, rtol=1e-6,
                               atol=1e-9)


@pytest.mark.parametrize("efficiency, rmse_max_m", [
    ((1.0, 0.8), 0.05), ((1.0, 0.7), 0.15), ((0.85, 0.85), 0.03)])
def test_robust_figure8_under_rotor_loss(params, efficiency, rmse_max_m):
    """The issue's cases on the figure-eight (AT-DEA alone diverges from 0.95 on one UAV):
    one UAV at 80 % within 0.05 m RMSE per axis and no slack, at 70 % no divergence
    (0.15 m), both at 85 % within 0.03 m."""
    from slung_env.evaluation import evaluate
    from slung_env.scenarios.scenario import scenario_from_dict

    spec = scenario_from_dict("fig8-loss", {"reference": {"name": "figure8"},
                                            "disturbances": {"rotor_efficiency": efficiency}})
    summary, _ = evaluate("at-dea-robust", spec, seed=0)
    assert summary["terminated"] is None
    assert max(summary["rmse_m"].values()) <= rmse_max_m, summary["rmse_m"]
    assert summary["slack_events"] == 0


def test_bandwidth_is_held_on_a_weakened_vehicle(params):
    robust = make_controller("at-dea-robust", params)
    assert robust.fusion.tuner.config.bandwidth_max > 1.0
    sim = Simulator(params, DisturbanceConfig(rotor_efficiency=(1.0, 0.8)))
    ref = make_reference("hover")
    state = sim.reset(rng=np.random.default_rng(0), payload_pos_w=ref.sample(0.0)[0])
    robust.reset(state)
    dt = params.rates.control_dt_s
    for k in range(100):
        out = robust.compute(k * dt, state, ref)
        state = sim.step(out.thrust_w, out.thrust_rate_w, out.thrust_gain)
    assert robust.thrust_gain[1] < 0.85
    assert robust.fusion.tuner.config.bandwidth_max == 1.0
    np.testing.assert_allclose(out.thrust_gain, robust.thrust_gain)
    robust.reset(state)
    assert robust.fusion.tuner.config.bandwidth_max > 1.0
