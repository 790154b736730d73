"""Curves and table of the tracking ablation runs (``runs/ablation_RECIPE_VARIANT_sSEED``).

    python experiments/tracking_ablation/ablation_table.py [--recipe 8n|2n] [--seeds 0 1]
        [--runs runs] [--out DIR]

For each variant and seed that has been trained (``ablate.py VARIANT``), from its run
directory: the curriculum level against env steps (``curriculum.json``: a decision every
window of episodes; the level the run trains at is the training distribution's
difficulty), the validation success on the 8 full-task draws (``curve.json``) and SB3's
mean episode length and return per step (TensorBoard ``rollout/*``, kept as
``rollout.json``). Writes ``curves.png`` and ``table.md`` to ``--out`` (default: this
directory's ``results/RECIPE/``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from ablate import RECIPES, VARIANTS, run_dir  # noqa: E402
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator  # noqa: E402

HERE = Path(__file__).parent


def level_curve(run: Path) -> list[tuple[int, float]]:
    """(env steps, level trained at from then on) at the start and after every curriculum
    decision; a run without a curriculum trains at the task itself (level 1)."""
    path = run / "curriculum.json"
    if not path.is_file():
        return [(0, 1.0)]
    data = json.loads(path.read_text())
    history = data["history"]
    if not history:
        return [(0, float(data["level"]))]
    after = [h["level"] for h in history[1:]] + [data["level"]]
    return [(0, float(history[0]["level"]))] + [(h["timesteps"], float(lv))
                                                 for h, lv in zip(history, after, strict=True)]


def rollout_curves(run: Path) -> dict[str, list[tuple[int, float]]]:
    """TensorBoard ``rollout/ep_len_mean`` and return per step against env steps, kept in
    the run's ``rollout.json`` (read from there when the run has no ``tb/``)."""
    kept = run / "rollout.json"
    files = sorted((run / "tb").rglob("events.out.tfevents.*"))
    if not files:
        if kept.is_file():
            return {k: [tuple(p) for p in v] for k, v in json.loads(kept.read_text()).items()}
        return {"ep_len": [], "return_per_step": []}
    ea = EventAccumulator(str(files[-1]))
    ea.Reload()
    length = {e.step: e.value for e in ea.Scalars("rollout/ep_len_mean")}
    ret = {e.step: e.value for e in ea.Scalars("rollout/ep_rew_mean")}
    steps = sorted(set(length) & set(ret))
    curves = {"ep_len": [(s, length[s]) for s in steps],
              "return_per_step": [(s, ret[s] / length[s]) for s in steps]}
    kept.write_text(json.dumps(curves))
    return curves


def first_step_at(levels: list[tuple[int, float]], level: float) -> int | None:
    return next((s for s, lv in levels if lv >= level - 1e-9), None)


def load_run(run: Path) -> dict:
    """One run's validation curve, its points, curriculum levels and rollout curves."""
    curve = json.loads((run / "curve.json").read_text())
    return {"curve": curve, "points": validation_points(curve), "levels": level_curve(run),
            "roll": rollout_curves(run)}


def run_row(data: dict, level: float) -> dict[str, str]:
    """One run's table cells (see ``main``) from ``load_run``'s data."""
    curve, points, levels, roll = data["curve"], data["points"], data["levels"], data["roll"]
    at = {p["timesteps"] // 250_000 * 250_000: p for p in points}
    s1, s2 = at.get(1_000_000), at.get(2_000_000)
    tail = [v for s, v in roll["ep_len"] if s >= 1_800_000]
    tail_r = [v for s, v in roll["return_per_step"] if s >= 1_800_000]
    reach = first_step_at(levels, level)
    return {
        "level": f"{levels[-1][1]:.1f}",
        "reach": ("level 1 throughout" if levels == [(0, 1.0)] else
                  f"{reach / 1e6:.2f}M" if reach is not None else "-"),
        "success": " / ".join(str(round(8 * p["success_rate"])) if p else "-" for p in (s1, s2)),
        "rmse": f"{s2['rmse_max_axis_m']:.3f}" if s2 else "-",
        "episodes": (f"{sum(tail) / len(tail):,.0f} / {sum(tail_r) / len(tail_r):.2f}"
                     if tail else "-"),
        "wall": f"{curve[-1]['wall_s']:.0f}"}


def validation_points(curve: list[dict]) -> list[dict]:
    """The curve's points without the final model's point beside the last one."""
    return [p for j, p in enumerate(curve)
            if j == 0 or p["timesteps"] - curve[j - 1]["timesteps"] > 10_000]


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--recipe", choices=sorted(RECIPES), default="8n")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0])
    ap.add_argument("--level", type=float, default=0.3,
                    help="the curriculum level whose first step the table reports")
    ap.add_argument("--runs", default="runs")
    ap.add_argument("--out", help="default: results/RECIPE/ beside this script")
    args = ap.parse_args(argv)
    out = Path(args.out) if args.out else HERE / "results" / args.recipe
    out.mkdir(parents=True, exist_ok=True)
    keys = ("level", "reach", "success", "rmse", "episodes", "wall")
    rows = [f"| variant | seed | level at 2M | steps to level {args.level:.1f} | validation "
            "success at 1M / 2M (of 8) | median max-axis RMSE at 2M (m) | episode length / "
            "return per step (last 200k) | wall (s) |", "|---|---|---|---|---|---|---|---|"]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, name in enumerate(VARIANTS):
        colour = colours[k % len(colours)]
        for j, seed in enumerate(args.seeds):
            run = run_dir(args.recipe, name, seed, Path(args.runs))
            if not (run / "curve.json").is_file():
                continue
            data = load_run(run)
            cells = run_row(data, args.level)
            rows.append(f"| {name} | {seed} | " + " | ".join(cells[c] for c in keys) + " |")
            label = name if j == 0 else None
            curve, points, levels, roll = (data["curve"], data["points"], data["levels"],
                                           data["roll"])
            xs, ys = zip(*levels, (curve[-1]["timesteps"], levels[-1][1]), strict=True)
            axes[0].step(xs, ys, where="post", label=label, color=colour)
            axes[1].plot([p["timesteps"] for p in points],
                         [8 * p["success_rate"] for p in points], marker="o", label=label,
                         color=colour)
            if roll["return_per_step"]:
                xs, ys = zip(*roll["return_per_step"], strict=True)
                axes[2].plot(xs, ys, label=label, color=colour)
    for ax, title in zip(axes, ("curriculum level trained at", "validation successes (of 8)",
                                "return per step (SB3 rollout mean)"), strict=True):
        ax.set_xlabel("env steps")
        ax.set_title(title)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"recipe {args.recipe}, seeds {', '.join(map(str, args.seeds))}")
    fig.tight_layout()
    fig.savefig(out / "curves.png", dpi=110)
    (out / "table.md").write_text("\n".join(rows) + "\n")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
