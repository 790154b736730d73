"""RLlib sampling throughput: env steps/s of the env runners alone (no learning), by runner count.

    python benchmarks/bench_rllib.py [--config configs/training/rllib_marl_hover.yaml]
        [--runners 1 2] [--steps 2048] [--rounds 3] [--address auto|HOST:PORT] [--json OUT]

For each runner count, builds the config's algorithm on a local Ray (or on the Ray cluster
at ``--address``; the output names the nodes the runners landed on), samples once to warm
up (numba, first episodes), then times ``--rounds`` parallel rounds in which every remote
env runner samples ``--steps`` env steps (``EnvRunner.sample``, exploring). Prints and writes
the median env steps/s summed over runners; ``progress.jsonl`` of a training run gives the
throughput with learning (``env_steps_per_s``).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path


def _sample(runner, steps: int) -> int:
    episodes = runner.sample(num_timesteps=steps, explore=True)
    return int(sum(len(e) for e in episodes))


def main() -> None:
    from agents.rllib.algo import build_ppo_config
    from agents.rllib.cli import with_overrides
    from agents.rllib.config import load_rllib_config
    from agents.rllib.envs import register_envs
    from agents.rllib.train import env_runner_nodes, init_ray
    from slung_env import resources
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", type=Path,
                    default=resources.config_file("training/rllib_marl_hover.yaml"))
    ap.add_argument("--runners", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--steps", type=int, default=2048, help="env steps per runner per round")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--address", default=None,
                    help="Ray cluster to join ('auto' or HOST:PORT); default: a local Ray")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    init_ray(args.address)
    register_envs()
    out = {"config": str(args.config), "steps_per_runner": args.steps, "rounds": args.rounds,
           "address": args.address}
    for n in args.runners:
        cfg = with_overrides(load_rllib_config(args.config), num_env_runners=n)
        algo = build_ppo_config(cfg).build_algo()
        group = algo.env_runner_group
        nodes = env_runner_nodes(algo)
        group.foreach_env_runner(lambda r: _sample(r, args.steps), local_env_runner=False)
        rates = []
        for _ in range(args.rounds):
            t0 = time.perf_counter()
            counts = group.foreach_env_runner(lambda r: _sample(r, args.steps),
                                              local_env_runner=False)
            rates.append(sum(counts) / (time.perf_counter() - t0))
        algo.stop()
        out[f"runners_{n}_env_steps_per_s"] = statistics.median(rates)
        out[f"runners_{n}_nodes"] = len(set(nodes))
        print(f"{n} env runner(s) x {cfg.train.num_envs_per_env_runner} env(s) on "
              f"{len(set(nodes))} node(s) ({', '.join(x[:8] for x in nodes)}): "
              f"{statistics.median(rates):,.0f} env steps/s (rounds: "
              + ", ".join(f"{r:,.0f}" for r in rates) + ")", flush=True)
    if args.json:
        args.json.write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
