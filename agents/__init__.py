"""Training and evaluation of learned policies on slung-env (SB3 PPO, shared-parameter MARL).

- ``agents.config``: the training YAML as typed, validated dataclasses.
- ``agents.ppo``: single-agent PPO on ``SlungLoad-v0`` (shielded by default).
- ``agents.marl``: one shared per-vehicle PPO policy on the PettingZoo env (SuperSuit).
- ``agents.policies``: saved policies as ``Controller``s (``make_policy_controller``).
- ``agents.comparison``: policies x scenarios table with the SPEC 10 metrics.

Needs the ``train`` extra (stable-baselines3, supersuit, tensorboard, tqdm, rich).
"""
