"""Independent checks of the DEA's closed-form Lie derivatives (design §5.3).

1. sympy: the model of design §2 written from scratch (thrust u_i as input, tension from
   S^-1), differentiated symbolically along the extended vector field.
2. numerics: the analytic reduced model (``PayloadLayerModel``) integrated open loop with
   smooth inputs; finite differences of its ddP_L and dq along the trajectory.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from dea_support import rotation
from scipy.integrate import solve_ivp

from slung_env.control.dea import DEAController
from slung_env.model import PayloadLayerModel, SystemParams


@pytest.fixture(scope="module")
def params() -> SystemParams:
    # Unequal masses and lengths so a swapped index cannot hide.
    from slung_env.model import CableParams, PayloadParams, QuadrotorParams

    return SystemParams(uavs=(QuadrotorParams(mass_kg=1.4), QuadrotorParams(mass_kg=1.7)),
                        payload=PayloadParams(mass_kg=0.37),
                        cables=CableParams(length_m=(0.9, 1.15)))


@pytest.fixture(scope="module")
def ctrl(params) -> DEAController:
    return DEAController(params)


def _random_state(params, rng):
    q = params.hover_cable_dirs.copy()
    for i in range(2):
        q[i] = rotation(rng.normal(size=3), rng.uniform(0.0, 0.5)) @ q[i]
    w = rng.normal(size=(2, 3))
    w -= np.sum(w * q, axis=1, keepdims=True) * q
    mu = rng.uniform(15.0, 25.0, size=2)
    dmu = rng.normal(size=2) * 5
    nu = rng.normal(size=2) * 20
    u_perp = rng.normal(size=(2, 3)) * 3
    u_perp -= np.sum(u_perp * q, axis=1, keepdims=True) * q
    return q, w, mu, dmu, nu, u_perp


@pytest.fixture(scope="module")
def sympy_derivatives(params):
    """Lambdified (ddP, d3P, d4P, ddq_1, ddq_2) from sympy differentiation of design §2."""
    m = [sp.Float(v) for v in params.uav_mass_kg]
    length = [sp.Float(v) for v in params.cable_length_m]
    m_l = sp.Float(params.payload.mass_kg)
    g = sp.Float(params.gravity_m_s2)
    e3 = sp.Matrix([0, 0, 1])
    q = [sp.Matrix(sp.symbols(f"q{i}_0:3")) for i in range(2)]
    w = [sp.Matrix(sp.symbols(f"w{i}_0:3")) for i in range(2)]
    vel = sp.Matrix(sp.symbols("v0:3"))
    mu = sp.symbols("mu0:2")
    dmu = sp.symbols("dmu0:2")
    nu = sp.symbols("nu0:2")
    up = [sp.Matrix(sp.symbols(f"up{i}_0:3")) for i in range(2)]
    # thrust: the DEA's reconstruction; u_perp is taken tangent (projected) to stay exact
    u = [(mu[i] - m[i] * length[i] * w[i].dot(w[i])) * q[i] + up[i] - q[i] * q[i].dot(up[i])
         for i in range(2)]
    s_mat = m_l * sp.eye(3) + sum((m[i] * q[i] * q[i].T for i in range(2)), sp.zeros(3))
    s_inv = s_mat.adjugate() / s_mat.det()
    rhs = sum((q[i] * q[i].dot(u[i]) + m[i] * length[i] * w[i].dot(w[i]) * q[i]
               for i in range(2)), sp.zeros(3, 1))
    acc = -g * e3 + s_inv * rhs                               # design §2, eq. 6
    dw = [q[i].cross(u[i] - m[i] * g * e3 - m[i] * acc) / (m[i] * length[i]) for i in range(2)]
    ddq = [dw[i].cross(q[i]) - w[i].dot(w[i]) * q[i] for i in range(2)]
    x = list(vel) + list(q[0]) + list(q[1]) + list(w[0]) + list(w[1]) + list(mu) + list(dmu)
    f = sp.Matrix(list(acc) + list(w[0].cross(q[0])) + list(w[1].cross(q[1])) + list(dw[0])
                  + list(dw[1]) + list(dmu) + list(nu))
    xs = sp.Matrix(x)
    # On the cable manifold q.u_perp = 0, so ddP_L depends on (q, w, mu) only; differentiate
    # that form (the same function there, far smaller), and check it against eq. 6 as well.
    acc_mu = -g * e3 + s_inv * (mu[0] * q[0] + mu[1] * q[1])
    jerk = acc_mu.jacobian(xs) * f
    snap = jerk.jacobian(xs) * f
    args = x + list(nu) + list(up[0]) + list(up[1])
    fn = sp.lambdify(args, [acc, acc_mu, jerk, snap, ddq[0], ddq[1]], modules="numpy", cse=True)

    def evaluate(q_, w_, mu_, dmu_, nu_, up_):
        vals = (list(np.zeros(3)) + list(q_[0]) + list(q_[1]) + list(w_[0]) + list(w_[1])
                + list(mu_) + list(dmu_) + list(nu_) + list(up_[0]) + list(up_[1]))
        out = fn(*vals)
        return [np.asarray(o, dtype=float).ravel() for o in out]

    return evaluate


def test_lie_derivatives_match_sympy(params, ctrl, sympy_derivatives):
    rng = np.random.default_rng(11)
    for _ in range(25):
        q, w, mu, dmu, nu, u_perp = _random_state(params, rng)
        acc_u, acc_mu, jerk_s, snap_s, ddq1_s, ddq2_s = sympy_derivatives(q, w, mu, dmu, nu,
                                                                         u_perp)
        acc, jerk, snap, ddq = ctrl.lie_derivatives(q, w, mu, dmu, nu, u_perp)
        assert np.allclose(acc_u, acc_mu, rtol=1e-12, atol=1e-10)
        assert np.allclose(acc, acc_u, rtol=1e-10, atol=1e-10)
        assert np.allclose(jerk, jerk_s, rtol=1e-9, atol=1e-9)
        assert np.allclose(snap, snap_s, rtol=1e-9, atol=1e-8)
        assert np.allclose(ddq[0], ddq1_s, rtol=1e-10, atol=1e-10)
        assert np.allclose(ddq[1], ddq2_s, rtol=1e-10, atol=1e-10)


def test_decoupling_matrix_matches_sympy(params, ctrl, sympy_derivatives):
    """A and b of ``decoupling`` reproduce the sympy outputs for random inputs."""
    rng = np.random.default_rng(5)
    for _ in range(10):
        q, w, mu, dmu, _, _ = _random_state(params, rng)
        a, b, basis = ctrl.decoupling(q, w, mu, dmu)
        v = rng.normal(size=6)
        u_perp = np.array([v[2] * basis[0, 0] + v[3] * basis[0, 1],
                           v[4] * basis[1, 0] + v[5] * basis[1, 1]])
        _, _, _, snap, ddq1, ddq2 = sympy_derivatives(q, w, mu, dmu, v[:2], u_perp)
        y = a @ v + b
        assert np.allclose(y, np.concatenate([snap, [ddq2[0], ddq2[1], ddq1[0]]]),
                           rtol=1e-9, atol=1e-8)


def test_lie_derivatives_match_model_trajectory(params, ctrl):
    """Finite differences of PayloadLayerModel's ddP_L / dq along an open-loop trajectory
    (smooth nu(t), u_perp(t)) equal the closed-form d3P_L, d4P_L and ddq."""
    model = PayloadLayerModel(params)
    ml = params.uav_mass_kg * params.cable_length_m

    def inputs(t, q):
        nu = np.array([8.0 * np.sin(2.1 * t), -5.0 * np.cos(1.3 * t)])
        v = np.array([[1.5 * np.sin(1.7 * t), 0.8, -0.5 * np.cos(t)],
                      [-0.7, 1.2 * np.cos(2.3 * t), 0.4 * np.sin(0.9 * t)]])
        return nu, v - np.sum(v * q, axis=1, keepdims=True) * q

    def thrust(q, w, mu, u_perp):
        return (mu - ml * np.sum(w * w, axis=1))[:, None] * q + u_perp

    def rhs(t, x):
        vel, q, w = x[3:6], x[6:12].reshape(2, 3), x[12:18].reshape(2, 3)
        mu, dmu = x[18:20], x[20:22]
        nu, u_perp = inputs(t, q)
        dp, acc, dq, dw = model.state_derivative(vel, q, w, thrust(q, w, mu, u_perp))
        return np.concatenate([dp, acc, dq.ravel(), dw.ravel(), dmu, nu])

    q0 = params.hover_cable_dirs.copy()
    mu0 = ctrl.static_extension_state(q0)
    x0 = np.concatenate([[0, 0, 1.5], np.zeros(3), q0.ravel(), np.zeros(6), mu0, [1.0, -2.0]])
    sol = solve_ivp(rhs, (0.0, 3.0), x0, method="DOP853", rtol=1e-12, atol=1e-13,
                    dense_output=True)

    def model_acc(t):
        x = sol.sol(t)
        q, w = x[6:12].reshape(2, 3), x[12:18].reshape(2, 3)
        _, u_perp = inputs(t, q)
        return model.payload_acceleration(q, w, thrust(q, w, x[18:20], u_perp))

    def d1(f, t, h):  # five-point stencils, O(h^4)
        return (-f(t + 2 * h) + 8 * f(t + h) - 8 * f(t - h) + f(t - 2 * h)) / (12 * h)

    def d2(f, t, h):
        return (-f(t + 2 * h) + 16 * f(t + h) - 30 * f(t) + 16 * f(t - h)
                - f(t - 2 * h)) / (12 * h * h)

    def dq(tt):
        x = sol.sol(tt)
        return np.cross(x[12:18].reshape(2, 3), x[6:12].reshape(2, 3))

    h1, h2 = 2e-4, 1e-3  # truncation ~h^4 (checked: converges to ~1e-8 at these steps)
    for t in (0.4, 1.1, 1.9, 2.6):
        x = sol.sol(t)
        q, w, mu, dmu = x[6:12].reshape(2, 3), x[12:18].reshape(2, 3), x[18:20], x[20:22]
        nu, u_perp = inputs(t, q)
        acc, jerk, snap, ddq = ctrl.lie_derivatives(q, w, mu, dmu, nu, u_perp)
        assert np.allclose(acc, model_acc(t), atol=1e-10)
        assert np.abs(jerk - d1(model_acc, t, h1)).max() < 1e-6 * max(1.0, np.abs(jerk).max())
        assert np.abs(snap - d2(model_acc, t, h2)).max() < 1e-4 * max(1.0, np.abs(snap).max())
        assert np.abs(ddq - d1(dq, t, h1)).max() < 1e-6 * max(1.0, np.abs(ddq).max())
