"""Evaluate a controller on a scenario and print/write the SPEC 10 metrics.

    python scripts/evaluate.py --controller dea-nominal --scenario figure8 [--seed 0]
        [--json OUT] [--plots DIR]

Controllers: see ``slung_env.control.registry``, or saved policies (``ppo:PATH``,
``ppo+shield:PATH``, ``ppo-shield:PATH``, ``marl:PATH``, see ``agents.policies``);
scenarios: configs/scenarios/*.yaml.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from agents.policies import evaluate_any
from slung_env.control.registry import CONTROLLER_NAMES
from slung_env.scenarios.scenario import scenario_names


def format_summary(s: dict) -> str:
    r, m = s["rmse_m"], s["max_abs_error_m"]
    lines = [
        f"{s['controller']} on {s['scenario']} (seed {s['seed']}, {s['cycles']} cycles"
        + (f", TERMINATED: {s['terminated']}" if s["terminated"] else "") + ")",
        "| axis | RMSE (m) | max abs error (m) |",
        "|---|---|---|",
        *(f"| {a} | {r[a]:.4f} | {m[a]:.4f} |" for a in ("x", "y", "z")),
        f"tension (N): min {s['tension_n']['min']:.3f}, max {s['tension_n']['max']:.3f}; "
        f"slack events {s['slack_events']}; outside [T_min, T_max] "
        f"{s['tension_outside_time_s']:.2f} s",
        f"swing from hover formation (deg): max {s['swing_deg']['max']:.2f}, rms "
        f"{s['swing_deg']['rms']:.2f}; from reference formation: max "
        f"{s['swing_from_reference_deg']['max']:.2f}",
        f"thrust max {s['thrust_n']['max']:.2f} N, tilt max {s['tilt_deg']['max']:.1f} deg, "
        f"saturation {100 * s['saturation_fraction']:.2f} %",
        "controller time (us): mean {mean:.1f}, median {median:.1f}, p99 {p99:.1f}, "
        "max {max:.1f}".format(**s["timing_us"]) + f"; 5 ms misses {s['deadline_misses']}",
    ]
    q = s["qp"]
    if q["mean_us"] is not None:
        lines.append(f"QP: mean {q['mean_us']:.1f} us, {q['mean_iterations']:.1f} iterations "
                     f"mean, {q['max_iterations']} max, fallbacks {q['fallbacks']}, "
                     f"active {100 * q['activation_rate']:.1f} % of cycles")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--controller", required=True,
                    help=", ".join(CONTROLLER_NAMES) + ", or a saved policy: ppo:PATH, "
                    "ppo+shield:PATH, ppo-shield:PATH (without the shield), marl:PATH")
    ap.add_argument("--scenario", required=True, help=", ".join(scenario_names()))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path, default=None, help="write the summary here")
    ap.add_argument("--plots", type=Path, default=None, help="write figures to this folder")
    args = ap.parse_args()
    summary, log = evaluate_any(args.controller, args.scenario, seed=args.seed)
    print(format_summary(summary))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(summary, indent=2))
    if args.plots:
        from slung_env.viz.plots import plot_all
        for p in plot_all([log], args.plots, prefix=f"{args.scenario}_{args.controller}"):
            print(f"wrote {p}")


if __name__ == "__main__":
    main()
