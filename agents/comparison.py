"""Compare controllers and learned policies over scenarios: one table, design §10 metrics.

Each entry is a controller spec, optionally labelled ``LABEL=SPEC``:

- a registered controller name (``at-dea``, ``dea``, ``dea-nominal``, ``pd``, ``hover-pd``);
- a saved policy (``ppo:PATH``, ``ppo+shield:PATH``, ``ppo-shield:PATH``, ``marl:PATH``;
  a residual policy is a ``ppo:`` policy whose config says ``action_mode: residual``).

Every (entry, scenario, seed) run is ``slung_env.evaluation.evaluate``, so a row equals
what ``scripts/evaluate.py`` prints for it. Over seeds, RMSEs and means are averaged and
maxima / counts take the worst / sum.

With ``distribution=N`` every entry also flies N draws of the tracking task
(``slung_env.distribution.evaluate_distribution``, what ``slung-evaluate --controller SPEC
--distribution N`` prints): one more table, success rate and RMSE quantiles per entry.
"""

from __future__ import annotations

import csv
import dataclasses
import functools
import json
import multiprocessing
import re
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from agents.policies import make_controller_from_spec
from slung_env.distribution import EVALUATION_SEED_START, TaskDistribution, evaluate_distribution
from slung_env.evaluation import evaluate
from slung_env.model.params import SystemParams
from slung_env.scenarios.scenario import load_scenario
from slung_env.viz.video import write_video

__all__ = ["Entry", "parse_entry", "run_comparison", "COLUMNS", "aggregate", "write_table",
           "merge_tables", "distribution_rows", "merge_distribution"]


@dataclasses.dataclass(frozen=True)
class Entry:
    label: str
    spec: str


def parse_entry(text: str) -> Entry:
    """``"LABEL=SPEC"`` or ``"SPEC"`` (label: the spec with a policy path shortened)."""
    if "=" in text:
        label, spec = text.split("=", 1)
        return Entry(label.strip(), spec.strip())
    if ":" in text:
        head, path = text.split(":", 1)
        return Entry(f"{head}:{Path(path).stem}", text)
    return Entry(text, text)


#: (column, header, how to get it from a summary, how to combine seeds)
COLUMNS: tuple[tuple[str, str, Any, str], ...] = (
    ("rmse_x_m", "RMSE x (m)", lambda s: s["rmse_m"]["x"], "mean"),
    ("rmse_y_m", "RMSE y (m)", lambda s: s["rmse_m"]["y"], "mean"),
    ("rmse_z_m", "RMSE z (m)", lambda s: s["rmse_m"]["z"], "mean"),
    ("max_x_m", "max abs x (m)", lambda s: s["max_abs_error_m"]["x"], "max"),
    ("max_y_m", "max abs y (m)", lambda s: s["max_abs_error_m"]["y"], "max"),
    ("max_z_m", "max abs z (m)", lambda s: s["max_abs_error_m"]["z"], "max"),
    ("swing_max_deg", "swing max (deg)", lambda s: s["swing_deg"]["max"], "max"),
    ("swing_rms_deg", "swing RMS (deg)", lambda s: s["swing_deg"]["rms"], "mean"),
    ("tension_min_n", "T min (N)", lambda s: s["tension_n"]["min"], "min"),
    ("tension_max_n", "T max (N)", lambda s: s["tension_n"]["max"], "max"),
    ("tension_outside_s", "T outside (s)", lambda s: s["tension_outside_time_s"], "sum"),
    ("slack_events", "slack events", lambda s: s["slack_events"], "sum"),
    ("thrust_max_n", "thrust max (N)", lambda s: s["thrust_n"]["max"], "max"),
    ("tilt_max_deg", "tilt max (deg)", lambda s: s["tilt_deg"]["max"], "max"),
    ("saturation_pct", "saturation (%)", lambda s: 100 * s["saturation_fraction"], "mean"),
    ("thrust_tv_n", "TV(u) (N)", lambda s: s["thrust_total_variation_n"], "mean"),
    ("qp_active_pct", "QP active (%)",
     lambda s: None if s["qp"]["activation_rate"] is None else 100 * s["qp"]["activation_rate"],
     "mean"),
    ("qp_fallbacks", "QP fallbacks", lambda s: s["qp"]["fallbacks"], "sum"),
    ("qp_mean_us", "QP mean (us)", lambda s: s["qp"]["mean_us"], "mean"),
    ("ctrl_mean_us", "ctrl mean (us)", lambda s: s["timing_us"]["mean"], "mean"),
    ("ctrl_p99_us", "ctrl p99 (us)", lambda s: s["timing_us"]["p99"], "max"),
    ("deadline_misses", "5 ms misses", lambda s: s["deadline_misses"], "sum"),
)


def aggregate(summaries: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """One row from the per-seed summaries of an (entry, scenario) pair."""
    row: dict[str, Any] = {}
    for key, _, get, how in COLUMNS:
        vals = [get(s) for s in summaries]
        if any(v is None for v in vals):
            row[key] = None
            continue
        f = {"mean": np.mean, "max": np.max, "min": np.min, "sum": np.sum}[how]
        v = f(vals)
        row[key] = int(v) if how == "sum" and all(isinstance(x, int) for x in vals) else float(v)
    terminated = [s["terminated"] for s in summaries if s["terminated"]]
    row["terminated"] = terminated[0] if terminated else ""
    return row


def _run_one(job: tuple[str, Entry, int, bool, SystemParams]) -> tuple[dict[str, Any], Any, float]:
    """One (scenario, entry, seed) run: (summary, log or None, wall time in s). Module-level,
    so a process pool can run it."""
    scenario, entry, seed, keep_log, params = job
    t0 = time.perf_counter()
    ctrl = make_controller_from_spec(entry.spec, params)
    s, log = evaluate(ctrl, load_scenario(scenario), seed=seed, params=params,
                      label=entry.label)
    s.update(spec=entry.spec, seed=s.pop("seed"))  # key order of earlier tables
    return s, (log if keep_log else None), time.perf_counter() - t0


def _results(jobs: list[tuple[str, Entry, int, bool, SystemParams]], workers: int) -> Any:
    """``_run_one`` of every job, in job order; ``workers`` > 1 runs them in that many
    processes (spawned: torch and numba threads do not survive a fork reliably)."""
    if workers <= 1:
        yield from map(_run_one, jobs)
        return
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        yield from pool.map(_run_one, jobs)


def distribution_rows(entries: Sequence[Entry], draws: int, seed: int,
                      params: SystemParams | None = None, workers: int = 1,
                      verbose: bool = True, duration_s: float | None = None
                      ) -> list[dict[str, Any]]:
    """One row per entry: its success rate and RMSE quantiles on ``draws`` task draws from
    ``seed`` (``slung_env.distribution.evaluate_distribution``; per-draw results under
    ``"per_draw"``)."""
    dist = TaskDistribution(params=params)
    rows = []
    for entry in entries:
        factory = functools.partial(make_controller_from_spec, entry.spec, dist.params)
        r = evaluate_distribution(factory, draws, seed, distribution=dist,
                                  duration_s=duration_s, label=entry.label, workers=workers)
        row = {"policy": entry.label, "spec": entry.spec, "draws": r["draws"],
               "seeds": r["seeds"], "episode_length_s": r["episode_length_s"],
               "success_rate": r["success_rate"],
               "successes": r["successes"]}
        for q in ("median", "p90", "max"):
            row.update({f"rmse_{q}_{a}_m": r["rmse_m"][a][q] for a in "xyz"})
        row.update(termination_reasons=r["termination_reasons"],
                   draws_with_slack=r["draws_with_slack"], wall_s=r["wall_s"],
                   per_draw=r["per_draw"])
        rows.append(row)
        if verbose:
            print(f"{'distribution':>15} {entry.label:>24}: success {r['successes']}/"
                  f"{r['draws']}, median RMSE x/y/z {row['rmse_median_x_m']:.3f}/"
                  f"{row['rmse_median_y_m']:.3f}/{row['rmse_median_z_m']:.3f} m "
                  f"({r['wall_s']:.1f} s)", flush=True)
    return rows


def merge_distribution(old: Sequence[dict[str, Any]], new: Sequence[dict[str, Any]]
                       ) -> list[dict[str, Any]]:
    """``old`` distribution rows with ``new`` ones replacing the same labels (order kept,
    new labels last).

    Raises:
        ValueError: the new rows flew other draws (seeds, episode length) than the old ones.
    """
    def draws(rows: Sequence[dict[str, Any]]) -> set[tuple[Any, ...]]:
        return {(*r["seeds"], r.get("episode_length_s")) for r in rows}

    if old and new and draws(old) != draws(new):
        raise ValueError(f"distribution seeds {new[0]['seeds']} / episode length "
                         f"{new[0].get('episode_length_s')} s differ from the table's "
                         f"{old[0]['seeds']} / {old[0].get('episode_length_s')} s: a merged "
                         "table must fly the same draws")
    merged = {r["policy"]: r for r in old}
    merged.update({r["policy"]: r for r in new})
    return list(merged.values())


def run_comparison(entries: Sequence[Entry | str], scenarios: Sequence[str],
                   seeds: Sequence[int] = (0,), out_dir: str | Path | None = None,
                   plots: bool = True, params: SystemParams | None = None,
                   verbose: bool = True, command: str = "", videos: bool = False,
                   workers: int = 1, update: bool = False, distribution: int | None = None,
                   distribution_seed: int | None = None,
                   distribution_duration_s: float | None = None) -> list[dict[str, Any]]:
    """Run every entry on every scenario and seed; write the table (and plots) to ``out_dir``.

    Args:
        workers: processes running the (entry, scenario, seed) runs (1: in this process).
            The results do not depend on it; the wall-clock timing columns (ctrl, QP) do,
            when the workers share cores.
        update: merge into the table already in ``out_dir`` (``merge_tables``): these
            entries' rows are replaced or added, every other row and run is kept, and the
            command is recorded under "Updated with". No plots or videos (they would show
            only these entries).
        distribution: also fly every entry on this many tracking-task draws
            (``distribution_rows``; None: not).
        distribution_seed: the first draw's seed (default: ``EVALUATION_SEED_START``).
        distribution_duration_s: their episode length (s; default: the env's).

    Returns:
        Rows ``{"policy", "spec", "scenario", "seeds", <COLUMNS>, "terminated", "wall_s"}``.
        Plots (``out_dir/plots/<scenario>_*.png``) overlay all entries, first seed; with
        ``videos``, ``out_dir/videos/<scenario>_<label>.mp4`` shows each entry's first seed
        (offscreen rendering, ~0.1 s per frame on a CPU: opt in).
    """
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers must be an integer >= 1; got {workers!r}")
    params = params or SystemParams()
    if update:
        if out_dir is None:
            raise ValueError("update needs out_dir (the table to merge into)")
        plots = videos = False
    entries = [parse_entry(e) if isinstance(e, str) else e for e in entries]
    seeds = list(seeds)
    keep = (out_dir is not None) and (plots or videos)
    jobs = [(sc, e, seed, keep and seed == seeds[0], params)
            for sc in scenarios for e in entries for seed in seeds]
    results = _results(jobs, workers)
    rows, per_run = [], []
    out = Path(out_dir) if out_dir is not None else None
    for scenario in scenarios:
        spec = load_scenario(scenario)
        logs = []
        for entry in entries:
            sums, wall = [], 0.0
            for _ in seeds:
                s, log, dt = next(results)
                sums.append(s)
                per_run.append({**s, "label": entry.label})
                wall += dt
                if log is not None:
                    logs.append(log)
            row = {"policy": entry.label, "spec": entry.spec, "scenario": spec.name,
                   "seeds": seeds, **aggregate(sums), "wall_s": round(wall, 2)}
            rows.append(row)
            if verbose:
                print(f"{spec.name:>15} {entry.label:>24}: RMSE x/y/z "
                      f"{row['rmse_x_m']:.3f}/{row['rmse_y_m']:.3f}/{row['rmse_z_m']:.3f} m"
                      f"{' TERMINATED ' + row['terminated'] if row['terminated'] else ''}"
                      f" ({row['wall_s']:.1f} s)", flush=True)
        if out is not None and plots:
            from slung_env.viz.plots import plot_all
            plot_all(logs, out / "plots", prefix=spec.name)
        if out is not None and videos:
            for log in logs:  # an unlabelled policy's label is its spec, a path
                name = re.sub(r"[^A-Za-z0-9_.+-]", "_", f"{spec.name}_{log.controller}")
                write_video(log, out / "videos" / f"{name}.mp4")
    dist_rows = None
    if distribution is not None:
        first = EVALUATION_SEED_START if distribution_seed is None else distribution_seed
        dist_rows = distribution_rows(entries, distribution, first, params, workers, verbose,
                                      distribution_duration_s)
    if out is not None:
        if update:
            merged, runs, base_command, updates = merge_tables(out, rows, per_run)
            old = json.loads((out / "comparison.json").read_text()).get("distribution", [])
            if dist_rows is not None or old:
                dist_rows = merge_distribution(old, dist_rows or [])
            write_table(merged, runs, out, base_command, [*updates, command], dist_rows)
        else:
            write_table(rows, per_run, out, command, distribution=dist_rows)
    return rows


def merge_tables(out_dir: str | Path, rows: Sequence[dict[str, Any]],
                 per_run: Sequence[dict[str, Any]]
                 ) -> tuple[list[dict[str, Any]], list[dict[str, Any]], str, list[str]]:
    """The table in ``out_dir/comparison.json`` with ``rows`` / ``per_run`` merged in.

    A row replaces the old row of the same (scenario, policy label) or is added; the old
    per-seed runs of a replaced label (by label; in older tables by its old spec) give way
    to the new ones.
    Scenarios and labels keep their old order, new ones follow.

    Returns:
        (rows, runs, the table's original command, its earlier "Updated with" commands).

    Raises:
        FileNotFoundError: no table to merge into.
        ValueError: the new rows ran other seeds than the table.
    """
    path = Path(out_dir) / "comparison.json"
    if not path.is_file():
        raise FileNotFoundError(f"no comparison to update at {path} (run without --update "
                                "first)")
    old = json.loads(path.read_text())
    old_seeds = sorted({s for r in old["rows"] for s in r["seeds"]})
    new_seeds = sorted({s for r in rows for s in r["seeds"]})
    if rows and new_seeds != old_seeds:  # no rows: only the distribution table changes
        raise ValueError(f"seeds {new_seeds} differ from the table's {old_seeds}: a merged "
                         "table must average the same seeds")
    labels = {r["policy"] for r in rows}
    replaced_specs = {r["spec"] for r in old["rows"] if r["policy"] in labels}
    scenarios = list(dict.fromkeys([r["scenario"] for r in old["rows"]]
                                   + [r["scenario"] for r in rows]))
    policies = list(dict.fromkeys([r["policy"] for r in old["rows"]]
                                  + [r["policy"] for r in rows]))
    merged = {(r["scenario"], r["policy"]): r for r in old["rows"] if r["policy"] not in labels}
    merged.update({(r["scenario"], r["policy"]): r for r in rows})
    ordered = sorted(merged.values(), key=lambda r: (scenarios.index(r["scenario"]),
                                                     policies.index(r["policy"])))
    def kept(run: dict[str, Any]) -> bool:  # tables before labels were recorded: by spec
        return (run["label"] not in labels if "label" in run
                else run.get("spec") not in replaced_specs)

    runs = [r for r in old["runs"] if kept(r)] + list(per_run)
    return ordered, runs, old.get("command", ""), list(old.get("updates", []))


def _fmt(v: Any) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.3f}" if abs(v) < 100 else f"{v:.0f}"
    return str(v)


def _distribution_table(rows: Sequence[dict[str, Any]]) -> list[str]:
    """The markdown section of the distribution rows."""
    first = rows[0]
    lines = [f"## Tracking-task distribution ({first['draws']} draws, seeds "
             f"{first['seeds'][0]}..{first['seeds'][1]}, {first['episode_length_s']:g} s "
             "episodes)", "",
             "SlungLoad-v1's reference draws with full domain randomisation "
             "(`slung_env.distribution`); success: no termination and no slack event in the "
             "episode. RMSE over each whole episode, quantiles over the draws.", "",
             "| policy | success | RMSE median x / y / z (m) | RMSE p90 x / y / z (m) "
             "| RMSE max x / y / z (m) | terminations | draws with slack |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        trip = [" / ".join(f"{r[f'rmse_{q}_{a}_m']:.3f}" for a in "xyz")
                for q in ("median", "p90", "max")]
        reasons = ", ".join(f"{k} {v}" for k, v in r["termination_reasons"].items()) or "-"
        lines.append(f"| {r['policy']} | {r['successes']}/{r['draws']} "
                     f"({100 * r['success_rate']:.0f} %) | {' | '.join(trip)} | {reasons} | "
                     f"{r['draws_with_slack']} |")
    return lines


def write_table(rows: Sequence[dict[str, Any]], per_run: Sequence[dict[str, Any]],
                out_dir: str | Path, command: str = "", updates: Sequence[str] = (),
                distribution: Sequence[dict[str, Any]] | None = None) -> dict[str, Path]:
    """``comparison.md``, ``comparison.csv``, ``comparison.json`` (rows + per-seed runs);
    ``updates``: the commands that re-ran some entries into this table since ``command``;
    ``distribution``: the entries' ``distribution_rows`` (a second table in the markdown,
    ``"distribution"`` in the JSON)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    keys = ["policy", "spec", "scenario", *[c[0] for c in COLUMNS], "terminated", "wall_s"]
    paths = {"csv": out / "comparison.csv", "md": out / "comparison.md",
             "json": out / "comparison.json"}
    with paths["csv"].open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k) for k in keys})
    headers = ["scenario", "policy", *[c[1] for c in COLUMNS], "terminated"]
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    for r in rows:
        cells = [r["scenario"], r["policy"], *[_fmt(r[c[0]]) for c in COLUMNS],
                 r["terminated"] or ""]
        lines.append("| " + " | ".join(cells) + " |")
    seeds = sorted({s for r in rows for s in r["seeds"]})
    specs = {r["policy"]: r["spec"] for r in rows}
    md = [f"# Comparison ({len(specs)} policies x {len({r['scenario'] for r in rows})} "
          f"scenarios, seeds {seeds})", ""]
    if command:
        md += ["Regenerate with:", "", "```bash", command, "```", ""]
    if updates:
        md += ["Updated with (these entries re-run, every other row kept):", "", "```bash",
               *updates, "```", "",
               "The plots (`plots/`), if any, are the first command's: an update draws none, "
               "so the re-run entries' curves in them are the old ones.", ""]
    md += ["Policies: " + "; ".join(f"`{k}` = `{v}`" for k, v in specs.items()), "",
           "RMSEs and means are averaged over seeds; maxima, minima and counts are the worst /"
           " total. Metrics: `slung_env.metrics.summarize` (the numbers of scripts/evaluate.py).",
           "", *lines, ""]
    if distribution:
        md += [*_distribution_table(distribution), ""]
    paths["md"].write_text("\n".join(md))
    doc = {"command": command, "rows": list(rows), "runs": list(per_run)}
    if updates:
        doc["updates"] = list(updates)
    if distribution:
        doc["distribution"] = list(distribution)
    paths["json"].write_text(json.dumps(doc, indent=1, default=float))
    return paths
