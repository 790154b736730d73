"""RLlib smoke tests: 2 iterations single- and multi-agent with 2 env runners, checkpoint,
restore, resume, and the exported actor against the RLlib module it came from.

Skipped without Ray (``pip install 'slung-env[rllib]'``); CI installs the extra in its own
venv and runs this file there (.ci/run).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

ray = pytest.importorskip("ray")
pytest.importorskip("ray.rllib")
torch = pytest.importorskip("torch")

from agents.rllib.config import parse_rllib_config  # noqa: E402
from agents.rllib.export import ExportedPolicy, load_exported  # noqa: E402
from agents.rllib.train import train  # noqa: E402

BATCH = 200


def _cfg(algo: str, envs_per_runner: int):
    return parse_rllib_config({
        "algo": algo,
        "env": {"thrust_scale_n": 2.0, "randomization": {"initial_offset_m": [0.3, 0.3, 0.3]}},
        "ppo": {"train_batch_size": BATCH, "minibatch_size": 100, "num_epochs": 2,
                "log_std_init": -1.5, "reward_scale": 0.01, "net_arch": [16, 16]},
        "train": {"total_env_steps": 10 * BATCH, "num_env_runners": 2,
                  "num_envs_per_env_runner": envs_per_runner, "eval_freq": 0,
                  "checkpoint_freq": 0, "eval_seeds": [0]},
    })


@pytest.fixture(scope="module", autouse=True)
def _ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def _random_obs(rng, rows):
    # observations of the scale the filter saw (hover states +- noise)
    return rng.normal(0.0, 0.5, size=(rows, 47)).astype(np.float32)


def _module_actions(algo, cfg, obs):
    """The RLlib module's deterministic action for raw observations, through the env
    runner's own MeanStdFilter (no statistics update)."""
    from ray.rllib.connectors.env_to_module import MeanStdFilter
    from ray.rllib.core.columns import Columns
    runner = algo.env_runner
    filt = next(c for c in runner._env_to_module.connectors if isinstance(c, MeanStdFilter))
    if cfg.multi_agent:
        module = runner.module["shared"]
        rows = [filt._filters[a](obs[k], update=False) for k, a in enumerate(("uav_0",
                                                                              "uav_1"))]
    else:
        module = runner.module
        (only,) = filt._filters.values()
        rows = [only(obs[0], update=False)]
    x = torch.as_tensor(np.stack(rows))
    with torch.no_grad():
        out = module.forward_inference({Columns.OBS: x})
    dist_inputs = out[Columns.ACTION_DIST_INPUTS].numpy()
    return dist_inputs[:, : dist_inputs.shape[1] // 2], module


@pytest.mark.parametrize(("algo_name", "envs_per_runner"),
                         [("rllib-marl", 1), ("rllib-ppo", 2)])
def test_two_iterations_checkpoint_restore_resume(tmp_path, algo_name, envs_per_runner):
    cfg = _cfg(algo_name, envs_per_runner)
    out = tmp_path / "run"
    summary = train(cfg, out, max_iterations=2, progress=None)
    # two iterations of BATCH env steps each, sampled by the two env runners
    assert summary["env_steps"] == 2 * BATCH
    rows = [json.loads(line) for line in (out / "progress.jsonl").read_text().splitlines()]
    assert [r["iteration"] for r in rows] == [1, 2]
    assert all(r["iter_env_steps"] == BATCH for r in rows)
    assert any((out / "tb").iterdir())
    ckpt = out / "checkpoints" / f"step_{2 * BATCH}"
    assert ckpt.is_dir() and summary["checkpoint"] == str(ckpt)
    assert len(summary["curve"]) == 1 and set(summary["curve"][0]["rmse_m"]) == set("xyz")

    # resume: the algorithm restored from the checkpoint acts exactly as the actor
    # exported at that checkpoint (numpy), and the step counter continues from it
    exported, exported_cfg = load_exported(out / "policy")
    assert exported_cfg == cfg
    checked = []

    def compare(algo):
        rng = np.random.default_rng(0)
        rows_n = 2 if cfg.multi_agent else 1
        for _ in range(3):
            obs = _random_obs(rng, rows_n)
            want, module = _module_actions(algo, cfg, obs)
            got = exported.action_mean(obs if cfg.multi_agent else obs[0])
            np.testing.assert_allclose(got.reshape(want.shape), want, rtol=1e-5, atol=1e-5)
        # the log std was set from the config before training (2 updates move it little)
        np.testing.assert_allclose(module.pi.log_std.detach().numpy(), cfg.ppo.log_std_init,
                                   atol=0.05)
        checked.append(True)

    summary2 = train(cfg, out, resume=ckpt, max_iterations=1, progress=None, on_built=compare)
    assert checked == [True]
    assert summary2["env_steps"] == 3 * BATCH
    assert len(summary2["curve"]) == 2
    # the filter's statistics came back from the checkpoint and kept updating
    assert exported.obs_std is not None and np.all(exported.obs_std.max(axis=1) > 0)
    again, _ = load_exported(out / "policy")
    assert not np.array_equal(again.obs_mean, exported.obs_mean)


def test_exported_policy_is_the_modules_mlp():
    """``actor_from_state_dict`` against a freshly built RLlib module (no env, no Ray
    actors): same deterministic actions on random observations."""
    import gymnasium
    from ray.rllib.algorithms.ppo.torch.default_ppo_torch_rl_module import (
        DefaultPPOTorchRLModule,
    )
    from ray.rllib.core.columns import Columns
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig

    from agents.rllib.export import actor_from_state_dict
    module = DefaultPPOTorchRLModule(
        observation_space=gymnasium.spaces.Box(-np.inf, np.inf, (47,), np.float32),
        action_space=gymnasium.spaces.Box(-1.0, 1.0, (3,), np.float32),
        inference_only=False,
        model_config=DefaultModelConfig(fcnet_hiddens=[32, 24], fcnet_activation="relu",
                                        vf_share_layers=False, free_log_std=True).__dict__)
    pol = actor_from_state_dict(module.state_dict(), "relu")
    assert isinstance(pol, ExportedPolicy) and pol.obs_dim == 47 and pol.action_dim == 3
    obs = np.random.default_rng(1).normal(size=(5, 47)).astype(np.float32)
    with torch.no_grad():
        out = module.forward_inference({Columns.OBS: torch.as_tensor(obs)})
    want = out[Columns.ACTION_DIST_INPUTS].numpy()[:, :3]
    pol_no_filter = pol  # no normalisation in this export: rows are free
    np.testing.assert_allclose(pol_no_filter.action_mean(obs), want, rtol=1e-5, atol=1e-5)
