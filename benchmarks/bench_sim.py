"""Benchmark the simulator: control steps/s (200 Hz control, 1 kHz physics, inner loop).

    python benchmarks/bench_sim.py [--steps 4000] [--repeats 7] [--json OUT]

Runs the hover formation under the feed-forward + PD law (its cost is included but
small) and reports the median over repeats. Never asserted in tests (design §11).
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time

import numpy as np

from slung_env.control.hover_pd import HoverPD
from slung_env.model.params import SystemParams
from slung_env.sim.simulator import Simulator


def bench(steps: int, repeats: int) -> dict:
    params = SystemParams()
    sim = Simulator(params)
    ctrl = HoverPD(params)
    rng = np.random.default_rng(0)
    rates, step_only, resets = [], [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        state = sim.reset(rng=rng)
        resets.append(time.perf_counter() - t0)
        u_fixed = params.hover_thrusts_w()
        start = time.perf_counter()
        for _ in range(steps):
            state = sim.step(ctrl.compute(state.time_s, state).thrust_w)
        rates.append(steps / (time.perf_counter() - start))
        sim.reset(rng=rng)
        start = time.perf_counter()
        for _ in range(steps):
            sim.step(u_fixed)
        step_only.append(steps / (time.perf_counter() - start))
    return {
        "control_steps_per_s": statistics.median(rates),
        "control_steps_per_s_no_controller": statistics.median(step_only),
        "reset_ms_median": 1e3 * statistics.median(resets),
        "physics_hz": params.rates.physics_hz,
        "control_hz": params.rates.control_hz,
        "real_time_factor": statistics.median(rates) / params.rates.control_hz,
        "steps": steps,
        "repeats": repeats,
        "all_runs_steps_per_s": rates,
        "python": platform.python_version(),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--json", type=str, default=None, help="write the figures to this file")
    args = ap.parse_args()
    r = bench(args.steps, args.repeats)
    print(f"simulator: {r['control_steps_per_s']:.0f} control steps/s median of {args.repeats} "
          f"(with hover PD), {r['control_steps_per_s_no_controller']:.0f} with a fixed command; "
          f"{r['real_time_factor']:.0f}x real time; reset {r['reset_ms_median']:.3f} ms")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(r, f, indent=2)


if __name__ == "__main__":
    main()
