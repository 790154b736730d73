"""The task's figure-eights at the edge of its envelope, flown with and without the shield's
cable-angle band rows.

    python experiments/shield_band/edge_eights.py ppo:ppo_track [--draws 12] [--json OUT]

The draws: the task's Lissajous family restricted to figure-eights (k = 2) with an x period
of 3-6 s, on the nominal plant in calm air, seeds from ``EDGE_SEED`` on (training range),
kept when their quasi-static formation (``slung_env.scenarios.feasibility``) passes below
``ANGLE_LOW_DEG`` and above ``ANGLE_HIGH_DEG`` from the vertical and their reference
accelerates by more than ``ACCELERATION_M_S2``: the corner of the envelope, near both ends of
the [20, 70] deg band at speed, that about 1 in 420 such draws reaches. Each policy flies
them three ways: with its shield as trained (``default``), with the shield's band rows off
(``band_free``: ``ProjectionConfig(cbf=False)``, the hard limits and the tension rows
kept), and unshielded (``none``). Success: no termination and no slack event.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from slung_env.distribution import TaskDistribution, check_training_seeds, fly_draw
from slung_env.model.params import SystemParams
from slung_env.scenarios.feasibility import check_reference

#: First seed scanned (training range; after the validation, calm and fast-eight seeds).
EDGE_SEED = 950_000
#: The formation's cable angle from the vertical must pass below this (deg) ...
ANGLE_LOW_DEG = 26.0
#: ... and above this (deg); the band is [20, 70] deg, the task keeps a 3 deg margin.
ANGLE_HIGH_DEG = 65.0
#: The reference's peak acceleration must exceed this (m/s^2).
ACCELERATION_M_S2 = 5.5
#: The shield's settings of the ``band_free`` variant (``env.shield_config``).
BAND_FREE = {"cbf": False}


def edge_eight_distribution() -> TaskDistribution:
    """The task's figure-eights of x period 3-6 s on the nominal plant in calm air."""
    tracking = {"weights": {"waypoints": 0.0, "lissajous": 1.0, "hover": 0.0},
                "lissajous": {"period_s": [3.0, 6.0], "frequency_ratios": [2]}}
    return TaskDistribution(tracking=tracking, domain_randomization=False)


def edge_eight_seeds(count: int, distribution: TaskDistribution | None = None,
                     first: int = EDGE_SEED) -> list[int]:
    """The first ``count`` seeds from ``first`` whose draw lies at the envelope's edge."""
    dist = distribution or edge_eight_distribution()
    seeds, seed = [], first
    while len(seeds) < count:
        report = check_reference(dist.draw(seed).reference, dist.params)
        low, high = report.cable_angle_range_deg
        if low < ANGLE_LOW_DEG and high > ANGLE_HIGH_DEG \
                and report.acceleration_max_m_s2 > ACCELERATION_M_S2:
            seeds.append(seed)
        seed += 1
    check_training_seeds(first, seed - first, "edge seeds")
    return seeds


def policy_with_shield(spec: str, variant: str, params: SystemParams):
    """The ``PolicyController`` of ``spec`` (``ppo:PATH``) with its shield as trained
    (``default``), without the band rows (``band_free``) or off (``none``)."""
    from agents.policies import make_policy_controller
    kind, path = spec.split(":", 1)
    if variant == "none":
        return make_policy_controller(f"{kind}-shield:{path}", params)
    changes = {"shield_config": BAND_FREE} if variant == "band_free" else None
    return make_policy_controller(spec, params, changes)


def fly_edge_eights(ctrl, seeds: list[int], distribution: TaskDistribution | None = None
                    ) -> dict:
    """``ctrl`` on the draws ``seeds``: successes, per-axis median RMSE and the failures."""
    dist = distribution or edge_eight_distribution()
    rows = []
    for seed in seeds:
        summary, _ = fly_draw(ctrl, dist.draw(seed), dist.params)
        rows.append({"seed": seed, "success": bool(summary["success"]),
                     "termination": summary["termination_reason"],
                     "slack_events": int(summary["slack_events"]),
                     "rmse_m": {a: round(summary["rmse_m"][a], 4) for a in "xyz"}})
    median = {a: round(float(np.median([r["rmse_m"][a] for r in rows])), 4) for a in "xyz"}
    return {"successes": sum(r["success"] for r in rows), "draws": len(rows),
            "rmse_median_m": median, "per_draw": rows}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("policy", help="a policy spec (ppo:ppo_track)")
    ap.add_argument("--draws", type=int, default=12)
    ap.add_argument("--variants", nargs="+", default=["default", "band_free", "none"])
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    import torch
    torch.set_num_threads(1)
    dist = edge_eight_distribution()
    seeds = edge_eight_seeds(args.draws, dist)
    out = {"policy": args.policy, "seeds": seeds}
    for variant in args.variants:
        res = fly_edge_eights(policy_with_shield(args.policy, variant, dist.params), seeds, dist)
        out[variant] = res
        failed = [(r["seed"], r["termination"], r["slack_events"]) for r in res["per_draw"]
                  if not r["success"]]
        print(f"{variant:>10}: {res['successes']}/{res['draws']}, median RMSE "
              f"{res['rmse_median_m']} m, failed {failed}", flush=True)
    if args.json is not None:
        args.json.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
