"""Policy adapters: the observation and thrust mapping are the env's; clear errors."""

from pathlib import Path
from types import SimpleNamespace

import gymnasium
import numpy as np
import pytest
from gymnasium import spaces

import slung_env  # noqa: F401
from agents.common import HardLimitMonitor, install_monitor
from agents.config import parse_config, save_config
from agents.policies import PolicyController, check_spaces, make_policy_controller
from slung_env import parallel_env
from slung_env.envs.core import SlungLoadCore
from slung_env.model.payload_dynamics import PayloadLayerModel
from slung_env.wrappers import SafetyProjection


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
        np.testing.assert_allclose(model.seen[-1], obs, atol=1e-6)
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


@pytest.mark.parametrize("spec", ["sac:x.zip", "x.zip", "ppo+safe:x.zip"])
def test_bad_spec(spec):
    with pytest.raises(ValueError, match="policy"):
        make_policy_controller(spec)


def test_monitor_tension_matches_the_model_and_flags_limits():
    core = SlungLoadCore()
    core.reset(np.random.default_rng(0))
    mon = HardLimitMonitor(core)
    model = PayloadLayerModel(core.params)
    rng = np.random.default_rng(1)
    hover = core.params.hover_thrusts_w()
    for _ in range(50):
        u = hover + rng.normal(0.0, 6.0, (2, 3))
        w = rng.normal(0.0, 1.0, (2, 3))
        s = core.state._replace(cable_omega_w=w)
        t = model.tensions(s.cable_dir, w, u, model.payload_acceleration(s.cable_dir, w, u))
        assert mon.check(s, u)["tension"] == pytest.approx(max(0.0, -t.min()), abs=1e-9)
    assert mon.check(core.state, hover) == {"thrust": 0.0, "tilt": 0.0, "tension": 0.0}
    lim = core.params.limits
    assert mon.check(core.state, hover * (1.1 * lim.thrust_max_n / hover[0, 2]))["thrust"] > 0
    tilted = hover.copy()
    tilted[0, 0] = hover[0, 2] * 5.0
    assert mon.check(core.state, tilted)["tilt"] > 0


def test_shield_leaves_no_hard_violation_under_random_actions():
    env = SafetyProjection(gymnasium.make("SlungLoad-v0", thrust_scale_n=10.0,
                                          episode_length_s=1.0))
    raw = gymnasium.make("SlungLoad-v0", thrust_scale_n=10.0, episode_length_s=1.0)
    mon, mon_raw = install_monitor(env), install_monitor(raw)
    for e in (env, raw):
        e.reset(seed=0)
        e.action_space.seed(0)
        for _ in range(200):
            _, _, term, trunc, info = e.step(e.action_space.sample())
            assert "hard_limit" in info
            if term or trunc:
                e.reset()
    assert sum(mon_raw.counts.values()) > 0  # the monitor can fail
    assert mon.counts == {"thrust": 0, "tilt": 0, "tension": 0}
