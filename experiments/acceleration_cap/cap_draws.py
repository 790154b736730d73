"""The task's Lissajous draws at the top of its acceleration range, for validation.

    python experiments/acceleration_cap/cap_draws.py ppo:ppo_track [--draws 12] [--json OUT]

The draws: the task's Lissajous family (``configs/tasks/tracking.yaml``, every period,
amplitude and frequency ratio it draws) on the nominal plant in calm air, seeds from
``CAP_SEED`` on (training range), kept when the reference's peak horizontal acceleration
reaches ``ACCELERATION_M_S2``, 6/7 of the family's per-axis cap: about 1 in 30 Lissajous
draws, 1 in 80 task draws. Every such draw accelerates along y (perpendicular to the
cables' plane): along x the cable-angle envelope rejects them. The policy flies them with
the shield it was trained with (``--band-free``: without the band rows). Reported: the
successes (no termination, no slack event) and the mean and median over the draws of the
max-axis RMSE: the mean, because the figure-eights a policy flies worst are what this set
is for.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "shield_band"))
from edge_eights import fly_edge_eights, policy_with_shield  # noqa: E402

from slung_env.distribution import TaskDistribution, check_training_seeds  # noqa: E402

#: First seed scanned (training range; after the validation, calm, fast- and edge-eight seeds).
CAP_SEED = 960_000
#: The reference's peak horizontal acceleration must reach this (m/s^2; the cap is 7).
ACCELERATION_M_S2 = 6.0
#: Reference sampling period of the acceleration check (s).
CHECK_DT_S = 0.02


def cap_distribution() -> TaskDistribution:
    """The task's Lissajous family on the nominal plant in calm air."""
    tracking = {"weights": {"waypoints": 0.0, "lissajous": 1.0, "hover": 0.0}}
    return TaskDistribution(tracking=tracking, domain_randomization=False)


def peak_horizontal_acceleration(reference) -> float:
    """The largest |x or y acceleration| of ``reference`` over its duration (m/s^2)."""
    times = np.arange(0.0, reference.duration_s, CHECK_DT_S)
    return float(np.abs(reference.sample_many(times)[:, 2, :2]).max())


def cap_seeds(count: int, distribution: TaskDistribution | None = None,
              first: int = CAP_SEED) -> list[int]:
    """The first ``count`` seeds from ``first`` whose draw reaches ``ACCELERATION_M_S2``."""
    dist = distribution or cap_distribution()
    seeds, seed = [], first
    while len(seeds) < count:
        if peak_horizontal_acceleration(dist.draw(seed).reference) >= ACCELERATION_M_S2:
            seeds.append(seed)
        seed += 1
    check_training_seeds(first, seed - first, "cap seeds")
    return seeds


def fly_cap_draws(ctrl, seeds: list[int], distribution: TaskDistribution | None = None
                  ) -> dict:
    """``ctrl`` on the draws ``seeds``: successes, per-draw RMSE, each draw's max-axis RMSE
    and their mean and median over the draws (m)."""
    res = fly_edge_eights(ctrl, seeds, distribution or cap_distribution())
    worst_axis = [max(r["rmse_m"].values()) for r in res["per_draw"]]
    return {**res, "rmse_max_axis_per_draw_m": worst_axis,
            "rmse_max_axis_mean_m": round(float(np.mean(worst_axis)), 4),
            "rmse_max_axis_median_m": round(float(np.median(worst_axis)), 4)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("policy", help="a policy spec (ppo:ppo_track)")
    ap.add_argument("--draws", type=int, default=12)
    ap.add_argument("--band-free", action="store_true", help="fly without the band rows")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    import torch
    torch.set_num_threads(1)
    dist = cap_distribution()
    seeds = cap_seeds(args.draws, dist)
    variant = "band_free" if args.band_free else "default"
    res = fly_cap_draws(policy_with_shield(args.policy, variant, dist.params), seeds, dist)
    print(f"{res['successes']}/{res['draws']}, max-axis RMSE mean "
          f"{res['rmse_max_axis_mean_m']} m, median {res['rmse_max_axis_median_m']} m")
    if args.json is not None:
        args.json.write_text(json.dumps({"policy": args.policy, "seeds": seeds, **res},
                                        indent=1) + "\n")


if __name__ == "__main__":
    main()
