"""The v1 PettingZoo env: API, mirror equivariance with the lookahead, same task as SlungLoad-v1."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

import slung_env  # noqa: F401
from slung_env.envs.tracking import TRACKING_OBS_SIZE
from slung_env.envs.tracking_multi_agent import tracking_parallel_env

MIRROR = np.array([-1.0, 1.0, 1.0], np.float32)
pytestmark = pytest.mark.usefixtures("quiet_unknown_reset_options")



def test_parallel_api_v1():
    env = tracking_parallel_env(episode_length_s=2.0)
    assert env.observation_space("uav_1").shape == (TRACKING_OBS_SIZE,)
    parallel_api_test(env, num_cycles=300)


def test_mirrored_episodes_swap_the_agents_views_v1():
    """Hover reference on the mirror plane, mirrored offsets, swapped own-frame actions: each
    agent sees in one episode what the other sees in the mirrored one (lookahead included)."""
    rng = np.random.default_rng(0)
    acts = rng.uniform(-0.3, 0.3, (60, 2, 3)).astype(np.float32)
    kw = {"tracking": False, "domain_randomization": False, "thrust_scale_n": 4.0}
    a, b = tracking_parallel_env(**kw), tracking_parallel_env(**kw)
    oa, _ = a.reset(seed=0, options={"initial_offset_m": [0.15, 0.05, -0.1]})
    ob, _ = b.reset(seed=0, options={"initial_offset_m": [-0.15, 0.05, -0.1]})
    assert np.abs(oa["uav_0"][47:59]).max() > 0.05  # the lookahead sees the offset
    for k in range(len(acts)):
        np.testing.assert_allclose(oa["uav_0"], ob["uav_1"], atol=1e-5)
        np.testing.assert_allclose(oa["uav_1"], ob["uav_0"], atol=1e-5)
        oa, ra, *_ = a.step({"uav_0": acts[k, 0], "uav_1": acts[k, 1]})
        ob, rb, *_ = b.step({"uav_0": acts[k, 1], "uav_1": acts[k, 0]})
        assert ra["uav_0"] == pytest.approx(rb["uav_0"], abs=1e-6)


@pytest.mark.parametrize("observation,rate", [("absolute", "finite_difference"),
                                              ("formation_rates", "finite_difference"),
                                              ("formation_rates", "filtered")])
def test_same_task_as_the_single_agent_v1_env(observation, rate):
    rng = np.random.default_rng(1)
    acts = rng.uniform(-0.5, 0.5, (100, 2, 3)).astype(np.float32)
    par = tracking_parallel_env(thrust_scale_n=4.0, observation=observation, command_rate=rate)
    single = gym.make("SlungLoad-v1", thrust_scale_n=4.0, observation=observation,
                      command_rate=rate)
    obs_p, _ = par.reset(seed=7)
    obs_s, _ = single.reset(seed=7)
    np.testing.assert_array_equal(obs_p["uav_0"], obs_s)
    for k in range(len(acts)):
        obs_p, rew, term, *_ = par.step({"uav_0": acts[k, 0], "uav_1": acts[k, 1]})
        obs_s, r, te, *_ = single.step(np.concatenate([acts[k, 0], MIRROR * acts[k, 1]]))
        np.testing.assert_array_equal(par.state(), obs_s)
        assert rew["uav_0"] == r and term["uav_0"] == te
        if te:
            break
