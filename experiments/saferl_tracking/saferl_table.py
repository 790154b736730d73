"""The tracking safe-RL comparison's tables and plot from its nine runs and their evaluations.

    python experiments/saferl_tracking/saferl_table.py [--runs runs] \
        [--out experiments/saferl_tracking/results]

Reads ``RUNS/saferl_track_ARM_sSEED`` (``run.sh``'s training outputs) for every arm and
seed, and ``experiments/saferl_tracking/results/eval/`` (its evaluations); writes the arm
table (``arms.md``), the run table (``table.md``), ``curves.png`` and per-run summaries and
csv files (``agents.saferl_report``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from agents.saferl_report import build

ARMS = ("shield", "noshield", "lagrangian")
SEEDS = (0, 100, 200)
HERE = Path(__file__).resolve().parent


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=Path, default=Path("runs"))
    ap.add_argument("--out", type=Path, default=HERE / "results")
    args = ap.parse_args(argv)
    labels = {arm: [f"{arm}_s{seed}" for seed in SEEDS] for arm in ARMS}
    dirs = {lab: args.runs / f"saferl_track_{lab}" for labs in labels.values() for lab in labs}
    print(build(dirs, args.out / "eval", args.out, scenarios=("staircase", "figure8"),
                arms=labels))


if __name__ == "__main__":
    main()
