"""MovingAverageReference against its definition: the window mean of the reference."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from slung_env.scenarios.reference_smoothing import MovingAverageReference, smoothed
from slung_env.scenarios.references import PayloadReference, make_reference

H = 0.1
ONSET_S = 4.0  # the default staircase's first move starts here (initial_hold_s)


def _window_mean(reference, t, h, nodes=64, pieces=40):
    """(5, 3) mean of reference.sample over [t - h, t + h], composite Gauss-Legendre."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    edges = np.linspace(t - h, t + h, pieces + 1)
    total = np.zeros((5, 3))
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        for xi, wi in zip(x, w, strict=True):
            total += wi * (b - a) / 2 * reference.sample(0.5 * (a + b) + 0.5 * (b - a) * xi)
    return total / (2 * h)


class _Quartic(PayloadReference):
    """p(t) = c0 + c1 t + ... + c4 t^4 per axis, for every real t (not at rest at 0)."""

    name = "quartic"
    duration_s = 10.0
    metrics_start_s = 0.0

    def __init__(self, coeffs):
        self.coeffs = np.asarray(coeffs, dtype=float)  # (5, 3): row j multiplies t^j

    def sample(self, t):
        out = np.zeros((5, 3))
        for k in range(5):
            for j in range(k, 5):
                fall = np.prod(np.arange(j, j - k, -1)) if k else 1.0
                out[k] += self.coeffs[j] * fall * t ** (j - k)
        return out


@pytest.mark.parametrize("name, times", [
    ("staircase", [3.95, 4.0, 4.05, 5.0, 5.93, 6.0, 30.07]),
    ("figure8", [0.5, 3.0, 12.3, 20.0])])
def test_sample_is_the_window_mean(name, times):
    ref = make_reference(name)
    avg = MovingAverageReference(ref, H)
    for t in times:
        expected, got = _window_mean(ref, t, H), avg.sample(t)
        scale = np.abs(expected).max(axis=1, keepdims=True) + 1e-3
        # velocity .. snap: exact; position: Euler-Maclaurin, within a few um (dropping its
        # L^3 / 720 term alone costs 1e-4 m on the figure-eight)
        np.testing.assert_allclose(got[1:] / scale[1:], expected[1:] / scale[1:], atol=1e-9,
                                   err_msg=f"{name} t={t}")
        np.testing.assert_allclose(got[0], expected[0], atol=1e-5, err_msg=f"{name} t={t}")


@settings(max_examples=30, deadline=None)
@given(coeffs=st.lists(st.floats(-2.0, 2.0), min_size=15, max_size=15),
       t=st.floats(-0.5, 3.0), h=st.floats(0.01, 1.0))
def test_polynomial_mean_is_exact_before_and_after_start(coeffs, t, h):
    """A quartic is continued exactly before t = 0 (its Taylor polynomial is itself), and
    Euler-Maclaurin is exact on it: the mean matches the analytic window mean everywhere."""
    ref = _Quartic(np.reshape(coeffs, (5, 3)))
    expected = _window_mean(ref, t, h, nodes=8, pieces=1)
    np.testing.assert_allclose(MovingAverageReference(ref, h).sample(t), expected,
                               rtol=1e-9, atol=1e-9)


def test_a_reference_at_rest_stays_put_before_it_starts():
    ref = make_reference("staircase")
    out = MovingAverageReference(ref, H).sample(0.0)
    np.testing.assert_allclose(out[0], ref.sample(0.0)[0], atol=1e-15)
    np.testing.assert_allclose(out[1:], 0.0, atol=1e-15)


def _fifth_derivative(reference, t, step=1e-6):
    return (reference.sample(t + step)[4] - reference.sample(t - step)[4]) / (2 * step)


def test_move_onset_becomes_c5():
    """The C4 staircase's 5th derivative steps at the move onset; the averaged one is
    continuous where the window's leading edge crosses the onset (it ramps from 0)."""
    ref = make_reference("staircase")
    avg = MovingAverageReference(ref, H)
    base_step = _fifth_derivative(ref, ONSET_S + 1e-4) - _fifth_derivative(ref, ONSET_S - 1e-4)
    assert np.abs(base_step).max() > 1.0  # the step this smoothing is for
    before = _fifth_derivative(avg, ONSET_S - H - 1e-4)
    after = _fifth_derivative(avg, ONSET_S - H + 1e-4)
    assert np.abs(after - before).max() < 1e-3 * np.abs(base_step).max()


def test_deviation_is_h_squared_over_six_times_acceleration():
    """The price of the window on a smooth path: r_h - r = h^2 / 6 r'' + O(h^4)."""
    ref = make_reference("figure8")
    for t in (13.0, 14.5, 17.3):
        r = ref.sample(t)
        assert np.abs(r[2]).max() > 1.0
        dev = MovingAverageReference(ref, H).sample(t)[0] - r[0]
        np.testing.assert_allclose(dev, H**2 / 6 * r[2], atol=0.03 * H**2 / 6 * np.abs(r[2]).max())


def test_metadata_is_the_wrapped_references():
    ref = make_reference("staircase")
    avg = MovingAverageReference(ref, H)
    assert (avg.name, avg.duration_s, avg.metrics_start_s) == (
        ref.name, ref.duration_s, ref.metrics_start_s)


@pytest.mark.parametrize("h", [0.0, -0.1, float("nan"), 1.5, "0.1"])
def test_bad_half_width_names_the_field(h):
    with pytest.raises(ValueError, match=r"half_width_s must be a number in \(0, 1\]"):
        MovingAverageReference(make_reference("hover"), h)


def test_bad_reference_and_time_are_refused():
    with pytest.raises(ValueError, match="sample"):
        MovingAverageReference(object(), H)
    with pytest.raises(ValueError, match="finite time"):
        MovingAverageReference(make_reference("hover"), H).sample(float("inf"))


def test_smoothed_leaves_arrays_and_zero_width_alone():
    ref = make_reference("hover")
    table = ref.sample(0.0)
    assert smoothed(table, H) is table
    assert smoothed(ref, 0.0) is ref
    assert isinstance(smoothed(ref, H), MovingAverageReference)
