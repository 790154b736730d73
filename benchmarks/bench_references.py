"""Benchmark the per-cycle cost of the payload references and the formation reference.

Prints the median wall time per call (us) of ``sample(t)`` for every named reference,
of ``formation_reference`` on that sample, and of the two together (what a controller
pays per 5 ms cycle). Each figure is the median over ``--repeats`` batches of
``--calls`` calls at successive control times, so Python call overhead is included and
no single repeated argument flatters the result. The loop itself costs ~0.05 us a call.

    python benchmarks/bench_references.py [--calls 13000] [--repeats 15] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Callable
from typing import Any

from slung_env.model.params import SystemParams
from slung_env.scenarios import REFERENCE_NAMES, formation_reference, make_reference


def _median_us(fn: Callable[[Any], object], args: list[Any], repeats: int) -> float:
    """Median over repeats of the mean per-call time (us) of ``fn(a)`` for a in ``args``."""
    per_call = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for a in args:
            fn(a)
        per_call.append((time.perf_counter() - t0) / len(args) * 1e6)
    return statistics.median(per_call)


def run(calls: int = 13_000, repeats: int = 15) -> dict[str, dict[str, float]]:
    """Per-call median times (us), keyed by reference name then by what was timed."""
    params = SystemParams()
    dt = params.rates.control_dt_s
    results: dict[str, dict[str, float]] = {}
    for name in REFERENCE_NAMES:
        ref = make_reference(name)
        times = [(k * dt) % ref.duration_s for k in range(calls)]
        derivs = [ref.sample(t) for t in times]  # distinct arrays, as in a real run
        results[name] = {
            "sample_us": _median_us(ref.sample, times, repeats),
            "formation_us": _median_us(lambda d: formation_reference(d, params), derivs,
                                       repeats),
            "sample_and_formation_us": _median_us(
                lambda t, ref=ref: formation_reference(ref.sample(t), params), times, repeats),
        }
    return results


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=13_000, help="calls per batch")
    parser.add_argument("--repeats", type=int, default=15, help="batches (median taken)")
    parser.add_argument("--json", default=None, help="also write the results to this file")
    args = parser.parse_args(argv)
    results = run(args.calls, args.repeats)
    print(f"{'reference':<10} {'sample (us)':>12} {'formation (us)':>15} {'both (us)':>10}")
    for name, r in results.items():
        print(f"{name:<10} {r['sample_us']:>12.2f} {r['formation_us']:>15.2f} "
              f"{r['sample_and_formation_us']:>10.2f}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(results, fh, indent=2)


if __name__ == "__main__":
    main()
