"""The MARL vec env keeps SB3's VecEnv contract at episode ends (agents.marl.make_vec_env)."""

import numpy as np

from agents.config import parse_config
from agents.marl import make_vec_env


def _run_to_first_end(venv, n_slots):
    venv.reset()
    zero = np.zeros((n_slots, 3), dtype=np.float32)
    for _ in range(10_000):
        obs, rewards, dones, infos = venv.step(zero)
        if dones.any():
            return obs, dones, infos
    raise AssertionError("no episode ended")


def test_time_limit_is_a_truncation_with_terminal_observation():
    # Zero actions hold the hover: the episode can only end by its 0.1 s time limit.
    cfg = parse_config({"algo": "marl", "env": {"shield": False, "episode_length_s": 0.1},
                        "train": {"n_envs": 2}})
    venv = make_vec_env(cfg, seed=3)
    obs, dones, infos = _run_to_first_end(venv, 4)
    assert dones.all()
    for slot, info in enumerate(infos):
        # Without this flag SB3 PPO would not bootstrap the value of the cut-off state.
        assert info["TimeLimit.truncated"] is True
        assert info["terminal_observation"].shape == (47,)
        # The slot was reset: the returned observation is the new episode's first one.
        assert not np.array_equal(info["terminal_observation"], obs[slot])


def test_termination_is_not_marked_truncated():
    # Full thrust down drives the payload out of bounds long before the 30 s limit.
    cfg = parse_config({"algo": "marl", "env": {"shield": False, "episode_length_s": 30.0},
                        "train": {"n_envs": 1}})
    venv = make_vec_env(cfg, seed=0)
    venv.reset()
    down = np.tile(np.array([0.0, 0.0, -1.0], dtype=np.float32), (2, 1))
    for _ in range(6_000):
        _, _, dones, infos = venv.step(down)
        if dones.any():
            break
    assert dones.all()
    assert all(info.get("TimeLimit.truncated", False) is False for info in infos)


def test_subproc_vec_env_matches_the_in_process_one():
    """train.vec_env: subproc runs the shielded copies in processes, same transitions."""
    base = {"algo": "marl", "env": {"episode_length_s": 0.5, "thrust_scale_n": 8.0},
            "train": {"n_envs": 2}}
    runs = {}
    for kind in ("subproc", "dummy"):
        cfg = parse_config({**base, "train": {**base["train"], "vec_env": kind}})
        venv = make_vec_env(cfg, seed=4)
        if kind == "subproc":
            from supersuit.vector import ProcConcatVec
            assert isinstance(venv.venv.venv, ProcConcatVec)
        rng = np.random.default_rng(0)
        obs = [venv.reset()]
        rewards = []
        for _ in range(150):  # past the first episode end (100 steps)
            o, r, _, _ = venv.step(rng.uniform(-1, 1, (4, 3)).astype(np.float32))
            obs.append(o)
            rewards.append(r)
        venv.close()
        runs[kind] = np.array(obs), np.array(rewards)
    np.testing.assert_array_equal(runs["subproc"][0], runs["dummy"][0])
    np.testing.assert_array_equal(runs["subproc"][1], runs["dummy"][1])
