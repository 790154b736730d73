"""Fly a tracking policy on its training config's draws at one curriculum level, with and
without ``thrust_gain_compensation``: per draw the outcome and what was drawn.

    python experiments/thrust_gain_compensation/fly_level.py POLICY.zip \
        [--config configs/training/ppo_track.yaml] [--level 1.0] [--draws 40] \
        [--seed 7000000] [--json OUT.json]

The env is the config's training env (its 1 m training bound, the shield as it trains;
``agents.checkpoint_eval.training_env``), the policy deterministic, the draws seeded
``seed .. seed + draws - 1`` (outside the validation and evaluation ranges). A success is
the curriculum's: no termination and an RMS payload error of at most the config's
``curriculum.success_error_m``. A privileged-critic policy is given the observation with the
privileged state appended, the input its saved network takes (its actor reads the
observation only).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

import numpy as np

from agents.checkpoint_eval import load_checkpoint, training_env
from agents.config import load_config


def fly(policy_path: Path, config: Path, level: float, draws: int, seed: int,
        compensation: bool) -> list[dict]:
    cfg = load_config(config)
    env_cfg = dataclasses.replace(cfg.env, thrust_gain_compensation=compensation)
    cfg = dataclasses.replace(cfg, env=env_cfg)
    env = training_env(cfg)
    base = env.unwrapped
    base.set_curriculum_level(level)
    policy = load_checkpoint(policy_path)
    privileged = cfg.ppo.privileged_critic
    rows = []
    for k in range(draws):
        obs, info = env.reset(seed=seed + k)
        efficiency = np.asarray(info["domain_rotor_efficiency"], float)
        errors, done = [], False
        while not done:
            x = (np.concatenate([obs, base.privileged_state()]).astype(np.float32)
                 if privileged else obs)
            obs, _, term, trunc, info = env.step(policy(x))
            errors.append(info["position_error_m"])
            done = term or trunc
        rmse = float(np.sqrt(np.mean(np.square(errors))))
        rows.append({"seed": seed + k, "steps": len(errors), "terminated": bool(term),
                     "rmse_m": round(rmse, 4),
                     "success": bool(not term and rmse <= cfg.curriculum.success_error_m),
                     "min_rotor_efficiency": round(float(efficiency.min()), 4),
                     "payload_mass_kg": round(float(info["domain_payload_mass_kg"]), 4)})
    env.close()
    return rows


def summary(rows: list[dict]) -> dict:
    weak = [r for r in rows if r["min_rotor_efficiency"] < 0.85]
    return {"draws": len(rows), "successes": sum(r["success"] for r in rows),
            "terminated": sum(r["terminated"] for r in rows),
            "median_rmse_m": round(float(np.median([r["rmse_m"] for r in rows])), 4),
            "weak_rotor_draws": len(weak),
            "weak_rotor_terminated": sum(r["terminated"] for r in weak)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("policy", type=Path)
    ap.add_argument("--config", type=Path, default=Path("configs/training/ppo_track.yaml"))
    ap.add_argument("--level", type=float, default=1.0)
    ap.add_argument("--draws", type=int, default=40)
    ap.add_argument("--seed", type=int, default=7_000_000)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    out = {"policy": str(args.policy), "config": str(args.config), "level": args.level,
           "seed": args.seed}
    for compensation in (False, True):
        rows = fly(args.policy, args.config, args.level, args.draws, args.seed, compensation)
        key = "compensated" if compensation else "uncompensated"
        out[key] = {"summary": summary(rows), "draws": rows}
        print(key, json.dumps(out[key]["summary"]), flush=True)
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
