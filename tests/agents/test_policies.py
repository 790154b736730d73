"""Policy adapters: the observation and thrust mapping are the env's; clear errors."""

from pathlib import Path
from types import SimpleNamespace

import gymnasium
import numpy as np
import pytest
from gymnasium import spaces

import slung_env  # noqa: F401
from agents.config import parse_config, save_config
from agents.policies import PolicyController, check_spaces, make_policy_controller
from slung_env import parallel_env


class ScriptedModel:
    """Stands in for an SB3 model: fixed spaces, actions from a generator."""

    def __init__(self, n_act, seed=0):
        self.observation_space = spaces.Box(-np.inf, np.inf, (47,), np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (n_act,), np.float32)
        self.rng = np.random.default_rng(seed)
        self.seen = []

    def predict(self, obs, deterministic=True):
        self.seen.append(np.array(obs))
        return self.rng.uniform(-0.5, 0.5, (*np.shape(obs)[:-1], self.action_space.shape[0])
                                ).astype(np.float32), None


def _cfg(**env):
    return parse_config({"algo": "ppo", "env": {"shield": False, "episode_length_s": 1.0,
                                                **env}})


@pytest.mark.parametrize("mode", ["thrust", "residual"])
def test_observation_and_command_match_the_env(mode):
    cfg = _cfg(action_mode=mode, base_controller="pd" if mode == "residual" else None)
    env = gymnasium.make("SlungLoad-v0", **cfg.env.env_kwargs())
    model = ScriptedModel(6)
    ctrl = PolicyController(model, cfg, "ppo")
    obs, _ = env.reset(seed=3)
    core = env.unwrapped.core
    ctrl.reset(core.measured)
    for _ in range(40):
        t = core.time_s
        out = ctrl.compute(t, core.measured, core.reference)
        np.testing.assert_allclose(model.seen[-1][0], obs, atol=1e-6)
        obs, _, term, trunc, info = env.step(ctrl._a)
        np.testing.assert_allclose(out.thrust_w, info["thrust_w"], atol=1e-9)
        assert not term


def test_marl_observations_are_the_parallel_envs():
    cfg = parse_config({"algo": "marl", "env": {"shield": False, "episode_length_s": 1.0}})
    env = parallel_env(**cfg.env.env_kwargs())
    model = ScriptedModel(3)
    ctrl = PolicyController(model, cfg, "marl")
    obs, _ = env.reset(seed=1)
    core = env.core
    ctrl.reset(core.measured)
    for _ in range(20):
        out = ctrl.compute(core.time_s, core.measured, core.reference)
        np.testing.assert_allclose(model.seen[-1][0], obs["uav_0"], atol=1e-6)
        np.testing.assert_allclose(model.seen[-1][1], obs["uav_1"], atol=1e-6)
        a = ctrl._a
        obs, _, _, _, infos = env.step({"uav_0": a[:3], "uav_1": a[3:] * [-1, 1, 1]})
        np.testing.assert_allclose(out.thrust_w, infos["uav_0"]["thrust_w"], atol=1e-9)


def test_space_mismatch_is_a_clear_error():
    cfg = _cfg()
    with pytest.raises(ValueError, match="action space.*marl: prefix"):
        PolicyController(ScriptedModel(3), cfg, "ppo")
    with pytest.raises(ValueError, match="action space.*ppo: prefix"):
        check_spaces(ScriptedModel(6), "marl")
    bad = SimpleNamespace(observation_space=spaces.Box(-1, 1, (12,)),
                          action_space=spaces.Box(-1, 1, (6,)))
    with pytest.raises(ValueError, match="observation space"):
        check_spaces(bad, "ppo")


def test_missing_checkpoint_and_config(tmp_path):
    with pytest.raises(FileNotFoundError, match="no saved policy"):
        make_policy_controller(f"ppo:{tmp_path / 'missing.zip'}")
    (tmp_path / "m.zip").write_bytes(b"")
    with pytest.raises(FileNotFoundError, match=r"m\.yaml"):
        make_policy_controller(f"ppo:{tmp_path / 'm.zip'}")
    save_config(parse_config({"algo": "marl"}), tmp_path / "m.yaml")
    with pytest.raises(ValueError, match="'marl:' prefix"):
        make_policy_controller(f"ppo:{tmp_path / 'm.zip'}")


def test_shipped_policies_by_name(tmp_path, monkeypatch):
    from agents.policies import resolve_policy_path, shipped_policies
    from slung_env.resources import pretrained_dir
    names = shipped_policies()
    assert {"ppo_shielded_hover", "marl_hover", "residual_gust"} <= set(names)
    monkeypatch.chdir(tmp_path)
    assert resolve_policy_path("marl_hover") == pretrained_dir() / "marl_hover.zip"
    # a file of that name here, a directory or a .zip suffix: the path as given
    for given in ("runs/marl_hover", "marl_hover.zip"):
        assert resolve_policy_path(given) == Path(given)
    (tmp_path / "marl_hover.zip").write_bytes(b"")
    assert resolve_policy_path("marl_hover") == Path("marl_hover")
    (tmp_path / "marl_hover.zip").unlink()
    with pytest.raises(FileNotFoundError, match="shipped policies, by name: .*marl_hover"):
        make_policy_controller("ppo:no_such_policy")
    # the wrong kind for a shipped policy is the usual clear error
    with pytest.raises(ValueError, match="'marl:' prefix"):
        make_policy_controller("ppo:marl_hover")


def test_policy_without_the_train_extra_names_it(monkeypatch):
    import sys
    monkeypatch.setitem(sys.modules, "stable_baselines3", None)  # import raises ImportError
    with pytest.raises(ImportError, match=r"slung-env\[train\]"):
        make_policy_controller("ppo:ppo_shielded_hover")


@pytest.mark.parametrize("spec", ["sac:x.zip", "x.zip", "ppo+safe:x.zip"])
def test_bad_spec(spec):
    with pytest.raises(ValueError, match="policy"):
        make_policy_controller(spec)


