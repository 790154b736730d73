"""Acceptance bars of the robust reference controller under rotor loss, measured.

    python experiments/robustness_bars/robustness_bars.py [--controller at-dea-robust]

Runs each bar of ``BARS`` (seed 0): the figure-eight under one UAV at 80 % / 70 % and both at
85 % rotor efficiency against absolute RMSE bounds, and the nominal and rotor-loss staircase
and the nominal figure-eight against nominal AT-DEA + 10 % per axis. Prints a markdown table
(RMSE and bound x / y / z in m, slack events, met). See README.md beside this file.
"""

from __future__ import annotations

import argparse
import dataclasses
from collections.abc import Sequence
from typing import Any

from slung_env.evaluation import evaluate
from slung_env.robustness import AXES, scenario_for
from slung_env.scenarios.scenario import scenario_from_dict


@dataclasses.dataclass(frozen=True)
class Bar:
    """One acceptance bar for the robust controller.

    Attributes:
        reference: ``staircase`` or ``figure8``.
        efficiency: (UAV 1, UAV 2) rotor efficiency in the simulator.
        rmse_max_m: RMSE bound on every axis (m); None: relative to ``relative_to``.
        relative_to: reference whose nominal AT-DEA RMSE, times 1.1, is the bound per axis.
        no_slack: the run must not slacken a cable.
    """

    reference: str
    efficiency: tuple[float, float]
    rmse_max_m: float | None = None
    relative_to: str | None = None
    no_slack: bool = False


#: The figure-eight under rotor loss against absolute bounds, and the nominal / rotor-loss
#: staircase and the nominal figure-eight within 10 % of nominal AT-DEA (the shipped
#: ``rotor-loss`` scenario is the staircase with UAV 1 at 85 %).
BARS: tuple[Bar, ...] = (
    Bar("figure8", (1.0, 0.8), 0.05, no_slack=True),
    Bar("figure8", (1.0, 0.7), 0.15),
    Bar("figure8", (0.85, 0.85), 0.03),
    Bar("figure8", (1.0, 1.0), relative_to="figure8"),
    Bar("staircase", (1.0, 1.0), relative_to="staircase"),
    Bar("staircase", (0.85, 1.0), relative_to="staircase"),
    Bar("staircase", (1.0, 0.8), relative_to="staircase"),
    Bar("staircase", (0.85, 0.85), relative_to="staircase"),
    Bar("staircase", (1.0, 0.7), relative_to="staircase"),
)


def check_bars(controller: str = "at-dea-robust", bars: Sequence[Bar] = BARS,
               ) -> list[dict[str, Any]]:
    """Run every bar (seed 0) and compare; AT-DEA's nominal runs give the relative bounds.

    Returns one dict per bar: reference, efficiency, rmse_m, bound_m (per axis), slack
    events, met.
    """
    nominal = {ref: evaluate("at-dea", scenario_for(ref, AXES[0], 1.0), seed=0)[0]["rmse_m"]
               for ref in sorted({b.relative_to for b in bars if b.relative_to})}
    out = []
    for bar in bars:
        data = {"description": f"{bar.reference}, rotor efficiency {bar.efficiency}",
                "reference": {"name": bar.reference},
                "disturbances": {"rotor_efficiency": list(bar.efficiency)}}
        s = evaluate(controller, scenario_from_dict(f"{bar.reference}-bar", data), seed=0)[0]
        bound = ({a: 1.1 * nominal[bar.relative_to][a] for a in "xyz"} if bar.relative_to
                 else {a: bar.rmse_max_m for a in "xyz"})
        met = all(s["rmse_m"][a] <= bound[a] for a in "xyz") and not (
            bar.no_slack and s["slack_events"]) and not s["terminated"]
        out.append({"reference": bar.reference, "efficiency": bar.efficiency,
                    "rmse_m": dict(s["rmse_m"]), "bound_m": bound,
                    "slack_events": int(s["slack_events"]), "met": bool(met)})
    return out


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--controller", default="at-dea-robust")
    args = ap.parse_args(argv)
    print(f"{args.controller}, seed 0:")
    print("| reference | rotor efficiency | RMSE x / y / z (m) | bound x / y / z (m) | slack "
          "| met |")
    print("|---|---|---|---|---|---|")
    for r in check_bars(args.controller):
        rm, bd = r["rmse_m"], r["bound_m"]
        print(f"| {r['reference']} | {r['efficiency'][0]:g}, {r['efficiency'][1]:g} | "
              f"{rm['x']:.4f} / {rm['y']:.4f} / {rm['z']:.4f} | "
              f"{bd['x']:.4f} / {bd['y']:.4f} / {bd['z']:.4f} | {r['slack_events']} | "
              f"{'yes' if r['met'] else '**no**'} |", flush=True)


if __name__ == "__main__":
    main()
