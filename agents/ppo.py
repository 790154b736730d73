"""Single-agent PPO (stable-baselines3) on ``SlungLoad-v0``, shielded by default.

This module only builds the envs: ``make_env`` gives one
``SafetyProjection(gymnasium.make("SlungLoad-v0", ...))`` (unless ``cfg.env.shield`` is
false) with a ``HardLimitMonitor`` after the shield, ``make_vec_env`` runs ``cfg.train.n_envs``
of them in a ``SubprocVecEnv`` or ``DummyVecEnv``. ``train`` hands that vec env to
``agents.training.run_training`` (model, VecNormalize, evaluation, checkpoints, files
written; see there).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from agents.common import SlimInfo, install_monitor
from agents.config import TrainingConfig
from agents.training import run_training

__all__ = ["make_env", "make_vec_env", "train"]


def make_env(cfg: TrainingConfig, seed: int) -> Callable[[], Any]:
    """A thunk building one (shielded, monitored) ``cfg.env.env_id`` env for ``cfg``."""
    def thunk() -> Any:
        import gymnasium

        import slung_env  # noqa: F401  (registers SlungLoad-v0)
        from slung_env.wrappers import SafetyProjection
        env = gymnasium.make(cfg.env.env_id, **cfg.env.env_kwargs())
        if cfg.env.shield:
            env = SafetyProjection(env, penalty_per_n=cfg.env.shield_penalty_per_n)
        install_monitor(env)
        env = SlimInfo(env)
        env.reset(seed=seed)
        env.action_space.seed(seed)
        return env
    return thunk


def make_vec_env(cfg: TrainingConfig, seed: int | None = None) -> Any:
    """``n_envs`` envs in a Subproc/DummyVecEnv (env k seeded ``seed + k``), with a Monitor."""
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecMonitor
    seed = cfg.train.seed if seed is None else seed
    fns = [make_env(cfg, seed + k) for k in range(cfg.train.n_envs)]
    if cfg.train.vec_env == "subproc" and cfg.train.n_envs > 1:
        venv = SubprocVecEnv(fns, start_method="fork")
    else:
        venv = DummyVecEnv(fns)
    venv.seed(seed)
    return VecMonitor(venv)


def train(cfg: TrainingConfig, out_dir: str | Path, resume: str | Path | None = None,
          progress_bar: bool = True, tb: bool = True) -> dict[str, Any]:
    """Train single-agent PPO per ``cfg`` into ``out_dir`` (files: ``agents.training``).

    Returns:
        The summary also written to ``out_dir/model_summary.json``: timesteps, training
        wall time (s, evaluations excluded), final closed-loop eval, hard-limit counts and
        the learning curve.
    """
    if cfg.algo != "ppo":
        raise ValueError(f"agents.ppo.train needs algo 'ppo'; got {cfg.algo!r} "
                         "(use agents.marl.train)")
    return run_training(cfg, out_dir, make_vec_env(cfg), "ppo", 1, resume, progress_bar, tb)
