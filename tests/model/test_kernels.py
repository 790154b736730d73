"""The compiled model (``slung_env.model.kernels``) against the numpy reference model.

Every kernel is compared with ``PayloadLayerModel`` (or with a definition written out here)
on random states; the formation's analytic derivatives are compared with central finite
differences along random smooth payload trajectories.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from slung_env.model import PayloadLayerModel, SystemParams
from slung_env.model import kernels as mk
from slung_env.model.params import CableParams, PayloadParams, QuadrotorParams

E3 = np.array([0.0, 0.0, 1.0])


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


@st.composite
def systems(draw) -> SystemParams:
    """Parameters with distinct masses and lengths (a swapped index would show)."""
    m1, m2 = draw(st.floats(0.5, 3.0)), draw(st.floats(0.5, 3.0))
    return SystemParams(
        uavs=(QuadrotorParams(mass_kg=m1), QuadrotorParams(mass_kg=m2)),
        payload=PayloadParams(mass_kg=draw(st.floats(0.05, 1.5))),
        cables=CableParams(length_m=(draw(st.floats(0.3, 2.0)), draw(st.floats(0.3, 2.0)))),
    )


@st.composite
def states(draw):
    """(q (2, 3) unit with q_z > 0.1, w (2, 3) tangent, u (2, 3) N)."""
    vec = st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3).map(np.array)
    q = np.empty((2, 3))
    w = np.empty((2, 3))
    for i in range(2):
        v = draw(vec) + np.array([0.0, 0.0, 1.2])
        q[i] = unit(v)
        r = 3.0 * draw(vec)
        w[i] = r - (r @ q[i]) * q[i]
    u = 20.0 * np.array([draw(vec), draw(vec)]) + np.array([[0, 0, 15.0], [0, 0, 15.0]])
    return q, w, u


def _args(p: SystemParams):
    return p.uav_mass_kg, p.cable_length_m, float(p.payload.mass_kg), float(p.gravity_m_s2)


@settings(max_examples=60, deadline=None)
@given(systems(), states())
def test_inertia_matrix_and_its_inverse_match_the_model(p, state):
    q, _, _ = state
    m_uav, _, m_l, _ = _args(p)
    s = mk.inertia_matrix(q, m_uav, m_l)
    np.testing.assert_allclose(s, PayloadLayerModel(p).inertia_matrix(q), rtol=1e-14,
                               atol=1e-14)
    np.testing.assert_allclose(mk.inverse_sym3(s) @ s, np.eye(3), atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(systems(), states())
def test_forward_dynamics_match_the_model(p, state):
    q, w, u = state
    m_uav, length, m_l, g = _args(p)
    model = PayloadLayerModel(p)
    acc_ref = model.payload_acceleration(q, w, u)
    acc = mk.payload_acceleration(q, w, u, m_uav, length, m_l, g)
    np.testing.assert_allclose(acc, acc_ref, rtol=1e-11, atol=1e-11)
    mu = mk.tension_scalars(q, w, u, m_uav, length)
    np.testing.assert_allclose(mu, np.sum(q * u, axis=1) + model.centripetal(w), rtol=1e-14)
    h = mk.specific_cable_force(q, mu, m_uav, m_l)
    np.testing.assert_allclose(h, acc_ref + g * E3, rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(mk.model_tensions(q, mu, h, m_uav),
                               model.tensions(q, w, u, acc_ref), rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(mk.cable_angular_acceleration(q, u, h, m_uav, length),
                               model.cable_angular_acceleration(q, w, u, acc_ref),
                               rtol=1e-10, atol=1e-10)


@settings(max_examples=60, deadline=None)
@given(systems(), states())
def test_affine_maps_match_the_model_and_the_forward_functions(p, state):
    q, w, u = state
    m_uav, length, m_l, g = _args(p)
    model = PayloadLayerModel(p)
    mm, c = mk.payload_acceleration_affine(q, w, m_uav, length, m_l, g)
    mm_ref, c_ref = model.payload_acceleration_affine(q, w)
    np.testing.assert_allclose(mm, mm_ref, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(c, c_ref, rtol=1e-12, atol=1e-12)
    a, b = mk.tension_affine(q, w, mm, c, m_uav, length, g)
    a_ref, b_ref = model.tension_affine(q, w)
    np.testing.assert_allclose(a, a_ref, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(b, b_ref, rtol=1e-12, atol=1e-12)
    # the maps evaluated at u equal the forward functions (independent code paths)
    acc = mk.payload_acceleration(q, w, u, m_uav, length, m_l, g)
    np.testing.assert_allclose(mm @ u.ravel() + c, acc, rtol=1e-10, atol=1e-10)
    mu = mk.tension_scalars(q, w, u, m_uav, length)
    np.testing.assert_allclose(a @ u.ravel() + b,
                               mk.model_tensions(q, mu, acc + g * E3, m_uav),
                               rtol=1e-10, atol=1e-9)


# --------------------------------------------------------------------------- formation
def _q(params: SystemParams, d: np.ndarray) -> np.ndarray:
    g = params.gravity_m_s2
    status, q, dq, ddq = mk.formation(d[2], d[3], d[4], params.hover_cable_dirs, g,
                                      mk.FREE_FALL_TOL * g)
    assert status == mk.FormationStatus.OK
    return np.stack([q, dq, ddq])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-3.0, 3.0), min_size=9, max_size=9), st.floats(0.0, 2.0))
def test_formation_derivatives_match_finite_differences(c, t):
    """Trajectory with acceleration a0 + j t + s t^2 / 2 (|a| well below g)."""
    params = SystemParams()
    coef = np.zeros((6, 3))
    coef[2] = np.array(c[0:3]) / 2.0  # acc = 2 coef2 + 6 coef3 t + 12 coef4 t^2
    coef[3] = np.array(c[3:6]) / 6.0 / 3.0
    coef[4] = np.array(c[6:9]) / 12.0 / 3.0

    def derivs(tt: float) -> np.ndarray:
        out = np.zeros((5, 3))
        for k in range(5):
            for n in range(k, 6):
                out[k] += coef[n] * math.factorial(n) / math.factorial(n - k) * tt ** (n - k)
        return out

    h = 1e-4
    f0, fp, fm = _q(params, derivs(t)), _q(params, derivs(t + h)), _q(params, derivs(t - h))
    np.testing.assert_allclose((fp[0] - fm[0]) / (2 * h), f0[1], atol=1e-6)
    np.testing.assert_allclose((fp[1] - fm[1]) / (2 * h), f0[2], atol=1e-5)
    np.testing.assert_allclose(np.linalg.norm(f0[0], axis=1), 1.0, rtol=1e-13)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-8.0, 8.0), min_size=3, max_size=3))
def test_formation_is_the_hover_formation_rotated_onto_the_force(acc):
    params = SystemParams()
    acc = np.array(acc)
    n = unit(acc + params.gravity_m_s2 * E3)
    status, q = mk.formation_directions(acc, params.hover_cable_dirs, params.gravity_m_s2,
                                        1e-5)
    assert status == mk.FormationStatus.OK
    c = math.cos(math.radians(params.formation_half_angle_deg))
    np.testing.assert_allclose(q[0] + q[1], 2.0 * c * n, atol=1e-12)  # symmetry axis on n
    np.testing.assert_allclose(q[0] @ q[1], params.hover_cable_dirs[0] @
                               params.hover_cable_dirs[1], atol=1e-12)  # rigid rotation
    full = _q(params, np.vstack([np.zeros((2, 3)), acc, np.zeros((2, 3))]))
    np.testing.assert_array_equal(full[0], q)  # same arithmetic as the zeroth order


@pytest.mark.parametrize("acc, status", [
    ((0.0, 0.0, -9.81), mk.FormationStatus.FREE_FALL),
    ((0.0, 0.0, -19.62), mk.FormationStatus.ANTIPODAL),
    ((math.nan, 0.0, 0.0), mk.FormationStatus.NOT_FINITE),
])
def test_formation_reports_its_singularities(acc, status):
    params = SystemParams()
    z = np.zeros(3)
    got = mk.formation(np.array(acc), z, z, params.hover_cable_dirs, 9.81, 1e-5)[0]
    assert got == status
    assert mk.formation_directions(np.array(acc), params.hover_cable_dirs, 9.81, 1e-5)[0] \
        == status


# --------------------------------------------------------------------------- limits
@settings(max_examples=100, deadline=None)
@given(st.lists(st.floats(-30.0, 30.0), min_size=3, max_size=3))
def test_thrust_and_tilt_are_the_definitions(u):
    u = np.array(u)
    mag, tilt = mk.thrust_and_tilt(u)
    assert mag == pytest.approx(np.linalg.norm(u), rel=1e-14, abs=1e-300)
    if mag > 1e-9:
        expected = math.degrees(math.acos(max(-1.0, min(1.0, u[2] / np.linalg.norm(u)))))
        assert tilt == pytest.approx(expected, abs=1e-6)


@settings(deadline=None)  # the first call loads the compiled kernel
@given(st.floats(-50, 50), st.floats(-10, 10), st.floats(0, 20))
def test_band_violation_is_the_distance_outside_the_band(x, lo, width):
    hi = lo + width
    expected = lo - x if x < lo else (x - hi if x > hi else 0.0)
    assert mk.band_violation(x, lo, hi) == pytest.approx(expected, abs=1e-12)
    assert mk.band_violation(x, -math.inf, hi) == pytest.approx(max(x - hi, 0.0), abs=1e-12)


@settings(deadline=None)
@given(st.floats(-1.5, 1.5))
def test_angle_from_cos_is_clipped_acos(c):
    assert mk.angle_from_cos_deg(c) == pytest.approx(
        math.degrees(math.acos(max(-1.0, min(1.0, c)))), abs=1e-12)
