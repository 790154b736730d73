"""Adaptive tuning: projections keep H SPD within bounds and the bandwidth within bounds."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from slung_env.control.adaptation import AdaptationConfig, AdaptiveTuner, lyapunov_matrices

GAINS = [np.array([16.0, 32.0, 24.0, 8.0])] * 3 + [np.array([4.0, 4.0])] * 3


def test_lyapunov_matrices_solve_the_equation():
    for k, p in zip(GAINS, lyapunov_matrices(GAINS), strict=True):
        r = len(k)
        a = np.zeros((r, r))
        a[:-1, 1:] = np.eye(r - 1)
        a[-1] = -k
        np.testing.assert_allclose(a.T @ p + p @ a, -np.eye(r), atol=1e-9)
        assert np.all(np.linalg.eigvalsh(p) > 0)
    with pytest.raises(ValueError, match="not Hurwitz"):
        lyapunov_matrices([np.array([-1.0, 1.0])])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-5, 5), min_size=18, max_size=18),
       st.lists(st.floats(-3, 3), min_size=36, max_size=36), st.integers(1, 200))
def test_projections_hold_for_any_inputs(errs, ups, cycles):
    cfg = AdaptationConfig(period_cycles=1)
    tuner = AdaptiveTuner(cfg, np.eye(6), GAINS)
    chains = [np.array(errs[3 * c:3 * c + len(GAINS[c])] + [0.0] * 4)[:len(GAINS[c])]
              for c in range(6)]
    u = np.array(ups).reshape(6, 6)
    upsilon = u @ u.T  # PSD like A^T diag(mu) A
    for _ in range(cycles):
        tuner.observe(chains, upsilon)
        vals = np.linalg.eigvalsh(tuner.h)
        assert vals.min() >= cfg.h_min - 1e-9 and vals.max() <= cfg.h_max + 1e-9
        np.testing.assert_allclose(tuner.h, tuner.h.T)
        assert cfg.bandwidth_min <= tuner.bandwidth <= cfg.bandwidth_max


def test_error_raises_bandwidth_and_leak_returns_to_nominal():
    cfg = AdaptationConfig(period_cycles=10)
    tuner = AdaptiveTuner(cfg, np.eye(6), GAINS)
    big = [np.r_[0.1, np.zeros(len(k) - 1)] for k in GAINS]
    for _ in range(500):
        tuner.observe(big, None)
    assert tuner.bandwidth > 1.2
    assert np.linalg.eigvalsh(tuner.h).min() > 1.0  # H grew with the error energy
    zero = [np.zeros(len(k)) for k in GAINS]
    for _ in range(20000):
        tuner.observe(zero, None)
    assert tuner.bandwidth == pytest.approx(1.0, abs=1e-3)
    np.testing.assert_allclose(tuner.h, np.eye(6), atol=1e-3)


def test_update_only_every_period():
    tuner = AdaptiveTuner(AdaptationConfig(period_cycles=10), np.eye(6), GAINS)
    chains = [np.ones(len(k)) for k in GAINS]
    updates = [tuner.observe(chains, None) for _ in range(30)]
    assert sum(updates) == 3 and updates[9] and updates[19] and updates[29]


@pytest.mark.parametrize("kwargs, field", [
    ({"period_cycles": 0}, "period_cycles"), ({"h_min": 0.0}, "h_min"),
    ({"bandwidth_min": 1.2}, "bandwidth_min"), ({"rho_k": -1.0}, "rho_k"),
])
def test_invalid_config_names_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        AdaptationConfig(**kwargs)
