"""Adaptive tuning: projections keep H SPD within bounds and the bandwidth within bounds."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from slung_env.control.adaptation import AdaptationConfig, AdaptiveTuner, lyapunov_matrix
from slung_env.control.dea import DEAConfig

GAINS = DEAConfig().gains()
A_CL = GAINS.closed_loop_matrix()
N = len(A_CL)
POS = (0, 4, 8)


def test_lyapunov_matrix_solves_the_equation():
    p = lyapunov_matrix(A_CL)
    np.testing.assert_allclose(A_CL.T @ p + p @ A_CL, -np.eye(N), atol=1e-8)
    assert np.all(np.linalg.eigvalsh(p) > 0)
    with pytest.raises(ValueError, match="not Hurwitz"):
        lyapunov_matrix(np.array([[0.0, 1.0], [1.0, -1.0]]))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-5, 5), min_size=N, max_size=N),
       st.lists(st.floats(-3, 3), min_size=36, max_size=36), st.integers(1, 200))
def test_projections_hold_for_any_inputs(errs, ups, cycles):
    cfg = AdaptationConfig(period_cycles=1)
    tuner = AdaptiveTuner(cfg, np.eye(6), A_CL, POS)
    chains = np.array(errs)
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
    tuner = AdaptiveTuner(cfg, np.eye(6), A_CL, POS)
    big = np.zeros(N)
    big[list(POS)] = 0.1
    for _ in range(500):
        tuner.observe(big, None)
    assert tuner.bandwidth > 1.1
    assert np.linalg.eigvalsh(tuner.h).min() > 1.0  # H grew with the error energy
    zero = np.zeros(N)
    for _ in range(20000):
        tuner.observe(zero, None)
    assert tuner.bandwidth == pytest.approx(1.0, abs=1e-3)
    np.testing.assert_allclose(tuner.h, np.eye(6), atol=1e-3)


def test_update_only_every_period():
    tuner = AdaptiveTuner(AdaptationConfig(period_cycles=10), np.eye(6), A_CL, POS)
    chains = np.ones(N)
    updates = [tuner.observe(chains, None) for _ in range(30)]
    assert sum(updates) == 3 and updates[9] and updates[19] and updates[29]


@pytest.mark.parametrize("kwargs, field", [
    ({"period_cycles": 0}, "period_cycles"), ({"h_min": 0.0}, "h_min"),
    ({"bandwidth_min": 1.2}, "bandwidth_min"), ({"rho_k": -1.0}, "rho_k"),
])
def test_invalid_config_names_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        AdaptationConfig(**kwargs)


def test_no_adaptation_inside_the_dead_zone():
    cfg = AdaptationConfig(period_cycles=1)
    tuner = AdaptiveTuner(cfg, np.eye(6), A_CL, POS)
    small = np.zeros(N)
    small[0] = 0.01  # a centimetre: nominal-tracking energy, below the dead zone
    assert tuner.energy_of(small) < cfg.energy_deadzone
    for _ in range(100):
        tuner.observe(small, None)
    assert tuner.bandwidth == 1.0
    np.testing.assert_array_equal(tuner.h, np.eye(6))
