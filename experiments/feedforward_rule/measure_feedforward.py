"""Measure the thrust-rate feed-forward rule on corrected cycles (keep vs drop).

``slung_env.safety.feedforward.corrected_thrust_rate`` decides what the inner loop gets as
thrust-rate feed-forward when a projection corrected the command. This script runs both
candidate rules, patched in at every call site, on:

* ``controller``: AT-DEA through ``slung_env.evaluation.evaluate`` (its own QP), with the
  safety configuration's CBF gains and with softer ones that make the QP act more often;
* ``shield``: ``SafetyProjection(gym.make("SlungLoad-v0", action_mode="residual"))``
  stepped with a zero residual (AT-DEA's command is the nominal one), with the default
  safety configuration and with the shield's former default CBF gains (25, 10).

Printed per case: termination, share of corrected cycles, payload RMS / max error after
the scenario's metrics start (m).

    python experiments/feedforward_rule/measure_feedforward.py [--scenarios figure8 staircase]
        [--json OUT]
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Iterator
from contextlib import contextmanager

import gymnasium as gym
import numpy as np

import slung_env  # noqa: F401 - registers SlungLoad-v0
import slung_env.control.fusion as fusion_mod
import slung_env.envs.core as core_mod
from slung_env.envs.termination import termination_name
from slung_env.evaluation import evaluate
from slung_env.safety.feedforward import corrected_thrust_rate
from slung_env.wrappers import SafetyProjection


def _drop(rate, nominal, applied):
    """The alternative rule: no feed-forward on a corrected cycle."""
    return None if rate is None or not np.array_equal(nominal, applied) else rate


RULES = {"keep": corrected_thrust_rate, "drop": _drop}
CBF_CASES = {"default": {}, "cbf(100,20)": {"cbf_k0_per_s2": 100.0, "cbf_k1_per_s": 20.0},
             "cbf(25,10)": {"cbf_k0_per_s2": 25.0, "cbf_k1_per_s": 10.0}}


@contextmanager
def rule(name: str) -> Iterator[None]:
    saved = fusion_mod.corrected_thrust_rate, core_mod.corrected_thrust_rate
    fusion_mod.corrected_thrust_rate = core_mod.corrected_thrust_rate = RULES[name]
    try:
        yield
    finally:
        fusion_mod.corrected_thrust_rate, core_mod.corrected_thrust_rate = saved


def run_controller(scenario: str, projection: dict) -> dict:
    """AT-DEA with its own QP (projection fields overriding the safety config)."""
    from slung_env.control.registry import load_controller_config
    cfg = load_controller_config("at-dea")
    cfg["projection"] = projection
    summary, log = evaluate("at-dea", scenario, controller_config=cfg)
    start = int(round(log.metrics_start_s / log.dt_s))
    err = np.linalg.norm(log.payload_pos[start:] - log.payload_ref[start:], axis=1)
    return {"terminated": log.terminated, "time_s": log.cycles * log.dt_s,
            "corrected": float(np.mean(log.qp_correction_n > 0.0)),
            "rms_error_m": float(np.sqrt(np.mean(err ** 2))) if err.size else float("nan"),
            "max_error_m": float(err.max()) if err.size else float("nan")}


def run_shield(scenario: str, projection: dict | None, seed: int = 0) -> dict:
    """Zero residual on AT-DEA through the env; ``projection=None`` runs unshielded."""
    env = gym.make("SlungLoad-v0", scenario=scenario, action_mode="residual")
    if projection is not None:
        env = SafetyProjection(env, projection)
    env.reset(seed=seed)
    core = env.unwrapped.core
    start = int(round(core.reference.metrics_start_s / core.dt))
    errs, corrected, reason = [], 0, None
    action = np.zeros(6)
    for _ in range(core.max_steps):
        _, _, term, trunc, info = env.step(action)
        errs.append(info["position_error_m"])
        if projection is not None and info["safety_correction_norm_n"] > 0.0:
            corrected += 1
        if term or trunc:
            reason = termination_name(info["termination_code"]) if term else None
            break
    env.close()
    e = np.asarray(errs)[start:]
    return {"terminated": reason, "time_s": len(errs) * core.dt,
            "corrected": corrected / len(errs),
            "rms_error_m": float(np.sqrt(np.mean(e ** 2))) if e.size else float("nan"),
            "max_error_m": float(e.max()) if e.size else float("nan")}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenarios", nargs="+", default=["figure8", "staircase"])
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args()
    rows = []
    for scenario in args.scenarios:
        rows.append(("unshielded env", scenario, "-", "-", run_shield(scenario, None)))
        for name in RULES:
            with rule(name):
                for label, proj in CBF_CASES.items():
                    rows.append(("controller", scenario, label, name,
                                 run_controller(scenario, proj)))
                for label in ("default", "cbf(25,10)"):
                    rows.append(("shield", scenario, label, name,
                                 run_shield(scenario, CBF_CASES[label])))
    print("| case | scenario | safety config | rule | terminated | time (s) | corrected "
          "| RMS err (m) | max err (m) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for case, scen, label, name, r in rows:
        print(f"| {case} | {scen} | {label} | {name} | {r['terminated'] or '-'} | "
              f"{r['time_s']:.2f} | {100 * r['corrected']:.1f} % | {r['rms_error_m']:.4f} | "
              f"{r['max_error_m']:.4f} |", flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump([{"case": c, "scenario": s, "config": lab, "rule": n, **r}
                       for c, s, lab, n, r in rows], f, indent=2)


if __name__ == "__main__":
    main()
