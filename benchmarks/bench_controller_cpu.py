"""Controller CPU time per cycle in the closed loop (staircase, 13,000 cycles).

    python benchmarks/bench_controller_cpu.py [--controllers at-dea at-dea-robust] [--repeats 1]

``benchmarks/bench_controller.py`` reports wall time, which on a shared machine is mostly
preemption by other processes; this wraps each controller's ``compute()`` in a
``time.thread_time_ns`` bracket inside the same ``evaluate`` loop, so only this thread's
CPU time counts. Prints mean / median / p99 / max CPU us and the run's wall mean / median.
Never asserted in tests.
"""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np

from slung_env.control.registry import make_controller
from slung_env.evaluation import evaluate
from slung_env.model.params import SystemParams


class CpuTimed:
    """A controller wrapper recording the CPU time (ns) of every ``compute()`` call."""

    def __init__(self, controller: Any) -> None:
        self.controller = controller
        self.name = controller.name
        self.cpu_ns: list[int] = []

    def reset(self, state: Any = None) -> None:
        self.cpu_ns = []
        self.controller.reset(state)

    def compute(self, t: float, state: Any, reference: Any) -> Any:
        t0 = time.thread_time_ns()
        out = self.controller.compute(t, state, reference)
        self.cpu_ns.append(time.thread_time_ns() - t0)
        return out


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--controllers", nargs="+", default=["at-dea", "at-dea-robust"])
    ap.add_argument("--repeats", type=int, default=1)
    args = ap.parse_args(argv)
    for _ in range(args.repeats):
        for name in args.controllers:
            timed = CpuTimed(make_controller(name, SystemParams()))
            summary, _ = evaluate(timed, "staircase")
            cpu = np.array(timed.cpu_ns) / 1e3
            wall = summary["timing_us"]
            print(f"{name}: CPU us mean {cpu.mean():.1f} median {np.median(cpu):.1f} "
                  f"p99 {np.percentile(cpu, 99):.1f} max {cpu.max():.0f} | wall us mean "
                  f"{wall['mean']:.1f} median {wall['median']:.1f}", flush=True)


if __name__ == "__main__":
    main()
