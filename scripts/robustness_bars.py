"""Issue 13's acceptance bars for the robust reference controller, measured.

    python scripts/robustness_bars.py [--controller at-dea-robust]

Runs each bar of ``slung_env.robustness.BARS`` (seed 0): the figure-eight under one UAV at
80 % / 70 % and both at 85 % rotor efficiency against absolute RMSE bounds, and the
nominal and rotor-loss staircase and nominal figure-eight against nominal AT-DEA + 10 %
per axis. Prints a markdown table (RMSE and bound x / y / z in m, slack events, met).
"""

from __future__ import annotations

import argparse

from slung_env.robustness import check_bars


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
