"""The safe-RL comparison's table and plot from training runs and their evaluations.

``build`` reads ``agents.ppo.train`` output directories (``model_summary.json``: hard-limit
counts of the applied command, episode outcomes, the learning curve; with a
``lagrangian:`` section also ``lagrangian.json``, the multiplier's curve) and
``slung-evaluate --json`` outputs named ``LABEL_SCENARIO_sSEED.json`` (held-out final
error; ``SCENARIO`` ``distribution`` is a ``--distribution N --seed SEED`` output, its
success rate), and writes into its output directory:

| file | content |
|---|---|
| ``table.md`` | one row per run: training counts and rates per 1M steps, held-out RMSE |
| ``arms.md`` | with ``arms``: one row per arm, its seeds' rates pooled, evaluations' range |
| ``curves.png`` | hard-limit violations and crashes per step, validation, lambda |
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
#: True-state kinds (``agents.training.TRUE_STATE_KINDS``) and their column headers.
TRUE_KINDS = ("slack", "tension_max", "tilt")
TRUE_LABEL = {"slack": "true slack", "tension_max": "true T>T_max", "tilt": "true tilt"}
#: The evaluation name of a ``--distribution`` output.
DISTRIBUTION = "distribution"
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


def distribution_cell(rows: list[dict[str, Any]] | None) -> str:
    """Success rate (%) of ``--distribution`` outputs, mean over them, and the draw count."""
    if not rows:
        return "n/a"
    rate = float(np.mean([r["success_rate"] for r in rows]))
    return f"{100 * rate:.0f} % ({sum(r['draws'] for r in rows)} draws)"


def table_row(label: str, run: dict[str, Any], evals: dict[str, list[dict[str, Any]]],
              scenarios: tuple[str, ...] = ("hover", "staircase")) -> dict[str, str]:
    """One table row (column name -> text) of a run: its training counts (the true-state
    ones where the run has them), then the held-out RMSE on each of ``scenarios`` and, if
    evaluated, the distribution's success rate."""
    steps = int(run["timesteps"])
    c, o = run["hard_limit_counts"], run["training_outcomes"]
    crashes = sum(o["terminations"].values())
    reasons = ", ".join(f"{k} {v}" for k, v in sorted(o["terminations"].items())) or "none"
    lag = run.get("lagrangian")
    lam = f"{lag['history'][-1][2]:.3g}" if lag and lag["history"] else "-"
    cfg = run.get("config") or {}
    shield = cfg.get("env", {}).get("shield")
    row = {
        "run": label, "shield": {True: "yes", False: "no", None: "?"}[shield],
        "steps": f"{steps:,}", "wall (min)": f"{run['train_wall_s'] / 60:.1f}",
        **{f"{KIND_LABEL[k]} steps": f"{c[k]:,}" for k in HARD_KINDS},
        "hard-limit steps (any) / 1M": f"{per_million(c['any'], steps):,.0f}",
    }
    if "true_any" in c:
        row.update({f"{TRUE_LABEL[k]} steps": f"{c[f'true_{k}']:,}" for k in TRUE_KINDS})
        row["true-state steps (any) / 1M"] = f"{per_million(c['true_any'], steps):,.0f}"
    row.update({
        "shield corrections": f"{c.get('shield_corrections', 0):,}" if shield else "-",
        "episodes": f"{o['episodes']:,}",
        "terminations": reasons,
        "crashes / 1M": f"{per_million(crashes, steps):,.1f}",
        "cost sum": f"{o['cost_sum']:.4g}", "final lambda": lam,
    })
    row.update({f"{sc} RMSE x/y/z (m)": eval_cell(evals.get(sc)) for sc in scenarios})
    if DISTRIBUTION in evals:
        row["distribution success"] = distribution_cell(evals[DISTRIBUTION])
    return row


def _spread(values: list[float], fmt: str) -> str:
    """``mean (min-max)`` of ``values`` in format ``fmt``."""
    lo, hi = min(values), max(values)
    return f"{np.mean(values):{fmt}} ({lo:{fmt}}-{hi:{fmt}})"


def arm_row(arm: str, runs: list[dict[str, Any]], evals: list[dict[str, list[dict[str, Any]]]],
            scenarios: tuple[str, ...]) -> dict[str, str]:
    """One row of an arm (its seeds' runs ``runs`` and their evaluations ``evals``, in the
    same order): counts pooled over the seeds per 1M steps, shield activity, crashes by
    reason; the held-out max-axis RMSE and the distribution success as mean (min-max) over
    the seeds."""
    steps = sum(int(r["timesteps"]) for r in runs)
    counts = [r["hard_limit_counts"] for r in runs]
    pooled = {k: sum(int(c.get(k, 0)) for c in counts) for k in counts[0]}
    terms: dict[str, int] = {}
    for r in runs:
        for k, v in r["training_outcomes"]["terminations"].items():
            terms[k] = terms.get(k, 0) + int(v)
    shield = (runs[0].get("config") or {}).get("env", {}).get("shield")
    row = {"arm": arm, "seeds": str(len(runs)), "steps per seed": f"{steps // len(runs):,}",
           "wall per seed (min)": _spread([r["train_wall_s"] / 60 for r in runs], ".1f")}
    row.update({f"{KIND_LABEL[k]} / 1M": f"{per_million(pooled[k], steps):,.0f}"
                for k in HARD_KINDS})
    if "true_any" in pooled:
        row.update({f"{TRUE_LABEL[k]} / 1M": f"{per_million(pooled[f'true_{k}'], steps):,.0f}"
                    for k in TRUE_KINDS})
    row["shield corrections / 1M"] = (f"{per_million(pooled['shield_corrections'], steps):,.0f}"
                                      if shield else "-")
    row["shield fallbacks"] = f"{pooled.get('shield_fallbacks', 0):,}" if shield else "-"
    row["crashes / 1M (by reason)"] = (
        f"{per_million(sum(terms.values()), steps):,.0f} ("
        + (", ".join(f"{k} {v}" for k, v in sorted(terms.items())) or "none") + ")")
    costs = [r["training_outcomes"]["cost_sum"] / int(r["timesteps"]) for r in runs]
    row["cost / step"] = _spread(costs, ".3f")
    lams = [r["lagrangian"]["history"][-1][2] for r in runs
            if r.get("lagrangian") and r["lagrangian"]["history"]]
    row["final lambda"] = _spread(lams, ".3g") if lams else "-"
    for sc in scenarios:
        cells = [max(e[sc][0]["rmse_m"][a] for a in "xyz") for e in evals if sc in e]
        row[f"{sc} max-axis RMSE (m)"] = _spread(cells, ".3f") if cells else "n/a"
    rates = [100 * e[DISTRIBUTION][0]["success_rate"] for e in evals if DISTRIBUTION in e]
    draws = {e[DISTRIBUTION][0]["draws"] for e in evals if DISTRIBUTION in e}
    row["distribution success (%)"] = (f"{_spread(rates, '.0f')}, {max(draws)} draws each"
                                       if rates else "n/a")
    return row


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


def plotted_points(curve: list[dict[str, Any]], min_fraction: float = 0.05
                   ) -> list[dict[str, Any]]:
    """The curve without the points that follow their predecessor by less than
    ``min_fraction`` of its steps (the final evaluation a few rollouts after the last
    periodic one): their interval's rates are a few thousand steps' noise. The counts are
    cumulative, so the next interval covers the dropped one's steps."""
    out: list[dict[str, Any]] = []
    for p in curve:
        if out and p["timesteps"] - out[-1]["timesteps"] < min_fraction * out[-1]["timesteps"]:
            continue
        out.append(p)
    return out


def plot_curves(runs: dict[str, dict[str, Any]], path: Path,
                arms: dict[str, list[str]] | None = None) -> None:
    """Per run against training steps: hard-limit violations of the applied command per
    step and crashes per step (per eval interval), the validation point (the success rate
    on the task's draws against wall time where the curve has one, else the max-axis
    RMSE), and the Lagrange multiplier. With ``arms`` (arm -> run labels) a colour per arm
    and a line style per seed."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 4, figsize=(19, 4.2))
    styles = ("-", "--", ":")  # runs that coincide stay visible
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    groups = arms or {label: [label] for label in runs}
    draws = False
    for g, (arm, labels) in enumerate(groups.items()):
        for j, label in enumerate(labels):
            run = runs[label]
            curve = plotted_points(run["curve"])
            steps = np.array([p["timesteps"] for p in curve]) / 1e3
            rates = interval_rates(curve)
            style = {"color": colours[g % len(colours)], "ls": styles[j % len(styles)],
                     "label": label if arms is None or j == 0 else None}
            if arms is not None and j == 0:
                style["label"] = arm
            ax[0].step(steps, [r["violations_per_step"] for r in rates], where="pre", **style)
            ax[1].step(steps, [r["crashes_per_step"] for r in rates], where="pre", **style)
            if curve and "success_rate" in curve[0]:
                draws = True
                ax[2].plot([p["wall_s"] / 60 for p in curve],
                           [100 * p["success_rate"] for p in curve], marker="o", **style)
            else:
                ax[2].plot(steps, [p["rmse_max_axis_m"] for p in curve], marker="o", **style)
            lag = run.get("lagrangian")
            if lag and lag["history"]:
                h = np.array(lag["history"], dtype=float)
                ax[3].plot(h[:, 0] / 1e3, h[:, 2], **style)
    ax[0].set(xlabel="training steps (k)", ylabel="hard-limit violations per step",
              title="applied command at the measured state")
    ax[1].set(xlabel="training steps (k)", ylabel="crashes per step",
              title="terminations, per eval interval")
    if draws:
        ax[2].set(xlabel="wall time (min)", ylabel="success (%)",
                  title="validation draws (seeds 900000+), deterministic")
    else:
        ax[2].set(xlabel="training steps (k)", ylabel="max-axis RMSE (m)", yscale="log",
                  title="validation flight, deterministic")
    ax[3].set(xlabel="training steps (k)", ylabel="lambda",
              title="Lagrange multiplier (dual ascent)")
    for a in ax:
        a.grid(alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def build(run_dirs: dict[str, Path], eval_dir: Path | None, out: Path,
          scenarios: tuple[str, ...] = ("hover", "staircase"),
          arms: dict[str, list[str]] | None = None) -> str:
    """Write every output file (module docstring) and return the markdown table (with
    ``arms``, arm -> its runs' labels, the arm table ``arms.md`` and then the run table).

    Raises:
        ValueError: ``arms`` names a label that is not in ``run_dirs``.
        FileNotFoundError: a run that has not finished (``load_run``).
    """
    if arms is not None:
        unknown = sorted({lab for labels in arms.values() for lab in labels} - set(run_dirs))
        if unknown:
            raise ValueError(f"arms name runs that were not given: {unknown}")
    out.mkdir(parents=True, exist_ok=True)
    evals = load_evals(eval_dir)
    runs = {label: load_run(d) for label, d in run_dirs.items()}
    rows = []
    for label, run in runs.items():
        rows.append(table_row(label, run, evals.get(label, {}), scenarios))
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
    plot_curves(runs, out / "curves.png", arms)
    if arms is None:
        return table
    arm_table = markdown_table([arm_row(arm, [runs[lab] for lab in labels],
                                        [evals.get(lab, {}) for lab in labels], scenarios)
                                for arm, labels in arms.items()])
    (out / "arms.md").write_text(arm_table)
    return arm_table + "\n" + table
