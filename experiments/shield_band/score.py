"""Score a run's checkpoints and other policies on training-range draws, then pick one
(README.md: the pick rule).

    python experiments/shield_band/score.py runs/band_ppo \
        --also ppo:experiments/thrust_gain_compensation/results/ppo_track_chain.zip \
        ppo:ppo_track --json experiments/shield_band/results/ppo_scores.json

Every ``checkpoints/model_STEPS_steps.zip`` of the run and its final ``model.zip`` fly with
the run's own config (``config.yaml``: its band-free shield); every ``--also`` policy flies
with its own config and the band-free shield (``edge_eights.BAND_FREE``). Each flies the
run config's validation draws (``train.eval_draws`` from ``train.eval_draw_seed``), 4 calm
nominal-plant draws (``validate_checkpoints.CALM_SEED``) and 12 figure-eights at the edge of
the envelope (``edge_eights.py``), all in the training range.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from edge_eights import (
    edge_eight_distribution,
    edge_eight_seeds,
    fly_edge_eights,
    policy_with_shield,
)

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "thrust_gain_compensation"))
from validate_checkpoints import calm_flights, checkpoint_controllers  # noqa: E402

from agents.config import load_config  # noqa: E402
from agents.training import evaluate_policy_draws  # noqa: E402
from slung_env.model.params import SystemParams  # noqa: E402

#: Flights per candidate.
CALM_DRAWS = 4
EDGE_DRAWS = 12
#: A candidate within this many successes of the best is compared on the validation RMSE.
SUCCESS_TOLERANCE = 1


def score(ctrl, cfg, seeds: list[int]) -> dict:
    """One candidate's flights: successes of each kind and the validation RMSE."""
    res = evaluate_policy_draws(ctrl, cfg.train.eval_draws, cfg.train.eval_draw_seed)
    calm = calm_flights(ctrl, CALM_DRAWS)
    edge = fly_edge_eights(ctrl, seeds)
    successes = {"validation": round(res["success_rate"] * cfg.train.eval_draws),
                 "calm": round(calm["calm_success_rate"] * CALM_DRAWS),
                 "edge_eight": edge["successes"]}
    return {"successes": successes, "total_successes": sum(successes.values()),
            "validation_rmse_m": {a: round(res["rmse_m"][a], 4) for a in "xyz"},
            "validation_rmse_max_axis_m": round(res["rmse_max_axis_m"], 4),
            "edge_eight_rmse_median_m": edge["rmse_median_m"],
            "failures": {"validation": [t for t in res["terminated"] if t is not None],
                         "calm": calm["calm_terminations"],
                         "edge_eight": [(r["seed"], r["termination"], r["slack_events"])
                                        for r in edge["per_draw"] if not r["success"]]}}


def pick(points: list[dict]) -> dict:
    """The rule: among the candidates within ``SUCCESS_TOLERANCE`` successes of the most,
    the lowest validation RMSE (max axis); the first listed wins a tie."""
    best = max(p["total_successes"] for p in points)
    close = [p for p in points if p["total_successes"] >= best - SUCCESS_TOLERANCE]
    return min(close, key=lambda p: p["validation_rmse_max_axis_m"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--also", nargs="*", default=[], help="policy specs scored beside")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    import torch
    torch.set_num_threads(1)
    cfg = load_config(args.run / "config.yaml")
    seeds = edge_eight_seeds(EDGE_DRAWS, edge_eight_distribution())
    points = []
    for steps, path, wall, ctrl in checkpoint_controllers(args.run):
        points.append({"timesteps": steps, "checkpoint": path.name, "wall_s": wall,
                       **score(ctrl, cfg, seeds)})
        print(json.dumps(points[-1]), flush=True)
    for spec in args.also:
        ctrl = policy_with_shield(spec, "band_free", SystemParams())
        points.append({"policy": spec, **score(ctrl, cfg, seeds)})
        print(json.dumps(points[-1]), flush=True)
    best = pick(points)
    print("pick", json.dumps(best))
    if args.json is not None:
        args.json.write_text(json.dumps({"edge_seeds": seeds, "points": points, "pick": best},
                                        indent=1) + "\n")


if __name__ == "__main__":
    main()
