"""BC fit on a known target, critic warm-up freezing, Lagrangian penalty and dual ascent."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv

from agents.lagrangian import DualAscent, LagrangianPenalty, find_penalty


class _CostEnv(gymnasium.Env):
    """Minimal Gymnasium env: reward 1, cost 0.5 per step."""

    observation_space = gymnasium.spaces.Box(-1.0, 1.0, (2,), np.float32)
    action_space = gymnasium.spaces.Box(-1.0, 1.0, (1,), np.float32)

    def reset(self, *, seed=None, options=None):
        return np.zeros(2, np.float32), {}

    def step(self, action):
        return np.zeros(2, np.float32), 1.0, False, False, {"cost": 0.5}



def test_penalty_subtracts_multiplier_times_cost():
    venv = LagrangianPenalty(DummyVecEnv([_CostEnv, _CostEnv]), multiplier=0.4)
    venv.reset()
    _, rewards, _, _ = venv.step(np.zeros((2, 1)))
    np.testing.assert_allclose(rewards, [1.0 - 0.4 * 0.5] * 2)
    assert venv.pop_mean_cost() == pytest.approx(0.5)
    assert venv.pop_mean_cost() == 0.0
    assert find_penalty(venv) is venv
    with pytest.raises(ValueError, match="multiplier"):
        LagrangianPenalty(DummyVecEnv([_CostEnv]), multiplier=-1.0)


def test_dual_ascent_moves_lambda_by_the_excess():
    from types import SimpleNamespace
    venv = LagrangianPenalty(DummyVecEnv([_CostEnv]), multiplier=0.0)
    venv.reset()
    for _ in range(4):
        venv.step(np.zeros((1, 1)))
    cb = DualAscent(cost_limit=0.1, lr=2.0)
    cb.model = SimpleNamespace(get_env=lambda: venv,
                               logger=SimpleNamespace(record=lambda *a, **k: None))
    cb.num_timesteps = 4
    cb._on_rollout_end()
    assert venv.multiplier == pytest.approx(2.0 * (0.5 - 0.1))
    cb._on_rollout_end()  # no steps since: mean cost 0 -> lambda falls, never below 0
    assert venv.multiplier == pytest.approx(max(0.0, 0.8 - 2.0 * 0.1))


def test_bc_fit_recovers_a_linear_policy():
    import torch
    from stable_baselines3 import PPO

    from agents.imitation import fit_policy
    torch.manual_seed(0)
    model = PPO("MlpPolicy", DummyVecEnv([_CostEnv]), policy_kwargs={"net_arch": [32, 32]},
                seed=0, device="cpu")
    rng = np.random.default_rng(0)
    x = rng.uniform(-1, 1, (2000, 2)).astype(np.float32)
    y = (0.6 * x[:, :1] - 0.3 * x[:, 1:]).astype(np.float32)
    with torch.no_grad():
        before = float(torch.mean((model.policy.get_distribution(torch.as_tensor(x))
                                   .distribution.mean - torch.as_tensor(y)) ** 2))
    after = fit_policy(model, x, y, epochs=30, batch_size=128, learning_rate=3e-3)
    assert after < 0.02 * before and after < 1e-3


def test_critic_warmup_freezes_only_the_actor():
    from stable_baselines3 import PPO

    from agents.imitation import CriticWarmup
    model = PPO("MlpPolicy", DummyVecEnv([_CostEnv]), n_steps=64, batch_size=64, seed=0,
                device="cpu")
    cb = CriticWarmup(10_000)
    cb.init_callback(model)
    cb.on_training_start({}, {})
    assert all(not p.requires_grad for p in model.policy.action_net.parameters())
    assert all(p.requires_grad for p in model.policy.value_net.parameters())
    actor = [p.detach().clone() for p in model.policy.action_net.parameters()]
    critic = [p.detach().clone() for p in model.policy.value_net.parameters()]
    model.learn(128, callback=cb)
    assert all(torch_equal(a, b) for a, b in
               zip(actor, model.policy.action_net.parameters(), strict=True))
    assert not all(torch_equal(a, b) for a, b in
                   zip(critic, model.policy.value_net.parameters(), strict=True))


def torch_equal(a, b):
    import torch
    return bool(torch.equal(a, b.detach()))


def test_collect_counts_the_hard_limits_of_every_shielded_step():
    """BC's data collection is shielded training too: its steps are counted like PPO's."""
    from agents.common import make_env
    from agents.config import parse_config
    from agents.imitation import collect
    from agents.training import new_hard_limit_counts
    cfg = parse_config({"algo": "ppo", "env": {
        "env_id": "SlungLoad-v1", "expert": True, "shield": True, "episode_length_s": 0.1,
        "command_rate": "filtered", "domain_randomization": False}})
    envs = [make_env(cfg, 3)(), make_env(cfg, 4)()]
    limits = new_hard_limit_counts()
    obs, act, ends = collect(envs, 60, np.random.default_rng(0), limits=limits)
    assert obs.shape == (60, 62) and act.shape == (60, 6)
    assert limits["steps"] == 60 and limits["any"] == 0
    assert ends == {"time_limit": 2}   # 20-step episodes, 30 steps per env


def test_cosine_lr_anneals_the_fit_to_a_stop():
    """The step size of every Adam step: constant without ``cosine_lr``; with it, falling
    from ``learning_rate`` to ~0 over the fit's 4 epochs x 8 minibatches."""
    import torch
    from stable_baselines3 import PPO

    from agents.imitation import fit_policy
    rng = np.random.default_rng(1)
    x = rng.uniform(-1, 1, (512, 2)).astype(np.float32)
    y = np.sin(3 * x[:, :1]).astype(np.float32)
    lrs = {}
    for cosine in (False, True):
        torch.manual_seed(0)
        model = PPO("MlpPolicy", DummyVecEnv([_CostEnv]), seed=0, device="cpu")
        lrs[cosine] = []
        original = torch.optim.Adam.step

        def spy(self, *a, seen=lrs[cosine], step=original, **k):
            seen.append(self.param_groups[0]["lr"])
            return step(self, *a, **k)
        torch.optim.Adam.step = spy
        try:
            fit_policy(model, x, y, epochs=4, batch_size=64, learning_rate=1e-3,
                       cosine_lr=cosine)
        finally:
            torch.optim.Adam.step = original
    assert len(lrs[True]) == len(lrs[False]) == 4 * 8
    assert all(v == 1e-3 for v in lrs[False])
    assert lrs[True][0] == pytest.approx(1e-3)
    assert lrs[True][-1] < 0.01 * 1e-3 and np.all(np.diff(lrs[True]) <= 0)
