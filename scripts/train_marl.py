"""Train one shared per-vehicle PPO policy on the PettingZoo env (SuperSuit parameter sharing).

    python scripts/train_marl.py [--config configs/training/marl_hover.yaml]
        [--out runs/marl_hover] [--timesteps N] [--seed N] [--n-envs N] [--no-shield]
        [--resume runs/marl_hover/checkpoints/model_200000_steps.zip] [--no-progress]

Timesteps count agent-steps (2 per env step); outputs as scripts/train_ppo.py (agents/marl.py).
"""

from pathlib import Path

from agents.config import cli

ROOT = Path(__file__).resolve().parents[1]

if __name__ == "__main__":
    cli("marl", __doc__, ROOT / "configs/training/marl_hover.yaml", Path("runs/marl_hover"))
