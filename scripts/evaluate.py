"""Evaluate a controller on a scenario, or compare several over scenarios (SPEC 10 metrics).

One run:

    python scripts/evaluate.py --controller dea-nominal --scenario figure8 [--seed 0]
        [--json OUT] [--plots DIR] [--video OUT.mp4]

Comparison mode (one table for all entries x scenarios x seeds):

    python scripts/evaluate.py --compare at-dea dea pd \
        ppo=ppo:agents/pretrained/ppo_shielded_hover.zip \
        marl=marl:agents/pretrained/marl_hover.zip \
        [--scenarios hover staircase ...] [--seeds 0 1] [--out results/comparison] [--no-plots]
        [--videos]

Controllers: see ``slung_env.control.registry``, or saved policies (``ppo:PATH``,
``ppo+shield:PATH``, ``ppo-shield:PATH``, ``marl:PATH``, see ``agents.policies``); comparison
entries may be labelled ``LABEL=SPEC``. Scenarios: configs/scenarios/*.yaml (comparison
default: all). The comparison writes OUT/comparison.{md,csv,json}, OUT/plots/ and, with
``--videos``, OUT/videos/<scenario>_<label>.mp4 of the first seed (``agents.comparison``).
Videos render offscreen: set ``MUJOCO_GL=egl`` on a machine without a display.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
import time
from pathlib import Path

from agents.comparison import parse_entry, run_comparison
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


def evaluate_one(args: argparse.Namespace) -> None:
    summary, log = evaluate_any(args.controller, args.scenario, seed=args.seed)
    print(format_summary(summary))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(summary, indent=2))
    if args.plots:
        from slung_env.viz.plots import plot_all
        for p in plot_all([log], args.plots, prefix=f"{args.scenario}_{args.controller}"):
            print(f"wrote {p}")
    if args.video:
        from slung_env.viz.video import write_video
        print(f"wrote {write_video(log, args.video)}")


def compare(args: argparse.Namespace, ap: argparse.ArgumentParser) -> None:
    scenarios = args.scenarios or list(scenario_names())
    unknown = sorted(set(scenarios) - set(scenario_names()))
    if unknown:
        ap.error(f"unknown scenario(s) {unknown}; available: {', '.join(scenario_names())}")
    t0 = time.perf_counter()
    entries = [parse_entry(p) for p in args.compare]
    command = "python scripts/evaluate.py " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    run_comparison(entries, scenarios, args.seeds, args.out, plots=not args.no_plots,
                   videos=args.videos, command=command)
    print(f"wrote {args.out}/comparison.{{md,csv,json}} in {time.perf_counter() - t0:.0f} s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--controller",
                      help=", ".join(CONTROLLER_NAMES) + ", or a saved policy: ppo:PATH, "
                      "ppo+shield:PATH, ppo-shield:PATH (without the shield), marl:PATH")
    mode.add_argument("--compare", nargs="+", metavar="[LABEL=]SPEC",
                      help="comparison mode: controllers / policy specs to compare")
    one = ap.add_argument_group("one run (--controller)")
    one.add_argument("--scenario", help=", ".join(scenario_names()))
    one.add_argument("--seed", type=int, default=0)
    one.add_argument("--json", type=Path, default=None, help="write the summary here")
    one.add_argument("--plots", type=Path, default=None, help="write figures to this folder")
    one.add_argument("--video", type=Path, default=None, help="write an MP4 of the run here")
    many = ap.add_argument_group("comparison mode (--compare)")
    many.add_argument("--scenarios", nargs="+", default=None, help="default: all")
    many.add_argument("--seeds", nargs="+", type=int, default=[0])
    many.add_argument("--out", type=Path, default=Path("results/comparison"))
    many.add_argument("--no-plots", action="store_true")
    many.add_argument("--videos", action="store_true", help="one MP4 per scenario and entry")
    args = ap.parse_args()
    if args.controller is not None:
        if args.scenario is None:
            ap.error("--controller needs --scenario")
        evaluate_one(args)
    else:
        if args.scenario is not None:
            ap.error("--compare takes --scenarios (plural), not --scenario")
        compare(args, ap)


if __name__ == "__main__":
    main()
