"""agents.warm_start: a saved policy's weights carried into a run with a longer observation."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

import slung_env  # noqa: F401  (registers the envs)
from agents.policies import ObsNormalizer
from agents.warm_start import HIDDEN_VAR, input_indices, warm_start
from slung_env.envs.observation import OBS


def _ppo(env_id, net_arch, seed, **env_kw):
    venv = VecNormalize(DummyVecEnv([lambda: gymnasium.make(env_id, **env_kw)]))
    kw = {"net_arch": {"pi": net_arch, "vf": net_arch}, "log_std_init": -1.3}
    return PPO("MlpPolicy", venv, policy_kwargs=kw, seed=seed, device="cpu"), venv


@pytest.fixture()
def source(tmp_path):
    """A random v0 policy saved with a normaliser in which entries 6-8 never varied."""
    model, _ = _ppo("SlungLoad-v0", [16, 16], seed=1)
    path = tmp_path / "src.zip"
    model.save(path)
    rng = np.random.default_rng(0)
    var = rng.uniform(0.5, 2.0, 47)
    var[6:9] = 1e-9
    ObsNormalizer(rng.normal(size=47), var).save(tmp_path / "src_obs_norm.npz")
    # its training config (the trainer reads the source's action scale from it)
    (tmp_path / "src.yaml").write_text("algo: ppo\nenv: {env_id: SlungLoad-v0}\n")
    return model, path, var


def test_the_copy_is_the_source_on_the_shared_inputs(source):
    src, path, var = source
    new, venv = _ppo("SlungLoad-v1", [16, 16], seed=2, observation="formation",
                     domain_randomization=False)
    info = warm_start(new, venv, path, prior_count=500.0)
    assert info["shared_inputs"] == 44 and info["zeroed_inputs"] == 62 - 44
    z = torch.as_tensor(np.random.default_rng(3).normal(size=(64, 62)), dtype=torch.float32)
    z_src = z[:, :47].clone()
    z_src[:, 6:9] = 0.0  # what the source saw there
    with torch.no_grad():
        a_new = new.policy.get_distribution(z).distribution.mean
        a_src = src.policy.get_distribution(z_src).distribution.mean
        v_new = new.policy.predict_values(z)
        v_src = src.policy.predict_values(z_src)
    torch.testing.assert_close(a_new, a_src)
    torch.testing.assert_close(v_new, v_src)
    torch.testing.assert_close(new.policy.log_std, src.policy.log_std)
    # the normaliser starts from the source's statistics (variance 1 where it had none)
    norm = ObsNormalizer.load(path.with_name("src_obs_norm.npz"))
    np.testing.assert_allclose(venv.obs_rms.mean[:47], np.where(var < 1e-6, 0.0, norm.mean))
    np.testing.assert_allclose(venv.obs_rms.mean[47:], 0.0)
    np.testing.assert_allclose(venv.obs_rms.var[:47], np.where(var < 1e-6, 1.0, var))
    assert venv.obs_rms.count == 500.0


def test_dropped_inputs_start_at_zero_and_are_hidden(source):
    src, path, var = source
    new, venv = _ppo("SlungLoad-v1", [16, 16], seed=2, observation="formation",
                     domain_randomization=False)
    drop = ("uav_x_axis_0", "uav_body_rate_1[2]")
    idx = input_indices(drop, 62)
    np.testing.assert_array_equal(idx, [*range(OBS.uav_x_axis_0, OBS.uav_x_axis_0 + 3),
                                        OBS.uav_body_rate_1 + 2])
    info = warm_start(new, venv, path, drop_inputs=drop)
    assert info["zeroed_inputs"] == 62 - 44 + 4
    z = torch.as_tensor(np.random.default_rng(3).normal(size=(64, 62)), dtype=torch.float32)
    z_src = z[:, :47].clone()
    z_src[:, 6:9] = 0.0
    z_src[:, idx] = 0.0  # the dropped inputs read as if at the source's mean
    with torch.no_grad():
        a_new = new.policy.get_distribution(z).distribution.mean
        a_src = src.policy.get_distribution(z_src).distribution.mean
        first = new.policy.mlp_extractor.policy_net[0].weight
    torch.testing.assert_close(a_new, a_src)
    assert torch.all(first[:, idx] == 0.0) and torch.all(first[:, :6] != 0.0)
    np.testing.assert_allclose(venv.obs_rms.var[idx], HIDDEN_VAR)
    np.testing.assert_allclose(venv.obs_rms.mean[idx], 0.0)
    keep = np.setdiff1d(np.arange(47), np.r_[6, 7, 8, idx])
    np.testing.assert_allclose(venv.obs_rms.var[keep], var[keep])


@pytest.mark.parametrize("name, match", [("uav_yaw", "unknown observation block"),
                                         ("uav_body_rate_0[3]", r"in \[0, 2\]"),
                                         ("uav_body_rate_0[x]", r"in \[0, 2\]")])
def test_a_bad_dropped_input_is_named(name, match):
    with pytest.raises(ValueError, match=match):
        input_indices((name,), 62)


def test_dropping_inputs_needs_a_warm_start():
    from agents.config import PPOConfig
    with pytest.raises(ValueError, match="init_drop_inputs needs ppo.init_from"):
        PPOConfig(init_drop_inputs=("uav_x_axis_0",))


def test_a_shape_that_cannot_be_carried_is_named(source):
    _, path, _ = source
    new, venv = _ppo("SlungLoad-v1", [32, 16], seed=2, domain_randomization=False)
    with pytest.raises(ValueError, match="policy_net.2.weight|net_arch"):
        warm_start(new, venv, path)


def test_a_source_of_another_action_scale_commands_the_same_thrusts(source):
    """action_scale = source N per unit action / new: the mean action and its std scale by
    it, so mean and noise in N are the source's."""
    src, path, _ = source
    new, venv = _ppo("SlungLoad-v1", [16, 16], seed=2, observation="formation",
                     domain_randomization=False)
    info = warm_start(new, venv, path, action_scale=0.25)
    assert info["action_scale"] == 0.25
    z = torch.as_tensor(np.random.default_rng(3).normal(size=(64, 62)), dtype=torch.float32)
    z_src = z[:, :47].clone()
    z_src[:, 6:9] = 0.0
    with torch.no_grad():
        d_new = new.policy.get_distribution(z).distribution
        d_src = src.policy.get_distribution(z_src).distribution
    torch.testing.assert_close(d_new.mean, 0.25 * d_src.mean)
    torch.testing.assert_close(d_new.stddev, 0.25 * d_src.stddev)
    with pytest.raises(ValueError, match="action_scale"):
        warm_start(new, venv, path, action_scale=0.0)


def test_the_trainer_reads_the_source_action_scale_from_its_config(source, tmp_path):
    from agents.training import source_action_scale
    _, path, _ = source
    assert source_action_scale(path) == 10.0  # SlungLoad-v0's default thrust_scale_n
    path.with_suffix(".yaml").write_text(
        "algo: ppo\nenv: {env_id: SlungLoad-v0, thrust_scale_n: 2.0}\n")
    assert source_action_scale(path) == 2.0
    path.with_suffix(".yaml").unlink()
    with pytest.raises(FileNotFoundError, match="action scale"):
        source_action_scale(path)


def test_missing_source_is_named(tmp_path):
    new, venv = _ppo("SlungLoad-v1", [16, 16], seed=2, domain_randomization=False)
    with pytest.raises(FileNotFoundError, match="init_from"):
        warm_start(new, venv, tmp_path / "nothing.zip")


def test_a_training_config_starts_from_the_source_and_keeps_it_frozen_in_warmup(source, tmp_path):
    """``ppo.init_from`` + ``ppo.critic_warmup_steps`` through the trainer: after a run
    shorter than the warm-up the actor is still the copied one, the critic has moved."""
    from agents.config import parse_config
    from agents.ppo import train
    src, path, _ = source
    cfg = parse_config({
        "algo": "ppo",
        "env": {"env_id": "SlungLoad-v1", "observation": "formation", "shield": False,
                "domain_randomization": False, "episode_length_s": 0.5,
                "command_rate": "reference"},
        "ppo": {"init_from": str(path), "critic_warmup_steps": 10_000, "net_arch": [16, 16],
                "n_steps": 128, "batch_size": 64, "n_epochs": 2},
        "train": {"total_timesteps": 256, "n_envs": 1, "vec_env": "dummy", "eval_freq": 0,
                  "checkpoint_freq": 0}})
    train(cfg, tmp_path / "run", progress_bar=False, tb=False)
    new = PPO.load(tmp_path / "run" / "model.zip", device="cpu")
    s_src, s_new = src.policy.state_dict(), new.policy.state_dict()
    torch.testing.assert_close(s_new["action_net.weight"], s_src["action_net.weight"])
    torch.testing.assert_close(s_new["mlp_extractor.policy_net.2.weight"],
                               s_src["mlp_extractor.policy_net.2.weight"])
    assert not torch.equal(s_new["value_net.weight"], s_src["value_net.weight"])
    with pytest.raises(ValueError, match="ppo.critic_warmup_steps"):
        parse_config({"algo": "ppo", "ppo": {"critic_warmup_steps": -1}})


def test_a_training_checkpoint_brings_its_vecnormalize_statistics(source, tmp_path):
    """``model_<n>_steps.zip`` has no ``_obs_norm.npz``: the statistics come from the
    ``model_vecnormalize_<n>_steps.pkl`` beside it."""
    src, _, _ = source
    venv_src = VecNormalize(DummyVecEnv([lambda: gymnasium.make("SlungLoad-v0")]))
    venv_src.obs_rms.mean[:] = np.linspace(-1.0, 1.0, 47)
    venv_src.obs_rms.var[:] = np.linspace(0.5, 2.0, 47)
    ckpt = tmp_path / "checkpoints" / "model_800_steps.zip"
    ckpt.parent.mkdir()
    src.save(ckpt)
    venv_src.save(str(ckpt.with_name("model_vecnormalize_800_steps.pkl")))
    new, venv = _ppo("SlungLoad-v1", [16, 16], seed=2, domain_randomization=False)
    info = warm_start(new, venv, ckpt)
    assert info["shared_inputs"] == 47
    np.testing.assert_allclose(venv.obs_rms.mean[:47], np.linspace(-1.0, 1.0, 47))
    np.testing.assert_allclose(venv.obs_rms.var[:47], np.linspace(0.5, 2.0, 47))


def test_a_per_vehicle_source_starts_an_asymmetric_mirror_actor(tmp_path):
    """marl -> mirror-equivariant actor with a privileged critic: each vehicle's half is the
    per-vehicle source on that vehicle's view; the critic reads the source's inputs."""
    from stable_baselines3.common.vec_env import VecMonitor

    from agents.asymmetric import AsymmetricPolicy, PrivilegedCritic
    from agents.policies import mirror_of
    from slung_env.envs.multi_agent import MIRROR_ACTION
    from slung_env.vector.sb3 import make_sb3_vec_env
    src_venv = VecNormalize(DummyVecEnv([lambda: gymnasium.make("SlungLoad-v0")]))
    obs3 = gymnasium.spaces.Box(-1.0, 1.0, (3,), np.float32)
    src_venv.action_space = obs3
    src = PPO("MlpPolicy", src_venv, policy_kwargs={"net_arch": [16, 16]}, seed=1,
              device="cpu")
    with torch.no_grad():
        src.policy.action_net.weight.normal_(0, 0.3)
        src.policy.log_std.copy_(torch.tensor([-1.0, -1.5, -2.0]))
    path = tmp_path / "per_vehicle.zip"
    src.save(path)
    venv = VecNormalize(PrivilegedCritic(VecMonitor(make_sb3_vec_env(
        {"config": "SlungLoadTracking-v0", "error_integral": False}, 2, 0,
        env_id="SlungLoadTracking-v0"))))
    new = PPO(AsymmetricPolicy, venv, policy_kwargs={
        "actor_obs_dim": 62, "mirror": True, "net_arch": {"pi": [16, 16], "vf": [16, 16]}},
        seed=2, device="cpu")
    warm_start(new, venv, path)
    perm, sign = mirror_of(62)
    rng = np.random.default_rng(4)
    x = torch.as_tensor(rng.normal(size=(8, 62 + 12)), dtype=torch.float32)
    x[:, 47:62] = 0.0  # the tracking inputs the source lacks start at zero weight anyway
    mirrored = x[:, :62][:, perm] * torch.as_tensor(sign, dtype=torch.float32)
    with torch.no_grad():
        a = new.policy.get_distribution(x).distribution.mean
        own = src.policy.get_distribution(x[:, :47]).distribution.mean
        other = src.policy.get_distribution(mirrored[:, :47]).distribution.mean
        v_new = new.policy.predict_values(x)
        v_src = src.policy.predict_values(x[:, :47])
    torch.testing.assert_close(a[:, :3], own)
    mirror = torch.as_tensor(MIRROR_ACTION, dtype=torch.float32)
    torch.testing.assert_close(a[:, 3:], other * mirror)
    torch.testing.assert_close(v_new, v_src)
    torch.testing.assert_close(new.policy.log_std, torch.tensor([-1.0, -1.5, -2.0] * 2))
    venv.close()
