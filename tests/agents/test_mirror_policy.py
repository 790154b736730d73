"""``ppo.mirror_equivariant``: the single-agent policy ``[f(o), M f(P o)]`` gives the mirrored
state the mirrored, swapped command for any weights; its DAgger normalisation commutes with
the mirror; it trains, saves and loads as ``ppo:``; configs that cannot use it are refused."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from agents.mirror_policy import MirrorEquivariantPolicy, symmetric_statistics
from agents.policies import joint_action, mirror_of
from slung_env.envs.multi_agent import MIRROR_ACTION

ENV = {"env_id": "SlungLoad-v1", "action_mode": "feedforward", "command_rate": "filtered",
       "observation": "formation_rates", "domain_randomization": False,
       "episode_length_s": 2.0}


def _mirror_joint(a: np.ndarray) -> np.ndarray:
    """The world-frame joint command of the mirrored state: UAVs swapped, each mirrored."""
    return np.concatenate([a[:, 3:] * MIRROR_ACTION, a[:, :3] * MIRROR_ACTION], axis=1)


def _policy(seed: int) -> MirrorEquivariantPolicy:
    from gymnasium import spaces
    torch.manual_seed(seed)
    policy = MirrorEquivariantPolicy(spaces.Box(-np.inf, np.inf, (62,), np.float32),
                                     spaces.Box(-1.0, 1.0, (6,), np.float32),
                                     lambda _: 1e-3, net_arch={"pi": [16, 8], "vf": [8]})
    with torch.no_grad():  # O(1) weights everywhere: SB3's 0.01 output gain hides little
        for p in policy.parameters():
            p.normal_()
    return policy


def _mean(policy: MirrorEquivariantPolicy, x: np.ndarray) -> np.ndarray:
    with torch.no_grad():
        dist = policy.get_distribution(torch.as_tensor(x, dtype=torch.float32))
        return dist.distribution.mean.numpy().astype(np.float64)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**16), obs_seed=st.integers(0, 2**16))
def test_the_mirrored_state_gets_the_mirrored_swapped_command_for_any_weights(seed, obs_seed):
    policy = _policy(seed)
    perm, sign = mirror_of(62)
    x = np.random.default_rng(obs_seed).normal(0.0, 2.0, (4, 62)).astype(np.float32)
    a, a_mirrored = _mean(policy, x), _mean(policy, x[:, perm] * sign)
    assert np.abs(a).max() > 0.1     # a command large enough that a wrong sign would show
    np.testing.assert_allclose(a_mirrored, _mirror_joint(a), rtol=1e-5, atol=1e-5)
    # and not because the two halves are trivially related: UAV 1's half is its own
    assert not np.allclose(a[:, :3], a[:, 3:] * MIRROR_ACTION, atol=1e-3)


def test_symmetric_statistics_are_those_of_the_data_pooled_with_its_mirror():
    perm, sign = mirror_of(62)
    obs = np.random.default_rng(1).normal(np.linspace(-1, 2, 62), np.linspace(0.1, 3, 62),
                                          (500, 62))
    mean, var = symmetric_statistics(obs)
    pooled = np.concatenate([obs, obs[:, perm] * sign])
    np.testing.assert_allclose(mean, pooled.mean(axis=0), atol=1e-12)
    np.testing.assert_allclose(var, pooled.var(axis=0), rtol=1e-10, atol=1e-12)
    # the property that matters: normalising commutes with the mirror
    x = obs[:3]
    normalise = lambda o: (o - mean) / np.sqrt(var)  # noqa: E731
    np.testing.assert_allclose(normalise(x[:, perm] * sign), normalise(x)[:, perm] * sign,
                               atol=1e-12)


def test_a_tiny_mirror_dagger_run_loads_as_ppo_and_is_equivariant_on_raw_states(tmp_path):
    from agents.config import parse_config
    from agents.imitation import train_with_bc
    from agents.policies import load_policy
    cfg = parse_config({
        "algo": "ppo", "env": {"shield": True, **ENV},
        "ppo": {"net_arch": [16, 16], "mirror_equivariant": True},
        "bc": {"rounds": 2, "steps_per_round": 200, "collect_envs": 2, "epochs": 2},
        "train": {"total_timesteps": 1, "n_envs": 1, "vec_env": "dummy", "eval_freq": 0,
                  "checkpoint_freq": 0}})
    summary = train_with_bc(cfg, tmp_path, tb=False)
    assert [r["samples"] for r in summary["bc"]] == [200, 400]   # one sample per state
    model, _, normalizer = load_policy(tmp_path / "bc_model.zip", "ppo")
    assert isinstance(model.policy, MirrorEquivariantPolicy)
    perm, sign = mirror_of(62)
    # states of the data's own scale (the fitted statistics), away from the data mean
    obs = (normalizer.mean + np.sqrt(normalizer.var)
           * np.random.default_rng(2).normal(0.0, 1.0, (6, 62))).astype(np.float32)
    a = joint_action(model, normalizer, obs)
    a_mirrored = joint_action(model, normalizer, (obs[:, perm] * sign).astype(np.float32))
    np.testing.assert_allclose(a_mirrored, _mirror_joint(a), atol=1e-5)


@pytest.mark.parametrize(("change", "match"), [
    ({"algo": "marl"}, "algo 'marl'"),
    ({"env": {**ENV, "command_rate": "action"}}, "command_rate 'action'"),
    ({"ppo": {"mirror_equivariant": "yes"}}, "ppo.mirror_equivariant must be true or false"),
])
def test_configs_that_cannot_use_the_mirror_policy_are_refused(change, match):
    from agents.config import parse_config
    raw = {"algo": "ppo", "env": dict(ENV), "ppo": {"mirror_equivariant": True}}
    for key, value in change.items():
        raw[key] = {**raw[key], **value} if isinstance(value, dict) else value
    with pytest.raises(ValueError, match=match):
        parse_config(raw)


def test_the_shipped_dagger_track_is_mirror_equivariant_on_raw_states():
    from agents.policies import load_policy
    model, cfg, normalizer = load_policy("dagger_track", "ppo")
    assert cfg.ppo.mirror_equivariant and cfg.env.error_integral
    assert isinstance(model.policy, MirrorEquivariantPolicy)
    perm, sign = mirror_of(65)
    np.testing.assert_allclose(normalizer.mean[perm] * sign, normalizer.mean, atol=1e-9)
    np.testing.assert_allclose(normalizer.var[perm], normalizer.var, rtol=1e-9)
    obs = (normalizer.mean + np.sqrt(np.minimum(normalizer.var, 1.0))
           * np.random.default_rng(3).normal(0.0, 1.0, (6, 65))).astype(np.float32)
    a = joint_action(model, normalizer, obs)
    a_mirrored = joint_action(model, normalizer, (obs[:, perm] * sign).astype(np.float32))
    np.testing.assert_allclose(a_mirrored, _mirror_joint(a), atol=1e-5)
