"""Evaluate a controller on a scenario, or compare several over scenarios (design §10 metrics).

    python scripts/evaluate.py --controller NAME --scenario NAME [--seed N] [--json OUT]
        [--plots DIR] [--video OUT.mp4]
    python scripts/evaluate.py --compare [LABEL=]SPEC ... [--scenarios ...] [--seeds ...]
        [--out DIR] [--no-plots] [--videos]

The same command as the installed ``slung-evaluate``; ``--help`` lists everything
(``agents.cli.evaluate_main``).
"""

from agents.cli import evaluate_main

if __name__ == "__main__":
    evaluate_main(command_name="python scripts/evaluate.py")
