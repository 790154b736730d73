"""SafetyProjector.set_thrust_cap_scale: a per-UAV thrust cap below the configured one."""
from __future__ import annotations

import numpy as np
import pytest

from slung_env.model.params import SystemParams
from slung_env.safety import SafetyProjector


@pytest.fixture(scope="module")
def params() -> SystemParams:
    return SystemParams()


def _cap_rows(proj: SafetyProjector, i: int) -> np.ndarray:
    return np.array([k for k, n in enumerate(proj.names) if n.startswith(f"uav{i}/thrust_max")])


def test_cap_rows_scale_and_nothing_else(params):
    proj = SafetyProjector(params)
    q, w = params.hover_cable_dirs, np.zeros((2, 3))
    proj.project((q, w), params.hover_thrusts_w())
    b0 = proj.b_ineq
    proj.set_thrust_cap_scale([0.6, 1.0])
    assert proj.thrust_cap_scale == (0.6, 1.0)
    proj.project((q, w), params.hover_thrusts_w())
    b1 = proj.b_ineq
    rows0 = _cap_rows(proj, 0)
    assert rows0.size > 0
    np.testing.assert_allclose(b1[rows0], 0.6 * b0[rows0], rtol=1e-15)
    others = np.setdiff1d(np.arange(b0.size), rows0)
    np.testing.assert_array_equal(b1[others], b0[others])


def test_projection_respects_the_scaled_cap(params):
    proj = SafetyProjector(params)
    q, w = params.hover_cable_dirs, np.zeros((2, 3))
    big = params.hover_thrusts_w() * 4.0  # far above the 34 N cap
    u0, _ = proj.project((q, w), big)
    proj.set_thrust_cap_scale(np.array([0.6, 1.0]))
    u1, info = proj.project((q, w), big)
    f_max = params.limits.thrust_max_n
    assert np.linalg.norm(u0[0]) > 0.9 * f_max
    assert np.linalg.norm(u1[0]) <= 0.6 * f_max + 1e-6
    assert np.linalg.norm(u1[0]) > 0.5 * f_max  # the polyhedral cap's inner radius
    assert np.linalg.norm(u1[1]) == pytest.approx(np.linalg.norm(u0[1]), rel=1e-3)
    assert any(n.startswith("uav0/thrust_max") for n in info.active_names)
    proj.set_thrust_cap_scale(np.ones(2))
    u2, _ = proj.project((q, w), big)
    np.testing.assert_allclose(u2, u0, atol=1e-6)


@pytest.mark.parametrize("scale", [[0.0, 1.0], [1.0, 1.2], [np.nan, 1.0], [-0.5, 0.5], [0.5]])
def test_bad_scale_is_refused_naming_the_range(params, scale):
    proj = SafetyProjector(params)
    with pytest.raises(ValueError, match=r"thrust cap scale must be two numbers in \(0, 1\]"):
        proj.set_thrust_cap_scale(scale)
    assert proj.thrust_cap_scale == (1.0, 1.0)
