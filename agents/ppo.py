"""Single-agent PPO (stable-baselines3) on ``SlungLoad-v0`` or ``-v1``, shielded by default.

The envs come from ``agents.common`` (re-exported here; the BC warm start of
``agents.imitation`` builds the same ones): ``make_env`` gives one
``SafetyProjection(gymnasium.make(cfg.env.env_id, ...))`` (unless ``cfg.env.shield`` is
false) with a ``HardLimitMonitor`` after the shield, ``make_vec_env`` runs ``cfg.train.n_envs``
of them in a ``SubprocVecEnv`` or ``DummyVecEnv`` (or, ``vec_env: native``, as one
``slung_env.vector`` env). ``train`` hands that vec env to
``agents.training.run_training`` (model, VecNormalize, evaluation, checkpoints, files
written; see there). With a ``lagrangian`` section the vec env is wrapped in
``agents.lagrangian.LagrangianPenalty`` (reward ``r - lambda * info["cost"]``) and the
``DualAscent`` callback updates lambda after every rollout (``out_dir/lagrangian.json``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from agents.asymmetric import PrivilegedCritic
from agents.common import make_env, make_vec_env  # re-exported: the single-agent envs
from agents.config import TrainingConfig
from agents.curriculum import Curriculum, resumed_curriculum, set_level
from agents.lagrangian import DualAscent, LagrangianPenalty, resumed_multiplier
from agents.training import run_training

__all__ = ["make_env", "make_vec_env", "train"]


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
    venv, extra = make_vec_env(cfg), []
    if cfg.ppo.privileged_critic:  # below VecNormalize: the critic's inputs are normalised too
        venv = PrivilegedCritic(venv)
    if cfg.curriculum is not None:
        level, history = resumed_curriculum(Path(out_dir)) if resume else (None, [])
        curriculum = Curriculum(cfg.curriculum, level, Path(out_dir), history)
        set_level(venv, curriculum.level)  # before the first reset: its episodes too
        extra.append(curriculum)
    if cfg.lagrangian is not None:
        # Below VecNormalize (run_training adds it): the penalty is in the env's reward units.
        lag = cfg.lagrangian
        multiplier = lag.initial_multiplier if resume is None else resumed_multiplier(
            Path(out_dir), lag.initial_multiplier)
        venv = LagrangianPenalty(venv, multiplier)
        extra.append(DualAscent(lag.cost_limit, lag.lr_lambda, out_dir=Path(out_dir)))
    return run_training(cfg, out_dir, venv, "ppo", 1, resume, progress_bar, tb,
                        extra_callbacks=extra)
