"""``scripts/train_rllib.py``: train slung-env policies on Ray RLlib (``agents.rllib.train``)."""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path

from agents.rllib.config import load_rllib_config, parse_rllib_config, rllib_config_to_dict
from agents.rllib.train import train
from slung_env import resources

__all__ = ["TRAIN_RLLIB_DOC", "train_rllib_main", "with_overrides"]

TRAIN_RLLIB_DOC = """\
Train shielded PPO on Ray RLlib (new API stack): per-vehicle multi-agent with one shared
policy (algo rllib-marl, the default config) or single agent on the native vector env
(algo rllib-ppo, configs/training/rllib_ppo_hover.yaml).

    python scripts/train_rllib.py [--config configs/training/rllib_marl_hover.yaml]
        [--out runs/rllib_marl_hover] [--env-steps N] [--seed N] [--num-env-runners N]
        [--num-envs-per-env-runner N] [--no-shield] [--address auto|HOST:PORT]
        [--resume OUT/checkpoints/step_N] [--iterations N] [--no-tb] [--quiet]

Starts a local Ray unless --address joins a running cluster (`ray start --head` on one
machine, `ray start --address=HEAD:6379` on the others; README "Scaling out").
Writes OUT/policy (the exported actor: evaluate with
`python scripts/evaluate.py --controller rllib:OUT/policy --scenario hover`),
OUT/best_policy, OUT/checkpoints/, OUT/curve.json, OUT/progress.jsonl (one line per
iteration, with env steps/s) and OUT/tb (`tensorboard --logdir OUT/tb`).
"""


def with_overrides(cfg, *, env_steps=None, seed=None, num_env_runners=None,
                   num_envs_per_env_runner=None, shield=None):
    """``cfg`` with command-line overrides (None keeps the config's value), re-validated."""
    data = rllib_config_to_dict(cfg)
    for key, value in (("total_env_steps", env_steps), ("seed", seed),
                       ("num_env_runners", num_env_runners),
                       ("num_envs_per_env_runner", num_envs_per_env_runner)):
        if value is not None:
            data["train"][key] = value
    if shield is not None:
        data["env"]["shield"] = shield
    return parse_rllib_config(data)


def train_rllib_main(argv: Sequence[str] | None = None) -> None:
    """The command line (``argv`` default ``sys.argv[1:]``)."""
    ap = argparse.ArgumentParser(description=TRAIN_RLLIB_DOC,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--config", type=Path, default=None,
                    help="RLlib training YAML (default: the shipped "
                    "configs/training/rllib_marl_hover.yaml)")
    ap.add_argument("--out", type=Path, default=None, help="default: runs/<config name>")
    ap.add_argument("--env-steps", type=int, default=None, help="total env steps")
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--num-env-runners", type=int, default=None)
    ap.add_argument("--num-envs-per-env-runner", type=int, default=None)
    ap.add_argument("--no-shield", action="store_true", help="train without the shield")
    ap.add_argument("--address", default=None,
                    help="Ray cluster to join ('auto' or HOST:PORT); default: a local Ray")
    ap.add_argument("--resume", type=Path, default=None,
                    help="checkpoint directory (OUT/checkpoints/step_N) to continue")
    ap.add_argument("--iterations", type=int, default=None,
                    help="stop after N training iterations (throughput runs, smoke tests)")
    ap.add_argument("--no-tb", action="store_true", help="no TensorBoard logs")
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    args = ap.parse_args(argv)
    path = args.config or resources.config_file("training/rllib_marl_hover.yaml")
    cfg = with_overrides(load_rllib_config(path), env_steps=args.env_steps, seed=args.seed,
                         num_env_runners=args.num_env_runners,
                         num_envs_per_env_runner=args.num_envs_per_env_runner,
                         shield=False if args.no_shield else None)
    if args.resume is not None and not args.resume.is_dir():
        ap.error(f"--resume {args.resume}: not a checkpoint directory")
    try:
        import ray  # noqa: F401
    except ImportError:
        ap.error("RLlib training needs the rllib extra: pip install 'slung-env[rllib]'")
    out = args.out or Path("runs") / Path(path).stem
    summary = train(cfg, out, resume=args.resume, address=args.address, tb=not args.no_tb,
                    progress=None if args.quiet else print, max_iterations=args.iterations)
    summary.pop("curve", None)
    print(json.dumps(summary, indent=1))
