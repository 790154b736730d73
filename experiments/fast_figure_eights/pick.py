"""The pick across runs (README.md: the pick rule) from their checkpoint validations.

    python experiments/fast_figure_eights/pick.py \
        experiments/fast_figure_eights/results/fresh_a_validation.json \
        experiments/fast_figure_eights/results/fast_b_validation.json [--json OUT]

Each file is a ``validate_checkpoints.py --from-level 1.0 --calm 4 --fast-eights 12
--json`` output; the candidates are all their points, in the order given (a file's
checkpoints by step, then its ``--also`` policies), and the first of the best wins a tie,
so list the preferred run first. Prints the ten best with their success counts.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "thrust_gain_compensation"))
from validate_checkpoints import pick_score  # noqa: E402

#: Flights per candidate: validation, calm and fast figure-eight draws.
DRAWS = {"validation": 8, "calm": 4, "fast_eight": 12}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("validations", type=Path, nargs="+")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    candidates = []
    for path in args.validations:
        for point in json.loads(path.read_text())["points"]:
            candidates.append({"run": path.stem.removesuffix("_validation"), **point})

    def score(p: dict) -> tuple[float, float]:
        return pick_score(p, DRAWS["validation"], DRAWS["calm"], DRAWS["fast_eight"])

    ranked = sorted(candidates, key=score, reverse=True)  # stable: ties keep the file order
    total = sum(DRAWS.values())
    for p in ranked[:10]:
        rate, neg_rmse = score(p)
        print(f"{p['run']:>12} {p.get('checkpoint', p.get('policy')):>28}  "
              f"{round(rate * total)}/{total} successes, validation RMSE {-neg_rmse:.4f} m")
    print("pick", json.dumps(ranked[0]))
    if args.json is not None:
        args.json.write_text(json.dumps({"draws": DRAWS, "pick": ranked[0]}, indent=1) + "\n")


if __name__ == "__main__":
    main()
