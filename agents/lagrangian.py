"""Lagrangian penalty on ``info["cost"]`` (safe-RL baseline without the shield).

PPO maximises ``E[sum r] - lambda E[sum c]`` while ``lambda >= 0`` follows dual ascent on
the constraint ``E[c] <= cost_limit`` (per step):

    lambda <- max(0, lambda + lr_lambda (mean cost of the last rollout - cost_limit))

``LagrangianPenalty`` is a ``VecEnvWrapper`` that subtracts ``lambda * cost`` from every
reward (below ``VecNormalize``, so the penalty is in the env's reward units);
``DualAscent`` is the SB3 callback that updates ``lambda`` after every rollout and logs it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecEnvWrapper

__all__ = ["LagrangianPenalty", "DualAscent", "find_penalty"]


class LagrangianPenalty(VecEnvWrapper):
    """Rewards minus ``multiplier * info["cost"]``; accumulates the costs of the rollout.

    Args:
        venv: the vec env (its infos carry ``cost`` >= 0).
        multiplier: initial lambda (>= 0).
    """

    def __init__(self, venv: Any, multiplier: float = 0.0) -> None:
        super().__init__(venv)
        if not (np.isfinite(multiplier) and multiplier >= 0):
            raise ValueError(f"multiplier must be a finite number >= 0; got {multiplier!r}")
        self.multiplier = float(multiplier)
        self.cost_sum = 0.0
        self.cost_steps = 0

    def reset(self) -> Any:
        return self.venv.reset()

    def step_wait(self) -> Any:
        obs, rewards, dones, infos = self.venv.step_wait()
        costs = np.array([float(info.get("cost", 0.0)) for info in infos])
        self.cost_sum += float(costs.sum())
        self.cost_steps += costs.size
        return obs, rewards - self.multiplier * costs, dones, infos

    def pop_mean_cost(self) -> float:
        """Mean cost per step since the last call (0 if no step), and restart the sum."""
        mean = self.cost_sum / self.cost_steps if self.cost_steps else 0.0
        self.cost_sum, self.cost_steps = 0.0, 0
        return mean


def find_penalty(venv: Any) -> LagrangianPenalty:
    """The ``LagrangianPenalty`` inside a stack of vec-env wrappers."""
    v = venv
    while v is not None:
        if isinstance(v, LagrangianPenalty):
            return v
        v = getattr(v, "venv", None)
    raise ValueError("no LagrangianPenalty in the vec env stack")


class DualAscent(BaseCallback):
    """After each rollout: ``lambda <- max(0, lambda + lr (mean cost - cost_limit))``.

    Args:
        cost_limit: allowed mean cost per step (>= 0).
        lr: dual step size (lambda per unit of cost excess).
    """

    def __init__(self, cost_limit: float = 0.0, lr: float = 0.05) -> None:
        super().__init__()
        if cost_limit < 0 or lr <= 0:
            raise ValueError(f"cost_limit must be >= 0 and lr > 0; got {cost_limit}, {lr}")
        self.cost_limit = float(cost_limit)
        self.lr = float(lr)
        self.history: list[tuple[int, float, float]] = []

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        pen = find_penalty(self.model.get_env())
        mean = pen.pop_mean_cost()
        pen.multiplier = max(0.0, pen.multiplier + self.lr * (mean - self.cost_limit))
        self.history.append((int(self.num_timesteps), mean, pen.multiplier))
        self.logger.record("lagrangian/lambda", pen.multiplier)
        self.logger.record("lagrangian/mean_cost", mean)
