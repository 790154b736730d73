"""The safe-RL comparison's table and plot from three training runs and their evaluations.

    python experiments/saferl_hover/saferl_table.py --run shield=runs/saferl_shield \
        --run noshield=runs/saferl_noshield --run lagrangian=runs/saferl_lagrangian \
        [--evals experiments/saferl_hover/results/eval] [--out experiments/saferl_hover/results]

Each ``--run LABEL=DIR`` is an ``agents.ppo.train`` output directory; ``--evals`` holds
``slung-evaluate --json`` outputs named ``LABEL_SCENARIO_sSEED.json``. The files written
are listed in ``agents.saferl_report``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from agents.saferl_report import build


def _label_dir(text: str) -> tuple[str, Path]:
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"--run takes LABEL=DIR; got {text!r}")
    label, d = text.split("=", 1)
    return label, Path(d)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--run", type=_label_dir, action="append", required=True,
                    metavar="LABEL=DIR", help="a training output directory (repeat)")
    ap.add_argument("--evals", type=Path, default=Path("experiments/saferl_hover/results/eval"))
    ap.add_argument("--out", type=Path, default=Path("experiments/saferl_hover/results"))
    args = ap.parse_args(argv)
    print(build(dict(args.run), args.evals, args.out))


if __name__ == "__main__":
    main()
