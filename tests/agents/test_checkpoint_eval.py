"""agents.checkpoint_eval: the training-distribution error it reports, for single-agent and
per-vehicle runs, against the error computed from the env's own trajectory."""

from __future__ import annotations

import gymnasium
import numpy as np

import agents.checkpoint_eval as tc
import slung_env  # noqa: F401  (registers the envs)
from agents.config import parse_config

ENV = {"env_id": "SlungLoad-v1", "episode_length_s": 0.5, "shield": True,
       "command_rate": "reference", "domain_randomization": {"noise_scale": [0.0, 0.0]}}


def _true_rmse(seeds) -> float:
    """RMS of |P_L - P_ref| over the zero-action episodes, from the env's true state."""
    kwargs = parse_config({"algo": "ppo", "env": ENV}).env.env_kwargs()
    env = gymnasium.make("SlungLoad-v1", **kwargs)
    sq = []
    for seed in seeds:
        env.reset(seed=seed)
        core = env.unwrapped.core
        done = False
        while not done:
            _, _, term, trunc, _ = env.step(np.zeros(6))
            sq.append(np.sum(np.square(core.state.payload_pos_w
                                       - core.reference.sample(core.time_s)[0])))
            done = term or trunc
    return float(np.sqrt(np.mean(sq)))


def test_single_agent_and_per_vehicle_zero_action_report_the_same_true_error():
    single = tc.fly(parse_config({"algo": "ppo", "env": ENV}), None, 2, 1000)
    marl = tc.fly(parse_config({"algo": "marl", "env": ENV}), None, 2, 1000)
    assert single == marl
    np.testing.assert_allclose(single["rmse_m"], _true_rmse([1000, 1001]), atol=1e-4)
    assert len(single["episode_rmse_m"]) == 2 and single["crashes"] == 0


def test_a_policy_is_called_with_the_observation_and_its_action_is_flown():
    cfg = parse_config({"algo": "marl", "env": ENV})
    seen = []

    def policy(obs):
        seen.append(obs.shape)
        return np.full((2, 3), 0.3, np.float32)

    pushed = tc.fly(cfg, policy, 1, 1000)
    assert seen and set(seen) == {(2, 62)}
    assert pushed["rmse_m"] != tc.fly(cfg, None, 1, 1000)["rmse_m"]


def test_a_shipped_policy_is_flown_with_its_saved_normaliser(tmp_path):
    # a shipped policy keeps its statistics in MODEL_obs_norm.npz only (no VecNormalize pickle)
    from stable_baselines3 import PPO

    from agents.policies import ObsNormalizer
    env = gymnasium.make("SlungLoad-v1")
    model = PPO("MlpPolicy", env, policy_kwargs={"net_arch": [8]}, n_steps=8, device="cpu")
    path = tmp_path / "policy.zip"
    model.save(path)
    rng = np.random.default_rng(0)
    norm = ObsNormalizer(rng.normal(size=62), rng.uniform(0.5, 4.0, 62))
    norm.save(tmp_path / "policy_obs_norm.npz")
    obs = rng.normal(size=62).astype(np.float32)
    flown = tc.load_checkpoint(path, None)(obs)
    np.testing.assert_allclose(flown, model.predict(norm(obs), deterministic=True)[0])
    assert not np.allclose(flown, model.predict(obs, deterministic=True)[0])
