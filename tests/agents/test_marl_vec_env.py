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
