"""RLlib training config and exported policies: everything that needs neither Ray nor torch."""

from __future__ import annotations

import numpy as np
import pytest

from agents.policies import PolicyController, is_policy_spec, make_policy_controller
from agents.rllib.config import (
    load_rllib_config,
    parse_rllib_config,
    rllib_config_to_dict,
    save_rllib_config,
)
from agents.rllib.export import ExportedPolicy, load_exported
from slung_env import resources


def test_shipped_configs_parse_and_round_trip(tmp_path):
    for name in ("rllib_marl_hover", "rllib_ppo_hover"):
        cfg = load_rllib_config(resources.config_file(f"training/{name}.yaml"))
        path = save_rllib_config(cfg, tmp_path / f"{name}.yaml")
        assert load_rllib_config(path) == cfg
    marl = load_rllib_config(resources.config_file("training/rllib_marl_hover.yaml"))
    assert marl.multi_agent and marl.env.shield
    # the policy controller reads the SB3-style config of the same env
    assert marl.policy_config().algo == "marl" and marl.policy_config().env == marl.env


@pytest.mark.parametrize(("data", "needle"), [
    ({"algo": "rllib-marl", "ppo": {"lr": 1e-3}}, "ppo.lr"),
    ({"algo": "rllib-marl", "env": {"thrust_scale": 2.0}}, "env.thrust_scale"),
    ({"algo": "rllib-marl", "train": {"num_env_runners": -1}}, "train.num_env_runners"),
    ({"algo": "rllib-marl", "ppo": {"gamma": 1.5}}, "ppo.gamma"),
    ({"algo": "rllib-marl", "ppo": {"minibatch_size": 8192}}, "ppo.minibatch_size"),
    ({"algo": "rllib-marl", "ppo": {"reward_scale": 0.0}}, "ppo.reward_scale"),
    ({"algo": "ppo"}, "algo"),
    ({"algo": "rllib-ppo", "env": {"action_mode": "residual"}}, "env.action_mode"),
    ({"algo": "rllib-marl", "env": {"env_id": "SlungLoad-v1"}}, "env.env_id"),
    ({"algo": "rllib-marl", "env": {"randomization": {"offset": 1}}}, "env.randomization"),
])
def test_bad_config_names_the_key(data, needle):
    with pytest.raises(ValueError, match=needle.replace(".", r"\.")):
        parse_rllib_config(data)


def _random_policy(rng, obs_dim=47, act_dim=3, rows=2, hidden=(16, 8)):
    sizes = (obs_dim, *hidden, act_dim)
    w = tuple(rng.normal(size=(o, i)).astype(np.float32) / np.sqrt(i)
              for i, o in zip(sizes[:-1], sizes[1:], strict=True))
    b = tuple(rng.normal(size=o).astype(np.float32) for o in sizes[1:])
    mean = rng.normal(size=(rows, obs_dim))
    std = rng.uniform(0.1, 3.0, size=(rows, obs_dim))
    return ExportedPolicy(w, b, "tanh", mean, std, 5.0, 1e-8)


def test_exported_policy_matches_its_definition_and_round_trips(tmp_path):
    rng = np.random.default_rng(0)
    pol = _random_policy(rng)
    obs = rng.normal(size=(2, 47)).astype(np.float32) * 4
    # the definition, written out: filter per agent row, clip, tanh MLP, linear head
    x = np.clip((obs - pol.obs_mean) / (pol.obs_std + 1e-8), -5, 5).astype(np.float32)
    h = np.tanh(x @ pol.weights[0].T + pol.biases[0])
    h = np.tanh(h @ pol.weights[1].T + pol.biases[1])
    want = h @ pol.weights[2].T + pol.biases[2]
    np.testing.assert_allclose(pol.action_mean(obs), want, rtol=1e-6, atol=1e-6)
    a, _ = pol.predict(obs)
    assert a.min() >= -1 and a.max() <= 1
    np.testing.assert_allclose(a, np.clip(want, -1, 1), atol=1e-6)
    pol.save(tmp_path / "policy.npz")
    back = ExportedPolicy.load(tmp_path)
    np.testing.assert_array_equal(back.action_mean(obs), pol.action_mean(obs))
    assert back.obs_clip == 5.0 and back.activation == "tanh"
    with pytest.raises(ValueError, match="row"):
        pol.action_mean(obs[:1].repeat(3, axis=0))
    with pytest.raises(ValueError, match="deterministic"):
        pol.predict(obs, deterministic=False)


def _export_dir(tmp_path, rng, algo="rllib-marl"):
    from agents.rllib.export import CONFIG_FILE, POLICY_FILE
    d = tmp_path / "exported"
    d.mkdir()
    act = 3 if algo == "rllib-marl" else 6
    _random_policy(rng, act_dim=act, rows=2 if act == 3 else 1).save(d / POLICY_FILE)
    save_rllib_config(parse_rllib_config({"algo": algo}), d / CONFIG_FILE)
    return d


def test_rllib_spec_builds_a_policy_controller(tmp_path):
    d = _export_dir(tmp_path, np.random.default_rng(1))
    assert is_policy_spec(f"rllib:{d}") and is_policy_spec(f"rllib-shield:{d}")
    ctrl = make_policy_controller(f"rllib:{d}")
    assert isinstance(ctrl, PolicyController) and ctrl.kind == "marl" and ctrl.shield
    assert not make_policy_controller(f"rllib-shield:{d}").shield


def test_rllib_spec_errors_name_the_problem(tmp_path):
    with pytest.raises(FileNotFoundError, match="policy.npz"):
        make_policy_controller(f"rllib:{tmp_path / 'nothing'}")
    d = _export_dir(tmp_path, np.random.default_rng(2))
    (d / "config.yaml").unlink()
    with pytest.raises(FileNotFoundError, match="config.yaml"):
        load_exported(d)
    # a per-vehicle actor (3 actions) declared single-agent in its config
    d2 = tmp_path / "mismatch"
    d2.mkdir()
    (d / "policy.npz").rename(d2 / "policy.npz")
    save_rllib_config(parse_rllib_config({"algo": "rllib-ppo"}), d2 / "config.yaml")
    with pytest.raises(ValueError, match="action space"):
        load_exported(d2)


def test_config_dict_is_plain_yaml_data():
    cfg = load_rllib_config(resources.config_file("training/rllib_marl_hover.yaml"))
    data = rllib_config_to_dict(cfg)
    assert isinstance(data["ppo"]["net_arch"], list)
    assert parse_rllib_config(data) == cfg


def test_shipped_rllib_policy_holds_hover_below_10_cm():
    """The shipped policy (agents/pretrained/rllib_marl_hover), by name, through the same
    path as ``scripts/evaluate.py --controller rllib:rllib_marl_hover --scenario hover``."""
    from agents.policies import evaluate_any
    summary, _ = evaluate_any("rllib:rllib_marl_hover", "hover", seed=0)
    assert summary["cycles"] == 4000 and summary["terminated"] is None
    assert max(summary["rmse_m"].values()) < 0.1, summary["rmse_m"]
    policy, cfg = load_exported("rllib_marl_hover")
    assert cfg.multi_agent and cfg.env.shield and policy.obs_mean.shape == (2, 47)
