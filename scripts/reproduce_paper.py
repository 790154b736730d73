"""Reproduce the paper's Tables 2-3 and Figures 4-9 in our simulator.

    python scripts/reproduce_paper.py [--out results/paper] [--seed 0] [--no-plots]

The same command as the installed ``slung-reproduce`` (``slung_env.reproduce.main``).
"""

from slung_env.reproduce import main

if __name__ == "__main__":
    main()
