"""Constraint rows of the safety QP: polyhedral thrust set and state-dependent rows."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from safety_reference import (
    cable_z_acc_map,
    reference_rows,
    taut_states,
    tensions,
)

from slung_env.model import LimitParams, SystemParams
from slung_env.safety import (
    ConstraintGroup,
    PayloadConstraints,
    ProjectionConfig,
    ThrustPolyhedron,
)

PARAMS = SystemParams()


@pytest.mark.parametrize("facets,rings,cap", [(3, 1, None), (4, 1, None), (8, 1, None),
                                              (8, 2, None), (12, 3, None), (8, 1, 4),
                                              (8, 2, 3), (5, 1, 7)])
def test_polyhedron_rows(facets, rings, cap):
    lim = PARAMS.limits
    poly = ThrustPolyhedron(lim, facets, rings, cap)
    k = facets if cap is None else cap
    assert poly.n_rows == facets + k * rings + 1
    np.testing.assert_allclose(np.linalg.norm(poly.A, axis=1), 1.0, atol=1e-12)
    tilt, capr = slice(0, facets), slice(facets, facets + k * rings)
    np.testing.assert_array_equal(poly.b[tilt], 0.0)  # tilt planes pass through the apex
    # Each tilt plane touches the true cone along two edges (polar angle = tilt_max).
    theta = math.radians(lim.tilt_max_deg)
    for row in poly.A[tilt]:
        psi = math.atan2(row[1], row[0])
        for az in (psi - math.pi / facets, psi + math.pi / facets):
            edge = np.array([math.sin(theta) * math.cos(az), math.sin(theta) * math.sin(az),
                             math.cos(theta)])
            assert abs(row @ edge) < 1e-12
    # Cap planes support the cap points (all on the sphere) and touch >= 3 of them.
    pts = poly.vertices[1:]
    np.testing.assert_allclose(np.linalg.norm(pts, axis=1), lim.thrust_max_n, rtol=1e-12)
    g = poly.A[capr] @ pts.T - poly.b[capr, None]
    assert g.max() <= 1e-9
    assert ((np.abs(g) < 1e-9).sum(axis=1) >= 3).all()


@pytest.mark.parametrize("facets,rings,cap", [(3, 1, None), (8, 1, None), (8, 2, None),
                                              (8, 1, 4), (8, 2, 3), (5, 3, 7)])
def test_polyhedron_is_inner_approximation(facets, rings, cap):
    """Every point inside the polyhedral rows satisfies the true thrust and tilt limits."""
    lim = PARAMS.limits
    poly = ThrustPolyhedron(lim, facets, rings, cap)
    rng = np.random.default_rng(0)
    u = rng.uniform([-25, -25, -2], [25, 25, 36], size=(300_000, 3))
    # Oversample the corners where an outer approximation would show: near the sphere.
    d = rng.normal(size=(100_000, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    d[:, 2] = np.abs(d[:, 2])
    u = np.vstack([u, d * lim.thrust_max_n * rng.uniform(0.85, 1.0, size=(100_000, 1))])
    inside = (u @ poly.A.T - poly.b).max(axis=1) <= 0.0
    assert inside.sum() > 10_000
    ui = u[inside]
    mag = np.linalg.norm(ui, axis=1)
    tilt = np.arctan2(np.hypot(ui[:, 0], ui[:, 1]), ui[:, 2])
    assert mag.max() <= lim.thrust_max_n
    assert mag.min() >= lim.thrust_min_n
    assert tilt.max() <= math.radians(lim.tilt_max_deg)
    # ...and it is not absurdly conservative: the documented inscribed cone / radius hold.
    assert poly.tilt_inscribed_rad >= math.atan(math.tan(math.radians(lim.tilt_max_deg))
                                                * math.cos(math.pi / facets)) - 1e-12
    assert poly.radius_inscribed_n > 0.7 * lim.thrust_max_n
    r_in = ui[mag <= poly.radius_inscribed_n]
    assert r_in.size  # and points within the inscribed radius and cone are all inside:
    probe = d[:2000] * poly.radius_inscribed_n * 0.999
    probe = probe[np.arctan2(np.hypot(probe[:, 0], probe[:, 1]), probe[:, 2])
                  <= poly.tilt_inscribed_rad]
    assert ((probe @ poly.A[:-1].T - poly.b[:-1]).max(axis=1) <= 1e-9).all()


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(-1e6, 1e6), min_size=3, max_size=3))
def test_closed_form_clip_lands_inside(vec):
    poly = ThrustPolyhedron(PARAMS.limits, 8, 1)
    u = poly.clip(np.array(vec))
    assert np.isfinite(u).all()
    assert (poly.A @ u - poly.b).max() <= 0.0


def test_clip_keeps_interior_points():
    poly = ThrustPolyhedron(PARAMS.limits, 8, 1)
    u = np.array([1.0, -0.5, 15.0])
    np.testing.assert_allclose(poly.clip(u), u, atol=1e-12)


def test_row_metadata():
    con = PayloadConstraints(PARAMS)
    assert len(set(con.names)) == con.n_rows
    hard = dict(zip(con.names, con.hard, strict=True))
    assert hard["cable0/tension_nonneg"] and hard["cable1/tension_max"]
    assert not hard["cable0/tension_min"] and not hard["cable1/angle_max_cbf"]
    assert all(hard[n] for n in con.names if n.startswith("uav"))
    soft_max = PayloadConstraints(PARAMS, tension_max_hard=False)
    assert not dict(zip(soft_max.names, soft_max.hard, strict=True))["cable0/tension_max"]
    no_cbf = PayloadConstraints(PARAMS, cbf=False)
    assert ConstraintGroup.ANGLE_MAX_CBF not in no_cbf.groups
    assert no_cbf.n_rows == con.n_rows - 4


@pytest.mark.parametrize("kwargs", [{"facets": 2}, {"facets": 8.0}, {"cap_rings": 0},
                                    {"cap_facets": 2}])
def test_bad_polyhedron_arguments_rejected(kwargs):
    with pytest.raises(ValueError, match="facets|cap_rings"):
        PayloadConstraints(PARAMS, **kwargs)


def test_thrust_min_too_large_rejected():
    lim = LimitParams(thrust_min_n=33.0, thrust_max_n=34.0)
    with pytest.raises(ValueError, match="thrust_min_n"):
        ThrustPolyhedron(lim, 8, 1)


@settings(max_examples=200, deadline=None)
@given(taut_states(theta_range=(0.0, 100.0), w_max=5.0))
def test_state_rows_match_the_model(state):
    """The numba kernel reproduces rows built from PayloadLayerModel, in the same order."""
    q, w = state
    cfg = ProjectionConfig()
    con = PayloadConstraints(PARAMS, facets=cfg.facets, cap_rings=cfg.cap_rings,
                             cap_facets=cfg.cap_facets, cbf_k0=cfg.cbf_k0_per_s2,
                             cbf_k1=cfg.cbf_k1_per_s)
    a, b = con.build(q, w)
    ref = reference_rows(PARAMS, cfg, q, w)
    assert len(ref) == con.n_rows
    np.testing.assert_allclose(a, np.array([r[1] for r in ref]), atol=1e-10)
    np.testing.assert_allclose(b, np.array([r[2] for r in ref]), rtol=1e-9, atol=1e-9)
    np.testing.assert_array_equal(con.hard, np.array([r[3] for r in ref]))


@settings(max_examples=100, deadline=None)
@given(taut_states(), st.lists(st.floats(-40.0, 40.0), min_size=6, max_size=6))
def test_tension_rows_evaluate_the_tension(state, u):
    """g of the tension rows is the model's tension (forward path) in N."""
    q, w = state
    u = np.array(u)
    con = PayloadConstraints(PARAMS)
    g = con.evaluate(q, w, u)
    t = tensions(PARAMS, q, w, u)
    idx = {n: i for i, n in enumerate(con.names)}
    lim = PARAMS.limits
    for i in range(2):
        np.testing.assert_allclose(g[idx[f"cable{i}/tension_nonneg"]], -t[i], atol=1e-9)
        np.testing.assert_allclose(g[idx[f"cable{i}/tension_max"]], t[i] - lim.tension_max_n,
                                   atol=1e-9)
        np.testing.assert_allclose(g[idx[f"cable{i}/tension_min"]], lim.tension_min_n - t[i],
                                   atol=1e-9)


def test_cbf_row_against_finite_differences_of_the_dynamics():
    """ddq_z from the affine map equals a second difference along a simulated trajectory."""
    from slung_env.model import PayloadLayerModel

    model = PayloadLayerModel(PARAMS)
    q = PARAMS.hover_cable_dirs.copy()
    w = np.array([[0.0, 0.8, 0.0], [0.3, -0.5, 0.0]])
    w -= np.einsum("ij,ij->i", w, q)[:, None] * q
    u = PARAMS.hover_thrusts_w() + np.array([[1.0, 0.5, -2.0], [-0.5, 1.0, 3.0]])
    c, d = cable_z_acc_map(PARAMS, q, w)
    ddqz = c @ u.ravel() + d

    def rates(q_, w_):
        acc = model.payload_acceleration(q_, w_, u)
        return np.cross(w_, q_), model.cable_angular_acceleration(q_, w_, u, acc)

    h = 1e-4

    def step(q_, w_, dt):  # RK4 on (q, w)
        k1 = rates(q_, w_)
        k2 = rates(q_ + dt / 2 * k1[0], w_ + dt / 2 * k1[1])
        k3 = rates(q_ + dt / 2 * k2[0], w_ + dt / 2 * k2[1])
        k4 = rates(q_ + dt * k3[0], w_ + dt * k3[1])
        return (q_ + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]),
                w_ + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]))

    qp, _ = step(q, w, h)
    qm, _ = step(q, w, -h)
    fd = (qp[:, 2] - 2 * q[:, 2] + qm[:, 2]) / h**2
    np.testing.assert_allclose(ddqz, fd, rtol=1e-5, atol=1e-5)
