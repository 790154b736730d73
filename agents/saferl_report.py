"""The safe-RL comparison's table and plot from training runs and their evaluations.

``build`` reads ``agents.ppo.train`` output directories (``model_summary.json``: hard-limit
counts of the applied command, episode outcomes, the learning curve; with a
``lagrangian:`` section also ``lagrangian.json``, the multiplier's curve) and
``slung-evaluate --json`` outputs named ``LABEL_SCENARIO_sSEED.json`` (held-out final
error), and writes into its output directory:

| file | content |
|---|---|
| ``table.md`` | one row per run: training counts and rates per 1M steps, held-out RMSE |
| ``curves.png`` | hard-limit violations per step, held-out hover RMSE, lambda vs steps |
| ``LABEL_summary.json`` | the run's summary (counts, outcomes, curve) and config |
| ``LABEL_curve.csv`` | the learning curve with per-interval violation and crash rates |
| ``LABEL_multiplier.csv`` | runs with a ``lagrangian:`` section: per rollout the steps, |
|  | the mean cost per step and lambda after the update |
"""


from __future__ import annotations

import csv
import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import yaml

HARD_KINDS = ("thrust", "tilt", "tension", "tension_max")
#: Column headers of the hard-limit kinds (``agents.common.HARD_LIMIT_KINDS``).
KIND_LABEL = {"thrust": "thrust", "tilt": "tilt", "tension": "T<0", "tension_max": "T>T_max"}
EVAL_NAME = re.compile(r"^(?P<label>.+)_(?P<scenario>[a-z0-9-]+)_s(?P<seed>\d+)\.json$")


def load_run(run_dir: Path) -> dict[str, Any]:
    """``model_summary.json`` of a run, plus ``lagrangian`` (its history) when present.

    Raises:
        FileNotFoundError: the run has no ``model_summary.json`` (not finished).
    """
    f = run_dir / "model_summary.json"
    if not f.is_file():
        raise FileNotFoundError(f"{f} not found: has the run in {run_dir} finished?")
    run = json.loads(f.read_text())
    lag = run_dir / "lagrangian.json"
    run["lagrangian"] = json.loads(lag.read_text()) if lag.is_file() else None
    cfg = run_dir / "config.yaml"
    run["config"] = yaml.safe_load(cfg.read_text()) if cfg.is_file() else None
    return run


def per_million(count: float, steps: int) -> float:
    """``count`` per 1,000,000 env steps of ``steps`` (ValueError if ``steps`` < 1)."""
    if steps < 1:
        raise ValueError(f"steps must be >= 1; got {steps}")
    return 1e6 * count / steps


def interval_rates(curve: list[dict[str, Any]]) -> list[dict[str, float]]:
    """Per evaluation interval (previous point, or step 0, to this point): hard-limit
    violation steps per env step, crashes (terminations) per env step and cost per step,
    from the cumulative counts the training curve stores at each point."""
    out = []
    prev = {"timesteps": 0, "any": 0, "crashes": 0, "cost_sum": 0.0}
    for p in curve:
        steps = p["timesteps"] - prev["timesteps"]
        crashes = sum(p.get("terminations", {}).values())
        cur = {"timesteps": p["timesteps"], "any": p.get("hard_limit_steps", 0),
               "crashes": crashes, "cost_sum": p.get("cost_sum", 0.0)}
        if steps <= 0:
            raise ValueError(f"curve timesteps must increase; got {prev['timesteps']} then "
                             f"{p['timesteps']}")
        out.append({"timesteps": p["timesteps"],
                    "violations_per_step": (cur["any"] - prev["any"]) / steps,
                    "crashes_per_step": (cur["crashes"] - prev["crashes"]) / steps,
                    "cost_per_step": (cur["cost_sum"] - prev["cost_sum"]) / steps})
        prev = cur
    return out


def load_evals(eval_dir: Path | None) -> dict[str, dict[str, list[dict[str, Any]]]]:
    """``{label: {scenario: [summary per seed, by seed]}}`` from ``LABEL_SCENARIO_sSEED.json``."""
    out: dict[str, dict[str, list[tuple[int, dict[str, Any]]]]] = {}
    if eval_dir is None or not eval_dir.is_dir():
        return {}
    for f in sorted(eval_dir.glob("*.json")):
        m = EVAL_NAME.match(f.name)
        if m is None:
            continue
        out.setdefault(m["label"], {}).setdefault(m["scenario"], []).append(
            (int(m["seed"]), json.loads(f.read_text())))
    return {lab: {sc: [s for _, s in sorted(rows, key=lambda r: r[0])]
                  for sc, rows in scen.items()} for lab, scen in out.items()}


def eval_cell(rows: list[dict[str, Any]] | None) -> str:
    """``x / y / z`` RMSE (m), mean over the seeds, with the seed count and crashes."""
    if not rows:
        return "n/a"
    rmse = [float(np.mean([r["rmse_m"][a] for r in rows])) for a in "xyz"]
    crashed = sum(r.get("terminated") is not None for r in rows)
    text = " / ".join(f"{v:.3f}" for v in rmse) + f" ({len(rows)} seed{'s' * (len(rows) > 1)}"
    return text + (f", {crashed} terminated)" if crashed else ")")


def table_row(label: str, run: dict[str, Any], evals: dict[str, list[dict[str, Any]]]
              ) -> dict[str, str]:
    """One table row (column name -> text) of a run."""
    steps = int(run["timesteps"])
    c, o = run["hard_limit_counts"], run["training_outcomes"]
    crashes = sum(o["terminations"].values())
    reasons = ", ".join(f"{k} {v}" for k, v in sorted(o["terminations"].items())) or "none"
    lag = run.get("lagrangian")
    lam = f"{lag['history'][-1][2]:.3g}" if lag and lag["history"] else "-"
    cfg = run.get("config") or {}
    shield = cfg.get("env", {}).get("shield")
    return {
        "run": label, "shield": {True: "yes", False: "no", None: "?"}[shield],
        "steps": f"{steps:,}", "wall (min)": f"{run['train_wall_s'] / 60:.1f}",
        **{f"{KIND_LABEL[k]} steps": f"{c[k]:,}" for k in HARD_KINDS},
        "hard-limit steps (any) / 1M": f"{per_million(c['any'], steps):,.0f}",
        "shield corrections": f"{c.get('shield_corrections', 0):,}" if shield else "-",
        "episodes": f"{o['episodes']:,}",
        "terminations": reasons,
        "crashes / 1M": f"{per_million(crashes, steps):,.1f}",
        "cost sum": f"{o['cost_sum']:.4g}", "final lambda": lam,
        "hover RMSE x/y/z (m)": eval_cell(evals.get("hover")),
        "staircase RMSE x/y/z (m)": eval_cell(evals.get("staircase")),
    }


def markdown_table(rows: list[dict[str, str]]) -> str:
    """A GitHub markdown table of rows with the same columns."""
    if not rows:
        raise ValueError("no rows")
    cols = list(rows[0])
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(r[c] for c in cols) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def write_curve_csv(path: Path, curve: list[dict[str, Any]]) -> None:
    rates = interval_rates(curve)
    cols = ["timesteps", "wall_s", "rmse_x_m", "rmse_y_m", "rmse_z_m", "rmse_max_axis_m",
            "ep_rew_mean", "hard_limit_steps", "episodes", "cost_sum",
            "violations_per_step", "crashes_per_step", "cost_per_step"]
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for p, r in zip(curve, rates, strict=True):
            row = {**p, **r}
            w.writerow([row.get(k) for k in cols])


def plot_curves(runs: dict[str, dict[str, Any]], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    styles = ("-", "--", ":")  # runs that coincide stay visible
    for j, (label, run) in enumerate(runs.items()):
        curve = run["curve"]
        steps = np.array([p["timesteps"] for p in curve]) / 1e3
        rates = interval_rates(curve)
        ls = styles[j % len(styles)]
        ax[0].step(steps, [r["violations_per_step"] for r in rates], where="pre", ls=ls,
                   lw=2.5 - 0.5 * (j % 3), label=label)
        ax[1].plot(steps, [p["rmse_max_axis_m"] for p in curve], marker="o", ls=ls,
                   ms=8 - 2 * (j % 3), label=label)
        lag = run.get("lagrangian")
        if lag and lag["history"]:
            h = np.array(lag["history"], dtype=float)
            ax[2].plot(h[:, 0] / 1e3, h[:, 2], label=f"{label}: lambda")
            ax[2].plot(h[:, 0] / 1e3, h[:, 1], "--", label=f"{label}: mean cost / step")
    ax[0].set(xlabel="training steps (k)", ylabel="hard-limit violations per step",
              title="applied command, per eval interval")
    ax[1].set(xlabel="training steps (k)", ylabel="max-axis RMSE (m)", yscale="log",
              title="hover, seed 0, deterministic")
    ax[2].set(xlabel="training steps (k)", title="Lagrange multiplier (dual ascent)")
    for a in ax:
        a.grid(alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def build(run_dirs: dict[str, Path], eval_dir: Path | None, out: Path) -> str:
    """Write every output file (module docstring) and return the markdown table."""
    out.mkdir(parents=True, exist_ok=True)
    evals = load_evals(eval_dir)
    runs = {label: load_run(d) for label, d in run_dirs.items()}
    rows = []
    for label, run in runs.items():
        rows.append(table_row(label, run, evals.get(label, {})))
        (out / f"{label}_summary.json").write_text(json.dumps(run, indent=1))
        write_curve_csv(out / f"{label}_curve.csv", run["curve"])
        lag = run.get("lagrangian")
        if lag:
            with (out / f"{label}_multiplier.csv").open("w", newline="") as fh:
                w = csv.writer(fh)
                w.writerow(lag["columns"])
                w.writerows(lag["history"])
    table = markdown_table(rows)
    (out / "table.md").write_text(table)
    plot_curves(runs, out / "curves.png")
    return table
