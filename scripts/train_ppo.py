"""Train shielded single-agent PPO on SlungLoad-v0.

    python scripts/train_ppo.py [--config configs/training/ppo_shielded_hover.yaml]
        [--out runs/ppo_hover] [--timesteps N] [--seed N] [--n-envs N] [--vec-env dummy]
        [--no-shield] [--resume runs/ppo_hover/checkpoints/model_250000_steps.zip]
        [--no-progress]

The same command as the installed ``slung-train-ppo`` (``agents.cli.train_ppo_main``).
"""

from agents.cli import train_ppo_main

if __name__ == "__main__":
    train_ppo_main()
