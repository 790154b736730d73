"""Train slung-env policies on Ray RLlib; ``--help`` lists everything (``agents.rllib.cli``).

    python scripts/train_rllib.py [--config configs/training/rllib_marl_hover.yaml]
        [--out runs/rllib_marl_hover] [--address auto] [--resume OUT/checkpoints/step_N]
"""

from agents.rllib.cli import train_rllib_main

if __name__ == "__main__":
    train_rllib_main()
