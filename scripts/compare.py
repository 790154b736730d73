"""Compare controllers and learned policies over scenarios (one table + plots).

    python scripts/compare.py --policies at-dea dea pd \
        ppo=ppo:agents/pretrained/ppo_shielded_hover.zip \
        [--scenarios hover staircase ...] [--seeds 0 1] [--out results/comparison] [--no-plots]

Entries: registered controller names or policy specs (ppo:PATH, ppo+shield:PATH,
ppo-shield:PATH, marl:PATH), optionally labelled LABEL=SPEC. Scenarios default to all of
configs/scenarios. Writes OUT/comparison.{md,csv,json} and OUT/plots/ (see agents/comparison.py).
"""

from __future__ import annotations

import argparse
import shlex
import sys
import time
from pathlib import Path

from agents.comparison import parse_entry, run_comparison
from slung_env.scenarios.scenario import scenario_names


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--policies", nargs="+", required=True)
    ap.add_argument("--scenarios", nargs="+", default=None, help=", ".join(scenario_names()))
    ap.add_argument("--seeds", nargs="+", type=int, default=[0])
    ap.add_argument("--out", type=Path, default=Path("results/comparison"))
    ap.add_argument("--no-plots", action="store_true")
    args = ap.parse_args()
    scenarios = args.scenarios or list(scenario_names())
    unknown = sorted(set(scenarios) - set(scenario_names()))
    if unknown:
        ap.error(f"unknown scenario(s) {unknown}; available: {', '.join(scenario_names())}")
    t0 = time.perf_counter()
    entries = [parse_entry(p) for p in args.policies]
    command = "python scripts/compare.py " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    run_comparison(entries, scenarios, args.seeds, args.out, plots=not args.no_plots,
                   command=command)
    print(f"wrote {args.out}/comparison.{{md,csv,json}} in {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
