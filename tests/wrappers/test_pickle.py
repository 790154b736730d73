"""Shielded envs pickle and deep-copy into working envs.

A restored copy must continue exactly as the original from the same state: same
observations, rewards, safety reports over many steps, with the MuJoCo state, the random
generators (env, disturbances, noise), the base controller and the QP solver carried over.
"""

from __future__ import annotations

import copy
import pickle

import gymnasium as gym
import numpy as np
import pytest

import slung_env  # noqa: F401 - registers SlungLoad-v0
from slung_env.envs.multi_agent import parallel_env
from slung_env.wrappers import SafetyProjection

RESTORE = {"pickle": lambda env: pickle.loads(pickle.dumps(env)), "deepcopy": copy.deepcopy}


def _single(backend: str):
    # Residual mode on AT-DEA (its own projector), gusts and sensor noise (random
    # generators in the simulator), actions large enough for the shield to correct.
    return SafetyProjection(gym.make("SlungLoad-v0", scenario="gust-heavy",
                                     action_mode="residual", residual_scale_n=8.0,
                                     episode_length_s=2.0), {"backend": backend})


def _assert_same(a, b):
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for k in a:
            _assert_same(a[k], b[k])
    elif isinstance(a, np.ndarray):
        np.testing.assert_array_equal(a, b)
    else:
        assert a == b


@pytest.mark.parametrize("how", list(RESTORE))
@pytest.mark.parametrize("backend", ["piqp", "daqp"])
def test_shielded_single_env_continues_identically(how, backend):
    env = _single(backend)
    env.reset(seed=3)
    rng = np.random.default_rng(0)
    for _ in range(50):
        env.step(rng.uniform(-1, 1, 6))
    copy_ = RESTORE[how](env)
    assert copy_.hook is copy_.unwrapped.core.command_hooks[0]
    assert copy_.projector is not env.projector
    corrected = 0
    for _ in range(300):
        a = rng.uniform(-1, 1, 6)
        r1, r2 = env.step(a), copy_.step(a)
        for x, y in zip(r1, r2, strict=True):
            _assert_same(x, y)
        corrected += r1[4]["safety_correction_norm_n"] > 0
        if r1[2] or r1[3]:
            o1, i1 = env.reset(seed=11)
            o2, i2 = copy_.reset(seed=11)
            _assert_same(o1, o2)
    assert corrected > 10, "the run must exercise the QP"
    # The copy is independent: closing it leaves the original shielded.
    copy_.close()
    assert env.unwrapped.core.command_hooks == (env.hook,)


@pytest.mark.parametrize("how", list(RESTORE))
def test_shielded_parallel_env_continues_identically(how):
    env = SafetyProjection(parallel_env(scenario="noise", episode_length_s=2.0))
    env.reset(seed=5)
    rng = np.random.default_rng(1)

    def actions():
        return {ag: rng.uniform(-1, 1, 3).astype(np.float32) for ag in env.possible_agents}
    for _ in range(40):
        env.step(actions())
    copy_ = RESTORE[how](env)
    for _ in range(300):
        a = actions()
        r1, r2 = env.step(a), copy_.step(a)
        for x, y in zip(r1, r2, strict=True):
            _assert_same(x, y)
        if not env.agents:
            _assert_same(env.reset(seed=9), copy_.reset(seed=9))


def test_restored_projector_solves_like_the_original():
    """The rebuilt solver gives the original's answers on fresh problems."""
    from slung_env.model.params import SystemParams
    from slung_env.safety import SafetyProjector
    params = SystemParams()
    proj = SafetyProjector(params)
    twin = pickle.loads(pickle.dumps(proj))
    rng = np.random.default_rng(2)
    for _ in range(100):
        u = params.hover_thrusts_w() + rng.normal(scale=12.0, size=(2, 3))
        w = rng.normal(scale=0.5, size=(2, 3))
        u1, i1 = proj.project((params.hover_cable_dirs, w), u)
        u2, i2 = twin.project((params.hover_cable_dirs, w), u)
        np.testing.assert_array_equal(u1, u2)
        np.testing.assert_array_equal(i1.duals, i2.duals)
