"""Train one shared per-vehicle PPO policy on the PettingZoo env (SuperSuit parameter sharing).

    python scripts/train_marl.py [--config configs/training/marl_hover.yaml]
        [--out runs/marl_hover] [--timesteps N] [--seed N] [--n-envs N] [--no-shield]
        [--resume runs/marl_hover/checkpoints/model_200000_steps.zip] [--no-progress]

The same command as the installed ``slung-train-marl`` (``agents.cli.train_marl_main``).
"""

from agents.cli import train_marl_main

if __name__ == "__main__":
    train_marl_main()
