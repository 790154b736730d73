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
    # the numpy actor, as a saved policy's controller flies it: equal to SB3's to float32
    np.testing.assert_allclose(flown, model.predict(norm(obs), deterministic=True)[0],
                               rtol=0, atol=1e-6)
    assert not np.allclose(flown, model.predict(obs, deterministic=True)[0])


def test_a_privileged_critic_model_acts_on_the_observation_alone(tmp_path):
    # its normaliser covers the observation and the critic's privileged entries; the actor
    # reads the observation only, as a saved policy's controller runs it
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecMonitor

    from agents.asymmetric import AsymmetricPolicy, PrivilegedCritic
    from agents.policies import ObsNormalizer
    from slung_env.envs.privileged import PRIVILEGED_SIZE
    from slung_env.vector.sb3 import make_sb3_vec_env
    venv = make_sb3_vec_env({}, 2, 0, env_id="SlungLoad-v1")
    n_obs = venv.observation_space.shape[0]
    model = PPO(AsymmetricPolicy, PrivilegedCritic(VecMonitor(venv)), n_steps=8, device="cpu",
                policy_kwargs={"actor_obs_dim": n_obs, "net_arch": {"pi": [16], "vf": [16]}})
    with torch.no_grad():
        for p in model.policy.action_net.parameters():
            p.normal_(0, 0.3)
    path = tmp_path / "policy.zip"
    model.save(path)
    rng = np.random.default_rng(2)
    norm = ObsNormalizer(rng.normal(size=n_obs + PRIVILEGED_SIZE),
                         rng.uniform(0.5, 2.0, n_obs + PRIVILEGED_SIZE))
    norm.save(tmp_path / "policy_obs_norm.npz")
    policy = tc.load_checkpoint(path, None)
    for _ in range(4):
        obs = rng.normal(size=n_obs).astype(np.float32)
        full = np.concatenate([obs, rng.normal(size=PRIVILEGED_SIZE)]).astype(np.float32)
        a, _ = model.predict(norm(full[None]), deterministic=True)
        np.testing.assert_allclose(policy(obs), np.clip(a[0], -1, 1), rtol=0, atol=1e-5)
    venv.close()
