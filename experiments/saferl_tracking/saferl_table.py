"""The tracking safe-RL comparison's tables and plot from its nine runs and their evaluations.

    python experiments/saferl_tracking/saferl_table.py [--runs runs] \
        [--out experiments/saferl_tracking/results]

Reads ``RUNS/saferl_track_ARM_sSEED`` (``run.sh``'s training outputs) for every arm and
seed, and ``experiments/saferl_tracking/results/eval/`` (its evaluations); writes the arm
table (``arms.md``), the run table (``table.md``), ``curves.png`` and per-run summaries and
csv files (``agents.saferl_report``). A run missing from ``RUNS`` is read from its committed
summary (``results/ARM_sSEED_summary.json``, what ``agents.saferl_report.load_run`` read of
it), so one arm can be rerun without the others.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import yaml

from agents.saferl_report import build

ARMS = ("shield", "band_free", "noshield", "lagrangian")
SEEDS = (0, 100, 200)
HERE = Path(__file__).resolve().parent


def run_dir_from_summary(summary: Path, into: Path) -> Path:
    """A run directory rebuilt from ``summary`` (a ``results/LABEL_summary.json``):
    ``model_summary.json``, and ``lagrangian.json`` / ``config.yaml`` when it had them."""
    run = json.loads(summary.read_text())
    into.mkdir(parents=True)
    lagrangian, config = run.pop("lagrangian", None), run.pop("config", None)
    (into / "model_summary.json").write_text(json.dumps(run))
    if lagrangian is not None:
        (into / "lagrangian.json").write_text(json.dumps(lagrangian))
    if config is not None:
        (into / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    return into


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=Path, default=Path("runs"))
    ap.add_argument("--out", type=Path, default=HERE / "results")
    args = ap.parse_args(argv)
    labels = {arm: [f"{arm}_s{seed}" for seed in SEEDS] for arm in ARMS}
    dirs = {lab: args.runs / f"saferl_track_{lab}" for labs in labels.values() for lab in labs}
    with tempfile.TemporaryDirectory() as tmp:
        for lab, d in dirs.items():
            if not (d / "model_summary.json").is_file():
                dirs[lab] = run_dir_from_summary(args.out / f"{lab}_summary.json",
                                                 Path(tmp) / f"saferl_track_{lab}")
        print(build(dirs, args.out / "eval", args.out, scenarios=("staircase", "figure8"),
                    arms=labels))


if __name__ == "__main__":
    main()
