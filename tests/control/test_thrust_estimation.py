"""Thrust-gain estimation and the at-dea-robust controller against known truth."""

from __future__ import annotations

import numpy as np
import pytest

from slung_env.control.fusion import FusionController
from slung_env.control.registry import load_controller_config, make_controller
from slung_env.control.robust import RobustFusionController
from slung_env.control.thrust_estimation import (
    MissingSensorError,
    ThrustEstimationConfig,
    ThrustGainEstimator,
)
from slung_env.model.params import SystemParams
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


@pytest.mark.parametrize("noisy", [False, True])
def test_reset_from_the_first_measurement_starts_at_the_true_gain(params, noisy):
    """A vehicle weak from t = 0: reset(state) takes the gain the first measured state shows
    (at the hover keyframe, motors at the modelled hover thrust), within 0.5 % (2 % with the
    noise scenario's sensor noise); reset() alone is the eta = 1 prior."""
    noise = load_scenario("noise").disturbances.noise if noisy else None
    dist = DisturbanceConfig(rotor_efficiency=(0.8, 1.0), **({"noise": noise} if noisy else {}))
    sim = Simulator(params, dist)
    state = sim.measured_state(sim.reset(rng=np.random.default_rng(3)))
    est = ThrustGainEstimator(params, ThrustEstimationConfig(enabled=True))
    est.reset(state)
    np.testing.assert_allclose(est.gain, [0.8, 1.0], rtol=0.02 if noisy else 5e-3)
    est.reset()
    np.testing.assert_array_equal(est.gain, [1.0, 1.0])
    robust = make_controller("at-dea-robust", params)
    robust.reset(state)
    np.testing.assert_allclose(robust.thrust_gain, [0.8, 1.0], rtol=0.02 if noisy else 5e-3)
    assert robust.fusion.projector.thrust_cap_scale[0] == pytest.approx(robust.thrust_gain[0])


def test_reset_without_a_usable_reading_keeps_the_prior(params):
    sim = Simulator(params, DisturbanceConfig(rotor_efficiency=(0.8, 1.0)))
    state = sim.reset()
    est = ThrustGainEstimator(params, ThrustEstimationConfig(enabled=True))
    est.reset(state._replace(rotor_thrust_n=np.zeros((2, 4))))  # below min_thrust_n
    np.testing.assert_array_equal(est.gain, [1.0, 1.0])
    est.reset(state._replace(uav_specific_force_b=None))
    np.testing.assert_array_equal(est.gain, [1.0, 1.0])


def test_estimator_needs_an_accelerometer(params):
    sim = Simulator(params)
    state = sim.reset()._replace(uav_specific_force_b=None)
    with pytest.raises(MissingSensorError, match="uav_specific_force_b"):
        ThrustGainEstimator(params).update(state)


@pytest.mark.parametrize("kwargs, field", [
    ({"time_constant_s": 0.0}, "time_constant_s"), ({"gain_min": 1.5}, "gain_min"),
    ({"enabled": 1}, "enabled"), ({"min_thrust_n": -1.0}, "min_thrust_n"),
    ({"reference_smoothing_s": -0.1}, "reference_smoothing_s"),
    ({"reference_smoothing_s": 2.0}, "reference_smoothing_s")])
def test_config_errors_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        ThrustEstimationConfig(**kwargs)


def test_config_rejects_unknown_keys():
    with pytest.raises(ValueError, match="tau"):
        ThrustEstimationConfig.from_dict({"tau": 0.1})


def test_robust_controller_sets_the_qp_thrust_cap_from_its_estimate(params):
    """With follow_thrust_limit the projector's per-UAV cap is min(eta_hat, 1); reset()
    restores the configured cap, reset(state) starts from the state's measured gains."""
    sim = Simulator(params, DisturbanceConfig(rotor_efficiency=(1.0, 0.8)))
    ref = make_reference("hover")
    state = sim.reset(rng=np.random.default_rng(0), payload_pos_w=ref.sample(0.0)[0])
    robust = make_controller("at-dea-robust", params)
    robust.reset(state)
    for k in range(100):
        out = robust.compute(k * params.rates.control_dt_s, state, ref)
        state = sim.step(out.thrust_w, out.thrust_rate_w, out.thrust_gain)
    cap = robust.fusion.projector.thrust_cap_scale
    assert cap[0] == pytest.approx(1.0, abs=2e-3)
    assert cap[1] == pytest.approx(min(robust.thrust_gain[1], 1.0), abs=1e-3)
    assert cap[1] == pytest.approx(0.8, abs=0.01)
    robust.reset()
    assert robust.fusion.projector.thrust_cap_scale == (1.0, 1.0)
    robust.reset(state)  # from the state's measured gains
    g = robust.thrust_gain
    assert robust.fusion.projector.thrust_cap_scale == (min(g[0], 1.0), min(g[1], 1.0))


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


@pytest.mark.parametrize("half_width_s", [0.0, 0.1])
def test_robust_controller_tracks_the_smoothed_reference(params, half_width_s):
    """At a move onset the robust command is the fusion command for the moving-average
    reference (the raw one when the smoothing is off), over the gain."""
    from slung_env.scenarios.reference_smoothing import MovingAverageReference

    sim = Simulator(params)
    ref = make_reference("staircase")
    state = sim.measured_state(sim.reset(rng=np.random.default_rng(0),
                                         payload_pos_w=ref.sample(0.0)[0]))
    cfg = load_controller_config("at-dea-robust")
    cfg["thrust_estimation"] = {"reference_smoothing_s": half_width_s}
    robust = make_controller("at-dea-robust", params, cfg)
    plain = make_controller("at-dea", params)
    robust.reset(state)
    plain.reset(state._replace(rotor_thrust_n=state.rotor_thrust_n * robust.thrust_gain[:, None]))
    seen = MovingAverageReference(ref, half_width_s) if half_width_s else ref
    t = 4.02  # inside the first move's onset window
    out = robust.compute(t, state, ref)
    u_plan = plain.compute(t, state._replace(
        rotor_thrust_n=state.rotor_thrust_n * robust.thrust_gain[:, None]), seen)
    np.testing.assert_allclose(out.thrust_w * robust.thrust_gain[:, None], u_plan.thrust_w,
                               rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(out.thrust_rate_w * robust.thrust_gain[:, None],
                               u_plan.thrust_rate_w, rtol=1e-9, atol=1e-9)
    assert robust.config.reference_smoothing_s == half_width_s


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


@pytest.fixture(scope="module")
def at_dea_staircase_rmse():
    from slung_env.evaluation import evaluate

    return evaluate("at-dea", "staircase", seed=0)[0]["rmse_m"]


@pytest.mark.parametrize("efficiency", [(0.85, 1.0), (1.0, 0.8), (0.85, 0.85)])
def test_robust_staircase_under_rotor_loss_stays_within_nominal_at_dea(
        efficiency, at_dea_staircase_rmse):
    """The issue's staircase bar: under rotor loss within nominal AT-DEA + 10 % per axis.
    Without the reference smoothing (reference_smoothing_s 0) x and z miss by 30-160 %:
    the move-onset torque bursts saturate the weak rotors (docs/robustness.md)."""
    from slung_env.evaluation import evaluate
    from slung_env.scenarios.scenario import scenario_from_dict

    spec = scenario_from_dict("stair-loss", {"reference": {"name": "staircase"},
                                             "disturbances": {"rotor_efficiency": efficiency}})
    summary, _ = evaluate("at-dea-robust", spec, seed=0)
    assert summary["terminated"] is None and summary["slack_events"] == 0
    for axis, nominal in at_dea_staircase_rmse.items():
        assert summary["rmse_m"][axis] <= 1.1 * nominal, (axis, summary["rmse_m"], nominal)


def test_tuner_bandwidth_is_capped(params):
    robust = make_controller("at-dea-robust", params)
    plain = make_controller("at-dea", params)
    assert plain.tuner.config.bandwidth_max > 1.0
    assert robust.fusion.tuner.config.bandwidth_max == robust.config.tuner_bandwidth_max == 1.0
    # a persistent error that drives AT-DEA's bandwidth up leaves the robust one at <= 1
    sim = Simulator(params, DisturbanceConfig(rotor_efficiency=(1.0, 0.8)))
    ref = make_reference("hover")
    for ctrl in (plain, robust):
        state = sim.reset(rng=np.random.default_rng(0), payload_pos_w=ref.sample(0.0)[0]
                          + np.array([0.3, 0.0, 0.3]))
        ctrl.reset(state)
        dt = params.rates.control_dt_s
        for k in range(400):
            out = ctrl.compute(k * dt, state, ref)
            state = sim.step(out.thrust_w, out.thrust_rate_w, out.thrust_gain)
    assert plain.tuner.bandwidth > 1.05
    assert robust.fusion.tuner.bandwidth <= 1.0
    np.testing.assert_allclose(out.thrust_gain, robust.thrust_gain)
    with pytest.raises(ValueError, match="tuner_bandwidth_max"):
        ThrustEstimationConfig(tuner_bandwidth_max=0.9)


def test_kernel_matches_the_least_squares_definition(params):
    """The compiled update equals sum lambda^(n-k) y f / sum lambda^(n-k) f^2 with the prior,
    y from the readable ``delivered_thrust``; samples below min_thrust_n are skipped."""
    rng = np.random.default_rng(2)
    cfg = ThrustEstimationConfig(enabled=True, gain_min=0.01, gain_max=10.0)
    est = ThrustGainEstimator(params, cfg)
    sim = Simulator(params)
    base = sim.reset()
    lam = np.exp(-est.dt_s / cfg.time_constant_s)
    f_hover = np.linalg.norm(params.hover_thrusts_w(), axis=1)
    num = f_hover**2 * cfg.prior_weight_s / est.dt_s
    den = num.copy()
    for k in range(60):
        rotor = rng.uniform(0.0, 6.0, (2, 4))
        if k % 7 == 0:
            rotor[0] = 0.1  # f = 0.4 N < min_thrust_n: UAV 1 skips this sample
        state = base._replace(rotor_thrust_n=rotor, tension_n=rng.uniform(1, 4, 2),
                              uav_specific_force_b=rng.normal(0, 3, (2, 3)) + [0, 0, 9])
        y = ThrustGainEstimator.delivered_thrust(state, params.uav_mass_kg)
        f = rotor.sum(axis=1)
        use = f >= cfg.min_thrust_n
        num = np.where(use, lam * num + y * f, num)
        den = np.where(use, lam * den + f * f, den)
        np.testing.assert_allclose(est.update(state), num / den, rtol=1e-12)
