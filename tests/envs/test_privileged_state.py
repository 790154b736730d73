"""The privileged state (slung_env.envs.privileged) against its definition and across envs."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import slung_env  # noqa: F401  (registers the tasks)
from slung_env.envs.privileged import PRIVILEGED_SIZE, WIND_SCALE_M_S


def _single(seed: int):
    env = gym.make("SlungLoadTracking-v0").unwrapped
    env.reset(seed=seed)
    return env


@pytest.mark.parametrize("seed", [3, 11])
def test_single_env_row_is_its_definition(seed):
    env = _single(seed)
    rng = np.random.default_rng(seed)
    for _ in range(25):
        env.step(0.1 * rng.uniform(-1, 1, 6))
    row = env.privileged_state()
    assert row.shape == (PRIVILEGED_SIZE,) and row.dtype == np.float32
    domain, params, sim = env.task.domain, env.core.params, env.core.sim
    assert row[0] == pytest.approx(domain.payload_mass_kg / params.payload.mass_kg - 1, abs=1e-6)
    np.testing.assert_allclose(row[1:3], np.asarray(domain.cable_length_m)
                               / np.asarray(params.cables.length_m) - 1, atol=1e-6)
    np.testing.assert_allclose(row[3:5], 1 - np.asarray(domain.disturbances.rotor_efficiency),
                               atol=1e-6)
    wind = sim.wind
    mean = np.zeros(3) if wind is None else wind.mean
    gust = np.zeros(3) if wind is None else wind.gust_m_s
    np.testing.assert_allclose(row[5:8], mean / WIND_SCALE_M_S, atol=1e-6)
    np.testing.assert_allclose(row[8:11], gust / WIND_SCALE_M_S, atol=1e-6)
    assert row[11] == pytest.approx(25 / env.core.max_steps)


def test_a_draw_with_wind_has_a_moving_gust():
    for seed in range(40):
        env = _single(seed)
        if env.core.sim.wind is not None and env.core.sim.wind.config.gust_std_m_s > 0.3:
            break
    first = env.privileged_state().copy()
    for _ in range(40):
        env.step(np.zeros(6))
    later = env.privileged_state()
    np.testing.assert_array_equal(first[:8], later[:8])  # constants and mean wind
    assert np.abs(later[8:11] - first[8:11]).max() > 1e-4  # the gust moves


def test_vector_env_rows_equal_single_envs():
    n, seed = 4, 20
    venv = gym.make_vec("SlungLoadTracking-v0", num_envs=n,
                        vectorization_mode="vector_entry_point")
    venv.reset(seed=seed)
    singles = [_single(seed + k) for k in range(n)]
    rng = np.random.default_rng(0)
    base = venv.unwrapped
    for step in range(30):
        a = 0.1 * rng.uniform(-1, 1, (n, 6)).astype(np.float32)
        venv.step(a)
        for k, env in enumerate(singles):
            env.step(a[k])
        if step % 10 == 9:
            rows = base.privileged_state()
            want = np.stack([env.privileged_state() for env in singles])
            np.testing.assert_allclose(rows, want, atol=1e-6)
    venv.close()
