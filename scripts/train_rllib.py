"""Train slung-env policies on Ray RLlib (needs the ``rllib`` extra).

    python scripts/train_rllib.py [--config configs/training/rllib_marl_hover.yaml]
        [--out runs/rllib_marl_hover] [--address auto] [--resume OUT/checkpoints/step_N]

The same command as the installed ``slung-train-rllib``; ``--help`` lists everything
(``agents.rllib.cli.train_rllib_main``, which imports Ray only once it trains).
"""

from agents.rllib.cli import train_rllib_main

if __name__ == "__main__":
    train_rllib_main()
