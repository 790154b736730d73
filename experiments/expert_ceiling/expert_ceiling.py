"""How accurately the env's expert (AT-DEA) flies through a policy's action interface.

    python experiments/expert_ceiling/expert_ceiling.py \
        --config configs/training/dagger_track.yaml \
        [--scenarios figure8 gust staircase] [--episodes 4] [--seed0 1000] \
        [--thrust-scale 2 8] [--command-rate reference finite_difference] [--json OUT]

The v1 env is built as ``--config`` builds it (action mode, observation, shield), with
``expert=True``, for every combination of ``--thrust-scale`` (N per action unit; default:
the config's) and ``--command-rate`` (default: the config's). Every step sends
``info["expert_action"]`` (``agents.expert_flight.fly_expert``): AT-DEA's command for the
current state, as an action of that interface, clipped to [-1, 1]. AT-DEA with its own
analytic thrust rate flies figure8 at ~0.01 m; the loss through the interface is what the
interface removes: the command's rate feed-forward (``command_rate``) and, by clipping,
the range ``thrust_scale_n`` allows. It bounds what imitating the expert through that
interface can reach (a policy is not bound to the expert's law, so it is not a bound on
every policy).

Flown on each ``--scenarios`` entry (its reference and disturbances, no randomisation, env
seed 0) and, with ``--episodes N``, on N episodes of the config's training distribution (env
seeds ``seed0 ..``). Printed per case: RMSE per axis of the true payload position error over
the flight (m), steps flown, termination reason and the share of steps with a clipped
action entry (%).
"""

from __future__ import annotations

import argparse
import itertools
import json
from pathlib import Path

from agents.config import load_config
from agents.expert_flight import fly_expert, scenario_kwargs


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, required=True)
    ap.add_argument("--scenarios", nargs="*", default=["figure8"])
    ap.add_argument("--episodes", type=int, default=0,
                    help="training-distribution episodes (0: none)")
    ap.add_argument("--seed0", type=int, default=1000)
    ap.add_argument("--thrust-scale", type=float, nargs="*", default=None)
    ap.add_argument("--command-rate", nargs="*", default=None)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    cfg = load_config(args.config)
    if cfg.env.env_id != "SlungLoad-v1" or cfg.env.action_mode == "residual":
        raise SystemExit("--config must train on SlungLoad-v1 in action_mode feedforward or "
                         f"thrust (the expert is the residual's base); got {cfg.env.env_id}, "
                         f"{cfg.env.action_mode}")
    base = cfg.env.env_kwargs()
    rows = []
    for scale, rate in itertools.product(args.thrust_scale or [base["thrust_scale_n"]],
                                         args.command_rate or [base["command_rate"]]):
        kw = {**base, "thrust_scale_n": scale, "command_rate": rate}
        cases = [(name, scenario_kwargs(kw, name), 0) for name in args.scenarios]
        cases += [("training", kw, args.seed0 + k) for k in range(args.episodes)]
        for where, kwargs, seed in cases:
            row = {"thrust_scale_n": scale, "command_rate": rate, "where": where, "seed": seed,
                   **fly_expert(kwargs, cfg.env.shield, seed)}
            rows.append(row)
            print(json.dumps(row), flush=True)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
