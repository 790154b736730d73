"""Reproduce the paper's Tables 2-3 and Figures 4-9 in our simulator.

    slung-reproduce [--out results/paper] [--seed 0] [--no-plots]
    python scripts/reproduce_paper.py [--out results/paper] [--seed 0] [--no-plots]

Runs PD, DEA (DEA + QP) and AT-DEA (DEA + QP + adaptive tuning) on the staircase and the
figure-eight, plus the disturbed staircase (gusts and a 0.45 kg payload modelled as
0.32 kg) that shows what the adaptation does, and an AT-DEA staircase run with the QP
solved on every cycle (no feasible fast path) to time the solver as the paper does.
Writes Markdown + JSON tables and PNG figures to ``--out``.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from slung_env.control.registry import load_controller_config
from slung_env.evaluation import evaluate

CONTROLLERS = ("pd", "dea", "at-dea")
PAPER_TABLE2 = {  # staircase RMSE / max (m), the paper's Table 2 (ROS-PX4-Gazebo)
    "pd": {"x": (0.077, 0.271), "y": (0.042, 0.177), "z": (0.061, 0.312)},
    "dea": {"x": (0.093, 0.255), "y": (0.074, 0.281), "z": (0.045, 0.155)},
    "at-dea": {"x": (0.029, 0.094), "y": (0.021, 0.071), "z": (0.042, 0.097)},
}
PAPER_TABLE3 = {"mean": 808, "median": 696, "p99": 2019, "max": 7954, "miss_pct": 0.02,
                "qp_mean": 481, "qp_iter_mean": 53, "qp_iter_max": 325}


def tracking_table(results: dict[str, dict[str, Any]], scenario: str,
                   with_paper: bool) -> str:
    head = "| axis | " + " | ".join(f"{c} RMSE / max (m)" for c in CONTROLLERS)
    if with_paper:
        head += " | " + " | ".join(f"paper {c}" for c in CONTROLLERS)
    rows = [head + " |", "|---" * (1 + len(CONTROLLERS) * (2 if with_paper else 1)) + "|"]
    for a in ("x", "y", "z"):
        cells = [f"{results[c]['rmse_m'][a]:.4f} / {results[c]['max_abs_error_m'][a]:.4f}"
                 for c in CONTROLLERS]
        if with_paper:
            cells += [f"{PAPER_TABLE2[c][a][0]:.3f} / {PAPER_TABLE2[c][a][1]:.3f}"
                      for c in CONTROLLERS]
        rows.append(f"| {a} | " + " | ".join(cells) + " |")
    extra = []
    for c in CONTROLLERS:
        s = results[c]
        extra.append(f"- {c}: tension {s['tension_n']['min']:.2f}-{s['tension_n']['max']:.2f} N, "
                     f"slack events {s['slack_events']}, swing max {s['swing_deg']['max']:.1f} "
                     f"deg (from hover formation), tilt max {s['tilt_deg']['max']:.1f} deg"
                     + (f", QP active on {100 * s['qp']['activation_rate']:.1f} % of cycles, "
                        f"fallbacks {s['qp']['fallbacks']}" if s["qp"]["mean_us"] is not None
                        else "")
                     + (f", TERMINATED {s['terminated']}" if s["terminated"] else ""))
    return f"### {scenario}\n\n" + "\n".join(rows) + "\n\n" + "\n".join(extra) + "\n"


def timing_table(at_dea: dict[str, Any], forced: dict[str, Any]) -> str:
    t, tf = at_dea["timing_us"], forced["timing_us"]
    q, qf = at_dea["qp"], forced["qp"]
    p = PAPER_TABLE3
    miss = 100 * at_dea["deadline_miss_fraction"]
    missf = 100 * forced["deadline_miss_fraction"]
    return "\n".join([
        f"AT-DEA over the {at_dea['cycles']}-cycle staircase (wall time of compute(), us).",
        "",
        "| | ours (QP fast path on) | ours (QP solved every cycle) | paper |",
        "|---|---|---|---|",
        f"| controller mean | {t['mean']:.1f} | {tf['mean']:.1f} | {p['mean']} |",
        f"| controller median | {t['median']:.1f} | {tf['median']:.1f} | {p['median']} |",
        f"| controller p99 | {t['p99']:.1f} | {tf['p99']:.1f} | {p['p99']} |",
        f"| controller worst | {t['max']:.1f} | {tf['max']:.1f} | {p['max']} |",
        f"| 5 ms misses | {at_dea['deadline_misses']} ({miss:.3f} %) | "
        f"{forced['deadline_misses']} ({missf:.3f} %) | {p['miss_pct']} % |",
        f"| QP mean (us, over solved cycles) | {q['mean_us']:.1f} | {qf['mean_us']:.1f} | "
        f"{p['qp_mean']} |",
        f"| QP iterations mean / max | {q['mean_iterations']:.2f} / {q['max_iterations']} | "
        f"{qf['mean_iterations']:.2f} / {qf['max_iterations']} | "
        f"{p['qp_iter_mean']} / {p['qp_iter_max']} |",
        f"| QP active (corrected) cycles | {100 * q['activation_rate']:.2f} % | "
        f"{100 * qf['activation_rate']:.2f} % | - |",
        "",
        "With the fast path the QP is only solved when the nominal command violates a "
        "constraint (never on the nominal staircase); the second column forces a solve on "
        "every cycle, which is what the paper times. QP mean and iterations there are means "
        "over all cycles.",
    ]) + "\n"


def reproduce(out: Path, seed: int = 0, plots: bool = True) -> dict[str, Any]:
    """Run every table's evaluations; write ``tables.md``, ``results.json`` and figures.

    Returns:
        ``{scenario: {controller: summary}}`` plus ``"staircase_qp_every_cycle"``.
    """
    out.mkdir(parents=True, exist_ok=True)
    results: dict[str, Any] = {}
    logs: dict[str, list] = {}
    for scenario in ("staircase", "figure8", "gust-heavy"):
        results[scenario] = {}
        logs[scenario] = []
        for c in CONTROLLERS:
            t0 = time.perf_counter()
            summary, log = evaluate(c, scenario, seed=seed)
            summary["wall_s"] = time.perf_counter() - t0
            results[scenario][c] = summary
            logs[scenario].append(log)
            r = summary["rmse_m"]
            print(f"{scenario:11s} {c:7s} RMSE x {r['x']:.4f} y {r['y']:.4f} z {r['z']:.4f} "
                  f"({summary['wall_s']:.1f} s)", flush=True)
    cfg = load_controller_config("at-dea")
    cfg["projection"] = {**cfg.get("projection", {}), "skip_if_feasible": False}
    forced, _ = evaluate("at-dea", "staircase", seed=seed, controller_config=cfg)
    results["staircase_qp_every_cycle"] = {"at-dea": forced}

    md = ["# Reproduction of the paper's tables (slung-env, MuJoCo)", "",
          f"Generated by `python scripts/reproduce_paper.py --out {out}` (seed {seed}).",
          "The paper's figures come from ROS-PX4-Gazebo on a Ryzen 5 3600; ours from MuJoCo "
          "with our inner loop on this 2-core machine, so compare trends, not digits.", "",
          "## Table 2: tracking (payload position error, metrics after any entry ramp)", "",
          tracking_table(results["staircase"], "staircase", with_paper=True),
          tracking_table(results["figure8"], "figure8 (after the 4 s ramp)", with_paper=False),
          "## Disturbed: gusts + 0.45 kg payload (model 0.32 kg)", "",
          tracking_table(results["gust-heavy"], "gust-heavy staircase", with_paper=False),
          "## Table 3: computation time", "",
          timing_table(results["staircase"]["at-dea"], forced)]
    (out / "tables.md").write_text("\n".join(md))
    (out / "results.json").write_text(json.dumps(results, indent=2))
    print(f"wrote {out / 'tables.md'} and {out / 'results.json'}")
    if plots:
        from slung_env.viz.plots import plot_all
        for scenario in ("staircase", "figure8"):
            for p in plot_all(logs[scenario], out, prefix=scenario):
                print(f"wrote {p}")
    return results


def main(argv: Sequence[str] | None = None) -> None:
    """``slung-reproduce`` / scripts/reproduce_paper.py."""
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path("results/paper"))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--no-plots", action="store_true")
    args = ap.parse_args(argv)
    reproduce(args.out, args.seed, plots=not args.no_plots)
