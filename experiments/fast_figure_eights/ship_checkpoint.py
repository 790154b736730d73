"""Ship one checkpoint (or the final model) of a training run as a policy of ``agents/pretrained``.

    python experiments/fast_figure_eights/ship_checkpoint.py runs/fresh_a 7000000 \
        --name ppo_track --validation results/fresh_a_validation.json \
        --method "ppo (asymmetric actor-critic), from ppo_shielded_hover" --shipped "TEXT"

Writes ``NAME.zip`` (the checkpoint), ``NAME_obs_norm.npz`` (its ``VecNormalize`` input
statistics, all a shipped policy keeps) and ``NAME_summary.json``: the run's training
validation curve against wall time (``curve``), its hard-limit counts and outcomes over the
whole run and up to the checkpoint, its curriculum, and the checkpoint re-validation of
``validate_checkpoints.py`` (``checkpoint_validation``; ``shipped_eval`` the shipped point).
The recipe is ``configs/training/NAME.yaml``, which must equal the run's ``config.yaml``.
"""

from __future__ import annotations

import argparse
import json
import pickle
import shutil
from pathlib import Path

from agents.common import vecnormalize_for
from agents.config import load_config
from agents.policies import ObsNormalizer

PRETRAINED = Path(__file__).resolve().parents[2] / "agents" / "pretrained"
CONFIGS = Path(__file__).resolve().parents[2] / "configs" / "training"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("steps", type=int,
                    help="the checkpoint's step count (the run's last: its final model)")
    ap.add_argument("--name", required=True)
    ap.add_argument("--validation", type=Path, required=True,
                    help="validate_checkpoints.py --json output holding the checkpoint")
    ap.add_argument("--method", required=True)
    ap.add_argument("--shipped", required=True, help="how the checkpoint was picked")
    args = ap.parse_args()
    recipe = CONFIGS / f"{args.name}.yaml"
    if load_config(recipe) != load_config(args.run / "config.yaml"):
        raise ValueError(f"{recipe} is not the recipe {args.run} trained with")
    run = json.loads((args.run / "model_summary.json").read_text())
    # the run's final model (model.zip) when STEPS is its last step, else a checkpoint
    model = (args.run / "model.zip" if args.steps == run["timesteps"]
             else args.run / "checkpoints" / f"model_{args.steps}_steps.zip")
    with open(vecnormalize_for(model), "rb") as f:
        normalizer = ObsNormalizer.from_vecnormalize(pickle.load(f))
    curve = json.loads((args.run / "curve.json").read_text())
    validation = json.loads(args.validation.read_text())
    at_ckpt = [p for p in curve if p["timesteps"] == args.steps]
    picked = [p for p in validation["points"] if p.get("timesteps") == args.steps]
    if not at_ckpt or not picked:
        raise ValueError(f"no curve or validation point at {args.steps} steps")
    summary = {
        "algo": run["algo"], "method": args.method, "config": f"configs/training/{args.name}.yaml",
        "shipped": args.shipped, "shipped_eval": picked[0],
        "timesteps": run["timesteps"], "train_wall_s": run["train_wall_s"],
        "shipped_timesteps": args.steps, "shipped_train_wall_s": at_ckpt[0]["wall_s"],
        "hard_limit_counts": run["hard_limit_counts"],
        "training_outcomes": run["training_outcomes"],
        "hard_limit_counts_to_shipped": {**at_ckpt[0]["hard_limit_counts"],
                                         **{f"true_{k}": v for k, v in
                                            at_ckpt[0]["true_state_counts"].items()}},
        "curriculum": json.loads((args.run / "curriculum.json").read_text()),
        "curve": curve,
        "checkpoint_validation": validation["points"],
    }
    shutil.copy(model, PRETRAINED / f"{args.name}.zip")
    normalizer.save(PRETRAINED / f"{args.name}_obs_norm.npz")
    (PRETRAINED / f"{args.name}_summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    print(f"shipped {model} as {PRETRAINED / args.name}.zip")


if __name__ == "__main__":
    main()
