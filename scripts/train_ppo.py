"""Train shielded single-agent PPO on SlungLoad-v0.

    python scripts/train_ppo.py [--config configs/training/ppo_shielded_hover.yaml]
        [--out runs/ppo_hover] [--timesteps N] [--seed N] [--n-envs N] [--vec-env dummy]
        [--no-shield] [--resume runs/ppo_hover/checkpoints/model_250000_steps.zip]
        [--no-progress]

Writes the model (model.zip + model.yaml + model_obs_norm.npz + model_vecnormalize.pkl),
best_model.zip, checkpoints/, TensorBoard logs (tb/; `tensorboard --logdir OUT/tb`), the
closed-loop learning curve (curve.json) and the hard-limit counts (model_summary.json) to
--out; see agents/ppo.py. --resume continues the same run (same --out) from a checkpoint.
"""

from pathlib import Path

from agents.config import cli

ROOT = Path(__file__).resolve().parents[1]

if __name__ == "__main__":
    cli("ppo", __doc__, ROOT / "configs/training/ppo_shielded_hover.yaml", Path("runs/ppo_hover"))
