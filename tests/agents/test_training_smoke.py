"""Smoke tests of the trainers: a few thousand steps, save, reload, evaluate, resume.

Marked slow (``python -m pytest -m slow tests/agents``): each trains for ~10-30 s.
"""

import json

import pytest

from agents.config import parse_config
from agents.policies import make_policy_controller
from agents.training import evaluate_policy_rmse


def _cfg(algo, **train):
    return parse_config({
        "algo": algo,
        "env": {"episode_length_s": 1.0, "thrust_scale_n": 2.0},
        "ppo": {"n_steps": 256, "batch_size": 128, "n_epochs": 2, "log_std_init": -1.5},
        "train": {"total_timesteps": 2048, "n_envs": 2, "vec_env": "dummy",
                  "eval_freq": 1024, "checkpoint_freq": 1024, **train},
    })


def _check_run(out, algo, steps):
    summary = json.loads((out / "model_summary.json").read_text())
    assert summary["timesteps"] >= steps
    # the shield leaves no hard-limit violation of the applied command
    assert summary["hard_limit_counts"]["any"] == 0
    assert summary["hard_limit_counts"]["steps"] > 0
    assert summary["curve"] and summary["curve"][-1]["timesteps"] == summary["timesteps"]
    steps = [p["timesteps"] for p in summary["curve"]]
    assert steps == sorted(set(steps)), f"evaluations repeated: {steps}"
    ctrl = make_policy_controller(f"{algo}:{out / 'model.zip'}")
    res = evaluate_policy_rmse(ctrl, "hover", (0,))
    assert all(t is None for t in res["terminated"])
    assert res["rmse_max_axis_m"] > 0
    return summary


@pytest.mark.slow
@pytest.mark.parametrize("algo, vec_env", [("ppo", "dummy"), ("ppo", "subproc"),
                                           ("ppo", "native"), ("marl", "dummy"),
                                           ("marl", "subproc")])
def test_train_save_reload_evaluate_resume(tmp_path, algo, vec_env):
    # subproc: the shield and the hard-limit counts live in the worker processes.
    if vec_env == "native":
        pytest.importorskip("slung_env.vector.sb3")
    if algo == "ppo":
        from agents.ppo import train
    else:
        from agents.marl import train
    out = tmp_path / algo
    cfg = _cfg(algo, vec_env=vec_env)
    first = train(cfg, out, progress_bar=False)
    _check_run(out, algo, 2048)
    ckpts = sorted((out / "checkpoints").glob("model_*_steps.zip"))
    assert ckpts, "no checkpoint written"
    longer = _cfg(algo, total_timesteps=4096, vec_env=vec_env)
    second = train(longer, out, resume=ckpts[-1], progress_bar=False)
    _check_run(out, algo, 4096)
    # progress is kept: the curve continues, steps are counted on
    assert len(second["curve"]) > len(first["curve"])
    assert second["hard_limit_counts"]["steps"] > first["hard_limit_counts"]["steps"]
    tb_runs = list((out / "tb").iterdir())
    assert len(tb_runs) == 1, f"resume opened a new TensorBoard run: {tb_runs}"


def test_missing_resume_checkpoint(tmp_path):
    from agents.ppo import train
    with pytest.raises(FileNotFoundError, match="resume"):
        train(_cfg("ppo"), tmp_path, resume=tmp_path / "nope.zip", progress_bar=False)


def _trained_params(algo, out, seed):
    import torch
    from stable_baselines3 import PPO
    train = __import__(f"agents.{algo}", fromlist=["train"]).train
    cfg = _cfg(algo, total_timesteps=1024, eval_freq=10**6, checkpoint_freq=10**6, seed=seed)
    train(cfg, out, progress_bar=False, tb=False)
    params = PPO.load(out / "model.zip", device="cpu").policy.state_dict()
    return torch.cat([p.flatten() for p in params.values()])


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["ppo", "marl"])
def test_training_is_deterministic_for_a_seed(tmp_path, algo):
    import torch
    a = _trained_params(algo, tmp_path / "a", seed=5)
    b = _trained_params(algo, tmp_path / "b", seed=5)
    c = _trained_params(algo, tmp_path / "c", seed=6)
    assert torch.equal(a, b), "same seed, different weights"
    assert not torch.equal(a, c), "another seed gave the same weights"


@pytest.mark.slow
def test_violation_count_with_and_without_the_shield(tmp_path):
    # Wide exploration (std 1 x 8 N) reaches the tilt and tension limits often: the counter
    # must see that without the shield and see none with it.
    from agents.ppo import train
    counts = {}
    for shield in (False, True):
        cfg = parse_config({
            "algo": "ppo",
            "env": {"episode_length_s": 1.0, "thrust_scale_n": 8.0, "shield": shield},
            "ppo": {"n_steps": 512, "batch_size": 256, "n_epochs": 1, "log_std_init": 0.0},
            "train": {"total_timesteps": 2048, "n_envs": 2, "vec_env": "dummy",
                      "eval_freq": 0, "checkpoint_freq": 10**6},
        })
        counts[shield] = train(cfg, tmp_path / str(shield), progress_bar=False,
                               tb=False)["hard_limit_counts"]
    assert counts[False]["any"] > 100, counts[False]
    assert counts[True]["any"] == 0, counts[True]
    assert counts[True]["shield_corrections"] > 100, counts[True]
