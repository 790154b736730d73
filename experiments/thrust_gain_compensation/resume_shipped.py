"""Prepare a run directory that ``--resume`` continues from a shipped PPO policy.

    python experiments/thrust_gain_compensation/resume_shipped.py agents/pretrained/ppo_track.zip \
        --config configs/training/ppo_track.yaml --out runs/ppo_track [--steps-per-env 2000]
    python scripts/train_ppo.py --config configs/training/ppo_track.yaml --out runs/ppo_track \
        --resume runs/ppo_track/checkpoints/model_STEPS_steps.zip

A shipped model keeps its input normalisation (``*_obs_norm.npz``: the observation and, for a
privileged critic, its extra entries), while ``--resume`` needs the full ``VecNormalize`` of
training, which also holds the running variance of the discounted return that scales every
reward. This script rebuilds that pickle: the input statistics from the shipped file, the
return variance from ``--steps-per-env`` steps of the shipped model (stochastic actions, as
in training) on the config's training envs at the summary's last curriculum level, as
``VecNormalize`` itself updates it; each statistic is given the count of the steps trained
so far, so that it moves as slowly as the original would. The run directory also gets the
shipped summary (curve, wall time and hard-limit counts carry over) and the curriculum state.
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("model", type=Path)
    ap.add_argument("--config", type=Path, required=True)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--steps-per-env", type=int, default=2000)
    args = ap.parse_args()
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from agents.asymmetric import PrivilegedCritic
    from agents.common import artefact_paths, make_vec_env
    from agents.config import load_config
    from agents.curriculum import set_level
    from agents.policies import ObsNormalizer
    torch.set_num_threads(1)

    cfg = load_config(args.config)
    files = artefact_paths(args.model)
    summary = json.loads(files["summary"].read_text())
    shipped = ObsNormalizer.load(files["obs_norm"])
    model = PPO.load(args.model, device="cpu")
    steps = int(model.num_timesteps)
    level = float(summary["curriculum"]["level"])

    venv = PrivilegedCritic(make_vec_env(cfg))
    set_level(venv, level)
    norm = VecNormalize(venv, norm_obs=cfg.train.normalize_obs,
                        norm_reward=cfg.train.normalize_reward, clip_obs=cfg.train.clip_obs,
                        gamma=cfg.ppo.gamma)
    if norm.obs_rms.mean.shape != shipped.mean.shape:
        raise ValueError(f"{files['obs_norm']} has {shipped.mean.shape[0]} input entries; the "
                         f"training env of {args.config} has {norm.obs_rms.mean.shape[0]}")

    def use_shipped_inputs() -> None:
        norm.obs_rms.mean[:], norm.obs_rms.var[:] = shipped.mean, shipped.var
        norm.obs_rms.count = float(steps)  # moves as slowly as after the steps trained

    use_shipped_inputs()
    obs = norm.reset()
    for _ in range(args.steps_per_env):  # VecNormalize's own update of the return variance
        action, _ = model.predict(obs, deterministic=False)
        obs = norm.step(action)[0]
    use_shipped_inputs()  # exactly the shipped statistics, not nudged by the rollouts
    norm.ret_rms.count = float(steps)
    ckpt = args.out / "checkpoints"
    ckpt.mkdir(parents=True, exist_ok=True)
    shutil.copy(args.model, ckpt / f"model_{steps}_steps.zip")
    norm.save(str(ckpt / f"model_vecnormalize_{steps}_steps.pkl"))
    (args.out / "model_summary.json").write_text(json.dumps(summary, indent=1))
    (args.out / "curve.json").write_text(json.dumps(summary["curve"], indent=1))
    (args.out / "curriculum.json").write_text(json.dumps(summary["curriculum"], indent=1))
    venv.close()
    print(f"{ckpt / f'model_{steps}_steps.zip'}: level {level}, return std "
          f"{np.sqrt(norm.ret_rms.var):.1f} over {args.steps_per_env} x {venv.num_envs} steps")


if __name__ == "__main__":
    main()
