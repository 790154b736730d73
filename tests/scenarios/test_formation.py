"""Quasi-static cable formation reference (design §5.4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from slung_env.model.params import SystemParams
from slung_env.scenarios import (
    ANTIPODAL_TOL,
    FREE_FALL_TOL,
    formation_reference,
    formation_tension_n,
    make_reference,
)

PARAMS = SystemParams()
G = PARAMS.gravity_m_s2
E3 = np.array([0.0, 0.0, 1.0])

vec3 = st.tuples(*[st.floats(-20.0, 20.0)] * 3).map(np.array)


def derivs_from(acc, jerk=(0.0, 0.0, 0.0), snap=(0.0, 0.0, 0.0), pos=(0.0, 0.0, 1.5),
                vel=(0.0, 0.0, 0.0)) -> np.ndarray:
    return np.array([pos, vel, acc, jerk, snap], dtype=float)


def well_posed(acc: np.ndarray, margin: float = 0.1) -> bool:
    """F = m_L (acc + g e3) not small and not within ~25 deg of straight down."""
    f = acc + G * E3
    fn = np.linalg.norm(f)
    return fn > margin * G and 1.0 + f[2] / fn > margin


def scipy_formation(acc: np.ndarray, params: SystemParams) -> np.ndarray:
    """(2, 3) hover formation rotated by the minimal rotation e3 -> n, built independently."""
    n = (acc + params.gravity_m_s2 * E3) / np.linalg.norm(acc + params.gravity_m_s2 * E3)
    axis = np.cross(E3, n)
    s = np.linalg.norm(axis)
    if s < 1e-15:
        return params.hover_cable_dirs.copy()
    angle = math.atan2(s, n[2])
    rot = Rotation.from_rotvec(axis / s * angle)
    return rot.apply(params.hover_cable_dirs)


# --------------------------------------------------------------------------- geometry
def test_shape_and_hover_formation_at_rest() -> None:
    out = formation_reference(derivs_from((0.0, 0.0, 0.0)), PARAMS)
    assert out.shape == (3, 2, 3) and out.dtype == np.float64
    np.testing.assert_array_equal(out[0], PARAMS.hover_cable_dirs)
    np.testing.assert_array_equal(out[1:], 0.0)
    assert formation_tension_n(derivs_from((0, 0, 0)), PARAMS) == pytest.approx(
        PARAMS.hover_tension_n[0], rel=1e-15)


@given(st.floats(5.0, 85.0))
def test_hover_formation_for_any_half_angle(half_angle_deg: float) -> None:
    params = SystemParams(formation_half_angle_deg=half_angle_deg)
    out = formation_reference(make_reference("hover").sample(3.0), params)
    np.testing.assert_allclose(out[0], params.hover_cable_dirs, atol=1e-15)
    np.testing.assert_array_equal(out[1:], 0.0)


def test_hover_reference_gives_hover_formation() -> None:
    out = formation_reference(make_reference("hover").sample(1.0), PARAMS)
    np.testing.assert_array_equal(out[0], PARAMS.hover_cable_dirs)


@given(vec3, st.floats(10.0, 80.0))
def test_rotated_formation_geometry_and_force_balance(acc: np.ndarray, half: float) -> None:
    assume(well_posed(acc))
    params = SystemParams(formation_half_angle_deg=half)
    d = derivs_from(acc)
    q = formation_reference(d, params)[0]
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-13)
    # The formation is rigidly rotated: the angle between the cables stays 2 * half angle.
    assert float(q[0] @ q[1]) == pytest.approx(math.cos(math.radians(2 * half)), abs=1e-12)
    # Symmetry axis along F = m_L (acc + g e3).
    force = params.payload.mass_kg * (acc + params.gravity_m_s2 * E3)
    axis = q[0] + q[1]
    np.testing.assert_allclose(np.cross(axis, force), 0.0, atol=1e-12 * np.linalg.norm(force))
    assert axis @ force > 0.0
    assert abs((q[0] - q[1]) @ force) < 1e-12 * np.linalg.norm(force)
    # Quasi-static balance T1 q1 + T2 q2 = F is solved exactly by equal, positive tensions.
    tensions, *_ = np.linalg.lstsq(q.T, force, rcond=None)
    np.testing.assert_allclose(q.T @ tensions, force, atol=1e-12 * np.linalg.norm(force))
    assert tensions[0] == pytest.approx(tensions[1], rel=1e-9)
    assert tensions[0] > 0.0
    assert formation_tension_n(d, params) == pytest.approx(tensions[0], rel=1e-9)


@given(vec3)
def test_matches_minimal_rotation_built_with_scipy(acc: np.ndarray) -> None:
    assume(well_posed(acc))
    q = formation_reference(derivs_from(acc), PARAMS)[0]
    np.testing.assert_allclose(q, scipy_formation(acc, PARAMS), atol=1e-12)


def test_lateral_acceleration_tilts_formation_in_its_plane() -> None:
    # F in the x-z plane: the formation stays in that plane, tilted towards +x.
    q = formation_reference(derivs_from((G, 0.0, 0.0)), PARAMS)[0]
    np.testing.assert_allclose(q[:, 1], 0.0, atol=1e-15)
    np.testing.assert_allclose(q[1], [1.0, 0.0, 0.0], atol=1e-12)  # 45 + 45 deg: horizontal
    np.testing.assert_allclose(q[0], [0.0, 0.0, 1.0], atol=1e-12)
    # F in the y-z plane: the minimal rotation is about x, so the x components stay -/+ s.
    q = formation_reference(derivs_from((0.0, 3.0, 0.0)), PARAMS)[0]
    s = math.sin(math.radians(PARAMS.formation_half_angle_deg))
    np.testing.assert_allclose(q[:, 0], [-s, s], atol=1e-15)


# --------------------------------------------------------------------------- derivatives
def q_of_t(ref, t: float, params: SystemParams = PARAMS) -> np.ndarray:
    return formation_reference(ref.sample(t), params)


def assert_formation_derivatives_match(ref, t: float, h: float = 1e-5) -> None:
    out = q_of_t(ref, t)
    plus, minus = q_of_t(ref, t + h), q_of_t(ref, t - h)
    fd = (plus[:2] - minus[:2]) / (2.0 * h)
    # Truncation error ~ h^2 |q^(k+3)| / 6 < 1e-8 on these paths; a wrong term is O(0.1..10).
    np.testing.assert_allclose(fd[0], out[1], rtol=0, atol=1e-7, err_msg=f"dq at t={t}")
    np.testing.assert_allclose(fd[1], out[2], rtol=0, atol=1e-6, err_msg=f"ddq at t={t}")
    # Unit-vector identities: q.dq = 0 and q.ddq = -|dq|^2.
    for i in range(2):
        assert abs(out[0, i] @ out[1, i]) < 1e-12
        assert out[0, i] @ out[2, i] == pytest.approx(-(out[1, i] @ out[1, i]), abs=1e-10)


@pytest.mark.parametrize("t", [0.3, 1.1, 2.0, 2.7, 3.5, 3.99, 4.01, 4.5, 5.25, 7.0, 11.3, 19.0])
def test_derivatives_match_finite_differences_along_figure8(t: float) -> None:
    assert_formation_derivatives_match(make_reference("figure8"), t)


@given(st.floats(0.0, 20.0))
def test_derivatives_match_finite_differences_along_figure8_anywhere(t: float) -> None:
    assume(abs(t) > 1e-4 and abs(t - 4.0) > 1e-4)
    assert_formation_derivatives_match(make_reference("figure8"), t)


@pytest.mark.parametrize("t", [4.2, 4.7, 5.0, 5.6, 13.1, 29.5, 37.2, 45.0, 52.9, 58.0])
def test_derivatives_match_finite_differences_along_staircase(t: float) -> None:
    # Moves are 4..6, 12..14, ...; 58.0 lies in the last hold.
    assert_formation_derivatives_match(make_reference("staircase"), t)


def test_figure8_formation_moves_and_stays_in_band() -> None:
    ref = make_reference("figure8")
    angles = []
    for t in np.linspace(4.0, 20.0, 801):
        q = q_of_t(ref, float(t))[0]
        angles.extend(np.degrees(np.arccos(q[:, 2])))
    # design §5.4: following the figure-eight the cable angles span ~24..67 deg.
    assert 20.0 < min(angles) < 30.0 and 60.0 < max(angles) < 70.0


@settings(max_examples=60)
@given(vec3, vec3, vec3)
def test_derivatives_match_finite_differences_on_random_trajectories(a0, j0, s0) -> None:
    # a(t) = a0 + j0 t + s0 t^2 / 2: jerk j0 + s0 t, snap s0; difference q(t) around t = 0.
    assume(well_posed(a0, margin=0.3))

    def derivs(t: float) -> np.ndarray:
        return derivs_from(a0 + j0 * t + 0.5 * s0 * t * t, j0 + s0 * t, s0)

    h = 1e-6
    out = formation_reference(derivs(0.0), PARAMS)
    fd = (formation_reference(derivs(h), PARAMS) - formation_reference(derivs(-h), PARAMS)) / (
        2 * h)
    scale = 1.0 + np.abs(out[1:]).max()
    np.testing.assert_allclose(fd[0], out[1], rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(fd[1], out[2], rtol=0, atol=1e-5 * scale)


# --------------------------------------------------------------------------- singularities
def test_free_fall_raises() -> None:
    with pytest.raises(ValueError, match="free fall"):
        formation_reference(derivs_from((0.0, 0.0, -G)), PARAMS)
    tiny = 0.1 * FREE_FALL_TOL * G
    with pytest.raises(ValueError, match="free fall"):
        formation_reference(derivs_from((tiny, 0.0, -G)), PARAMS)


def test_force_straight_down_raises() -> None:
    with pytest.raises(ValueError, match="straight down"):
        formation_reference(derivs_from((0.0, 0.0, -2.0 * G)), PARAMS)
    # Just off the antipode (1 + n_z ~ 0.1 ANTIPODAL_TOL) still raises instead of blowing up.
    lateral = math.sqrt(2 * 0.1 * ANTIPODAL_TOL) * G
    with pytest.raises(ValueError, match="straight down"):
        formation_reference(derivs_from((lateral, 0.0, -2.0 * G)), PARAMS)


@given(vec3, vec3, vec3)
def test_never_nan(acc, jerk, snap) -> None:
    acc = acc.copy()
    acc[2] -= G  # centre the draw on free fall, where the singularities are
    try:
        out = formation_reference(derivs_from(acc, jerk, snap), PARAMS)
    except ValueError:
        return
    assert np.all(np.isfinite(out))


@pytest.mark.parametrize("bad", [np.zeros((4, 3)), np.zeros((5, 2)), np.zeros(15)])
def test_wrong_shape_raises(bad: np.ndarray) -> None:
    with pytest.raises(ValueError, match="derivs must have shape"):
        formation_reference(bad, PARAMS)


@pytest.mark.parametrize("row", [2, 3, 4])
def test_non_finite_derivatives_raise(row: int) -> None:
    d = derivs_from((0.0, 0.0, 0.0))
    d[row, 1] = np.nan
    with pytest.raises(ValueError, match="derivs.*finite"):
        formation_reference(d, PARAMS)


def test_accepts_lists_and_non_contiguous_arrays() -> None:
    d = derivs_from((1.0, -2.0, 0.5), (0.3, 0.1, 0.0), (1.0, 0.0, -1.0))
    expected = formation_reference(d, PARAMS)
    np.testing.assert_array_equal(formation_reference(d.tolist(), PARAMS), expected)
    wide = np.zeros((5, 6))
    wide[:, ::2] = d
    np.testing.assert_array_equal(formation_reference(wide[:, ::2], PARAMS), expected)
