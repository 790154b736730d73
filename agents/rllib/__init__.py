"""Distributed training on Ray RLlib (new API stack) and its exported policies.

- ``agents.rllib.config``: the ``configs/training/rllib_*.yaml`` dataclasses (the ``env``
  section is ``agents.config.EnvConfig``).
- ``agents.rllib.envs``: env creators run inside the env runners (native vector env for the
  single agent, ``ParallelPettingZooEnv`` for the shared per-vehicle policy).
- ``agents.rllib.algo``: the RLlib ``PPOConfig``.
- ``agents.rllib.train``: the loop (local Ray or ``--address``), checkpoints, resume,
  evaluation, TensorBoard.
- ``agents.rllib.export``: the actor and its observation filter in a small directory, run
  with numpy only (``scripts/evaluate.py --controller rllib:DIR``).
- ``agents.rllib.cli``: ``scripts/train_rllib.py``.

Only ``config`` and ``export`` are imported by evaluation; they need neither Ray nor torch.
Training needs ``pip install 'slung-env[rllib]'``. See docs/training.md (Ray RLlib) and
docs/scaling-out.md.
"""
