"""Curves and table of the tracking ablation runs (``runs/ablation_*``).

    python experiments/tracking_ablation/ablation_table.py [--runs runs] [--out DIR]

For each variant that has been trained (``ablate.py VARIANT``), from its run directory:
the curriculum level against env steps (``curriculum.json``: a decision every window of
episodes; the level the run trains at is the training distribution's difficulty), the
validation success on the 8 full-task draws (``curve.json``) and SB3's mean episode
length and return per step (TensorBoard ``rollout/*``). Writes ``curves.png`` and
``table.md`` to ``--out`` (default: this directory's ``results/``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from ablate import VARIANTS  # noqa: E402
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
    """TensorBoard ``rollout/ep_len_mean`` and return per step against env steps."""
    files = sorted((run / "tb").rglob("events.out.tfevents.*"))
    if not files:
        return {"ep_len": [], "return_per_step": []}
    ea = EventAccumulator(str(files[-1]))
    ea.Reload()
    length = {e.step: e.value for e in ea.Scalars("rollout/ep_len_mean")}
    ret = {e.step: e.value for e in ea.Scalars("rollout/ep_rew_mean")}
    steps = sorted(set(length) & set(ret))
    return {"ep_len": [(s, length[s]) for s in steps],
            "return_per_step": [(s, ret[s] / length[s]) for s in steps]}


def first_step_at(levels: list[tuple[int, float]], level: float) -> int | None:
    return next((s for s, lv in levels if lv >= level - 1e-9), None)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", default="runs")
    ap.add_argument("--out", default=str(HERE / "results"))
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = ["| variant | level at 2M | steps to level 0.3 | validation success at 1M / 2M "
            "(of 8) | median max-axis RMSE at 2M (m) | episode length / return per step "
            "(last 200k) | wall (s) |", "|---|---|---|---|---|---|---|"]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4))
    for name in VARIANTS:
        run = Path(args.runs) / f"ablation_{name}"
        if not (run / "curve.json").is_file():
            continue
        curve = json.loads((run / "curve.json").read_text())
        levels = level_curve(run)
        roll = rollout_curves(run)
        points = [p for j, p in enumerate(curve)  # not the final model's point beside the last
                  if j == 0 or p["timesteps"] - curve[j - 1]["timesteps"] > 10_000]
        at = {p["timesteps"] // 250_000 * 250_000: p for p in points}
        s1, s2 = at.get(1_000_000), at.get(2_000_000)
        tail = [v for s, v in roll["ep_len"] if s >= 1_800_000]
        tail_r = [v for s, v in roll["return_per_step"] if s >= 1_800_000]
        reach = first_step_at(levels, 0.3)
        success = " / ".join(str(round(8 * p["success_rate"])) if p else "-" for p in (s1, s2))
        rmse = f"{s2['rmse_max_axis_m']:.3f}" if s2 else "-"
        episodes = (f"{sum(tail) / len(tail):,.0f} / {sum(tail_r) / len(tail_r):.2f}"
                    if tail else "-")
        reached = ("level 1 throughout" if levels == [(0, 1.0)] else
                   f"{reach / 1e6:.2f}M" if reach is not None else "-")
        rows.append(f"| {name} | {levels[-1][1]:.1f} | {reached} | {success} | {rmse} | "
                    f"{episodes} | {curve[-1]['wall_s']:.0f} |")
        xs, ys = zip(*levels, (curve[-1]["timesteps"], levels[-1][1]), strict=True)
        axes[0].step(xs, ys, where="post", label=name)
        axes[1].plot([p["timesteps"] for p in points], [8 * p["success_rate"] for p in points],
                     marker="o", label=name)
        if roll["return_per_step"]:
            xs, ys = zip(*roll["return_per_step"], strict=True)
            axes[2].plot(xs, ys, label=name)
    for ax, title in zip(axes, ("curriculum level trained at", "validation successes (of 8)",
                                "return per step (SB3 rollout mean)"), strict=True):
        ax.set_xlabel("env steps")
        ax.set_title(title)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "curves.png", dpi=110)
    (out / "table.md").write_text("\n".join(rows) + "\n")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
