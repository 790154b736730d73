"""Score runs' checkpoints and other policies on training-range draws, then pick one
(README.md: the pick rule).

    python experiments/acceleration_cap/score_candidates.py runs/ppo_track_cap_eights \
        runs/ppo_track_fast_lissajous runs/ppo_track_band_free \
        --also ppo:experiments/thrust_gain_compensation/results/ppo_track_chain.zip \
        --json experiments/acceleration_cap/results/scores.json

Each candidate flies ``experiments/shield_band/score.py``'s 24 draws (the run config's 8
validation draws, 4 calm nominal-plant draws, 12 edge figure-eights) and the 12 draws at the
top of the task's acceleration range (``cap_draws.py``), all in the training range, with the
band-free shield: a run's checkpoints with their run's ``config.yaml``, an ``--also`` policy
with its own config and ``shield_config: {cbf: false}``. ``--merge`` adds the points of
earlier outputs (the same draws: e.g. another process's share of the candidates).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from cap_draws import cap_distribution, cap_seeds, fly_cap_draws

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "shield_band"))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "thrust_gain_compensation"))
from edge_eights import edge_eight_distribution, edge_eight_seeds, policy_with_shield  # noqa: E402
from score import EDGE_DRAWS, SUCCESS_TOLERANCE, score  # noqa: E402
from validate_checkpoints import checkpoint_controllers  # noqa: E402

from agents.config import load_config  # noqa: E402
from slung_env.model.params import SystemParams  # noqa: E402

#: Draws at the acceleration cap per candidate.
CAP_DRAWS = 12
#: A candidate's validation RMSE may exceed the lowest of the close candidates by this factor.
VALIDATION_RMSE_FACTOR = 1.10


def score_all(ctrl, cfg, edge: list[int], cap: list[int]) -> dict:
    """One candidate's 36 flights: the 24 of ``shield_band`` and the 12 at the cap."""
    point = score(ctrl, cfg, edge)
    flown = fly_cap_draws(ctrl, cap)
    point["successes"]["cap"] = flown["successes"]
    point["total_successes"] += flown["successes"]
    point["cap_rmse_max_axis_mean_m"] = flown["rmse_max_axis_mean_m"]
    point["cap_rmse_max_axis_median_m"] = flown["rmse_max_axis_median_m"]
    point["cap_rmse_max_axis_per_draw_m"] = flown["rmse_max_axis_per_draw_m"]
    point["failures"]["cap"] = [(r["seed"], r["termination"], r["slack_events"])
                                for r in flown["per_draw"] if not r["success"]]
    return point


def hard_limit_steps_by(run: Path, steps: int) -> int:
    """Applied-command hard-limit steps of ``run``'s training up to ``steps``: the
    cumulative count of its last validation point at or before ``steps`` (``curve.json``;
    the recipes validate at every checkpoint)."""
    curve = json.loads((run / "curve.json").read_text())
    return max([p["hard_limit_steps"] for p in curve if p["timesteps"] <= steps], default=0)


def pick(points: list[dict]) -> dict:
    """The rule: a run checkpoint whose training had an applied-command hard-limit step by
    then is out; among the others within ``SUCCESS_TOLERANCE`` successes of the most and
    within ``VALIDATION_RMSE_FACTOR`` of the lowest validation RMSE (max axis) among those,
    the lowest mean max-axis RMSE on the cap draws; the first listed wins a tie."""
    points = [p for p in points if not p.get("training_hard_limit_steps")]
    best = max(p["total_successes"] for p in points)
    close = [p for p in points if p["total_successes"] >= best - SUCCESS_TOLERANCE]
    lowest = min(p["validation_rmse_max_axis_m"] for p in close)
    precise = [p for p in close
               if p["validation_rmse_max_axis_m"] <= VALIDATION_RMSE_FACTOR * lowest]
    return min(precise, key=lambda p: p["cap_rmse_max_axis_mean_m"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", type=Path, nargs="*")
    ap.add_argument("--also", nargs="*", default=[], help="policy specs scored beside")
    ap.add_argument("--merge", type=Path, nargs="*", default=[],
                    help="earlier outputs (--json) whose points join the pick, listed first")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    if args.also and not args.runs:
        ap.error("--also flies the first run's validation draws: give a run")
    import torch
    torch.set_num_threads(1)
    edge = edge_eight_seeds(EDGE_DRAWS, edge_eight_distribution())
    cap = cap_seeds(CAP_DRAWS, cap_distribution())
    points = [p for path in args.merge for p in json.loads(path.read_text())["points"]]
    for run in args.runs:
        cfg = load_config(run / "config.yaml")
        for steps, path, wall, ctrl in checkpoint_controllers(run):
            points.append({"run": run.name, "timesteps": steps, "checkpoint": path.name,
                           "wall_s": wall,
                           "training_hard_limit_steps": hard_limit_steps_by(run, steps),
                           **score_all(ctrl, cfg, edge, cap)})
            print(json.dumps(points[-1]), flush=True)
    if args.also:  # they fly the first run's validation draws
        cfg = load_config(args.runs[0] / "config.yaml")
    for spec in args.also:
        ctrl = policy_with_shield(spec, "band_free", SystemParams())
        points.append({"policy": spec, **score_all(ctrl, cfg, edge, cap)})
        print(json.dumps(points[-1]), flush=True)
    best = pick(points)
    print("pick", json.dumps(best))
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"edge_seeds": edge, "cap_seeds": cap,
                                         "points": points, "pick": best}, indent=1) + "\n")


if __name__ == "__main__":
    main()
