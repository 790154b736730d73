"""Benchmark the fusion controller's full cycle over the 13,000-cycle staircase (design §11).

    python benchmarks/bench_controller.py [--repeats 3] [--json OUT]

For AT-DEA with piqp (the default) and daqp, with the QP's feasible fast path on (the
shipped setting) and with a solve forced on every cycle (what the paper times), reports
the median over repeats of the per-cycle compute() wall time (mean, median, p99, max),
5 ms deadline misses and the QP's mean time and iterations. Never asserted in tests.
"""

from __future__ import annotations

import argparse
import json
import statistics

from slung_env.control.registry import load_controller_config
from slung_env.evaluation import evaluate

VARIANTS = (
    ("piqp, fast path", "piqp", True),
    ("piqp, solve every cycle", "piqp", False),
    ("daqp, fast path", "daqp", True),
    ("daqp, solve every cycle", "daqp", False),
)


def bench(repeats: int, controller: str = "at-dea") -> dict:
    out = {}
    for label, backend, fast in VARIANTS:
        cfg = load_controller_config(controller)
        cfg["projection"] = {**cfg.get("projection", {}), "backend": backend,
                             "skip_if_feasible": fast}
        runs = [evaluate(controller, "staircase", seed=0, controller_config=cfg)[0]
                for _ in range(repeats)]

        def med(get, runs=runs):
            return statistics.median(get(r) for r in runs)

        out[label] = {
            "cycles": runs[0]["cycles"],
            "mean_us": med(lambda r: r["timing_us"]["mean"]),
            "median_us": med(lambda r: r["timing_us"]["median"]),
            "p99_us": med(lambda r: r["timing_us"]["p99"]),
            "max_us": med(lambda r: r["timing_us"]["max"]),
            "deadline_misses": max(r["deadline_misses"] for r in runs),
            "qp_mean_us": med(lambda r: r["qp"]["mean_us"]),
            "qp_mean_iterations": med(lambda r: r["qp"]["mean_iterations"]),
            "qp_max_iterations": max(r["qp"]["max_iterations"] for r in runs),
            "rmse_m": runs[0]["rmse_m"],
        }
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--controller", default="at-dea")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    r = bench(args.repeats, args.controller)
    print(f"{args.controller} on the staircase, median of {args.repeats} runs (us):")
    print("| variant | mean | median | p99 | max | 5 ms misses | QP mean | QP iter mean / max |")
    print("|---|---|---|---|---|---|---|---|")
    for label, v in r.items():
        print(f"| {label} | {v['mean_us']:.1f} | {v['median_us']:.1f} | {v['p99_us']:.1f} | "
              f"{v['max_us']:.0f} | {v['deadline_misses']} | {v['qp_mean_us']:.1f} | "
              f"{v['qp_mean_iterations']:.2f} / {v['qp_max_iterations']} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(r, f, indent=2)


if __name__ == "__main__":
    main()
