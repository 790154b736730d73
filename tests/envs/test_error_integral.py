"""``error_integral=True``: the observation's last 3 entries are the integral of the payload
position error by the DEA's own rule (minus AT-DEA's integral state along the same episode),
restart at every reset, are mirrored for ``uav_1``, and bad values are refused."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

import slung_env  # noqa: F401
from slung_env.envs.error_integral import TRACKING_OBS_INTEGRAL
from slung_env.envs.multi_agent import MIRROR_ACTION
from slung_env.envs.tracking import TRACKING_OBS_SIZE
from slung_env.envs.tracking_multi_agent import tracking_parallel_env

ENV = {"action_mode": "feedforward", "command_rate": "filtered",
       "observation": "formation_rates", "error_integral": True, "episode_length_s": 5.0}
I = slice(TRACKING_OBS_SIZE, TRACKING_OBS_INTEGRAL.size)


def test_the_integral_is_minus_at_deas_integral_state_along_a_perturbed_episode():
    env = gymnasium.make("SlungLoad-v1", expert=True, **ENV)
    assert env.observation_space.shape == (65,)
    obs, info = env.reset(seed=3, options={"initial_offset_m": [0.3, -0.2, 0.2]})
    dea = env.unwrapped.v1.expert.controller.dea
    dt = env.unwrapped.core.dt
    np.testing.assert_array_equal(obs[I], 0.0)
    rng = np.random.default_rng(0)
    largest = 0.0
    for _ in range(600):
        # off the expert's path (a biased, noisy action), so the integral grows large
        action = np.clip(info["expert_action"] + 0.2 + 0.3 * rng.normal(size=6), -1, 1)
        obs, _, term, trunc, info = env.step(action)
        assert not (term or trunc)
        # labelling this observation used -I_k, then advanced its state by dt e_k
        np.testing.assert_allclose(obs[I] + dt * obs[:3], -dea.integral_error, atol=1e-5)
        largest = max(largest, float(np.abs(obs[I]).max()))
    assert largest > 0.5   # m s: far from zero, so a wrong sign or step would show


def test_every_reset_starts_the_integral_again():
    env = gymnasium.make("SlungLoad-v1", **ENV)
    env.reset(seed=1)
    for _ in range(100):
        obs, *_ = env.step(np.full(6, 0.3, np.float32))
    assert np.abs(obs[I]).max() > 1e-3
    obs, _ = env.reset(seed=2)
    np.testing.assert_array_equal(obs[I], 0.0)


def test_uav_1_sees_the_integral_mirrored():
    par = tracking_parallel_env(**ENV)
    assert par.observation_space("uav_0").shape == (65,)
    par.reset(seed=5, options={"initial_offset_m": [0.25, -0.15, 0.1]})
    for _ in range(60):
        obs, *_ = par.step({"uav_0": np.array([0.2, 0.1, 0.3], np.float32),
                            "uav_1": np.array([-0.1, 0.0, 0.2], np.float32)})
    own, other = obs["uav_0"][I], obs["uav_1"][I]
    assert abs(own[0]) > 1e-3
    np.testing.assert_allclose(other, own * MIRROR_ACTION, atol=1e-7)


def test_bad_values_are_refused_with_the_field_named():
    with pytest.raises(ValueError, match="error_integral must be a bool"):
        gymnasium.make("SlungLoad-v1", error_integral=1)
    from slung_env.vector import SlungLoadTrackingVectorEnv
    with pytest.raises(ValueError, match="error_integral must be a bool"):
        SlungLoadTrackingVectorEnv(2, error_integral="yes")


def test_the_native_vector_env_restarts_each_sub_envs_integral():
    """(Equality with the single env on every step: tests/vector/test_vector_tracking.py.)"""
    from slung_env.vector import SlungLoadTrackingVectorEnv
    venv = SlungLoadTrackingVectorEnv(2, **ENV)
    obs, _ = venv.reset(seed=1)
    assert obs.shape == (2, 65)
    np.testing.assert_array_equal(obs[:, I], 0.0)
    for _ in range(50):
        obs, *_ = venv.step(np.full((2, 6), 0.3, np.float32))
    assert np.abs(obs[:, I]).min() > 1e-4
    obs, _ = venv.reset(seed=2)
    np.testing.assert_array_equal(obs[:, I], 0.0)
