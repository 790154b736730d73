"""Training and evaluation of learned policies on slung-env (SB3 PPO, shared-parameter MARL).

- ``agents.config``: the training YAML as typed, validated dataclasses.
- ``agents.common``: the hard-limit monitor, info slimming, artefact file names.
- ``agents.training``: the loop, callbacks and artefact saving shared by both algorithms.
- ``agents.ppo``: single-agent PPO envs on ``SlungLoad-v0`` (shielded by default).
- ``agents.marl``: one shared per-vehicle PPO policy on the PettingZoo env (SuperSuit).
- ``agents.policies``: saved policies as ``Controller``s (``make_policy_controller``).
- ``agents.spaces``: the observation / action spaces a saved policy must have.
- ``agents.comparison``: policies x scenarios table with the design §10 metrics.
- ``agents.cli``: the command lines (``slung-evaluate``, ``slung-train-ppo``,
  ``slung-train-marl``).

Guide: docs/training.md. Training needs the ``train`` extra (stable-baselines3,
supersuit, tensorboard, tqdm, rich); evaluating registered controllers does not.
"""
