"""SafetyProjection on both APIs: conformance, reporting, penalty, and the hard-limit guarantee."""

from __future__ import annotations

import math
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test, parallel_seed_test

import slung_env  # noqa: F401
from slung_env.envs.info import reward_terms_of, violations_of
from slung_env.envs.multi_agent import parallel_env
from slung_env.model.params import SystemParams
from slung_env.model.payload_dynamics import PayloadLayerModel
from slung_env.wrappers import ParallelSafetyProjection, SafetyProjection
from slung_env.wrappers.safety import SAFETY_STATUS_NAMES

SAFETY_KEYS = {"correction_norm_n", "status", "solved", "fallback", "slack_n",
               "hard_violation_n", "active", "iterations", "nominal_thrust_w", "safe_thrust_w"}


@pytest.fixture(autouse=True)
def _quiet():
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="ignoring unknown reset option")
        warnings.filterwarnings("ignore", message=".*Box observation space m.*")
        warnings.filterwarnings("ignore", message=".*is different from the unwrapped.*")
        yield


def test_gymnasium_check_env_on_the_wrapper():
    check_env(SafetyProjection(gym.make("SlungLoad-v0").unwrapped, penalty_per_n=0.1),
              skip_render_check=True)


def test_parallel_api_and_seed_on_the_wrapper():
    env = SafetyProjection(parallel_env())
    assert isinstance(env, ParallelSafetyProjection)
    parallel_api_test(env, num_cycles=300)
    parallel_seed_test(lambda: SafetyProjection(parallel_env()), num_cycles=300)


def test_rejects_other_envs_and_bad_arguments():
    with pytest.raises(TypeError, match="slung-env"):
        SafetyProjection(gym.make("CartPole-v1"))
    with pytest.raises(ValueError, match="penalty_per_n"):
        SafetyProjection(gym.make("SlungLoad-v0"), penalty_per_n=-1.0)
    with pytest.raises(ValueError, match="nonsense"):
        SafetyProjection(gym.make("SlungLoad-v0"), {"nonsense": 1})


def test_reports_and_penalty_add_up():
    env = SafetyProjection(gym.make("SlungLoad-v0"), penalty_per_n=0.5)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    corrected = 0
    for _ in range(300):
        _, reward, term, trunc, info = env.step(rng.uniform(-1, 1, 6).astype(np.float32))
        s = {k[len("safety_"):]: v for k, v in info.items() if k.startswith("safety_")}
        assert SAFETY_KEYS <= set(s)
        np.testing.assert_array_equal(s["safe_thrust_w"], info["thrust_w"])
        assert s["correction_norm_n"] == pytest.approx(
            np.linalg.norm(s["safe_thrust_w"] - s["nominal_thrust_w"]), abs=1e-9)
        assert info["reward_projection"] == pytest.approx(-0.5 * s["correction_norm_n"])
        assert reward == sum(reward_terms_of(info).values())
        corrected += s["correction_norm_n"] > 1e-6
        if term or trunc:
            env.reset()
    assert corrected > 30  # the random actions do get corrected
    assert env.hook.last_info is not None and env.hook.last_info.solve_time_s >= 0


def test_a_feasible_command_passes_unchanged():
    env = SafetyProjection(gym.make("SlungLoad-v0"))
    env.reset(seed=0, options={"initial_offset_m": [0.0, 0.0, 0.0]})
    *_, info = env.step(np.zeros(6, np.float32))
    np.testing.assert_array_equal(info["thrust_w"], SystemParams().hover_thrusts_w())
    assert info["safety_correction_norm_n"] == 0.0
    assert SAFETY_STATUS_NAMES[info["safety_status"]] == "solved"
    assert info["reward_projection"] == 0.0


def test_residual_mode_is_projected_after_the_mapping():
    env = SafetyProjection(gym.make("SlungLoad-v0", action_mode="residual",
                                    base_controller="hover-pd", residual_scale_n=15.0))
    env.reset(seed=0)
    *_, info = env.step(np.array([1, 0, -1, -1, 0, -1], np.float32))
    np.testing.assert_allclose(info["safety_nominal_thrust_w"],
                               info["base_thrust_w"] + 15.0 * np.array([[1, 0, -1], [-1, 0, -1]]))
    assert info["safety_correction_norm_n"] > 1.0
    assert violations_of(info)["tilt"] == 0.0


def test_parallel_wrapper_reports_per_agent():
    env = SafetyProjection(parallel_env(), penalty_per_n=1.0)
    env.reset(seed=0)
    big = np.array([1.0, 0.0, -1.0], np.float32)
    _, rewards, _, _, infos = env.step({"uav_0": big, "uav_1": big})
    for agent in ("uav_0", "uav_1"):
        assert infos[agent]["safety_correction_norm_n"] > 0
        assert rewards[agent] == sum(reward_terms_of(infos[agent]).values())
    assert env.state().shape == env.state_space.shape


def test_close_removes_the_hook():
    inner = gym.make("SlungLoad-v0")
    env = SafetyProjection(inner)
    assert len(inner.unwrapped.core.command_hooks) == 1
    env.close()
    assert inner.unwrapped.core.command_hooks == ()


def _hard_limit_excess(params, model, q, w, u, tol=1e-6):
    """Largest excess (N or deg) of a command over the hard limits at state (q, w)."""
    lim = params.limits
    mag = np.linalg.norm(u, axis=1)
    tilt = np.degrees(np.arctan2(np.linalg.norm(u[:, :2], axis=1), u[:, 2]))
    a, b = model.tension_affine(q, w)
    tension = a @ u.ravel() + b
    return max(float(np.max(mag - lim.thrust_max_n)), float(np.max(lim.thrust_min_n - mag)),
               float(np.max(tilt - lim.tilt_max_deg)), float(np.max(-tension)),
               float(np.max(tension - lim.tension_max_n))) - tol


def _max_excess_over_random_steps(env, steps, seed):
    params = env.unwrapped.core.params
    model = PayloadLayerModel(params)
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    worst = -math.inf
    for _ in range(steps):
        before = env.unwrapped.core.measured  # the state the command is computed for
        q, w = before.cable_dir.copy(), before.cable_omega_w.copy()
        _, _, term, trunc, info = env.step(rng.uniform(-1, 1, 6).astype(np.float32))
        worst = max(worst, _hard_limit_excess(params, model, q, w, info["thrust_w"]))
        if term or trunc:
            env.reset()
    return worst


def test_shielded_env_never_applies_a_command_outside_the_hard_limits():
    steps = 10_000
    unshielded = _max_excess_over_random_steps(gym.make("SlungLoad-v0"), steps, seed=11)
    shielded = _max_excess_over_random_steps(SafetyProjection(gym.make("SlungLoad-v0")), steps,
                                             seed=11)
    assert unshielded > 1.0  # random thrust commands do leave the limits (tilt, mostly)
    assert shielded <= 0.0
