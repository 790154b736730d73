"""``vec_env: native``: the trainer's native vector env reproduces its DummyVecEnv
(observations, rewards, dones and the slimmed infos the trainer reads), shielded and
monitored alike."""

import numpy as np
import pytest

from agents.config import parse_config

pytest.importorskip("slung_env.vector.sb3")


def _cfg(vec_env):
    return parse_config({
        "algo": "ppo",
        "env": {"episode_length_s": 0.5, "thrust_scale_n": 8.0,
                "randomization": {"initial_offset_m": [0.3, 0.3, 0.3]}},
        "train": {"n_envs": 3, "vec_env": vec_env, "seed": 5},
    })


def _assert_same_transitions(native, dummy, steps, action_shape, amplitude, seed):
    """Steps both with the same random actions; returns the number of episode ends."""
    np.testing.assert_allclose(native.reset(), dummy.reset(), rtol=0, atol=1e-9)
    rng = np.random.default_rng(seed)
    dones = 0
    for _ in range(steps):
        a = rng.uniform(-amplitude, amplitude, action_shape).astype(np.float32)
        o1, r1, d1, i1 = native.step(a)
        o2, r2, d2, i2 = dummy.step(a)
        np.testing.assert_allclose(o1, o2, rtol=0, atol=1e-9)
        np.testing.assert_allclose(r1, r2, rtol=0, atol=1e-9)
        assert np.array_equal(d1, d2)
        for x, y in zip(i1, i2, strict=True):
            assert x.keys() == y.keys()
            for key in x:  # the monitor's flags and magnitudes, the shield's, the outcome
                if key.startswith(("hard_limit_", "safety_")) or key == "termination_code":
                    assert np.array_equal(x[key], y[key]), key
            assert abs(x["cost"] - y["cost"]) <= 1e-9
            if "terminal_observation" in x:
                np.testing.assert_allclose(x["terminal_observation"],
                                           y["terminal_observation"], rtol=0, atol=1e-9)
        dones += int(d1.sum())
    return dones


def test_native_vec_env_matches_dummy_vec_env():
    from agents.ppo import make_vec_env
    native, dummy = make_vec_env(_cfg("native")), make_vec_env(_cfg("dummy"))
    dones = _assert_same_transitions(native, dummy, 220, (3, 6), 1.0, 0)
    assert dones >= 3  # episode ends and their monitor entries were compared too


def _v1_cfg(vec_env):
    return parse_config({
        "algo": "ppo",
        "env": {"env_id": "SlungLoad-v1", "episode_length_s": 0.3, "action_mode": "feedforward",
                "command_rate": "action"},
        "train": {"n_envs": 2, "vec_env": vec_env, "seed": 3},
    })


def test_native_vec_env_of_the_tracking_env_matches_dummy_vec_env():
    """``vec_env: native`` with ``env_id: SlungLoad-v1`` (per-episode references and domains,
    the 12-entry rate action), shielded and monitored: the same as the DummyVecEnv."""
    from agents.ppo import make_vec_env
    native, dummy = make_vec_env(_v1_cfg("native")), make_vec_env(_v1_cfg("dummy"))
    assert native.observation_space.shape == (62,) and native.action_space.shape == (12,)
    dones = _assert_same_transitions(native, dummy, 130, (2, 12), 0.3, 1)
    assert dones >= 2
