"""Fly a tracking policy on the nominal plant in calm air at a few sensor-noise levels.

    python experiments/thrust_gain_compensation/noise_dependence.py ppo:ppo_track \
        [--noise 0 0.3 1.0] [--draws 4] [--seed 910000] [--json OUT.json]

Each draw is a reference of the tracking task (``TaskDistribution``'s reference families)
on the nominal plant with no wind, gusts or rotor loss; the only randomised quantity is the
sensor noise, fixed at ``noise_scale`` x ``noise_unit`` (the ``noise`` scenario is 1.0,
the task draws 0-1.5). Seeds default to the training range (``check_training_seeds``), so
this can inform training without touching the evaluation range. Per level and draw: the
termination reason, the cycles flown and the RMSE per axis.
"""

from __future__ import annotations

import argparse
import functools
import json
from pathlib import Path

from agents.policies import make_controller_from_spec
from slung_env.distribution import TaskDistribution, check_training_seeds, evaluate_distribution

#: Every range of the task's randomisation off except the sensor noise.
CALM = {"payload_mass_kg": None, "cable_length_scale": None, "wind_speed_m_s": None,
        "gust_std_m_s": None, "rotor_efficiency": None}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("policy", help="a policy spec (ppo:ppo_track) or a controller name")
    ap.add_argument("--noise", type=float, nargs="+", default=[0.0, 0.3, 1.0])
    ap.add_argument("--draws", type=int, default=4)
    ap.add_argument("--seed", type=int, default=910_000)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    import torch
    torch.set_num_threads(1)
    check_training_seeds(args.seed, args.draws, "--seed")
    levels = []
    for scale in args.noise:
        dist = TaskDistribution(domain_randomization={**CALM, "noise_scale": [scale, scale]})
        factory = functools.partial(make_controller_from_spec, args.policy, dist.params)
        report = evaluate_distribution(factory, args.draws, args.seed, distribution=dist)
        rows = [{"seed": d["seed"], "family": d["family"],
                 "termination_reason": d["termination_reason"], "cycles": d["cycles"],
                 "rmse_m": {a: round(v, 4) for a, v in d["rmse_m"].items()}}
                for d in report["per_draw"]]
        levels.append({"noise_scale": scale, "success_rate": report["success_rate"],
                       "draws": rows})
        print(f"noise x {scale:g}: {report['successes']}/{args.draws} successes")
        for r in rows:
            print(f"  {r['seed']} {r['family']:>10}: {r['termination_reason'] or 'flew':>14} "
                  f"after {r['cycles']} cycles, RMSE {r['rmse_m']}")
    if args.json is not None:
        args.json.write_text(json.dumps({"policy": args.policy, "levels": levels},
                                        indent=1) + "\n")


if __name__ == "__main__":
    main()
