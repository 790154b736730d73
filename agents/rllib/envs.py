"""The env creators RLlib's env runners call (every env is built inside its runner process).

- Single agent (``rllib-ppo``): RLlib's ``SingleAgentEnvRunner`` with
  ``gym_env_vectorize_mode="vector_entry_point"`` calls the creator with
  ``num_envs`` in its context; the creator returns the native vector env
  (``gymnasium.make_vec("SlungLoad-v0", vectorization_mode="vector_entry_point")``,
  ``slung_env.vector``), shielded by ``VectorSafetyProjection``, one batch thread per runner.
- Multi-agent (``rllib-marl``): RLlib's ``ParallelPettingZooEnv`` around the shielded
  PettingZoo env of ``agents.marl.make_parallel_env`` (the SB3 MARL trainer's env).

Both multiply the reward by ``ppo.reward_scale`` and keep only the training-relevant info
entries (``agents.common.slim_info``): RLlib stores every step's info in its episodes.
MuJoCo models, solvers and numba kernels never cross process boundaries: each runner builds
(and numba-caches) its own.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium.vector import VectorWrapper

import slung_env  # noqa: F401  (registers SlungLoad-v0)
from agents.common import BatchHardLimitMonitor, make_env
from agents.config import TrainingConfig
from agents.rllib.config import (
    SHARED_POLICY,  # re-exported: the env creators and the algorithm config share it
    RLlibConfig,
    parse_rllib_config,
    rllib_config_to_dict,
)
from slung_env.vector import VectorSafetyProjection

__all__ = ["SINGLE_AGENT_ENV", "MULTI_AGENT_ENV", "SHARED_POLICY", "register_envs",
           "make_single_agent_env", "make_multi_agent_env", "env_context"]

#: Names under which the creators are registered with Ray Tune's registry.
SINGLE_AGENT_ENV = "slung-env-rllib-single"
MULTI_AGENT_ENV = "slung-env-rllib-marl"


def env_context(cfg: RLlibConfig) -> dict[str, Any]:
    """The ``env_config`` RLlib hands to the creators (plain data: it is pickled)."""
    return {"slung_config": rllib_config_to_dict(cfg)}


def _config_of(ctx: Any) -> RLlibConfig:
    return parse_rllib_config(ctx["slung_config"])


def make_single_agent_env(ctx: Any) -> Any:
    """The native vector env (``ctx["num_envs"]`` sub-envs) or, without ``num_envs``, one
    ``SlungLoad-v0`` env; shielded and hard-limit monitored as in ``agents.common``."""
    cfg = _config_of(ctx)
    scale = cfg.ppo.reward_scale
    if "num_envs" not in ctx:
        env = make_env(TrainingConfig(algo="ppo", env=cfg.env), cfg.train.seed)()
        return gymnasium.wrappers.TransformReward(env, lambda r: scale * r)
    venv: Any = gymnasium.make_vec(cfg.env.env_id, num_envs=int(ctx["num_envs"]),
                                   vectorization_mode="vector_entry_point", num_threads=1,
                                   **cfg.env.env_kwargs())
    if cfg.env.shield:
        venv = VectorSafetyProjection(venv, cfg.env.projection_config(),
                                      penalty_per_n=cfg.env.shield_penalty_per_n)
    base = venv.unwrapped
    base.add_batch_command_hook(BatchHardLimitMonitor(base))
    return _VectorSlimScaled(venv, scale)


class _VectorSlimScaled(VectorWrapper):
    """Scales the reward and keeps the vector info's training-relevant keys (and masks)."""

    _KEEP = ("termination_code", "position_error_m")

    def __init__(self, env: Any, scale: float) -> None:
        super().__init__(env)
        self._scale = float(scale)

    def step(self, actions: Any) -> tuple:
        obs, rew, term, trunc, info = self.env.step(actions)
        slim = {k: v for k, v in info.items()
                if k in self._KEEP or (k.startswith("_") and k[1:] in self._KEEP)}
        return obs, self._scale * np.asarray(rew), term, trunc, slim

    def reset(self, **kwargs: Any) -> tuple:
        obs, _ = self.env.reset(**kwargs)
        return obs, {}


def make_multi_agent_env(ctx: Any) -> Any:
    """``ParallelPettingZooEnv`` of the shielded, monitored PettingZoo env (both UAVs)."""
    from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv

    from agents.marl import make_parallel_env
    cfg = _config_of(ctx)
    scale = cfg.ppo.reward_scale

    class ScaledParallelPettingZooEnv(ParallelPettingZooEnv):
        def step(self, action_dict: dict) -> tuple:
            obs, rew, term, trunc, info = super().step(action_dict)
            return obs, {a: scale * r for a, r in rew.items()}, term, trunc, info

    return ScaledParallelPettingZooEnv(make_parallel_env(TrainingConfig(algo="marl",
                                                                        env=cfg.env)))


def register_envs() -> None:
    """Register both creators with Ray's registry (in the driver; Ray ships them to the
    runners)."""
    from ray.tune.registry import register_env
    register_env(SINGLE_AGENT_ENV, make_single_agent_env)
    register_env(MULTI_AGENT_ENV, make_multi_agent_env)
