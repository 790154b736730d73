"""Property tests of the QP safety projection (design §6), for both backends.

Constraints are evaluated independently of the solver: tensions through the model's forward
functions, CBF rows from the model's dynamics (safety_reference), true |u| and tilt limits,
and the optimum compared with a least-distance-programming (NNLS) solution of the same QP.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st
from safety_reference import (
    chebyshev_margin,
    commands,
    qp_objective,
    reference_qp,
    reference_rows,
    stack,
    taut_states,
    tensions,
    true_limit_violation,
)

from slung_env.model import LimitParams, SystemParams
from slung_env.safety import (
    ProjectionConfig,
    ProjectionInfo,
    ProjectionStatus,
    SafetyProjector,
)
from slung_env.sim.state import SystemState

PARAMS = SystemParams()
BACKENDS = ("piqp", "daqp")
TOL = 1e-6
_PROJECTORS: dict = {}


def projector(backend: str, params: SystemParams = PARAMS, **kwargs) -> SafetyProjector:
    """One projector per configuration, reused across examples (as in a control loop)."""
    key = (backend, id(params), tuple(sorted(kwargs.items())))
    if key not in _PROJECTORS:
        _PROJECTORS[key] = SafetyProjector(params, ProjectionConfig(backend=backend, **kwargs))
    return _PROJECTORS[key]


PROPERTY = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


def check_hard(params: SystemParams, proj: SafetyProjector, q, w, u, tol=TOL):
    """Every hard constraint, evaluated without the solver (and without the QP's rows)."""
    lim = params.limits
    t = tensions(params, q, w, u)
    assert t.min() >= -tol, f"T_i >= 0 violated: {t}"
    if proj.config.tension_max_hard:
        assert t.max() <= lim.tension_max_n + tol, f"T_i <= T_max violated: {t}"
    poly = proj.constraints.polyhedron
    u2 = np.asarray(u).reshape(2, 3)
    for ui in u2:
        assert (poly.A @ ui - poly.b).max() <= tol, "polyhedral thrust row violated"
    assert true_limit_violation(params, u2) <= tol, "true |u| / tilt limit violated"


# --- the required properties ------------------------------------------------------------

# Cheap slacks (rho = 0.01) let the proposals push through the soft rows, so the hard
# tension rows T_i >= 0 bind too (with rho = 1e3, T_min = 0.5 N shields them); a low T_max
# (4 N, hover is 2.2 N) makes T_i <= T_max bind.
LOW_TMAX = SystemParams(limits=LimitParams(tension_max_n=4.0))
HARD_CASES = {
    "default": (PARAMS, {}),
    "cheap-slack": (PARAMS, {"rho": 0.01}),
    "no-cbf": (PARAMS, {"rho": 0.01, "cbf": False, "facets": 5, "cap_rings": 2}),
    # the tracking recipes' shield (env.shield_config: {cbf: false}), otherwise the defaults
    "band-free": (PARAMS, {"cbf": False}),
    "low-tmax": (LOW_TMAX, {"rho": 0.01}),
}


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("case", list(HARD_CASES))
@PROPERTY
@given(data=st.data())
def test_hard_constraints_hold_whenever_feasible(backend, case, data):
    params, cfg = HARD_CASES[case]
    q, w = data.draw(taut_states())
    u_nom = data.draw(commands(params))
    proj = projector(backend, params=params, **cfg)
    ref = reference_rows(params, proj.config, q, w)
    margin, _ = chebyshev_margin(*stack(ref, True))
    u, info = proj.project((q, w), u_nom)
    assert np.isfinite(u).all()
    event(f"hard-feasible: {margin > 1e-6}, solver: {info.solver_status}")
    for name in info.active_names:
        event(f"active: {name.split('/')[1].rstrip('0123456789')}")
    if margin > 1e-6:
        assert info.status is ProjectionStatus.SOLVED, info.message
        assert info.solved and info.fallback is None
        check_hard(params, proj, q, w, u)
        assert info.hard_violation_n <= TOL
        assert (info.slack_n >= 0).all()
    else:
        assert info.status in (ProjectionStatus.RELAXED, ProjectionStatus.CLIPPED)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("skip", [True, False])
@PROPERTY
@given(data=st.data())
def test_strictly_feasible_command_is_unchanged(backend, skip, data):
    q, w = data.draw(taut_states())
    proj = projector(backend, skip_if_feasible=skip)
    ref = reference_rows(PARAMS, proj.config, q, w)
    a, b = stack(ref)  # all rows, soft ones with zero slack
    margin, centre = chebyshev_margin(a, b)
    assume(margin > 1e-3)
    direction = np.array(data.draw(st.lists(st.floats(-1, 1), min_size=6, max_size=6)))
    u_nom = centre + 0.5 * margin * direction / max(np.linalg.norm(direction), 1.0)
    assert (a @ u_nom - b).max() < 0.0
    u, info = proj.project((q, w), u_nom)
    assert info.status is ProjectionStatus.SOLVED
    np.testing.assert_allclose(u.ravel(), u_nom, atol=1e-6)
    assert info.correction_norm <= 1e-6
    if skip:
        assert info.solver_status == "skipped" and info.iterations == 0
        np.testing.assert_array_equal(u.ravel(), u_nom)
        # The fast path's report: the rows' values at u_nom, no slack, duals or violation.
        g = info.a_ineq @ u_nom - info.b_ineq
        np.testing.assert_allclose(info.constraint_values_n, g, rtol=0, atol=1e-9)
        np.testing.assert_array_equal(info.active, g >= -proj.config.active_tol_n)
        assert not info.duals.any() and not info.slack_n.any()
        assert info.hard_violation_n == 0.0 and info.correction_norm == 0.0


@pytest.mark.parametrize("backend", BACKENDS)
@PROPERTY
@given(data=st.data())
def test_projection_is_the_qp_optimum(backend, data):
    """Not farther from u_nom than needed: same answer as an NNLS-based solve of the QP."""
    q, w = data.draw(taut_states())
    u_nom = data.draw(commands(PARAMS))
    use_h = data.draw(st.booleans())
    h = None
    if use_h:  # an SPD weight as the adaptive tuner would pass
        m = np.array(data.draw(st.lists(st.floats(-1, 1), min_size=36, max_size=36)))
        m = m.reshape(6, 6)
        h = m @ m.T + np.diag(data.draw(st.lists(st.floats(0.2, 5.0), min_size=6,
                                                 max_size=6)))
    proj = projector(backend)
    u, info = proj.project((q, w), u_nom, H=h)
    assume(info.status is ProjectionStatus.SOLVED)
    hh = np.eye(6) if h is None else h
    ref = reference_rows(PARAMS, proj.config, q, w)
    u_ref, s_ref, j_ref, ok = reference_qp(ref, u_nom, hh, proj.config.rho)
    # The NNLS oracle loses accuracy on a few states where far-inactive CBF rows have
    # right-hand sides ~300 N (stiff ECBF gains); those are skipped, not counted as passes.
    event(f"reference solve {'ok' if ok else 'inaccurate (skipped)'}")
    assume(ok)
    j = qp_objective(u, info.slack_n, u_nom, hh, proj.config.rho)
    assert j <= j_ref + 1e-7 * (1.0 + abs(j_ref))
    # The projector's point must be feasible; if it is also strictly better than the
    # oracle's, the oracle is inexact (the QP is strictly convex: its optimum is unique),
    # so the draw is skipped and counted, not passed.
    ah, bh = stack(ref, True)
    as_, bs = stack(ref, False)
    slack = np.asarray(info.slack_n)
    assert (ah @ u.ravel() - bh).max() <= 1e-6
    assert (as_ @ u.ravel() - bs - slack).max() <= 1e-6 and slack.min() >= -1e-9
    # 1e-9 relative: the objective reaches ~2e4 when a soft row needs several N of slack
    # (rho = 1000), and an oracle slack of 5e-3 N too many then costs only 6e-7 of it.
    oracle_beaten = j < j_ref - 1e-9 * (1.0 + abs(j_ref))
    event(f"oracle {'beaten by a feasible point (skipped)' if oracle_beaten else 'optimal'}")
    assume(not oracle_beaten)
    np.testing.assert_allclose(u.ravel(), u_ref, atol=1e-4)
    np.testing.assert_allclose(info.slack_n, s_ref, atol=1e-4)


@pytest.mark.parametrize("backend", BACKENDS)
@PROPERTY
@given(data=st.data())
def test_duals_satisfy_kkt(backend, data):
    """The duals the tuner reads: H(u*-u_nom) + A^T mu = 0, mu >= 0, complementary."""
    q, w = data.draw(taut_states())
    u_nom = data.draw(commands(PARAMS))
    h = np.diag(data.draw(st.lists(st.floats(0.1, 20.0), min_size=6, max_size=6)))
    h = h if data.draw(st.booleans()) else None
    proj = projector(backend)
    u, info = proj.project((q, w), u_nom, H=h)
    assume(info.status is ProjectionStatus.SOLVED and info.solver_status != "skipped")
    mu, a = info.duals, info.a_ineq
    assert (mu >= 0).all()
    hh = np.eye(6) if h is None else h
    scale = (1.0 + np.abs(u_nom).max()) * hh.max()
    np.testing.assert_allclose(hh @ (u.ravel() - u_nom) + a.T @ mu, 0.0, atol=1e-5 * scale)
    s = np.zeros(proj.n_rows)
    s[proj.soft_rows] = info.slack_n
    resid = info.constraint_values_n - s
    assert np.all(np.abs(mu * resid) <= 1e-5 * scale * (1.0 + mu))
    np.testing.assert_allclose(mu[proj.soft_rows], proj.config.rho * info.slack_n,
                               atol=1e-4 * scale)
    ups = proj.upsilon(info)
    # symmetric up to rounding relative to its largest entry (A^T diag(mu) A in floats)
    np.testing.assert_allclose(ups, ups.T, atol=1e-14 * max(1.0, float(np.abs(ups).max())))
    assert np.linalg.eigvalsh(ups).min() >= -1e-9


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("eps", [1e-7, 1e-4, 1e-2])
def test_barely_infeasible_command_is_corrected(backend, eps):
    """A command a hair outside one tilt facet is moved back onto it, by that hair."""
    proj = projector(backend)
    poly = proj.constraints.polyhedron
    hover = PARAMS.hover_thrusts_w()
    n, b = poly.A[2], poly.b[2]  # a tilt facet of UAV 0
    u0 = hover[0] + (b - n @ hover[0] + eps) * n  # on the far side of the plane by eps
    u_nom = np.vstack([u0, hover[1]])
    u, info = proj.project((PARAMS.hover_cable_dirs, np.zeros((2, 3))), u_nom)
    assert info.status is ProjectionStatus.SOLVED and info.solver_status != "skipped"
    assert n @ u[0] - b <= 1e-9
    np.testing.assert_allclose(info.correction_norm, eps, rtol=1e-3, atol=1e-8)
    assert "uav0/tilt2" in info.active_names


# --- infeasible and absurd cases: the documented fallback chain ---------------------------

def _formation(angle_deg: float) -> np.ndarray:
    a = math.radians(angle_deg)
    return np.array([[-math.sin(a), 0.0, math.cos(a)], [math.sin(a), 0.0, math.cos(a)]])


@pytest.mark.parametrize("backend", BACKENDS)
def test_tension_max_conflict_falls_back_to_relaxed_qp(backend):
    """Cable 1 whirling at 8 rad/s: T_max cannot hold with the thrust limits."""
    q, w = _formation(45.0), np.array([[0.0, 8.0, 0.0], [0.0, 0.0, 0.0]])
    proj = projector(backend)
    hard = stack(reference_rows(PARAMS, proj.config, q, w), True)
    assert chebyshev_margin(*hard)[0] < 0.0  # independent check: the hard set is empty
    u, info = proj.project((q, w), PARAMS.hover_thrusts_w())
    assert np.isfinite(u).all()
    assert info.status is ProjectionStatus.RELAXED and info.fallback == "relaxed_qp"
    assert not info.solved and info.message
    t = tensions(PARAMS, q, w, u)
    assert t.min() >= -TOL  # the relaxed stage still keeps the cables taut
    assert true_limit_violation(PARAMS, u) <= TOL
    assert info.hard_violation_n > 0.0  # and says that T_max is violated


@pytest.mark.parametrize("backend", BACKENDS)
def test_slack_cable_conflict_falls_back_to_clip(backend):
    """T_2 >= 0 contradicts the thrust bounds (cable 1 whirls, narrow formation)."""
    q, w = _formation(20.0), np.array([[0.0, 8.0, 0.0], [0.0, 0.0, 0.0]])
    proj = projector(backend)
    rows = reference_rows(PARAMS, proj.config, q, w)
    core = [r for r in rows if r[0].startswith("uav") or r[0].endswith("tension_nonneg")]
    assert chebyshev_margin(*stack(core))[0] < 0.0
    u, info = proj.project((q, w), PARAMS.hover_thrusts_w() + 3.0)
    assert np.isfinite(u).all()
    assert info.status is ProjectionStatus.CLIPPED and info.fallback == "actuator_clip"
    assert "full QP" in info.message and "relaxed QP" in info.message
    assert true_limit_violation(PARAMS, u) <= 0.0
    poly = proj.constraints.polyhedron
    assert all((poly.A @ ui - poly.b).max() <= 0.0 for ui in u)


@pytest.mark.parametrize("backend", BACKENDS)
@settings(max_examples=100, deadline=None)
@given(state=taut_states(theta_range=(0.0, 179.0), w_max=60.0),
       u_exp=st.floats(-3.0, 12.0), direction=st.lists(st.floats(-1, 1), min_size=6,
                                                       max_size=6))
def test_absurd_inputs_never_raise_or_nan(backend, state, u_exp, direction):
    q, w = state
    u_nom = np.array(direction) * 10.0 ** u_exp
    proj = projector(backend)
    u, info = proj.project((q, w), u_nom)
    assert isinstance(info, ProjectionInfo)
    assert np.isfinite(u).all()
    assert np.isfinite(info.duals).all() and np.isfinite(info.slack_n).all()
    assert info.status in (ProjectionStatus.SOLVED, ProjectionStatus.RELAXED,
                           ProjectionStatus.CLIPPED)
    assert (info.fallback is None) == (info.status is ProjectionStatus.SOLVED)
    poly = proj.constraints.polyhedron
    for ui in u:  # whatever stage ran, the actuator limits hold
        assert (poly.A @ ui - poly.b).max() <= TOL
    if info.status is not ProjectionStatus.CLIPPED:
        assert tensions(PARAMS, q, w, u).min() >= -1e-5 * (1 + np.abs(w).max() ** 2)


# --- inputs, config, interface ---------------------------------------------------------

@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("field,where", [("u", "u_proposed"), ("q", "cable_dir"),
                                         ("w", "cable_omega_w")])
def test_non_finite_input_raises_naming_the_field(backend, field, where):
    proj = projector(backend)
    q, w, u = PARAMS.hover_cable_dirs.copy(), np.zeros((2, 3)), PARAMS.hover_thrusts_w()
    {"u": u, "q": q, "w": w}[field][1, 2] = np.nan
    with pytest.raises(ValueError, match=where):
        proj.project((q, w), u)


@pytest.mark.parametrize("backend", BACKENDS)
def test_non_finite_input_fallback_mode(backend):
    proj = projector(backend, invalid_input="fallback")
    q, w = PARAMS.hover_cable_dirs, np.zeros((2, 3))
    u, info = proj.project((q, w), np.full((2, 3), np.nan))
    assert np.isfinite(u).all() and info.status is ProjectionStatus.INVALID_INPUT
    assert info.fallback == "hover_command" and "u_proposed" in info.message
    np.testing.assert_allclose(u, PARAMS.hover_thrusts_w(), atol=1e-9)
    bad_q = q.copy()
    bad_q[0] = np.inf
    u, info = proj.project((bad_q, w), PARAMS.hover_thrusts_w())
    assert np.isfinite(u).all() and info.status is ProjectionStatus.INVALID_INPUT
    assert info.fallback == "actuator_clip" and "cable_dir" in info.message
    # and the next, valid cycle is normal again
    u, info = proj.project((q, w), PARAMS.hover_thrusts_w())
    assert info.status is ProjectionStatus.SOLVED


def test_shape_and_hessian_errors():
    proj = projector("piqp")
    q, w, u = PARAMS.hover_cable_dirs, np.zeros((2, 3)), PARAMS.hover_thrusts_w()
    with pytest.raises(ValueError, match="u_proposed"):
        proj.project((q, w), np.zeros(5))
    with pytest.raises(ValueError, match="cable_dir"):
        proj.project((np.zeros(3), w), u)
    with pytest.raises(ValueError, match="state"):
        proj.project(q, u)
    with pytest.raises(ValueError, match="zero|non-zero"):
        proj.project((np.zeros((2, 3)), w), u)
    with pytest.raises(ValueError, match="positive definite"):
        proj.project((q, w), u, H=-np.eye(6))
    with pytest.raises(ValueError, match="symmetric"):
        proj.project((q, w), u, H=np.eye(6) + np.triu(np.ones((6, 6)), 1))
    with pytest.raises(ValueError, match="H must have shape"):
        proj.project((q, w), u, H=np.eye(3))


@pytest.mark.parametrize("kwargs,field", [
    ({"backend": "osqp"}, "backend"), ({"facets": 2}, "facets"), ({"rho": 0.0}, "rho"),
    ({"weights": (1.0, 2.0)}, "weights"), ({"weights": (1.0, -1.0, 1.0)}, "weights"),
    ({"cbf_k0_per_s2": 100.0, "cbf_k1_per_s": 5.0}, "cbf_k1_per_s"),
    ({"invalid_input": "ignore"}, "invalid_input"), ({"max_iter": 0}, "max_iter"),
    ({"cbf": 1}, "cbf"),
])
def test_config_validation(kwargs, field):
    with pytest.raises(ValueError, match=field):
        ProjectionConfig(**kwargs)


def test_config_from_dict_rejects_unknown_keys():
    cfg = ProjectionConfig.from_dict({"backend": "daqp", "weights": [1, 1, 2]})
    assert cfg.backend == "daqp" and cfg.weights == (1.0, 1.0, 2.0)
    with pytest.raises(ValueError, match="unknown key"):
        ProjectionConfig.from_dict({"rhoo": 3.0})
    with pytest.raises(TypeError):
        ProjectionConfig(rhoo=3.0)  # noqa - the dataclass rejects unknown kwargs too
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.rho = 2.0


def test_system_state_input_and_flat_actions_agree():
    proj = projector("piqp")
    q, w = PARAMS.hover_cable_dirs, np.array([[0.0, 0.4, 0.0], [0.0, -0.2, 0.0]])
    state = SystemState(
        time_s=0.0, payload_pos_w=np.zeros(3), payload_vel_w=np.zeros(3), cable_dir=q,
        cable_omega_w=w, uav_pos_w=np.zeros((2, 3)), uav_vel_w=np.zeros((2, 3)),
        uav_rot_w=np.tile(np.eye(3), (2, 1, 1)), uav_omega_b=np.zeros((2, 3)),
        tension_n=np.zeros(2), slack=np.zeros(2, dtype=bool), rotor_thrust_n=np.zeros((2, 4)))
    action = PARAMS.hover_thrusts_w().ravel() + np.array([15.0, 0, 0, 0, -12.0, 3.0])
    u1, i1 = proj.project(state, action)            # RL action, flat (6,)
    u2, i2 = proj.project((q, w), action.reshape(2, 3))
    np.testing.assert_allclose(u1, u2, atol=1e-12)
    assert i1.active_names == i2.active_names and i1.active_names
    assert set(i1.active_names) <= set(proj.names)


@pytest.mark.parametrize("daqp_first", [False, True])
def test_solver_is_set_up_once_and_only_updated(daqp_first):
    proj = SafetyProjector(PARAMS, ProjectionConfig(daqp_first=daqp_first))

    class Spy:
        def __init__(self, inner):
            self.inner, self.calls = inner, []

        def __getattr__(self, name):
            attr = getattr(self.inner, name)
            if callable(attr):
                def wrapped(*a, **k):
                    self.calls.append(name)
                    return attr(*a, **k)
                return wrapped
            return attr

    piqp_spy = Spy(proj._backend._s)
    proj._backend._s = piqp_spy
    daqp_spy = Spy(proj._backend._daqp.model)
    proj._backend._daqp.model = daqp_spy
    rng = np.random.default_rng(1)
    for _ in range(20):
        proj.project((PARAMS.hover_cable_dirs, np.zeros((2, 3))),
                     PARAMS.hover_thrusts_w() + rng.normal(scale=10.0, size=(2, 3)))
    assert "setup" not in piqp_spy.calls and "setup" not in daqp_spy.calls
    # daqp_first: daqp answers (piqp only when daqp fails); else piqp, refined by daqp.
    first, second = (daqp_spy, piqp_spy) if daqp_first else (piqp_spy, daqp_spy)
    assert first.calls.count("update") >= 5
    if not daqp_first:
        assert second.calls.count("update") == first.calls.count("update")


@pytest.mark.parametrize("backend", BACKENDS)
def test_backends_agree(backend):
    """Same answers (and active sets) from piqp and daqp on a sweep of commands."""
    other = "daqp" if backend == "piqp" else "piqp"
    a, b = projector(backend), projector(other)
    rng = np.random.default_rng(7)
    q, w = _formation(40.0), np.array([[0.0, 1.0, 0.0], [0.5, 0.0, 0.0]])
    w -= np.einsum("ij,ij->i", w, q)[:, None] * q
    for _ in range(50):
        u_nom = PARAMS.hover_thrusts_w() + rng.normal(scale=10.0, size=(2, 3))
        ua, ia = a.project((q, w), u_nom)
        ub, ib = b.project((q, w), u_nom)
        np.testing.assert_allclose(ua, ub, atol=1e-5)
        np.testing.assert_allclose(ia.duals, ib.duals, atol=1e-4 * (1 + ia.duals.max()))


def test_soft_tension_max_option():
    """With tension_max_hard=False the T_max conflict is absorbed by a slack, no fallback."""
    q, w = _formation(45.0), np.array([[0.0, 8.0, 0.0], [0.0, 0.0, 0.0]])
    proj = projector("piqp", tension_max_hard=False)
    u, info = proj.project((q, w), PARAMS.hover_thrusts_w())
    assert info.status is ProjectionStatus.SOLVED
    soft = dict(zip(proj.soft_names, info.slack_n, strict=True))
    assert soft["cable0/tension_max"] > 0.0
    assert tensions(PARAMS, q, w, u).min() >= -TOL


def test_paper_band_and_other_limits():
    """Other LimitParams feed straight through (one source of truth)."""
    params = SystemParams(limits=LimitParams.paper_band(tilt_max_deg=30.0, thrust_max_n=30.0))
    proj = SafetyProjector(params)
    u, info = proj.project((params.hover_cable_dirs, np.zeros((2, 3))),
                           np.array([[20.0, 0.0, 20.0], [0.0, 0.0, 40.0]]))
    assert info.status is ProjectionStatus.SOLVED
    assert true_limit_violation(params, u) <= TOL
    assert np.linalg.norm(u[1]) <= 30.0 + TOL


@pytest.mark.parametrize("backend", BACKENDS)
def test_solver_exception_ends_in_the_clip(backend, monkeypatch):
    proj = SafetyProjector(PARAMS, ProjectionConfig(backend=backend))

    def broken(*args, **kwargs):
        raise RuntimeError("solver exploded")

    monkeypatch.setattr(proj._backend, "solve", broken)
    u_nom = PARAMS.hover_thrusts_w() + np.array([[40.0, 0, 0], [0, 0, 0]])
    u, info = proj.project((PARAMS.hover_cable_dirs, np.zeros((2, 3))), u_nom)
    assert info.status is ProjectionStatus.CLIPPED and "solver exploded" in info.message
    assert np.isfinite(u).all() and true_limit_violation(PARAMS, u) <= 0.0


def test_output_never_aliases_the_input():
    proj = projector("piqp")
    action = PARAMS.hover_thrusts_w().ravel().copy()
    u, _ = proj.project((PARAMS.hover_cable_dirs, np.zeros((2, 3))), action)  # fast path
    action[:] = 0.0
    np.testing.assert_allclose(u, PARAMS.hover_thrusts_w())
