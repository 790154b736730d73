"""Hover demo: the formation holds the payload for 10 s under a feed-forward + PD law.

    python scripts/hover_demo.py [--seconds 10] [--offset 0.2] [--seed 0]

Prints the payload position error, cable tensions and the simulation speed.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from slung_env.control.hover_pd import HoverPD
from slung_env.model.params import SystemParams
from slung_env.sim.simulator import Simulator


def run_hover(seconds: float = 10.0, offset_m: float = 0.2, seed: int = 0) -> dict:
    """Start the formation ``offset_m`` away from the target on each axis and hold it."""
    params = SystemParams()
    sim = Simulator(params)
    target = np.array([0.0, 0.0, 1.5])
    ctrl = HoverPD(params, payload_target_w=target)
    state = sim.reset(rng=np.random.default_rng(seed), payload_pos_w=target + offset_m)
    n = int(round(seconds * params.rates.control_hz))
    errors = np.empty((n, 3))
    tensions = np.empty((n, 2))
    start = time.perf_counter()
    for k in range(n):
        state = sim.step(ctrl.compute(state.time_s, state).thrust_w)
        errors[k] = state.payload_pos_w - target
        tensions[k] = state.tension_n
        if sim.warning:
            raise RuntimeError(sim.warning)
    wall = time.perf_counter() - start
    last = errors[n // 2:]
    return {
        "seconds": seconds,
        "final_error_m": errors[-1].tolist(),
        "rms_error_second_half_m": np.sqrt((last**2).mean(axis=0)).tolist(),
        "tension_n": {"min": float(tensions.min()), "max": float(tensions.max()),
                      "final": tensions[-1].tolist()},
        "control_steps_per_s": n / wall,
        "real_time_factor": seconds / wall,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--offset", type=float, default=0.2, help="initial offset per axis (m)")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    r = run_hover(args.seconds, args.offset, args.seed)
    print(f"hover {r['seconds']:.0f} s from a {args.offset} m offset per axis")
    print("final payload error (m):   " + "  ".join(f"{e:+.4f}" for e in r["final_error_m"]))
    print("RMS error, 2nd half (m):   " + "  ".join(f"{e:.4f}" for e in
                                                   r["rms_error_second_half_m"]))
    t = r["tension_n"]
    print(f"tension (N): min {t['min']:.3f}  max {t['max']:.3f}  final "
          f"{t['final'][0]:.3f} / {t['final'][1]:.3f}  (static 2.220)")
    print(f"speed: {r['control_steps_per_s']:.0f} control steps/s "
          f"({r['real_time_factor']:.0f}x real time)")


if __name__ == "__main__":
    main()
