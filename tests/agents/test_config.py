"""Training config: typed parsing, unknown / ill-typed keys named in the error."""

from pathlib import Path

import pytest

from agents.config import (
    EnvConfig,
    TrainingConfig,
    config_to_dict,
    load_config,
    parse_config,
)
from slung_env.resources import config_dir

# rllib_*.yaml are RLlib configs, parsed by agents.rllib.config (tests/agents/test_rllib_config.py)
CONFIGS = sorted(p for p in config_dir("training").glob("*.yaml")
                 if not p.name.startswith("rllib_"))
#: The studies' training configs (experiments/<study>/*.yaml) parse as well.
EXPERIMENT_CONFIGS = sorted((Path(__file__).resolve().parents[2] / "experiments").glob("*/*.yaml"))


def test_defaults_parse():
    cfg = parse_config({"algo": "ppo"})
    assert isinstance(cfg, TrainingConfig)
    assert cfg.env == EnvConfig()


@pytest.mark.parametrize("path", CONFIGS + EXPERIMENT_CONFIGS,
                         ids=[p.stem for p in CONFIGS + EXPERIMENT_CONFIGS])
def test_shipped_configs_parse_and_round_trip(path):
    cfg = load_config(path)
    assert parse_config(config_to_dict(cfg)) == cfg


@pytest.mark.parametrize("data, key", [
    ({"algo": "ppo", "bogus": 1}, "bogus"),
    ({"env": {"thrust_scal_n": 2.0}}, "env.thrust_scal_n"),
    ({"ppo": {"lr": 1e-3}}, "ppo.lr"),
    ({"train": {"timesteps": 10}}, "train.timesteps"),
    ({"env": {"randomization": {"offset": [0.1, 0.1, 0.1]}}}, "env.randomization.offset"),
    ({"env": {"reward_weights": {"trackin_per_m": 1.0}}}, "env.reward_weights.trackin_per_m"),
])
def test_unknown_keys_are_named(data, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        parse_config(data)


@pytest.mark.parametrize("data, key", [
    ({"algo": "dqn"}, "algo"),
    ({"env": {"thrust_scale_n": "big"}}, "env.thrust_scale_n"),
    ({"env": {"shield": "yes"}}, "env.shield"),
    ({"ppo": {"n_steps": 10.5}}, "ppo.n_steps"),
    ({"ppo": {"net_arch": [64, "x"]}}, r"ppo.net_arch\[1\]"),
    ({"ppo": {"gamma": 1.5}}, "ppo.gamma"),
    ({"train": {"n_envs": 0}}, "train.n_envs"),
    ({"train": {"vec_env": "ray"}}, "train.vec_env"),
    ({"ppo": {"lr_schedule": "cosine"}}, "ppo.lr_schedule"),
    ({"env": {"randomization": {"initial_offset_m": [-1, 0, 0]}}}, "initial_offset_m"),
    ({"env": "hover"}, "env"),
    ({"env": {"env_id": "SlungLoad-v1", "command_filter_s": 0.0}}, "env.command_filter_s"),
    ({"env": {"command_filter_s": 0.1}}, "env.command_filter_s needs env.env_id SlungLoad-v1"),
    ({"env": {"env_id": "SlungLoad-v1"}, "bc": {"cosine_lr": "yes"}}, "bc.cosine_lr"),
    ({"env": {"env_id": "SlungLoad-v1"}, "bc": {"hide_last_action": 1}}, "bc.hide_last_action"),
])
def test_ill_typed_values_are_named(data, key):
    with pytest.raises(ValueError, match=key):
        parse_config(data)


def test_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="nope.yaml"):
        load_config(tmp_path / "nope.yaml")


def test_file_errors_name_the_file(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("algo: ppo\nppo: {clip: 0.1}\n")
    with pytest.raises(ValueError, match=r"bad\.yaml.*ppo\.clip"):
        load_config(p)


@pytest.mark.parametrize("schedule, at_half", [("constant", 3e-4), ("linear", 1.5e-4)])
def test_learning_rate_schedule_reaches_the_model(schedule, at_half):
    from stable_baselines3.common.vec_env import DummyVecEnv

    from agents.ppo import make_env
    from agents.training import build_model
    cfg = parse_config({"algo": "ppo", "ppo": {"learning_rate": 3e-4, "lr_schedule": schedule},
                        "env": {"shield": False}})
    model = build_model(cfg, DummyVecEnv([make_env(cfg, 0)]), None)
    # SB3 evaluates the schedule at the remaining progress (1 at the start, 0 at the end).
    assert model.lr_schedule(1.0) == pytest.approx(3e-4)
    assert model.lr_schedule(0.5) == pytest.approx(at_half)


def test_action_scales_default_to_the_env_defaults():
    """One default for thrust_scale_n / residual_scale_n: the hover task's config tree."""
    from slung_env.envs.config import RESIDUAL_SCALE_N, THRUST_SCALE_N
    from slung_env.envs.task_config import HoverTaskConfig

    cfg = EnvConfig()
    assert (cfg.thrust_scale_n, cfg.residual_scale_n) == (THRUST_SCALE_N, RESIDUAL_SCALE_N)
    action = HoverTaskConfig.default().action
    assert (action.thrust_scale_n, action.residual_scale_n) == (THRUST_SCALE_N,
                                                                RESIDUAL_SCALE_N)
    import gymnasium as gym
    env = gym.make("SlungLoad-v0")
    assert env.unwrapped.core.thrust_scale_n == cfg.thrust_scale_n
