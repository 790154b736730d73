"""Robustness sweep, RMSE against the size of one disturbance at a time: ``slung-robustness``.

    slung-robustness [--controllers pd dea at-dea at-dea-robust [ppo:PATH ...]]
        [--references staircase figure8] [--axes NAME ...] [--out results/robustness]
        [--no-plot]

Axes (``slung_env.robustness.AXES``): one UAV's rotor efficiency 1.0-0.7, both UAVs'
1.0-0.7, payload mass 0.2-0.6 kg (model 0.32), cable-length mismatch +-10 %, mean wind
0-3 m/s with gusts. Writes OUT/robustness.{md,json,png}. The default sweep (4 controllers,
2 references, 17 distinct runs each) takes ~6 min on one core here.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from agents.policies import evaluate_any, is_policy_spec
from slung_env.robustness import AXES, RunResult, run_registered, sweep, write_results


def run_any(controller: str, spec) -> dict:
    """One seed-0 run of a registered controller or a saved policy (``ppo:PATH``, ...)."""
    if is_policy_spec(controller):
        return evaluate_any(controller, spec, seed=0)[0]
    return run_registered(controller, spec)


def main(argv: list[str] | None = None) -> None:
    """The command line (``argv`` default ``sys.argv[1:]``)."""
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--controllers", nargs="+",
                    default=["pd", "dea", "at-dea", "at-dea-robust"],
                    help="registered names or saved policies (ppo:PATH, marl:PATH, ...)")
    ap.add_argument("--references", nargs="+", default=["staircase", "figure8"])
    ap.add_argument("--axes", nargs="+", default=[a.name for a in AXES],
                    choices=[a.name for a in AXES])
    ap.add_argument("--out", type=Path, default=Path("results/robustness"))
    ap.add_argument("--no-plot", action="store_true")
    args = ap.parse_args(argv)
    axes = [a for a in AXES if a.name in args.axes]
    t0 = time.perf_counter()

    def progress(r: RunResult) -> None:
        x, y, z = (r.rmse_m[a] for a in "xyz")
        print(f"{r.reference:9s} {r.controller:14s} {r.axis:22s} {r.level:6g}  RMSE "
              f"{x:.3f} {y:.3f} {z:.3f}  slack {r.slack_events}{'  FAILED' if r.failed else ''}"
              f"  ({r.wall_s:.1f} s)", flush=True)

    results = sweep(args.controllers, args.references, axes, progress, run=run_any)
    for p in write_results(results, args.out, axes, with_plot=not args.no_plot):
        print(f"wrote {p}")
    print(f"{len(results)} points in {time.perf_counter() - t0:.0f} s", file=sys.stderr)

