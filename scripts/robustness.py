"""Robustness sweep: RMSE against the size of one disturbance at a time.

    python scripts/robustness.py [--controllers pd dea at-dea at-dea-robust [ppo:PATH ...]]
        [--references staircase figure8] [--axes NAME ...] [--out results/robustness]
        [--no-plot]

The same command as the installed ``slung-robustness``; ``--help`` lists everything
(``agents.robustness_cli.main``).
"""

from agents.robustness_cli import main

if __name__ == "__main__":
    main()
