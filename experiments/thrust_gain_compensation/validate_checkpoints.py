"""Validate a run's saved checkpoints as its training validates (and pick one by the rule).

    python experiments/thrust_gain_compensation/validate_checkpoints.py runs/ppo_track \
        [--after 13001280] [--calm 4] [--json runs/ppo_track/curve_checkpoints.json]

Every ``checkpoints/model_STEPS_steps.zip`` with STEPS > ``--after``, and the run's final
``model.zip``, flies the config's
validation draws (``train.eval_draws`` from ``train.eval_draw_seed``, the training's own
``evaluate_policy_draws`` through the ``PolicyController`` of the run's ``config.yaml``);
each point gets the wall time of the training's last validation point at or before it
(``curve.json``). The pick is ``agents.training.checkpoint_score``'s best (success rate,
then the lower per-axis median RMSE), the rule ``best_model.zip`` is chosen by. This is
for a run resumed with a changed action interface: its validation points during training
were flown by the code it started with.

``--calm N`` also flies each one on N draws of the task's references on the nominal plant in
calm air (no randomisation, wind, gusts or noise; seeds 910000 .. 910000 + N - 1, in the
training range), the corner of the task that full-range draws almost never reach; the pick
then takes the success rate over all the flights (validation and calm) first, and the
validation RMSE after it. ``--fast-eights N`` adds N of the task's fastest figure-eights
(``fast_figure_eights.py``; seeds 920000 onwards) to the flights the success rate is taken
over, the same way. ``--from-level L`` keeps only the checkpoints saved once the run's
curriculum had reached level L (its ``curriculum.json``), and ``--also SPEC`` scores other
policies (``ppo:ppo_track``) on the same flights as candidates of the same pick.
"""

from __future__ import annotations

import argparse
import json
import pickle
import re
from pathlib import Path

from fast_figure_eights import FAST_EIGHT_SEED, fast_figure_eight_distribution

from agents.common import vecnormalize_for
from agents.config import load_config
from agents.policies import ObsNormalizer, PolicyController, make_controller_from_spec
from agents.training import checkpoint_score, evaluate_policy_draws
from slung_env.distribution import TaskDistribution, check_training_seeds, evaluate_distribution

#: First seed of the calm draws (after the validation draws' 900000-900007).
CALM_SEED = 910_000


def extra_flights(ctrl, draws: int, seed: int, distribution: TaskDistribution,
                  prefix: str) -> dict:
    """``ctrl`` on ``draws`` draws of ``distribution`` from ``seed``: success rate and
    per-axis median RMSE, under keys starting with ``prefix``."""
    check_training_seeds(seed, draws, f"--{prefix}")
    report = evaluate_distribution(lambda: ctrl, draws, seed, distribution=distribution)
    rmse = {a: report["rmse_m"][a]["median"] for a in "xyz"}
    return {f"{prefix}_success_rate": round(report["success_rate"], 4),
            f"{prefix}_rmse_max_axis_m": round(max(rmse.values()), 4),
            f"{prefix}_terminations": [d["termination_reason"] for d in report["per_draw"]
                                       if d["termination_reason"] is not None]}


def calm_flights(ctrl, draws: int) -> dict:
    """``ctrl`` on ``draws`` calm nominal-plant draws: success rate and per-axis median RMSE."""
    return extra_flights(ctrl, draws, CALM_SEED, TaskDistribution(domain_randomization=False),
                         "calm")


def fast_eight_flights(ctrl, draws: int) -> dict:
    """``ctrl`` on ``draws`` of the task's fastest figure-eights (``fast_figure_eights.py``)."""
    return extra_flights(ctrl, draws, FAST_EIGHT_SEED, fast_figure_eight_distribution(),
                         "fast_eight")


def pick_score(point: dict, validation_draws: int, calm_draws: int,
               fast_eight_draws: int = 0) -> tuple[float, float]:
    """``checkpoint_score`` with the success rate taken over the validation, calm and fast
    figure-eight flights."""
    counts = {"": validation_draws, "calm_": calm_draws, "fast_eight_": fast_eight_draws}
    # Whole successes: the rates are rounded to 4 decimals, and 11/12 rounded must not beat
    # a tie of 23 successes out of 24 on the RMSE.
    successes = sum(round(point[f"{k}success_rate"] * n) for k, n in counts.items() if n)
    return checkpoint_score({**point, "success_rate": successes / sum(counts.values())})


def level_reached_at(run: Path, level: float, step: float) -> int:
    """The training step at which the run's curriculum (raised by ``step`` per decision)
    first stood at ``level`` or above (``ValueError`` if it never did)."""
    history = json.loads((run / "curriculum.json").read_text())["history"]
    for decision in history:
        reached = min(1.0, decision["level"] + step) if decision["raised"] else decision["level"]
        if reached >= level - 1e-9:
            return int(decision["timesteps"])
    raise ValueError(f"--from-level {level}: the run's curriculum never reached it")


def run_checkpoints(run: Path, after: int = 0) -> list[tuple[int, Path]]:
    """``(steps, path)`` of the run's checkpoints saved after ``after`` steps and of its
    final ``model.zip``, by step."""
    found = []
    for path in (run / "checkpoints").glob("model_*_steps.zip"):
        m = re.fullmatch(r"model_(\d+)_steps\.zip", path.name)
        if m and int(m.group(1)) > after:
            found.append((int(m.group(1)), path))
    final = run / "model_summary.json"
    if final.is_file():  # the run's last model, saved at its end
        found.append((int(json.loads(final.read_text())["timesteps"]), run / "model.zip"))
    return sorted(found)


def checkpoint_controllers(run: Path, after: int = 0):
    """Per checkpoint of ``run_checkpoints``: ``(steps, path, wall_s, controller)``, the
    ``PolicyController`` built with the run's ``config.yaml`` and the checkpoint's
    ``VecNormalize``, and the training wall time of the run's last validation point at or
    before it (``curve.json``)."""
    from stable_baselines3 import PPO
    cfg = load_config(run / "config.yaml")
    curve = json.loads((run / "curve.json").read_text())
    for steps, path in run_checkpoints(run, after):
        with open(vecnormalize_for(path), "rb") as f:
            norm = ObsNormalizer.from_vecnormalize(pickle.load(f))
        ctrl = PolicyController(PPO.load(path, device="cpu"), cfg, "ppo", norm)
        wall = max((p["wall_s"] for p in curve if p["timesteps"] <= steps), default=0.0)
        yield steps, path, wall, ctrl


def score_point(ctrl, cfg, args) -> dict:
    """One candidate's flights: the validation draws, then ``--calm`` and ``--fast-eights``."""
    res = evaluate_policy_draws(ctrl, cfg.train.eval_draws, cfg.train.eval_draw_seed)
    point = {**{f"rmse_{a}_m": round(res["rmse_m"][a], 4) for a in "xyz"},
             "rmse_max_axis_m": round(res["rmse_max_axis_m"], 4),
             "success_rate": round(res["success_rate"], 4),
             "terminations": [t for t in res["terminated"] if t is not None]}
    if args.calm:
        point.update(calm_flights(ctrl, args.calm))
    if args.fast_eights:
        point.update(fast_eight_flights(ctrl, args.fast_eights))
    return point


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--after", type=int, default=0)
    ap.add_argument("--calm", type=int, default=0, help="calm nominal-plant draws per point")
    ap.add_argument("--fast-eights", type=int, default=0, help="fast figure-eights per point")
    ap.add_argument("--from-level", type=float, default=None)
    ap.add_argument("--also", nargs="*", default=[], help="policy specs scored beside")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    import torch
    torch.set_num_threads(1)
    cfg = load_config(args.run / "config.yaml")
    after = args.after
    if args.from_level is not None:
        after = max(after, level_reached_at(args.run, args.from_level, cfg.curriculum.step) - 1)
    points = []
    for steps, path, wall, ctrl in checkpoint_controllers(args.run, after):
        point = {"timesteps": steps, "checkpoint": path.name, "wall_s": wall,
                 **score_point(ctrl, cfg, args)}
        points.append(point)
        print(json.dumps(point), flush=True)
    for spec in args.also:
        point = {"policy": spec, **score_point(make_controller_from_spec(spec), cfg, args)}
        points.append(point)
        print(json.dumps(point), flush=True)
    best = max(points, key=lambda p: pick_score(p, cfg.train.eval_draws, args.calm,
                                                args.fast_eights))
    print("pick", json.dumps(best))
    if args.json is not None:
        args.json.write_text(json.dumps({"points": points, "pick": best}, indent=1) + "\n")


if __name__ == "__main__":
    main()
