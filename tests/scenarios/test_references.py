"""Payload references: analytic derivatives, continuity, timing and validation (design §9)."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from slung_env.model.params import SystemParams
from slung_env.scenarios import (
    REFERENCE_NAMES,
    Figure8Reference,
    HoverReference,
    PayloadReference,
    StaircaseReference,
    make_reference,
)
from slung_env.scenarios.polynomials import (
    SIGMA_COEFS,
    SIGMA_INTEGRAL_COEFS,
    sigma_derivatives,
    sigma_integral,
)

P = np.polynomial.polynomial

# The staircase as design §9 writes it, independent of the implementation's table.
WAYPOINTS = np.array([
    (0, 0, 1.5), (1, 0, 1.5), (1, 1, 1.5), (0, 1, 1.5),
    (0, 0, 2.0), (1, 0, 2.0), (1, 1, 2.0), (0, 1, 2.0),
], dtype=float)
MOVES = [(4.0 + 8.0 * i, 6.0 + 8.0 * i) for i in range(7)]          # (start, end) of move i
HOLDS = [(0.0, 4.0)] + [(6.0 + 8.0 * i, 12.0 + 8.0 * i) for i in range(6)] + [(54.0, 65.0)]
STAIR_JOINS = sorted({t for seg in MOVES for t in seg})
RAMP_END_S = 4.0

FD_STEP_S = 1e-5


def central_difference(ref: PayloadReference, t: float, h: float = FD_STEP_S) -> np.ndarray:
    """(4, 3): d/dt of rows 0..3 of sample(t) by central differences."""
    return (ref.sample(t + h)[:4] - ref.sample(t - h)[:4]) / (2.0 * h)


@functools.lru_cache(maxsize=128)  # references are frozen and hashable
def peaks(ref: PayloadReference) -> np.ndarray:
    """(6,) peak |d^k p / dt^k| for k = 0..4 over the reference, and an estimate for k = 5.

    From a dense grid; the 5th derivative from difference quotients of the snap (a lower
    bound by the mean-value theorem, hence the factor 2).
    """
    times = np.linspace(0.0, ref.duration_s, 4001)
    samples = ref.sample_many(times)
    k5 = np.abs(np.diff(samples[:, 4], axis=0)).max() / (times[1] - times[0])
    return np.append(np.abs(samples).max(axis=(0, 2)), 2.0 * k5)


def assert_derivatives_match(ref: PayloadReference, t: float, h: float = FD_STEP_S) -> None:
    """Rows 1..4 of sample(t) equal central differences of rows 0..3.

    With h at most 1e-4 of the path's time scale, the truncation error (~ h^2 |d^(k+3)| / 6)
    and round-off are below 1e-6 of each row's peak magnitude; a wrong or missing term is
    off by a sizeable fraction of it, so 1e-5 of the peak separates the two.
    """
    allowed = 1e-5 * peaks(ref)[1:5, None] + 1e-9
    err = np.abs(central_difference(ref, t, h) - ref.sample(t)[1:])
    assert np.all(err <= allowed), (
        f"t = {t}: finite-difference mismatch per row {err.max(axis=1)}, "
        f"allowed {allowed.ravel()}")


# --------------------------------------------------------------------------- polynomial
def test_sigma_is_the_rest_to_rest_c4_polynomial() -> None:
    c = np.array(SIGMA_COEFS)
    assert c.size == 10  # degree 9: the lowest with 10 boundary conditions
    assert P.polyval(0.0, c) == 0.0
    assert P.polyval(1.0, c) == pytest.approx(1.0, abs=1e-12)
    for k in range(1, 5):
        ck = P.polyder(c, k)
        assert P.polyval(0.0, ck) == 0.0
        assert P.polyval(1.0, ck) == pytest.approx(0.0, abs=1e-9)
    # sigma' = 630 tau^4 (1 - tau)^4
    expected = 630.0 * P.polymul([0, 0, 0, 0, 1], P.polypow([1, -1], 4))
    np.testing.assert_allclose(P.polyder(c), expected[:9], atol=1e-9)
    assert P.polyval(1.0, SIGMA_INTEGRAL_COEFS) == pytest.approx(0.5)


@given(st.floats(0.0, 1.0))
def test_sigma_kernels_match_numpy(tau: float) -> None:
    got = sigma_derivatives(tau)
    for k in range(5):
        assert got[k] == pytest.approx(P.polyval(tau, P.polyder(SIGMA_COEFS, k)), abs=1e-9)
    assert sigma_integral(tau) == pytest.approx(P.polyval(tau, SIGMA_INTEGRAL_COEFS), abs=1e-12)


def test_sigma_clips_outside_unit_interval() -> None:
    assert sigma_derivatives(-0.5) == (0.0, 0.0, 0.0, 0.0, 0.0)
    assert sigma_derivatives(1.5) == (1.0, 0.0, 0.0, 0.0, 0.0)
    assert sigma_integral(-1.0) == 0.0 and sigma_integral(2.0) == 0.5


# --------------------------------------------------------------------------- interface
@pytest.mark.parametrize("name", REFERENCE_NAMES)
def test_named_references_sample_shape_and_fresh_arrays(name: str) -> None:
    ref = make_reference(name)
    assert isinstance(ref, PayloadReference)
    assert ref.name == name
    out = ref.sample(1.0)
    assert out.shape == (5, 3) and out.dtype == np.float64 and np.all(np.isfinite(out))
    out[:] = 99.0  # a caller scribbling on its sample must not change the reference
    assert not np.any(ref.sample(1.0) == 99.0)
    many = ref.sample_many([0.0, 1.0, 2.5])
    assert many.shape == (3, 5, 3)
    np.testing.assert_array_equal(many[2], ref.sample(2.5))


def test_reference_names_and_durations() -> None:
    assert REFERENCE_NAMES == ("hover", "staircase", "figure8")
    hz = SystemParams().rates.control_hz
    expected = {"hover": (20.0, 0.0), "staircase": (65.0, 0.0), "figure8": (20.0, 4.0)}
    for name, (duration, metrics_start) in expected.items():
        ref = make_reference(name)
        assert ref.duration_s == duration and ref.metrics_start_s == metrics_start
    assert round(make_reference("staircase").duration_s * hz) == 13_000


def test_overrides_reach_the_reference() -> None:
    assert make_reference("hover", duration_s=7.0).duration_s == 7.0
    f8 = make_reference("figure8", ramp_s=2.0, num_periods=2, period_s=3.0)
    assert f8.duration_s == 8.0 and f8.metrics_start_s == 2.0
    st8 = make_reference("staircase", waypoints_m=[(0, 0, 1), (0, 0, 2)], final_hold_s=0.0)
    assert st8.duration_s == 4.0 + 2.0 + 6.0


def test_references_are_frozen() -> None:
    ref = make_reference("figure8")
    with pytest.raises(AttributeError):
        ref.ramp_s = 1.0  # type: ignore[misc]


# --------------------------------------------------------------------------- hover
def test_hover_holds_point_at_rest() -> None:
    ref = HoverReference(position_m=(0.5, -0.2, 1.0))
    for t in (-1.0, 0.0, 3.3, 20.0, 25.0):
        out = ref.sample(t)
        np.testing.assert_array_equal(out[0], [0.5, -0.2, 1.0])
        np.testing.assert_array_equal(out[1:], 0.0)
    np.testing.assert_array_equal(make_reference("hover").sample(0.0)[0], [0.0, 0.0, 1.5])


# --------------------------------------------------------------------------- staircase
def test_staircase_segments_follow_spec_timeline() -> None:
    ref = make_reference("staircase")
    assert isinstance(ref, StaircaseReference)
    bounds = sorted({0.0, 65.0, *STAIR_JOINS})
    assert ref.segment_bounds_s == tuple(bounds)


def test_staircase_holds_each_waypoint_at_rest() -> None:
    ref = make_reference("staircase")
    for i, (t0, t1) in enumerate(HOLDS):
        for t in np.linspace(t0, t1, 13):
            out = ref.sample(float(t))
            np.testing.assert_allclose(out[0], WAYPOINTS[i], atol=1e-12, err_msg=f"t={t}")
            np.testing.assert_allclose(out[1:], 0.0, atol=1e-9, err_msg=f"t={t}")
    np.testing.assert_array_equal(ref.sample(-3.0)[0], WAYPOINTS[0])
    np.testing.assert_array_equal(ref.sample(100.0)[0], WAYPOINTS[-1])


def test_staircase_moves_along_straight_lines() -> None:
    ref = make_reference("staircase")
    for i, (t0, t1) in enumerate(MOVES):
        a, b = WAYPOINTS[i], WAYPOINTS[i + 1]
        prev = -1.0
        for t in np.linspace(t0, t1, 41):
            p = ref.sample(float(t))[0]
            lam = float(np.dot(p - a, b - a) / np.dot(b - a, b - a))
            np.testing.assert_allclose(p, a + lam * (b - a), atol=1e-12)
            assert lam >= prev - 1e-12  # monotone progress, no overshoot
            prev = lam
        assert ref.sample(0.5 * (t0 + t1))[0] == pytest.approx(0.5 * (a + b))
        # Rest-to-rest 9th-order move of length T: peak speed 630/256 |b - a| / T at mid-move.
        v_mid = np.linalg.norm(ref.sample(0.5 * (t0 + t1))[1])
        assert v_mid == pytest.approx(630.0 / 256.0 * np.linalg.norm(b - a) / (t1 - t0))


def _interior_times(segments: list[tuple[float, float]], fractions=(0.1, 0.37, 0.5, 0.83)):
    return [t0 + f * (t1 - t0) for t0, t1 in segments for f in fractions]


@pytest.mark.parametrize("t", _interior_times(MOVES) + _interior_times(HOLDS[:3]))
def test_staircase_derivatives_match_finite_differences(t: float) -> None:
    assert_derivatives_match(make_reference("staircase"), t)


@given(st.floats(0.0, 65.0))
def test_staircase_derivatives_match_finite_differences_anywhere(t: float) -> None:
    # The fifth derivative jumps at the joins, so keep the stencil off them.
    assume(min(abs(t - j) for j in STAIR_JOINS) > 3 * FD_STEP_S)
    assert_derivatives_match(make_reference("staircase"), t)


def assert_continuous_at(ref: PayloadReference, t_join: float, eps: float = 1e-9) -> None:
    """Left and right limits (t_join -/+ eps) of every row agree.

    Row k of a C4 path may change by 2 eps |d^(k+1)| across the gap (bounded by twice the
    peak), plus round-off; a C3 join instead (7th-order polynomial) would make the snap
    jump by ~50 m/s^4 on the default staircase, 1e7 times the allowance.
    """
    left, right = ref.sample(t_join - eps), ref.sample(t_join + eps)
    pk = peaks(ref)
    for k in range(5):
        atol = 4.0 * eps * pk[k + 1] + 1e-12 * (1.0 + pk[k])
        np.testing.assert_allclose(left[k], right[k], rtol=0, atol=atol,
                                   err_msg=f"row {k} at t = {t_join}")


@pytest.mark.parametrize("t_join", STAIR_JOINS)
def test_staircase_continuous_at_joins(t_join: float) -> None:
    assert_continuous_at(make_reference("staircase"), t_join)


@settings(max_examples=40, deadline=None)
@given(
    waypoints=st.lists(st.tuples(*[st.floats(-3, 3)] * 3), min_size=1, max_size=5),
    initial=st.floats(0.0, 3.0), move=st.floats(0.5, 4.0), hold=st.floats(0.0, 3.0),
    final=st.floats(0.1, 3.0), frac=st.floats(0.0, 1.0),
)
def test_random_staircases_are_smooth_and_consistent(waypoints, initial, move, hold, final,
                                                     frac) -> None:
    ref = StaircaseReference(waypoints_m=waypoints, initial_hold_s=initial, move_s=move,
                             hold_s=hold, final_hold_s=final)
    n = len(waypoints)
    assert ref.duration_s == pytest.approx(initial + (n - 1) * (move + hold) + final)
    joins = ref.segment_bounds_s
    for t_join in joins[1:-1]:
        assert_continuous_at(ref, t_join)
    t = frac * ref.duration_s
    h = 2e-5 * move  # the step follows the path's time scale
    assume(min(abs(t - j) for j in joins) > 3 * h)
    assert_derivatives_match(ref, t, h=h)
    np.testing.assert_allclose(ref.sample(ref.duration_s)[0], waypoints[-1], atol=1e-12)


# --------------------------------------------------------------------------- figure8
def closed_form(t: float) -> np.ndarray:
    """Paper 5.2.2: x = 1.5 sin(pi t / 2), y = 0.7 sin(pi t), z = 1.5, and derivatives."""
    wx, wy = 0.5 * math.pi, math.pi
    out = np.zeros((5, 3))
    for k in range(5):
        out[k, 0] = 1.5 * wx**k * math.sin(wx * t + k * math.pi / 2)
        out[k, 1] = 0.7 * wy**k * math.sin(wy * t + k * math.pi / 2)
    out[0, 2] = 1.5
    return out


def test_figure8_starts_at_rest_at_the_hover_point() -> None:
    ref = make_reference("figure8")
    out = ref.sample(0.0)
    np.testing.assert_allclose(out[0], [0.0, 0.0, 1.5], atol=1e-12)
    np.testing.assert_array_equal(out[1:], 0.0)
    np.testing.assert_allclose(ref.sample(-2.0), out, atol=1e-15)
    # Leaves rest smoothly: snap grows first, the others follow.
    early = ref.sample(0.05)
    assert np.linalg.norm(early[1]) < 1e-6 and np.linalg.norm(early[4]) > 0.0


@given(st.floats(RAMP_END_S, 20.0))
def test_figure8_matches_closed_form_after_the_ramp(t: float) -> None:
    np.testing.assert_allclose(make_reference("figure8").sample(t), closed_form(t),
                               rtol=1e-12, atol=1e-9)


def test_figure8_peak_lateral_acceleration() -> None:
    acc = make_reference("figure8").sample_many(np.linspace(4.0, 20.0, 3201))[:, 2]
    assert np.abs(acc[:, 1]).max() == pytest.approx(0.7 * math.pi**2, rel=1e-4)  # design §5.4: 6.9
    assert np.abs(acc[:, 0]).max() == pytest.approx(1.5 * (math.pi / 2) ** 2, rel=1e-4)


@pytest.mark.parametrize("t", [0.01, 0.5, 1.3, 2.0, 2.9, 3.7, 3.99, 4.01, 5.2, 9.9, 15.0, 19.5])
def test_figure8_derivatives_match_finite_differences(t: float) -> None:
    assert_derivatives_match(make_reference("figure8"), t)


@given(st.floats(-1.0, 21.0))
def test_figure8_derivatives_match_finite_differences_anywhere(t: float) -> None:
    # The 5th derivative of position jumps at 0 and at the ramp end: keep the stencil off.
    assume(abs(t) > 3 * FD_STEP_S and abs(t - RAMP_END_S) > 3 * FD_STEP_S)
    assert_derivatives_match(make_reference("figure8"), t)


@pytest.mark.parametrize("t_join", [0.0, RAMP_END_S])
def test_figure8_continuous_at_ramp_ends(t_join: float) -> None:
    assert_continuous_at(make_reference("figure8"), t_join)


@settings(max_examples=40, deadline=None)
@given(ax=st.floats(0.0, 2.0), ay=st.floats(0.0, 2.0), period=st.floats(2.0, 10.0),
       ramp=st.floats(0.5, 8.0), frac=st.floats(0.0, 1.0))
def test_random_figure8s_are_smooth_and_start_at_rest(ax, ay, period, ramp, frac) -> None:
    ref = Figure8Reference(amplitude_x_m=ax, amplitude_y_m=ay, period_s=period, ramp_s=ramp,
                           center_m=(0.3, -0.4, 1.2))
    np.testing.assert_array_equal(ref.sample(0.0)[1:], 0.0)
    assert_continuous_at(ref, ramp)
    t = frac * ref.duration_s
    h = 2e-5 * min(ramp, period)
    assume(abs(t) > 3 * h and abs(t - ramp) > 3 * h)
    assert_derivatives_match(ref, t, h=h)
    # After the ramp the phase is t itself.
    t_after = ramp + frac * period
    w = 2 * math.pi / period
    assert ref.sample(t_after)[0, 0] == pytest.approx(0.3 + ax * math.sin(w * t_after), abs=1e-9)
    assert ref.sample(t_after)[1, 1] == pytest.approx(
        ay * 2 * w * math.cos(2 * w * t_after), abs=1e-9)


def test_figure8_without_ramp_is_the_closed_form_everywhere() -> None:
    ref = make_reference("figure8", ramp_s=0.0)
    assert ref.metrics_start_s == 0.0
    for t in (-0.5, 0.0, 1.0, 3.0):
        np.testing.assert_allclose(ref.sample(t), closed_form(t), atol=1e-9)


# --------------------------------------------------------------------------- validation
def test_unknown_name_lists_allowed_names() -> None:
    with pytest.raises(ValueError, match="circle") as exc:
        make_reference("circle")
    for name in REFERENCE_NAMES:
        assert name in str(exc.value)


def test_unknown_override_is_rejected_with_allowed_keys() -> None:
    with pytest.raises(ValueError, match="amplitude_z_m") as exc:
        make_reference("figure8", amplitude_z_m=1.0)
    assert "amplitude_x_m" in str(exc.value)
    with pytest.raises(ValueError, match="duration_s"):
        make_reference("staircase", duration_s=10.0)  # derived, not settable


@pytest.mark.parametrize(
    ("name", "overrides", "field"),
    [
        ("hover", {"duration_s": 0.0}, "duration_s"),
        ("hover", {"duration_s": float("inf")}, "duration_s"),
        ("hover", {"position_m": (0.0, 0.0)}, "position_m"),
        ("hover", {"position_m": (0.0, float("nan"), 1.0)}, "position_m"),
        ("staircase", {"move_s": 0.0}, "move_s"),
        ("staircase", {"hold_s": -1.0}, "hold_s"),
        ("staircase", {"initial_hold_s": float("nan")}, "initial_hold_s"),
        ("staircase", {"final_hold_s": "5"}, "final_hold_s"),
        ("staircase", {"move_s": True}, "move_s"),
        ("staircase", {"waypoints_m": [(0.0, 0.0)]}, "waypoints_m"),
        ("staircase", {"waypoints_m": []}, "waypoints_m"),
        ("staircase", {"waypoints_m": [(0.0, 0.0, float("inf"))]}, "waypoints_m"),
        ("staircase", {"waypoints_m": [(0, 0, 1)], "initial_hold_s": 0.0, "final_hold_s": 0.0},
         "final_hold_s"),
        ("figure8", {"period_s": 0.0}, "period_s"),
        ("figure8", {"num_periods": -1}, "num_periods"),
        ("figure8", {"ramp_s": -0.1}, "ramp_s"),
        ("figure8", {"amplitude_x_m": -1.0}, "amplitude_x_m"),
        ("figure8", {"amplitude_y_m": float("nan")}, "amplitude_y_m"),
        ("figure8", {"center_m": "origin"}, "center_m"),
        ("staircase", {"move_s": 1e-4}, "move_s"),
        ("figure8", {"ramp_s": 1e-4}, "ramp_s"),
        ("figure8", {"period_s": 1e-4}, "period_s"),
        ("figure8", {"amplitude_x_m": 1e4}, "amplitude_x_m"),
    ],
)
def test_bad_parameters_name_the_field(name: str, overrides: dict, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        make_reference(name, **overrides)


@pytest.mark.parametrize("name", REFERENCE_NAMES)
@pytest.mark.parametrize("t", [float("nan"), float("inf")])
def test_non_finite_time_is_rejected(name: str, t: float) -> None:
    with pytest.raises(ValueError, match="t must be"):
        make_reference(name).sample(t)


def test_direct_construction_rejects_unknown_keywords() -> None:
    with pytest.raises(TypeError):
        HoverReference(position=(0, 0, 1))  # type: ignore[call-arg]


def test_tiny_holds_stay_finite() -> None:
    # A hold shorter than any time step must not divide by its duration (NaN found by
    # hypothesis in an earlier version).
    ref = StaircaseReference(waypoints_m=[(0, 0, 0), (0, 0, 1)], initial_hold_s=5e-324,
                             hold_s=1e-300, final_hold_s=1.0)
    for t in (0.0, 5e-324, 1e-300, 0.5, 3.0):
        assert np.all(np.isfinite(ref.sample(t)))
