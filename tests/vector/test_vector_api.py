"""Gymnasium vector-env conventions, Gymnasium's checker functions, bad input, SB3 use."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils import env_checker
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space
from vector_helpers import assert_same

from slung_env.vector.env import SlungLoadVectorEnv
from slung_env.vector.sb3 import SB3VecEnv, make_sb3_vec_env, unbatch_info


def _make(n: int = 3, **kwargs):
    return gymnasium.make_vec("SlungLoad-v0", num_envs=n, vectorization_mode="vector_entry_point",
                              num_threads=1, **kwargs)


def test_make_vec_returns_the_native_vector_env_with_batched_spaces():
    env = _make(3)
    assert isinstance(env, gymnasium.vector.VectorEnv)
    assert isinstance(env.unwrapped, SlungLoadVectorEnv)
    assert env.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert env.observation_space == batch_space(env.single_observation_space, 3)
    assert env.action_space == batch_space(env.single_action_space, 3)
    assert env.single_observation_space.shape == (47,)
    assert env.single_action_space.shape == (6,)
    same = _make(2, autoreset_mode="same_step")
    assert same.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP


@pytest.mark.parametrize(("name", "n"), [("check_reset_seed_determinism", 3),
                                         ("check_reset_options", 3),
                                         ("check_reset_return_type", 3),
                                         # tests `if terminated or truncated`: one env
                                         ("check_returned_data_not_reused", 1)])
def test_gymnasium_checker_functions_pass(name, n):
    check = getattr(env_checker, name, None)
    if check is None:  # not in every Gymnasium 1.x (e.g. 1.2.x, which Ray pins)
        pytest.skip(f"gymnasium {gymnasium.__version__} has no env_checker.{name}")
    check(_make(n))


def test_step_determinism_vector_form():
    """``check_step_determinism`` asserts a scalar ``truncated is False``; its vector form:
    the same seed and actions give exactly the same transitions, info included."""
    env = _make(3, randomization={"payload_mass_kg": (0.25, 0.5)})
    env.action_space.seed(123)
    actions = [env.action_space.sample() for _ in range(5)]
    runs = []
    for _ in range(2):
        env.reset(seed=123)
        runs.append([env.step(a) for a in actions])
    for r0, r1 in zip(*runs, strict=True):
        for x, y in zip(r0, r1, strict=True):
            assert env_checker.data_equivalence(x, y, exact=True)


def test_info_follows_the_vector_convention():
    env = _make(3)
    obs, info = env.reset(seed=0)
    assert obs.shape == (3, 47) and obs.dtype == np.float32 and obs in env.observation_space
    obs, rew, term, trunc, info = env.step(np.zeros((3, 6), np.float32))
    assert rew.shape == term.shape == trunc.shape == (3,)

    def walk(d):
        for key, value in d.items():
            if key.startswith("_"):
                continue
            mask = d[f"_{key}"]
            assert mask.dtype == np.bool_ and mask.shape == (3,), key
            if isinstance(value, dict):
                walk(value)
            else:
                assert len(value) == 3, key
    walk(info)
    assert info["thrust_w"].shape == (3, 2, 3)
    assert info["termination_code"].tolist() == [0] * 3


def test_reset_seeds_sub_env_k_with_seed_plus_k_and_reset_mask():
    env = _make(3, randomization={"initial_offset_m": (0.3, 0.3, 0.3)})
    obs, info = env.reset(seed=10)
    assert env.unwrapped.np_random_seeds == (10, 11, 12)
    obs2, _ = env.reset(seed=[11, 12, 13])
    assert np.array_equal(obs2[0], obs[1]) and np.array_equal(obs2[1], obs[2])
    env.step(np.zeros((3, 6), np.float32))
    before, *_ = env.step(np.zeros((3, 6), np.float32))
    mask = np.array([False, True, False])
    after, info = env.reset(options={"reset_mask": mask})
    assert np.array_equal(after[0], before[0]) and not np.array_equal(after[1], before[1])
    assert info["_time_s"].tolist() == [False, True, False]
    with pytest.raises(ValueError, match="reset_mask"):
        env.reset(options={"reset_mask": np.zeros(3, bool)})


def test_next_step_autoreset_returns_the_reset_observation_with_zero_reward():
    env = _make(2, episode_length_s=0.02)  # 4 steps
    env.reset(seed=0)
    a = np.zeros((2, 6), np.float32)
    for _ in range(3):
        assert not env.step(a)[3].any()
    _, _, term, trunc, _ = env.step(a)
    assert trunc.all() and not term.any()
    obs, rew, term, trunc, info = env.step(a)
    assert (rew == 0).all() and not term.any() and not trunc.any()
    assert info["time_s"].tolist() == [0.0, 0.0] and "domain_payload_mass_kg" in info


def test_bad_actions_raise_naming_env_and_element():
    env = _make(3)
    env.reset(seed=0)
    a = np.zeros((3, 6), np.float32)
    a[2, 4] = np.nan
    with pytest.raises(ValueError, match=r"actions\[2, 4\] \(env 2, element 4\) must be finite"):
        env.step(a)
    a[2, 4] = np.inf
    with pytest.raises(ValueError, match=r"env 2, element 4"):
        env.step(a)
    with pytest.raises(ValueError, match=r"shape \(3, 6\).*got \(6,\)"):
        env.step(np.zeros(6))
    with pytest.raises(ValueError, match=r"got \(2, 6\)"):
        env.step(np.zeros((2, 6)))
    # a rejected batch leaves the env as it was: the next step equals a fresh env's first
    fresh = _make(3)
    fresh.reset(seed=0)
    z = np.full((3, 6), 0.2, np.float32)
    assert_same(env.step(z)[0], fresh.step(z)[0])


def test_bad_construction_arguments_raise():
    with pytest.raises(TypeError, match="wrong_name"):
        SlungLoadVectorEnv(2, wrong_name=1)
    with pytest.raises(ValueError, match="num_envs"):
        SlungLoadVectorEnv(0)
    with pytest.raises(ValueError, match="num_threads"):
        SlungLoadVectorEnv(2, num_threads=0)
    with pytest.raises(ValueError, match="threading"):
        SlungLoadVectorEnv(2, threading="processes")
    with pytest.raises(ValueError, match="autoreset_mode"):
        SlungLoadVectorEnv(2, autoreset_mode="disabled")
    with pytest.raises(ValueError, match="action_mode"):
        SlungLoadVectorEnv(2, action_mode="hover")
    with pytest.raises(ValueError, match="thrust_scale_n"):
        SlungLoadVectorEnv(2, thrust_scale_n=-1.0)
    with pytest.raises(RuntimeError, match="reset"):
        SlungLoadVectorEnv(1).step(np.zeros((1, 6)))


def test_closing_an_env_whose_construction_was_refused_raises_nothing():
    # some gymnasium versions close a vector env when it is collected, also one whose
    # __init__ raised before it built its batch physics
    env = SlungLoadVectorEnv.__new__(SlungLoadVectorEnv)
    env.close_extras()
    assert env.cores == []


def test_sb3_adapter_matches_dummy_vec_env():
    from stable_baselines3.common.vec_env import DummyVecEnv
    kwargs = {"episode_length_s": 1.0}
    native = make_sb3_vec_env(kwargs, 3, seed=7, num_threads=1)
    dummy = DummyVecEnv([lambda: gymnasium.make("SlungLoad-v0", **kwargs) for _ in range(3)])
    dummy.seed(7)
    assert_same(native.reset(), dummy.reset())
    rng = np.random.default_rng(0)
    dones = 0
    for t in range(420):
        a = rng.uniform(-1, 1, (3, 6)).astype(np.float32)
        a[0, 2] = -1.0  # env 0 crashes
        r1, r2 = native.step(a), dummy.step(a)
        for j, name in enumerate(("obs", "reward", "done")):
            assert_same(r1[j], r2[j], f"{t} {name}")
        for k in range(3):
            assert_same(r1[3][k], r2[3][k], f"{t} info {k}")
            assert_same(native.reset_infos[k], dummy.reset_infos[k], f"{t} reset info {k}")
        dones += int(r1[2].sum())
    assert dones >= 3


def test_sb3_ppo_learns_through_the_adapter_with_monitor_and_normalize():
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize
    venv = VecNormalize(VecMonitor(make_sb3_vec_env(
        {"episode_length_s": 0.2}, 2, seed=0, shield=True, num_threads=1,
        info_keys=("cost", "termination_code"))))
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, n_epochs=1, seed=0)
    model.learn(256)
    assert model.num_timesteps >= 256
    assert len(model.ep_info_buffer) >= 2  # VecMonitor saw finished episodes


def test_sb3_adapter_needs_same_step_and_the_native_env():
    with pytest.raises(ValueError, match="same_step"):
        SB3VecEnv(_make(1))
    with pytest.raises(TypeError):
        SB3VecEnv(gymnasium.make_vec("SlungLoad-v0", num_envs=1, vectorization_mode="sync"))


def test_unbatch_info_picks_masked_entries():
    info = {"a": np.array([1.0, 2.0]), "_a": np.array([True, False]),
            "d": {"x": np.array([3, 4]), "_x": np.array([False, True])},
            "_d": np.array([False, True])}
    assert unbatch_info(info, 0) == {"a": 1.0}
    assert unbatch_info(info, 1) == {"d": {"x": 4}}
