"""Waypoint and Lissajous references: analytic derivatives, rest starts, bulk sampling."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from slung_env.scenarios import Figure8Reference, PayloadReference, make_reference
from slung_env.scenarios.path_references import (
    SIGMA_PEAK_ACCELERATION,
    LissajousReference,
    WaypointsReference,
)

point = st.tuples(st.floats(-2, 2), st.floats(-2, 2), st.floats(0.5, 3))


def central_difference(ref: PayloadReference, t: float, h: float) -> np.ndarray:
    """(4, 3): d/dt of rows 0..3 of sample(t) by central differences."""
    return (ref.sample(t + h)[:4] - ref.sample(t - h)[:4]) / (2.0 * h)


def row_peaks(ref: PayloadReference) -> np.ndarray:
    """(5,) peak |d^k p / dt^k| over a dense grid of the whole reference."""
    return np.abs(ref.sample_many(np.linspace(0.0, ref.duration_s, 4001))).max(axis=(0, 2))


def assert_derivatives_match(ref: PayloadReference, t: float, h: float) -> None:
    """Rows 1..4 of sample(t) equal central differences of rows 0..3, to 1e-5 of each
    row's peak (a missing or wrong term is off by a sizeable fraction of the peak)."""
    allowed = 1e-5 * row_peaks(ref)[1:5, None] + 1e-9
    err = np.abs(central_difference(ref, t, h) - ref.sample(t)[1:])
    assert np.all(err <= allowed), f"t = {t}: per-row error {err.max(axis=1)}, allowed " \
                                   f"{allowed.ravel()}"


def lissajous(**kw) -> LissajousReference:
    base = dict(amplitude_m=(1.2, 0.8, 0.2), phase_rad=(0.3, 1.1, -0.7),
                center_m=(0.1, -0.2, 1.6), period_s=5.0, frequency_ratio=2, num_periods=3.0,
                ramp_s=3.5)
    base.update(kw)
    return LissajousReference(**base)


# --------------------------------------------------------------------------- lissajous
def test_lissajous_with_the_figure8_parameters_is_the_figure8() -> None:
    f8 = Figure8Reference()
    ref = LissajousReference(amplitude_m=(1.5, 0.7, 0.0), center_m=(0.0, 0.0, 1.5),
                             period_s=4.0, frequency_ratio=2, num_periods=4.0, ramp_s=4.0)
    times = np.linspace(-1.0, 21.0, 2001)
    np.testing.assert_allclose(ref.sample_many(times), f8.sample_many(times), atol=1e-12)
    assert ref.duration_s == f8.duration_s and ref.metrics_start_s == f8.metrics_start_s


def test_lissajous_after_the_ramp_is_the_closed_form() -> None:
    ref = lissajous()
    w = 2.0 * math.pi / 5.0
    oms = np.array([w, 2.0 * w, w])
    for t in (3.5, 4.0, 7.3, 18.4):
        got = ref.sample(t)
        for k in range(5):
            want = np.array([(0.1, -0.2, 1.6)[j] * (k == 0)
                             + (1.2, 0.8, 0.2)[j] * oms[j] ** k
                             * math.sin(oms[j] * t + (0.3, 1.1, -0.7)[j] + k * math.pi / 2)
                             for j in range(3)])
            np.testing.assert_allclose(got[k], want, atol=1e-9 * max(1.0, oms.max() ** k))


def test_lissajous_starts_at_rest() -> None:
    d = lissajous().sample(0.0)
    np.testing.assert_allclose(d[1:], 0.0, atol=1e-12)
    assert np.linalg.norm(lissajous().sample(0.5)[1]) > 1e-3  # and then moves


@settings(max_examples=40, deadline=None)
@given(amp=st.tuples(st.floats(0, 2), st.floats(0, 2), st.floats(0, 0.5)),
       phase=st.tuples(*[st.floats(-4, 4)] * 3), period=st.floats(2.0, 12.0),
       k=st.sampled_from([1, 2]), ramp=st.floats(1.0, 6.0), frac=st.floats(0.0, 1.0))
def test_lissajous_derivatives_match_finite_differences(amp, phase, period, k, ramp,
                                                        frac) -> None:
    ref = lissajous(amplitude_m=amp, phase_rad=phase, period_s=period, frequency_ratio=k,
                    ramp_s=ramp)
    assume(max(amp) > 1e-3)
    t = frac * ref.duration_s
    h = 2e-5 * min(period / k, ramp)
    assume(abs(t - ramp) > 3 * h and t > 3 * h)  # snap has a kink at the ramp's end
    assert_derivatives_match(ref, t, h)


@pytest.mark.parametrize("kw, field", [
    ({"amplitude_m": (1.0, -0.1, 0.0)}, "amplitude_m"),
    ({"amplitude_m": (1.0, 0.1)}, "amplitude_m"),
    ({"phase_rad": (0.0, math.nan, 0.0)}, "phase_rad"),
    ({"period_s": 0.0}, "period_s"),
    ({"frequency_ratio": 0}, "frequency_ratio"),
    ({"num_periods": 0.0}, "num_periods"),
    ({"ramp_s": -1.0}, "ramp_s"),
])
def test_lissajous_bad_parameters_name_the_field(kw, field) -> None:
    with pytest.raises(ValueError, match=f"LissajousReference.{field}"):
        lissajous(**kw)


# --------------------------------------------------------------------------- waypoints
def test_waypoints_timeline_holds_and_moves() -> None:
    wps = [(0.0, 0.0, 1.0), (1.0, 0.0, 1.0), (1.0, 2.0, 2.0)]
    ref = WaypointsReference(waypoints_m=wps, move_s=(2.0, 3.0), hold_s=(1.0, 0.0, 2.5))
    assert ref.duration_s == pytest.approx(8.5)
    for t, p in ((0.0, wps[0]), (1.0, wps[0]), (3.0, wps[1]), (6.0, wps[2]), (8.5, wps[2])):
        d = ref.sample(t)
        np.testing.assert_allclose(d[0], p, atol=1e-12)
        np.testing.assert_allclose(d[1:], 0.0, atol=1e-9)
    # Halfway through the first move: half the way, at peak speed D * sigma'(1/2) / T.
    mid = ref.sample(2.0)
    np.testing.assert_allclose(mid[0], (0.5, 0.0, 1.0), atol=1e-12)
    assert mid[1, 0] == pytest.approx(1.0 * 630.0 / 256.0 / 2.0)


def test_sigma_peak_acceleration_is_the_peak_of_a_move() -> None:
    d, move = 2.0, 1.7
    ref = WaypointsReference(waypoints_m=[(0, 0, 1), (d, 0, 1)], move_s=(move,),
                             hold_s=(0.0, 0.0))
    acc = ref.sample_many(np.linspace(0.0, move, 200_001))[:, 2, 0]
    assert np.abs(acc).max() == pytest.approx(d * SIGMA_PEAK_ACCELERATION / move**2, rel=1e-8)
    assert SIGMA_PEAK_ACCELERATION == pytest.approx(9.372, abs=1e-3)


@settings(max_examples=40, deadline=None)
@given(points=st.lists(point, min_size=2, max_size=6), data=st.data(),
       frac=st.floats(0.0, 1.0))
def test_random_waypoints_are_smooth_and_derivatives_analytic(points, data, frac) -> None:
    n = len(points)
    moves = data.draw(st.lists(st.floats(0.5, 5.0), min_size=n - 1, max_size=n - 1))
    holds = data.draw(st.lists(st.floats(0.0, 3.0), min_size=n, max_size=n))
    ref = WaypointsReference(waypoints_m=points, move_s=moves, hold_s=holds)
    assert ref.duration_s == pytest.approx(sum(moves) + sum(holds))
    joins = np.cumsum([0.0] + [x for pair in zip(holds, [*moves, 0.0], strict=True)
                               for x in pair])
    for tj in joins[1:-1]:  # position and four derivatives continuous at every join
        np.testing.assert_allclose(ref.sample(tj - 1e-9), ref.sample(tj + 1e-9),
                                   atol=1e-5 * (1 + row_peaks(ref).max()))
    np.testing.assert_allclose(ref.sample(ref.duration_s)[0], points[-1], atol=1e-12)
    t = frac * ref.duration_s
    h = 2e-5 * min(moves)
    assume(np.min(np.abs(joins - t)) > 3 * h)
    assert_derivatives_match(ref, t, h)


@pytest.mark.parametrize("kw, field", [
    ({"move_s": (1.0,)}, "move_s"),
    ({"move_s": (1.0, 0.0)}, "move_s"),
    ({"hold_s": (1.0, -1.0, 0.0)}, "hold_s"),
    ({"hold_s": (1.0, 1.0)}, "hold_s"),
    ({"waypoints_m": [(0, 0), (1, 1), (2, 2)]}, "waypoints_m"),
])
def test_waypoints_bad_parameters_name_the_field(kw, field) -> None:
    base = dict(waypoints_m=[(0, 0, 1), (1, 0, 1), (1, 1, 1)], move_s=(1.0, 1.0),
                hold_s=(0.0, 1.0, 1.0))
    base.update(kw)
    with pytest.raises(ValueError, match=f"WaypointsReference.{field}"):
        WaypointsReference(**base)


def test_single_waypoint_needs_a_hold() -> None:
    with pytest.raises(ValueError, match="hold_s"):
        WaypointsReference(waypoints_m=[(0, 0, 1)], move_s=(), hold_s=(0.0,))
    ref = WaypointsReference(waypoints_m=[(0, 0, 1)], move_s=(), hold_s=(2.0,))
    np.testing.assert_allclose(ref.sample(1.0)[0], (0, 0, 1))


# --------------------------------------------------------------------------- bulk sampling
@pytest.mark.parametrize("ref", [
    make_reference("hover"), make_reference("staircase"), make_reference("figure8"),
    make_reference("figure8", ramp_s=0.0), lissajous(), lissajous(ramp_s=0.0),
    WaypointsReference(waypoints_m=[(0, 0, 1), (1, 0, 1), (1, 1, 2)], move_s=(2.0, 3.0),
                       hold_s=(1.0, 0.0, 2.5)),
], ids=lambda r: r.name)
def test_sample_many_is_sample_at_each_time(ref: PayloadReference) -> None:
    times = np.linspace(-1.0, ref.duration_s + 1.0, 777)
    many = ref.sample_many(times)
    assert many.shape == (777, 5, 3)
    np.testing.assert_array_equal(many, np.stack([ref.sample(t) for t in times]))
    many[:] = 0.0  # a fresh array: the reference is unchanged
    assert np.array_equal(ref.sample_many(times[:3]), np.stack([ref.sample(t)
                                                                for t in times[:3]]))


@pytest.mark.parametrize("bad", [[0.0, math.nan], [[0.0, 1.0]], [math.inf]])
def test_sample_many_rejects_bad_times(bad) -> None:
    for ref in (make_reference("staircase"), lissajous()):
        with pytest.raises(ValueError, match="times_s"):
            ref.sample_many(bad)
