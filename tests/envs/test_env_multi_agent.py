"""PettingZoo parallel env: API tests, mirror symmetry, shared core with SlungLoad-v0."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test
from pettingzoo.utils.conversions import parallel_to_aec

import slung_env
from slung_env.envs.multi_agent import AGENTS, SlungLoadParallelEnv, parallel_env

MIRROR = np.array([-1.0, 1.0, 1.0], np.float32)
pytestmark = pytest.mark.usefixtures("quiet_unknown_reset_options")



def test_package_level_factory():
    assert slung_env.parallel_env is parallel_env
    env = slung_env.parallel_env()
    assert isinstance(env, SlungLoadParallelEnv)
    assert env.possible_agents == list(AGENTS)


def test_parallel_api():
    parallel_api_test(parallel_env(), num_cycles=1000)


def test_parallel_api_residual_mode():
    parallel_api_test(parallel_env(action_mode="residual", base_controller="hover-pd"),
                      num_cycles=300)


def test_parallel_seed():
    parallel_seed_test(lambda: parallel_env(scenario="noise"), num_cycles=500)


def test_aec_api():
    api_test(parallel_to_aec(parallel_env()), num_cycles=1000)


def test_spaces_are_identical_across_agents():
    env = parallel_env()
    o0, o1 = env.observation_space("uav_0"), env.observation_space("uav_1")
    a0, a1 = env.action_space("uav_0"), env.action_space("uav_1")
    assert o0 == o1 and a0 == a1
    assert a0 == gym.spaces.Box(-1.0, 1.0, (3,), np.float32)
    assert o0.dtype == np.float32 and env.state_space.shape == o0.shape


def test_symmetric_start_gives_identical_observations():
    env = parallel_env()
    obs, _ = env.reset(seed=0, options={"initial_offset_m": [0.0, 0.1, 0.05]})
    np.testing.assert_allclose(obs["uav_0"], obs["uav_1"], atol=1e-6)


def test_mirrored_episodes_swap_the_agents_views():
    """Run an episode and its mirror image (x -> -x, agents swapped, same own-frame actions):
    each agent sees in one what the other sees in the other. The simulated dynamics are
    mirror symmetric, so this holds to rounding."""
    rng = np.random.default_rng(0)
    acts = rng.uniform(-0.3, 0.3, (100, 2, 3)).astype(np.float32)
    a, b = parallel_env(), parallel_env()
    oa, _ = a.reset(seed=0, options={"initial_offset_m": [0.15, 0.05, -0.1]})
    ob, _ = b.reset(seed=0, options={"initial_offset_m": [-0.15, 0.05, -0.1]})
    for k in range(len(acts)):
        np.testing.assert_allclose(oa["uav_0"], ob["uav_1"], atol=1e-5)
        np.testing.assert_allclose(oa["uav_1"], ob["uav_0"], atol=1e-5)
        oa, ra, *_ = a.step({"uav_0": acts[k, 0], "uav_1": acts[k, 1]})
        ob, rb, *_ = b.step({"uav_0": acts[k, 1], "uav_1": acts[k, 0]})
        assert ra["uav_0"] == pytest.approx(rb["uav_0"], abs=1e-6)


def test_same_core_as_the_single_agent_env():
    """Per-agent actions (a_0, a_1) equal the single-agent action (a_0, M a_1)."""
    rng = np.random.default_rng(1)
    acts = rng.uniform(-1, 1, (200, 2, 3)).astype(np.float32)
    par = parallel_env(scenario="noise")
    single = gym.make("SlungLoad-v0", scenario="noise")
    obs_p, _ = par.reset(seed=5)
    obs_s, _ = single.reset(seed=5)
    np.testing.assert_array_equal(par.state(), obs_s)
    np.testing.assert_array_equal(obs_p["uav_0"], obs_s)
    for k in range(len(acts)):
        obs_p, rew, term, trunc, infos = par.step({"uav_0": acts[k, 0], "uav_1": acts[k, 1]})
        obs_s, r, te, tr, info = single.step(np.concatenate([acts[k, 0], MIRROR * acts[k, 1]]))
        np.testing.assert_array_equal(par.state(), obs_s)
        assert rew["uav_0"] == rew["uav_1"] == r
        assert term["uav_0"] == term["uav_1"] == te
        assert trunc["uav_0"] == trunc["uav_1"] == tr
        assert infos["uav_1"]["cost"] == info["cost"]
        if te or tr:
            break


def test_bad_actions_are_rejected():
    env = parallel_env()
    env.reset(seed=0)
    zero = np.zeros(3, np.float32)
    with pytest.raises(ValueError, match="missing.*uav_1"):
        env.step({"uav_0": zero})
    with pytest.raises(ValueError, match=r"uav_1.*\[2\]"):
        env.step({"uav_0": zero, "uav_1": np.array([0, 0, np.nan], np.float32)})
    with pytest.raises(ValueError, match="shape"):
        env.step({"uav_0": zero, "uav_1": np.zeros(6, np.float32)})
    with pytest.raises(TypeError, match="bogus"):
        parallel_env(bogus=1)


def test_agents_leave_when_the_episode_ends():
    env = parallel_env(episode_length_s=0.02)
    env.reset(seed=0)
    zero = np.zeros(3, np.float32)
    for _ in range(4):
        assert env.agents == list(AGENTS)
        _, _, term, trunc, _ = env.step({"uav_0": zero, "uav_1": zero})
    assert all(trunc.values()) and not any(term.values())
    assert env.agents == []
    with pytest.raises(RuntimeError, match="reset"):
        env.step({"uav_0": zero, "uav_1": zero})
