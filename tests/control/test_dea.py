"""DEA nominal controller (design §5): exact linearisation, internal stability, singularities."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from dea_support import (
    cable_deviation_deg,
    error_chain_at,
    figure8_reference,
    hover_reference,
    hover_start,
    make_state,
    pack,
    rotation,
    simulate,
    unpack,
)
from scipy.linalg import expm

from slung_env.control.base import ControlOutput
from slung_env.control.dea import (
    DEAConfig,
    DEAController,
    DEAGains,
    load_dea_config,
    poles_to_coefficients,
)
from slung_env.model import PayloadLayerModel, SystemParams

CONFIG_FILE = Path(__file__).resolve().parents[2] / "configs" / "controllers" / "dea.yaml"
PURE = DEAConfig(payload_poles_per_s=(-2.0, -2.4, -2.8, -3.2))  # the paper's 4th-order law


@pytest.fixture(scope="module")
def params() -> SystemParams:
    return SystemParams()


@pytest.fixture(scope="module")
def model(params) -> PayloadLayerModel:
    return PayloadLayerModel(params)


@pytest.fixture(scope="module")
def ctrl(params) -> DEAController:
    return DEAController(params)


# --------------------------------------------------------------------------- exact linearisation
@pytest.mark.parametrize("config", [PURE, DEAConfig()], ids=["4-poles", "integral"])
def test_error_follows_designed_linear_ode_from_offset(params, model, config):
    """Hover reference, 0.2 m offset per axis and tilted cables: z(t) = exp(A_cl t) z(0)."""
    ctrl = DEAController(params, config)
    ref = hover_reference()
    q0 = params.hover_cable_dirs.copy()
    q0[1] = rotation([1.0, 1.0, 0.0], math.radians(3.0)) @ q0[1]
    q0[0] = rotation([0.0, 1.0, 0.3], math.radians(2.0)) @ q0[0]
    x0 = hover_start(ctrl, params, offset=(0.2, 0.2, 0.2), q=q0)
    sol = simulate(ctrl, model, ref, x0, 10.0, rtol=1e-10)
    assert sol.status == 0
    a_cl = ctrl.gains.closed_loop_matrix()
    z0 = error_chain_at(ctrl, 0.0, x0, ref)
    assert z0.shape == (a_cl.shape[0],)
    assert np.allclose(z0[[0, 4, 8]], -0.2)
    dev_pos = dev_cable = 0.0
    for t in np.linspace(0.0, 10.0, 101):
        z = error_chain_at(ctrl, t, sol.sol(t), ref)
        z_lin = expm(a_cl * t) @ z0
        dev_pos = max(dev_pos, np.abs(z - z_lin)[[0, 4, 8]].max())
        dev_cable = max(dev_cable, np.abs(z - z_lin)[[12, 14, 16]].max())
    assert dev_pos < 1e-4
    assert dev_cable < 1e-4
    # and the error really went through a transient and converged
    assert np.abs(error_chain_at(ctrl, 10.0, sol.sol(10.0), ref)[[0, 4, 8]]).max() < 0.01


def test_discrete_controller_tracks_hover_at_control_rate(params, model):
    """compute() at 200 Hz with zero-order hold on the reduced model: converges like the
    design (discretisation only)."""
    ctrl = DEAController(params)
    ref = hover_reference()
    x = hover_start(ctrl, params, offset=(0.2, -0.1, 0.15))
    pos, vel, q, w, mu, dmu, _ = unpack(x)
    ctrl.reset(make_state(pos, vel, q, w, params))
    assert np.allclose(ctrl.extension_state[0], mu)
    dt = params.rates.control_dt_s
    y = x[:18].copy()

    def f(y, u):
        dp, acc, dq, dw = model.state_derivative(y[3:6], y[6:12].reshape(2, 3),
                                                 y[12:18].reshape(2, 3), u)
        return np.concatenate([dp, acc, dq.ravel(), dw.ravel()])

    errors = []
    h = dt / 5
    for k in range(int(10.0 / dt)):
        state = make_state(y[0:3], y[3:6], y[6:12].reshape(2, 3), y[12:18].reshape(2, 3),
                           params, k * dt)
        out = ctrl.compute(k * dt, state, ref)
        assert out.ok, out.message
        for _ in range(5):  # RK4, thrust held over the control period
            k1 = f(y, out.thrust_w)
            k2 = f(y + 0.5 * h * k1, out.thrust_w)
            k3 = f(y + 0.5 * h * k2, out.thrust_w)
            k4 = f(y + h * k3, out.thrust_w)
            y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        errors.append(ref.sample(0)[0] - y[:3])
    errors = np.array(errors)
    assert np.abs(errors[0]).max() > 0.1
    assert np.abs(errors[-1]).max() < 5e-3


# --------------------------------------------------------------------------- internal stability
def _figure8_run(params, model, config, t_end):
    ctrl = DEAController(params, config)
    ref = figure8_reference()

    def deviation(t, x):
        pos, vel, q, w, mu, dmu, ie = unpack(x)
        return cable_deviation_deg(q, ctrl.formation(ref.sample(t))[0]).max()

    def swung_off(t, x):
        return 15.0 - deviation(t, x)

    def slack(t, x):
        pos, vel, q, w, mu, dmu, ie = unpack(x)
        law = ctrl.continuous_law(t, pos, vel, q, w, mu, dmu, ref, ie)
        acc = model.state_derivative(vel, q, w, law.thrust_w)[1]
        return model.tensions(q, w, law.thrust_w, acc).min()

    swung_off.terminal = slack.terminal = True
    x0 = hover_start(ctrl, params)
    try:
        sol = simulate(ctrl, model, ref, x0, t_end, rtol=1e-8, events=[swung_off, slack])
    except RuntimeError as exc:  # the law reported a singular configuration
        return ctrl, ref, None, str(exc)
    return ctrl, ref, sol, ""


def test_square_decoupling_keeps_cables_on_formation_figure8_60s(params, model):
    ctrl, ref, sol, failure = _figure8_run(params, model, DEAConfig(), 60.0)
    assert failure == "" and sol.status == 0 and sol.t[-1] == pytest.approx(60.0)
    worst_dev = worst_err = 0.0
    tensions = []
    for t in np.linspace(0.0, 60.0, 1201):
        pos, vel, q, w, mu, dmu, ie = unpack(sol.sol(t))
        worst_dev = max(worst_dev, cable_deviation_deg(q, ctrl.formation(ref.sample(t))[0]).max())
        worst_err = max(worst_err, np.abs(ref.sample(t)[0] - pos).max())
        law = ctrl.continuous_law(t, pos, vel, q, w, mu, dmu, ref, ie)
        acc = model.state_derivative(vel, q, w, law.thrust_w)[1]
        tensions.append(model.tensions(q, w, law.thrust_w, acc))
    tensions = np.array(tensions)
    assert worst_dev < 15.0
    assert worst_dev < 0.1  # design §5.2: within 0.1 deg of the moving formation
    assert worst_err < 1e-4
    assert tensions.min() > 0.0
    assert 2.0 < tensions.min() and tensions.max() < 3.0  # design §5.4: 2.2-2.8 N


def test_plain_pseudo_inverse_loses_the_internal_mode_figure8(params, model):
    """The paper's 5x6 pseudo-inverse (no sixth output): the five outputs are tracked to
    ~1e-12 m, but the load split drifts and cable 1 leaves the formation by 15 deg (about
    2 s into the ramp with the default gains)."""
    ctrl, ref, sol, failure = _figure8_run(params, model, DEAConfig(sixth_output="none"), 60.0)
    if sol is not None:
        assert sol.status == 1, "expected a terminal event (cable swung off / slack)"
        t_fail = sol.t[-1]
        assert t_fail < 60.0
        # up to the failure the five outputs themselves were tracked
        pos = sol.sol(0.9 * t_fail)[0:3]
        assert np.abs(ref.sample(0.9 * t_fail)[0] - pos).max() < 1e-3
    else:
        assert failure


# --------------------------------------------------------------------------- law structure
def test_law_realises_commanded_highest_derivatives(params, ctrl):
    """At random states the exact Lie derivatives of the outputs under the returned inputs
    equal y_ref^(r) + K_e z (independent of how the decoupling is solved)."""
    rng = np.random.default_rng(3)
    g = ctrl.gains
    for _ in range(50):
        q = params.hover_cable_dirs.copy()
        for i in range(2):
            q[i] = rotation(rng.normal(size=3), rng.uniform(0, 0.4)) @ q[i]
        w = rng.normal(size=(2, 3)) * 0.5
        w -= np.sum(w * q, axis=1, keepdims=True) * q
        mu = ctrl.static_extension_state(q) + 0.3 * rng.normal(size=2)
        dmu = rng.normal(size=2)
        ie = rng.normal(size=3) * 0.1
        ref = rng.normal(size=(5, 3))
        ref[0] += [0, 0, 1.5]
        pos = ref[0] + rng.normal(size=3) * 0.1
        vel = rng.normal(size=3) * 0.2
        law = ctrl.continuous_law(0.0, pos, vel, q, w, mu, dmu, ref, ie)
        assert law.ok, law.message
        u = law.thrust_w
        u_perp = u - np.sum(u * q, axis=1, keepdims=True) * q
        u_par = np.sum(u * q, axis=1)
        assert np.allclose(u_par, mu - params.uav_mass_kg * params.cable_length_m
                           * np.sum(w * w, axis=1))
        acc, jerk, snap, ddq = ctrl.lie_derivatives(q, w, mu, dmu, law.nu_n_s2, u_perp)
        form = ctrl.formation(ref)
        dq = np.cross(w, q)
        for ax in range(3):
            k = g.payload[ax]
            e = [ref[0, ax] - pos[ax], ref[1, ax] - vel[ax], ref[2, ax] - acc[ax],
                 ref[3, ax] - jerk[ax]]
            v = ref[4, ax] + k[0] * ie[ax] + sum(k[1 + j] * e[j] for j in range(4))
            assert snap[ax] == pytest.approx(v, rel=1e-9, abs=1e-8)
        for kk, (ci, comp) in enumerate([(1, 0), (1, 1), (0, 0)]):
            c = g.cable[kk]
            v = (form[2, ci, comp] + c[0] * (form[0, ci, comp] - q[ci, comp])
                 + c[1] * (form[1, ci, comp] - dq[ci, comp]))
            assert ddq[ci, comp] == pytest.approx(v, rel=1e-9, abs=1e-9)


def test_square_decoupling_matrix_matches_solver_and_is_invertible(params, ctrl):
    q = params.hover_cable_dirs
    w = np.zeros((2, 3))
    mu = ctrl.static_extension_state(q)
    a, b, basis = ctrl.decoupling(q, w, mu, np.zeros(2))
    assert a.shape == (6, 6) and np.linalg.cond(a) < 1e3
    # the paper's 5 rows have a one-dimensional null space: the load split
    assert np.linalg.matrix_rank(a[:5]) == 5
    for i in range(2):
        assert np.allclose(basis[i] @ q[i], 0.0)
        assert np.allclose(basis[i] @ basis[i].T, np.eye(2))


def test_extension_state_advances_exactly_for_held_nu(params):
    ctrl = DEAController(params)
    x = hover_start(ctrl, params, offset=(0.1, 0.0, 0.0))
    pos, vel, q, w, mu, dmu, _ = unpack(x)
    ctrl.set_extension_state(mu, dmu + [0.3, -0.2])
    mu0, dmu0 = ctrl.extension_state
    out = ctrl.compute(0.0, make_state(pos, vel, q, w, params), hover_reference())
    nu = out.diagnostics.nu_n_s2
    dt = ctrl.dt_s
    mu1, dmu1 = ctrl.extension_state
    assert np.allclose(mu1, mu0 + dt * dmu0 + 0.5 * dt * dt * nu)
    assert np.allclose(dmu1, dmu0 + dt * nu)
    assert np.allclose(ctrl.integral_error, dt * (hover_reference().sample(0)[0] - pos))
    # output: u_i = (mu_i - m_i L_i |w_i|^2) q_i + u_perp_i with the state used this cycle
    assert np.allclose(out.thrust_w, mu0[:, None] * q + out.diagnostics.u_perp_w)


def test_thrust_rate_is_derivative_of_command_along_closed_loop(params, model):
    """thrust_rate_w equals d/dt of the continuous law along the reduced-model closed loop."""
    config = DEAConfig(thrust_rate_flow="commanded")
    ctrl = DEAController(params, config)
    ref = figure8_reference()
    x0 = hover_start(ctrl, params, offset=(0.05, -0.05, 0.02))
    sol = simulate(ctrl, model, ref, x0, 6.0, rtol=1e-10)

    def u_of(t):
        pos, vel, q, w, mu, dmu, ie = unpack(sol.sol(t))
        return ctrl.continuous_law(t, pos, vel, q, w, mu, dmu, ref, ie).thrust_w

    h = 1e-4
    for t in (1.0, 3.3, 4.7, 5.5):
        pos, vel, q, w, mu, dmu, ie = unpack(sol.sol(t))
        probe = DEAController(params, config, warmup=False)
        probe.set_extension_state(mu, dmu, ie)
        rate = probe.compute(t, make_state(pos, vel, q, w, params, t), ref).thrust_rate_w
        fd = (u_of(t + h) - u_of(t - h)) / (2 * h)
        assert np.abs(rate - fd).max() < 1e-3 * max(1.0, np.abs(fd).max())


# --------------------------------------------------------------------------- singularities, input
def _state_with(params, q=None, w=None, pos=(0.0, 0.0, 1.5)):
    q = params.hover_cable_dirs.copy() if q is None else np.asarray(q, dtype=float)
    w = np.zeros((2, 3)) if w is None else w
    return make_state(np.array(pos, dtype=float), np.zeros(3), q, w, params)


@pytest.mark.parametrize("case", ["horizontal1", "horizontal2", "collinear", "below",
                                  "slack_model", "free_fall_reference"])
def test_singular_configurations_fall_back_with_finite_command(params, case):
    ctrl = DEAController(params)
    ref = hover_reference()
    good = ctrl.compute(0.0, _state_with(params), ref)
    assert good.ok
    q = params.hover_cable_dirs.copy()
    if case == "horizontal1":
        q[0] = [-0.999, 0.0, 0.02]
    elif case == "horizontal2":
        q[1] = [0.3, 0.95, 0.03]
    elif case == "collinear":
        q[0] = q[1] = [0.0, 0.0, 1.0]
    elif case == "below":
        q[1] = [0.7071, 0.0, -0.7071]
    if case == "slack_model":
        ctrl.set_extension_state([0.0, 0.0], [0.0, 0.0])
    if case == "free_fall_reference":
        ref = hover_reference()
        ref.derivs[2] = [0.0, 0.0, -params.gravity_m_s2]
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    out = ctrl.compute(0.005, _state_with(params, q), ref)
    assert isinstance(out, ControlOutput)
    assert not out.ok and out.message.startswith("DEA:")
    assert np.all(np.isfinite(out.thrust_w)) and np.all(np.isfinite(out.thrust_rate_w))
    assert np.allclose(out.thrust_w, good.thrust_w)  # last good command


def test_singular_before_any_good_command_gives_hover_thrust(params):
    ctrl = DEAController(params)
    q = params.hover_cable_dirs.copy()
    q[0] = [-1.0, 0.0, 0.0]
    out = ctrl.compute(0.0, _state_with(params, q), hover_reference())
    assert not out.ok
    assert np.allclose(out.thrust_w, params.hover_thrusts_w())


def test_no_nan_near_singularity(params):
    """Cable 1 swung towards the horizontal: every command finite, ok False past 85 deg."""
    ctrl = DEAController(params)
    ref = hover_reference()
    for ang in np.linspace(45.0, 90.0, 91):
        a = math.radians(ang)
        q = np.array([[-math.sin(a), 0.0, math.cos(a)], params.hover_cable_dirs[1]])
        state = _state_with(params, q)
        ctrl.reset(state)
        out = ctrl.compute(0.0, state, ref)
        assert np.all(np.isfinite(out.thrust_w)) and np.all(np.isfinite(out.thrust_rate_w))
        if abs(ang - 85.0) > 0.1:
            assert out.ok == (ang < 85.0), (ang, out.message)


@pytest.mark.parametrize("field", ["payload_pos_w", "payload_vel_w", "cable_dir",
                                   "cable_omega_w", "uav_rot_w", "rotor_thrust_n"])
def test_nan_state_raises_value_error_naming_field(params, field):
    ctrl = DEAController(params)
    state = _state_with(params)._replace(uav_rot_w=np.tile(np.eye(3), (2, 1, 1)),
                                         rotor_thrust_n=np.full((2, 4), 4.0))
    ctrl.compute(0.0, state, hover_reference())
    bad = np.array(getattr(state, field), dtype=float)
    bad.flat[1] = np.nan
    with pytest.raises(ValueError, match=field):
        ctrl.compute(0.005, state._replace(**{field: bad}), hover_reference())


def test_nan_state_on_first_call_raises_too(params):
    ctrl = DEAController(params)
    state = _state_with(params)
    q = state.cable_dir.copy()
    q[0, 0] = np.inf
    with pytest.raises(ValueError, match="cable_dir"):
        ctrl.compute(0.0, state._replace(cable_dir=q), hover_reference())


def test_nan_reference_and_bad_shapes_raise(params):
    ctrl = DEAController(params)
    ref = hover_reference()
    ref.derivs[4, 1] = np.nan
    with pytest.raises(ValueError, match="reference"):
        ctrl.compute(0.0, _state_with(params), ref)
    with pytest.raises(ValueError, match="shape"):
        ctrl.compute(0.0, _state_with(params), np.zeros((4, 3)))
    with pytest.raises(ValueError, match="payload_pos_w"):
        ctrl.compute(0.0, _state_with(params)._replace(payload_pos_w=np.zeros(2)),
                     hover_reference())


# --------------------------------------------------------------------------- interface, config
def test_output_contract_and_diagnostics(params):
    ctrl = DEAController(params)
    assert ctrl.name == "dea-nominal"
    out = ctrl.compute(0.0, _state_with(params, pos=(0.1, 0.0, 1.4)), hover_reference())
    assert out.ok and out.message == ""
    assert out.thrust_w.shape == (2, 3) and out.nominal_thrust_w.shape == (2, 3)
    assert out.thrust_rate_w.shape == (2, 3)
    d = out.diagnostics
    assert d.error_chain.shape == (21,)
    assert np.allclose(d.payload_error_m, [-0.1, 0.0, 0.1])
    assert np.allclose(d.cable_ref, params.hover_cable_dirs)
    assert set(d.as_dict()) >= {"error_chain", "margins", "model_tension_n", "status"}
    pure = DEAController(params, PURE)
    assert pure.compute(0.0, _state_with(params), hover_reference()).diagnostics \
        .error_chain.shape == (18,)


def test_reset_initialises_extension_from_state(params, model):
    ctrl = DEAController(params)
    state = _state_with(params)
    ctrl.reset(state)
    mu, dmu = ctrl.extension_state
    acc = model.payload_acceleration(state.cable_dir, state.cable_omega_w,
                                     (mu[:, None] * state.cable_dir))
    assert np.allclose(acc, 0.0, atol=1e-12) and np.allclose(dmu, 0.0)
    # "thrust": mu from the measured thrust vectors
    thr = DEAController(params, DEAConfig(extension_init="thrust"))
    u = params.hover_thrusts_w()
    rot = np.tile(np.eye(3), (2, 1, 1))
    for i in range(2):
        z = u[i] / np.linalg.norm(u[i])
        x = np.cross([0.0, 1.0, 0.0], z)
        x /= np.linalg.norm(x)
        rot[i] = np.column_stack([x, np.cross(z, x), z])
    rotor = np.repeat(np.linalg.norm(u, axis=1)[:, None] / 4.0, 4, axis=1)
    thr.reset(state._replace(uav_rot_w=rot, rotor_thrust_n=rotor))
    assert np.allclose(thr.extension_state[0], np.sum(u * state.cable_dir, axis=1))
    assert np.allclose(thr.extension_state[0], mu)  # at hover both agree


def test_lazy_initialisation_without_reset_matches_reset(params):
    a, b = DEAController(params), DEAController(params)
    state = _state_with(params, pos=(0.05, 0.0, 1.5))
    b.reset(state)
    ua = a.compute(0.0, state, hover_reference()).thrust_w
    ub = b.compute(0.0, state, hover_reference()).thrust_w
    assert np.allclose(ua, ub)


def test_external_formation_function_is_used(params):
    from slung_env.scenarios import formation_reference

    ref = figure8_reference()
    a = DEAController(params)
    b = DEAController(params, formation_fn=formation_reference)
    s = _state_with(params)
    for t in (0.0, 2.0, 5.1):
        oa, ob = a.compute(t, s, ref), b.compute(t, s, ref)
        assert np.allclose(oa.thrust_w, ob.thrust_w, atol=1e-9)
        assert np.allclose(oa.thrust_rate_w, ob.thrust_rate_w, atol=1e-5)


def test_compiled_formation_equals_scenarios_formation(params, ctrl):
    from slung_env.scenarios import formation_reference

    rng = np.random.default_rng(0)
    ref = figure8_reference()
    for t in np.linspace(0.0, 20.0, 81):
        d = ref.sample(t)
        assert np.allclose(ctrl.formation(d), formation_reference(d, params), atol=1e-12)
    for _ in range(200):
        d = rng.normal(size=(5, 3)) * 3.0
        assert np.allclose(ctrl.formation(d), formation_reference(d, params), atol=1e-12)


def test_config_file_parses_to_defaults():
    assert load_dea_config(CONFIG_FILE) == DEAConfig()


@pytest.mark.parametrize("bad", [
    {"payload_poles_per_s": [-1.0, -2.0, 3.0, -4.0]},
    {"payload_poles_per_s": [-1.0, -2.0, -3.0]},
    {"cable_poles_per_s": ["-1+1j", -2.0]},
    {"cable_poles_per_s": [[-1.0, -2.0]] * 2},
    {"sixth_output": "q2z"},
    {"thrust_rate_flow": "magic"},
    {"min_cable_elevation_deg": -1.0},
    {"unknown_key": 1},
])
def test_config_rejects_invalid(bad):
    with pytest.raises(ValueError):
        DEAConfig.from_dict(bad)


def test_poles_and_gains():
    assert np.allclose(poles_to_coefficients([-1.0, -2.0]), [2.0, 3.0])
    assert np.allclose(poles_to_coefficients(["-1+2j", "-1-2j"]), [5.0, 2.0])
    g = DEAConfig().gains()
    pp, pc = g.poles()
    assert np.allclose(np.sort(pp.real, axis=1), [[-3.2, -2.8, -2.4, -2.0, -0.5]] * 3)
    eig = np.sort(np.linalg.eigvals(g.closed_loop_matrix()).real)
    assert np.allclose(eig, np.sort(np.concatenate([pp.ravel(), pc.ravel()]).real))
    s = g.scaled(1.5)
    assert np.allclose(np.sort(s.poles()[0].real, axis=1), 1.5 * np.sort(pp.real, axis=1))
    assert np.allclose(np.sort(s.poles()[1].real, axis=1), 1.5 * np.sort(pc.real, axis=1))
    with pytest.raises(ValueError):
        DEAGains(np.ones((3, 4)) * [[1.0, -1.0, 1.0, 1.0]], np.ones((3, 2)))
    with pytest.raises(ValueError):
        g.scaled(0.0)


def test_unknown_constructor_arguments_rejected(params):
    with pytest.raises(TypeError):
        DEAController(params, gains=None)  # type: ignore[call-arg]
    with pytest.raises(ValueError):
        DEAController(params, dt_s=0.0)


def test_pack_unpack_roundtrip():
    x = np.arange(25.0)
    assert np.array_equal(pack(*unpack(x)), x)


# --------------------------------------------------------------------------- MuJoCo
@pytest.mark.parametrize("scenario", ["staircase", "figure8"])
def test_mujoco_nominal_tracking_within_target(scenario):
    """Drop-in check on the simulator (inner attitude loop, motor lag): default config keeps
    the per-axis RMSE within the 0.05 m target (measured 0.004 staircase, 0.013 figure8)."""
    pytest.importorskip("mujoco")
    from slung_env.metrics import summarize
    from slung_env.runner import run_closed_loop
    from slung_env.scenarios.scenario import load_scenario
    from slung_env.sim.simulator import Simulator

    params = SystemParams()
    spec = load_scenario(scenario)
    log = run_closed_loop(DEAController(params, load_dea_config(CONFIG_FILE)),
                          spec.make_reference(), Simulator(spec.sim_params(params),
                                                           spec.disturbances),
                          params, scenario=scenario, initial_offset_m=spec.initial_offset_m)
    assert log.terminated is None and log.ok.all()
    summary = summarize(log, params)
    assert max(summary["rmse_m"].values()) < 0.05, summary["rmse_m"]
    assert summary["tension_n"]["min"] > 1.0
