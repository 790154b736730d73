"""Per-vehicle PPO on the PettingZoo env: one policy shared by ``uav_0`` and ``uav_1``.

The parallel env gives both agents identical, mirrored observation and action spaces
(``slung_env.envs.multi_agent``), so parameter sharing is exact for the symmetric task:
SuperSuit turns the ``ParallelEnv`` into a vector env with one slot per agent
(``pettingzoo_env_to_vec_env_v1``) and stacks ``n_envs`` copies
(``concat_vec_envs_v1``), which SB3 PPO trains as a single-agent vec env of
``2 * n_envs`` slots, with time-limit ends flagged as truncations (SuperSuit's SB3 wrapper
omits the flag, which PPO needs to bootstrap them; see docs/training-notes.md). Each copy is
shielded (``SafetyProjection`` on the parallel env: the projection is joint over both
vehicles) and monitored (``HardLimitMonitor``).

Everything else (VecNormalize, closed-loop evaluation with ``PolicyController(kind="marl")``,
checkpoints, resume, summary files) is ``agents.training.run_training``, as for single-agent
PPO. ``total_timesteps`` counts agent-steps (two per env step), as SB3 sees them.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

import numpy as np
import supersuit as ss
from pettingzoo.utils.wrappers import BaseParallelWrapper
from stable_baselines3.common.vec_env import VecMonitor
from supersuit.vector import ConcatVecEnv, ProcConcatVec
from supersuit.vector.constructors import call_wrap
from supersuit.vector.sb3_vector_wrapper import SB3VecEnvWrapper

from agents.common import install_monitor, slim_info
from agents.config import TrainingConfig
from agents.training import run_training
from slung_env.distribution import check_training_seeds
from slung_env.envs.multi_agent import parallel_env
from slung_env.envs.tracking_multi_agent import tracking_parallel_env
from slung_env.wrappers import SafetyProjection

__all__ = ["make_parallel_env", "make_vec_env", "train", "SlimParallelInfo"]


class SlimParallelInfo(BaseParallelWrapper):
    """Keep only the training-relevant info entries (``agents.common.slim_info``)."""

    def step(self, actions: Any) -> tuple:
        obs, rew, term, trunc, infos = self.env.step(actions)
        slim = {}
        for agent, info in infos.items():
            slim[agent] = slim_info(info)
        return obs, rew, term, trunc, slim


def make_parallel_env(cfg: TrainingConfig) -> Any:
    """One shielded, monitored PettingZoo env for ``cfg``."""
    make = tracking_parallel_env if cfg.env.env_id == "SlungLoad-v1" else parallel_env
    env = make(**cfg.env.env_kwargs())
    if cfg.env.shield:
        env = SafetyProjection(env, cfg.env.projection_config(),
                               penalty_per_n=cfg.env.shield_penalty_per_n)
    install_monitor(env)
    return SlimParallelInfo(env)


def _markov_env(cfg: TrainingConfig) -> Any:
    """One env as a SuperSuit vector env of its two agents (built where it is called)."""
    return ss.pettingzoo_env_to_vec_env_v1(make_parallel_env(cfg))


def make_vec_env(cfg: TrainingConfig, seed: int | None = None) -> Any:
    """``cfg.train.n_envs`` copies x 2 agents as one SB3 vec env.

    ``train.vec_env``: ``"subproc"`` runs each copy in its own process (SuperSuit's
    ``ProcConcatVec``; each process builds its env from ``cfg``), ``"dummy"`` all in this
    process (``ConcatVecEnv``). Copy k is seeded with seed + k either way, so both give the
    same transitions.
    """
    seed = cfg.train.seed if seed is None else seed
    check_training_seeds(seed, cfg.train.n_envs, "train.seed")
    fns = [functools.partial(_markov_env, cfg) for _ in range(cfg.train.n_envs)]
    if cfg.train.vec_env == "subproc" and cfg.train.n_envs > 1:
        example = fns[0]()
        spaces = example.observation_space, example.action_space
        metadata, slots = example.metadata, example.num_envs * len(fns)
        example.close()
        # One process per copy (one ConcatVecEnv of one env each): process k reset with
        # seed + k seeds its env exactly as the in-process ConcatVecEnv seeds copy k.
        inner = ProcConcatVec([call_wrap(ConcatVecEnv, [fn]) for fn in fns], *spaces, slots,
                              metadata)
    else:
        inner = ConcatVecEnv(fns)
    venv = _with_sb3_contract(SB3VecEnvWrapper)(inner)
    venv.seed(seed)
    return VecMonitor(venv)


def _with_sb3_contract(base: type) -> type:
    """SuperSuit's SB3 wrapper made to follow SB3's VecEnv contract in two places.

    - ``seed()`` seeds the next reset (copy k: seed + k), as SB3's own vec envs do.
    - A time-limit end is reported as ``info["TimeLimit.truncated"]``: SuperSuit folds
      truncation into ``done`` without it, so PPO would treat every 5 s time limit as a
      terminal state (value 0) instead of bootstrapping from ``terminal_observation``,
      which biases the critic toward an end of episode it cannot observe (known upstream:
      Farama-Foundation/PettingZoo#1126).
    """
    class SB3ContractVecEnv(base):
        _next_seed: int | None = None

        def seed(self, seed: int | None = None) -> list:
            self._next_seed = seed
            return [None] * self.num_envs

        def reset(self, seed: int | None = None, options: Any = None) -> Any:
            seed = self._next_seed if seed is None else seed
            self._next_seed = None
            observations, self.reset_infos = self.venv.reset(seed=seed, options=options)
            return observations

        def step_wait(self) -> tuple:
            observations, rewards, terminations, truncations, infos = self.venv.step_wait()
            dones = np.logical_or(terminations, truncations)
            for info, term, trunc in zip(infos, terminations, truncations, strict=True):
                if trunc and not term:
                    info["TimeLimit.truncated"] = True
            return observations, rewards, dones, infos
    return SB3ContractVecEnv


def train(cfg: TrainingConfig, out_dir: str | Path, resume: str | Path | None = None,
          progress_bar: bool = True, tb: bool = True) -> dict[str, Any]:
    """Train the shared per-vehicle policy per ``cfg`` (algo ``"marl"``) into ``out_dir``."""
    if cfg.algo != "marl":
        raise ValueError(f"agents.marl.train needs algo 'marl'; got {cfg.algo!r} "
                         "(use agents.ppo.train)")
    return run_training(cfg, out_dir, make_vec_env(cfg), "marl", 2, resume, progress_bar, tb)
