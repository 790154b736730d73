"""The Lagrangian baseline of the safe-RL comparison (agents/lagrangian.py): the penalised
reward and the dual-ascent update against their definitions, the ``lagrangian:`` config
section, and its wiring into ``agents.ppo.train``."""

from __future__ import annotations

import json
from types import SimpleNamespace

import gymnasium
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from stable_baselines3.common.vec_env import DummyVecEnv

from agents.config import LagrangianConfig, parse_config
from agents.lagrangian import (
    HISTORY_FILE,
    DualAscent,
    LagrangianPenalty,
    dual_update,
    resumed_multiplier,
)

finite = st.floats(-10.0, 10.0, allow_nan=False)
nonneg = st.floats(0.0, 10.0, allow_nan=False)


class _ScriptedEnv(gymnasium.Env):
    """Reward and cost of step k read from two scripted lists (cost in ``info``)."""

    observation_space = gymnasium.spaces.Box(-1.0, 1.0, (1,), np.float32)
    action_space = gymnasium.spaces.Box(-1.0, 1.0, (1,), np.float32)

    def __init__(self, rewards, costs):
        self.rewards, self.costs, self.k = list(rewards), list(costs), 0

    def reset(self, *, seed=None, options=None):
        return np.zeros(1, np.float32), {}

    def step(self, action):
        r, c = self.rewards[self.k], self.costs[self.k]
        self.k += 1
        return np.zeros(1, np.float32), r, False, False, {"cost": c}


@given(lam=nonneg, steps=st.lists(st.tuples(finite, nonneg, finite, nonneg), min_size=1,
                                  max_size=8))
@settings(max_examples=50, deadline=None)
def test_penalised_reward_is_r_minus_lambda_c(lam, steps):
    """Per env and step: reward_seen = r - lambda * info["cost"]; the cost sum is kept."""
    r0, c0, r1, c1 = (list(x) for x in zip(*steps, strict=True))
    venv = LagrangianPenalty(DummyVecEnv([lambda: _ScriptedEnv(r0, c0),
                                          lambda: _ScriptedEnv(r1, c1)]), multiplier=lam)
    venv.reset()
    for k in range(len(steps)):
        _, rew, _, infos = venv.step(np.zeros((2, 1), np.float32))
        np.testing.assert_allclose(rew, [r0[k] - lam * c0[k], r1[k] - lam * c1[k]],
                                   rtol=1e-6, atol=1e-6)  # DummyVecEnv stores float32
        assert [i["cost"] for i in infos] == [c0[k], c1[k]]
    assert venv.pop_mean_cost() == pytest.approx(np.mean(c0 + c1))


@given(lam=nonneg, mean=nonneg, limit=nonneg, lr=st.floats(1e-3, 10.0))
def test_dual_update_is_projected_gradient_ascent(lam, mean, limit, lr):
    new = dual_update(lam, mean, limit, lr)
    assert new >= 0.0
    if lam + lr * (mean - limit) >= 0:
        assert new == pytest.approx(lam + lr * (mean - limit))
    else:
        assert new == 0.0
    # cost above the limit raises lambda, below lowers it (towards 0); strictly so whenever
    # the step is representable in floating point (1.0 + 1e-120 == 1.0)
    moved = lam + lr * (mean - limit) != lam
    if mean > limit:
        assert new > lam or not moved
    elif mean < limit and lam > 0:
        assert new < lam or not moved


def _callback_on(venv, cost_limit, lr, out_dir=None):
    cb = DualAscent(cost_limit=cost_limit, lr=lr, out_dir=out_dir)
    cb.model = SimpleNamespace(get_env=lambda: venv,
                               logger=SimpleNamespace(record=lambda *a, **k: None))
    return cb


def test_dual_ascent_callback_applies_the_update_per_rollout(tmp_path):
    costs = [0.2, 0.6, 0.0, 0.0]
    venv = LagrangianPenalty(DummyVecEnv([lambda: _ScriptedEnv([1.0] * 4, costs)]), 0.5)
    venv.reset()
    cb = _callback_on(venv, cost_limit=0.1, lr=3.0, out_dir=tmp_path)
    for _ in range(2):
        venv.step(np.zeros((1, 1), np.float32))
    cb.num_timesteps = 2
    cb._on_rollout_end()  # mean cost 0.4 > 0.1: lambda = 0.5 + 3 * 0.3
    assert venv.multiplier == pytest.approx(1.4)
    for _ in range(2):
        _, rew, _, _ = venv.step(np.zeros((1, 1), np.float32))
        assert rew[0] == pytest.approx(1.0)  # cost 0: no penalty whatever lambda
    cb.num_timesteps = 4
    cb._on_rollout_end()  # mean cost 0 < 0.1: lambda = 1.4 - 0.3
    assert venv.multiplier == pytest.approx(1.1)
    saved = json.loads((tmp_path / HISTORY_FILE).read_text())
    np.testing.assert_allclose(saved["history"], [[2, 0.4, 1.4], [4, 0.0, 1.1]])
    assert resumed_multiplier(tmp_path, 0.0) == pytest.approx(1.1)
    assert resumed_multiplier(tmp_path / "fresh", 0.25) == 0.25
    # a resumed callback continues the same history
    assert len(DualAscent(0.1, 3.0, out_dir=tmp_path).history) == 2


@pytest.mark.parametrize("kwargs, match", [({"cost_limit": -0.1}, "cost_limit"),
                                           ({"lr": 0.0}, "lr"),
                                           ({"lr": float("nan")}, "lr")])
def test_dual_ascent_rejects_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        DualAscent(**kwargs)


# --------------------------------------------------------------------------- config
def _cfg(**lagrangian):
    return {"algo": "ppo", "env": {"shield": False}, "lagrangian": lagrangian}


def test_lagrangian_section_parses_and_defaults_to_off():
    assert parse_config({"algo": "ppo"}).lagrangian is None
    lag = parse_config(_cfg(cost_limit=0.01, lr_lambda=2.0, initial_multiplier=0.5)).lagrangian
    assert lag == LagrangianConfig(cost_limit=0.01, lr_lambda=2.0, initial_multiplier=0.5)
    assert parse_config(_cfg()).lagrangian == LagrangianConfig()


@pytest.mark.parametrize("section, match", [
    ({"cost_limit": -1.0}, r"lagrangian\.cost_limit must be a finite number >= 0"),
    ({"cost_limit": float("inf")}, r"lagrangian\.cost_limit"),
    ({"lr_lambda": 0.0}, r"lagrangian\.lr_lambda must be a finite number > 0"),
    ({"lr_lambda": -2.0}, r"lagrangian\.lr_lambda"),
    ({"initial_multiplier": -0.5}, r"lagrangian\.initial_multiplier must be a finite"),
    ({"initial_multiplier": "big"}, r"lagrangian\.initial_multiplier must be a number"),
    ({"cost_limt": 0.1}, r"lagrangian\.cost_limt"),
])
def test_lagrangian_section_errors_name_the_field(section, match):
    with pytest.raises(ValueError, match=match):
        parse_config(_cfg(**section))


def test_lagrangian_needs_single_agent_ppo_without_bc():
    with pytest.raises(ValueError, match="lagrangian needs algo 'ppo'"):
        parse_config({"algo": "marl", "lagrangian": {}})
    with pytest.raises(ValueError, match="with bc"):
        parse_config({"algo": "ppo", "env": {"env_id": "SlungLoad-v1"}, "bc": {},
                      "lagrangian": {}})


@pytest.mark.parametrize("prefix", ["saferl_", "saferl_wide_"])
def test_saferl_configs_differ_only_in_shield_and_lagrangian(prefix):
    from pathlib import Path

    import yaml
    root = Path(__file__).resolve().parents[2] / "experiments" / "saferl_hover"
    raw = {v: yaml.safe_load((root / f"{prefix}{v}.yaml").read_text())
           for v in ("shield", "noshield", "lagrangian")}
    cfgs = {v: parse_config(d) for v, d in raw.items()}
    assert cfgs["shield"].env.shield and not cfgs["noshield"].env.shield
    assert not cfgs["lagrangian"].env.shield and cfgs["lagrangian"].lagrangian is not None
    assert cfgs["shield"].lagrangian is None and cfgs["noshield"].lagrangian is None
    for v, d in raw.items():
        rest = {**d, "env": {k: x for k, x in d["env"].items() if k != "shield"}}
        rest.pop("lagrangian", None)
        assert rest == {**raw["shield"], "env": {k: x for k, x in raw["shield"]["env"].items()
                                                 if k != "shield"}}, v


# --------------------------------------------------------------------------- wiring
def test_ppo_train_applies_the_penalty_and_dual_ascent(tmp_path):
    """A short unshielded run with wide exploration (so info["cost"] > 0): lambda follows
    the dual update of each rollout's mean cost, and the rollouts' costs add up to the
    cost the training counter saw."""
    from agents.ppo import train
    n_steps, n_envs, rollouts = 64, 2, 3
    cfg = parse_config({
        "algo": "ppo",
        "env": {"episode_length_s": 0.5, "thrust_scale_n": 12.0, "shield": False},
        "ppo": {"n_steps": n_steps, "batch_size": 64, "n_epochs": 1, "log_std_init": 0.5},
        "train": {"total_timesteps": rollouts * n_steps * n_envs, "n_envs": n_envs,
                  "vec_env": "dummy", "eval_freq": 0, "checkpoint_freq": 0},
        "lagrangian": {"cost_limit": 0.05, "lr_lambda": 0.5, "initial_multiplier": 0.2}})
    summary = train(cfg, tmp_path, progress_bar=False, tb=False)
    hist = json.loads((tmp_path / HISTORY_FILE).read_text())["history"]
    assert [h[0] for h in hist] == [(k + 1) * n_steps * n_envs for k in range(rollouts)]
    lam = 0.2
    for _, mean, after in hist:
        lam = max(0.0, lam + 0.5 * (mean - 0.05))
        assert after == pytest.approx(lam)
    assert max(h[1] for h in hist) > 0.05  # the constraint was active: lambda moved up
    cost_sum = summary["training_outcomes"]["cost_sum"]
    assert sum(h[1] for h in hist) * n_steps * n_envs == pytest.approx(cost_sum, rel=1e-6)
