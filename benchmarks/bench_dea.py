"""Benchmark the DEA nominal controller: wall time of one full ``compute()`` call.

    python benchmarks/bench_dea.py [--scenario staircase] [--cycles 13000] [--repeats 3]
        [--no-compile-check] [--json OUT]

Runs the controller in closed loop on the MuJoCo simulator (``slung_env.runner``, which
times exactly the ``compute()`` call: reference sampling, formation, Lie derivatives,
decoupling solve, thrust-rate feed-forward, diagnostics) and prints median / mean / p99 /
max over all cycles of all repeats, plus the compiled kernel alone on the same states.
Numba compilation is excluded from the loop; it is reported separately: the cold compile
(a subprocess with an empty ``NUMBA_CACHE_DIR``) and the cached load (constructor warm-up
in this process). Never asserted in tests (design §11, STYLE 12).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

from slung_env.control import dea_kernels
from slung_env.control.dea import DEAController, load_dea_config
from slung_env.model.params import SystemParams
from slung_env.resources import config_file

CONFIG = config_file("controllers/dea.yaml")

_COLD = """
import time
t0 = time.perf_counter()
from slung_env.control.dea import DEAController
from slung_env.model.params import SystemParams
t1 = time.perf_counter()
c = DEAController(SystemParams())
print(t1 - t0, c.warmup_s)
"""


def compile_times() -> dict:
    """Cold compile (fresh numba cache) and cached load, each in a fresh interpreter."""
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("cold_compile", "cached_load"):
            res = subprocess.run([sys.executable, "-c", _COLD], env=env, check=True,
                                 capture_output=True, text=True)
            imp, warm = (float(v) for v in res.stdout.split())
            out[f"{label}_s"] = warm
            out[f"{label}_import_s"] = imp
    return out


def _stats(x: np.ndarray) -> dict:
    us = 1e6 * np.asarray(x)
    return {"mean_us": float(us.mean()), "median_us": float(np.median(us)),
            "p99_us": float(np.percentile(us, 99)), "max_us": float(us.max()),
            "n": int(us.size)}


def bench(scenario: str, cycles: int, repeats: int) -> dict:
    from slung_env.runner import run_closed_loop
    from slung_env.scenarios.scenario import load_scenario
    from slung_env.sim.simulator import Simulator

    params = SystemParams()
    config = load_dea_config(CONFIG)
    spec = load_scenario(scenario)
    ref = spec.make_reference()
    duration = cycles * params.rates.control_dt_s
    times = []
    warmups = []
    states = []
    rmse = None
    for r in range(repeats):
        ctrl = DEAController(params, config)
        warmups.append(ctrl.warmup_s)
        sim = Simulator(spec.sim_params(params), spec.disturbances)
        log = run_closed_loop(ctrl, ref, sim, params, scenario=spec.name, seed=r,
                              duration_s=duration, initial_offset_m=spec.initial_offset_m)
        times.append(log.controller_time_s)
        if r == 0:
            m = log.time_s >= ref.metrics_start_s
            err = log.payload_ref[m] - log.payload_pos[m]
            rmse = np.sqrt(np.mean(err**2, axis=0)).tolist()
            states = (log.payload_pos, log.cable_dir, log.time_s)
    times = np.concatenate(times)

    # The compiled kernel alone on representative states (no Python wrapper).
    ctrl = DEAController(params, config)
    pos, qs, ts = states
    k = min(len(ts), 2000)
    kern = np.empty(k)
    vel = np.zeros(3)
    w = np.zeros((2, 3))
    ext = np.concatenate([ctrl.static_extension_state(params.hover_cable_dirs), np.zeros(5)])
    rot = np.tile(np.eye(3), (2, 1, 1))
    rotor = np.full((2, 4), 4.0)
    no_form = np.zeros((3, 2, 3))
    for i in range(k):
        d = ref.sample(ts[i])
        d2 = ref.sample(ts[i] + ctrl.config.thrust_rate_step_s)
        p = np.ascontiguousarray(pos[i])
        q = np.ascontiguousarray(qs[i])
        t0 = time.perf_counter()
        dea_kernels.dea_law(p, vel, q, w, ext, d, d2, no_form, no_form, False,
                            ctrl._consts, ctrl.config.thrust_rate_step_s, ctrl.dt_s, rot, rotor,
                            True)
        kern[i] = time.perf_counter() - t0
    return {
        "scenario": scenario,
        "cycles_per_repeat": cycles,
        "repeats": repeats,
        "compute": _stats(times),
        "kernel_only": _stats(kern),
        "deadline_misses_5ms": int(np.sum(times > 5e-3)),
        "warmup_in_process_s": warmups,
        "rmse_m_first_repeat": rmse,
        "python": platform.python_version(),
        "machine": platform.machine(),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--scenario", default="staircase")
    ap.add_argument("--cycles", type=int, default=13000, help="cycles per repeat (>= 10k)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-compile-check", action="store_true",
                    help="skip the cold-compile subprocess measurement")
    ap.add_argument("--json", default=None, help="write the results here")
    args = ap.parse_args()
    res = bench(args.scenario, args.cycles, args.repeats)
    if not args.no_compile_check:
        res["numba"] = compile_times()
    c, k = res["compute"], res["kernel_only"]
    print(f"DEA compute() on {res['scenario']}: {c['n']} calls "
          f"({res['repeats']} x {res['cycles_per_repeat']})")
    print(f"  compute():   mean {c['mean_us']:.1f} us, median {c['median_us']:.1f}, "
          f"p99 {c['p99_us']:.1f}, max {c['max_us']:.1f}; 5 ms misses "
          f"{res['deadline_misses_5ms']}")
    print(f"  kernel only: mean {k['mean_us']:.1f} us, median {k['median_us']:.1f}, "
          f"p99 {k['p99_us']:.1f} ({k['n']} calls)")
    if "numba" in res:
        n = res["numba"]
        print(f"  numba: cold compile {n['cold_compile_s']:.2f} s, cached load "
              f"{n['cached_load_s']:.3f} s (module import {n['cached_load_import_s']:.2f} s)")
    print(f"  tracking RMSE (m, first repeat): "
          f"{', '.join(f'{v:.4f}' for v in res['rmse_m_first_repeat'])}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(res, fh, indent=2)


if __name__ == "__main__":
    main()
