"""Fly a controller or policy on the tracking task's fastest figure-eights, calm nominal plant.

    python experiments/thrust_gain_compensation/fast_figure_eights.py ppo:ppo_track \
        [--period 3 5] [--draws 12] [--seed 920000] [--no-compensation] [--json OUT.json]

The draws are the task's Lissajous family restricted to frequency ratio 2 (a figure-eight),
an x period in ``--period`` (s) and an xy amplitude of 1.2-1.8 m (each capped, as in the
task, by its 7 m/s^2 peak acceleration), every other reference setting the task's, with no
randomisation (nominal plant, no wind, gusts or noise). The seeds are training-range ones
(``check_training_seeds``). Prints the success rate, the per-axis median RMSE, the
terminations and the slack events.
"""

from __future__ import annotations

import argparse
import functools
import json
from pathlib import Path

from slung_env.distribution import TaskDistribution, check_training_seeds, evaluate_distribution

#: First seed of the fast figure-eight draws (after the calm draws' 910000 onwards).
FAST_EIGHT_SEED = 920_000


def fast_figure_eight_distribution(period_s: tuple[float, float] | list[float] = (3.0, 5.0)
                                   ) -> TaskDistribution:
    """The task's Lissajous family restricted to figure-eights (k = 2) of x period
    ``period_s`` (s) and xy amplitude 1.2-1.8 m, on the nominal plant in calm air."""
    tracking = {"weights": {"waypoints": 0.0, "lissajous": 1.0, "hover": 0.0},
                "lissajous": {"period_s": list(period_s), "frequency_ratios": [2],
                              "amplitude_xy_m": [1.2, 1.8]}}
    return TaskDistribution(tracking=tracking, domain_randomization=False)


def uncompensated_policy(spec: str, params):
    """The policy of ``spec`` (``ppo:PATH``) flown with ``thrust_gain_compensation`` off."""
    from agents.policies import make_policy_controller
    return make_policy_controller(spec, params, {"thrust_gain_compensation": False})


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("controller", help="a controller name (at-dea) or a policy spec")
    ap.add_argument("--period", type=float, nargs=2, default=[3.0, 5.0])
    ap.add_argument("--draws", type=int, default=12)
    ap.add_argument("--seed", type=int, default=FAST_EIGHT_SEED)
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--no-compensation", action="store_true",
                    help="fly a policy with its thrust-gain compensation switched off")
    args = ap.parse_args()
    import torch

    from agents.policies import make_controller_from_spec
    torch.set_num_threads(1)
    check_training_seeds(args.seed, args.draws, "--seed")
    dist = fast_figure_eight_distribution(args.period)
    factory = functools.partial(make_controller_from_spec, args.controller, dist.params)
    if args.no_compensation:
        factory = functools.partial(uncompensated_policy, args.controller, dist.params)
    report = evaluate_distribution(factory, args.draws, args.seed, distribution=dist,
                                   label=args.controller)
    median = {a: round(report["rmse_m"][a]["median"], 4) for a in "xyz"}
    print(f"{args.controller}: {report['successes']}/{args.draws} successes, median RMSE "
          f"{median}, terminations {report['termination_reasons'] or 'none'}, slack events "
          f"{report['slack_events']}")
    if args.json is not None:
        args.json.write_text(json.dumps(report, indent=1) + "\n")


if __name__ == "__main__":
    main()
