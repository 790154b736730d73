"""Benchmark the MARL vec env: process-based (``train.vec_env: subproc``) vs in-process.

Builds ``agents.marl.make_vec_env`` from a training config (default
``configs/training/marl_hover.yaml``: shielded, monitored copies) with ``n_envs`` copies,
steps it with random actions and prints env steps/s (one env step = both agents of one
copy; SB3 sees 2 agent-steps) after a warm-up, for each vec env kind.

    python benchmarks/bench_marl_vec.py [--config FILE] [--n-envs 2] [--steps 2000] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from agents.config import apply_overrides, load_config
from agents.marl import make_vec_env

DEFAULT_CONFIG = Path(__file__).resolve().parents[1] / "configs" / "training" / "marl_hover.yaml"


def bench(kind: str, config: Path, n_envs: int, steps: int, warmup: int = 200) -> float:
    """Env steps/s of the ``kind`` vec env over ``steps`` vectorised steps."""
    cfg = apply_overrides(load_config(config), n_envs=n_envs, vec_env=kind)
    venv = make_vec_env(cfg, seed=0)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (warmup + steps, 2 * n_envs, 3)).astype(np.float32)
    venv.reset()
    for a in actions[:warmup]:
        venv.step(a)
    t = time.perf_counter()
    for a in actions[warmup:]:
        venv.step(a)
    dt = time.perf_counter() - t
    venv.close()
    return steps * n_envs / dt


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--config", type=Path, default=DEFAULT_CONFIG)
    ap.add_argument("--n-envs", type=int, default=2)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args()
    out = {}
    for kind in ("dummy", "subproc"):
        out[f"{kind}_env_steps_per_s"] = bench(kind, args.config, args.n_envs, args.steps)
        print(f"{kind:8s} n_envs={args.n_envs}: {out[f'{kind}_env_steps_per_s']:8.0f} env steps/s",
              flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
