"""Lagrangian penalty on ``info["cost"]`` (safe-RL baseline without the shield).

PPO maximises ``E[sum r] - lambda E[sum c]`` while ``lambda >= 0`` follows dual ascent on
the constraint ``E[c] <= cost_limit`` (per step):

    lambda <- max(0, lambda + lr_lambda (mean cost of the last rollout - cost_limit))

``LagrangianPenalty`` is a ``VecEnvWrapper`` that subtracts ``lambda * cost`` from every
reward (below ``VecNormalize``, so the penalty is in the env's reward units);
``DualAscent`` is the SB3 callback that updates ``lambda`` after every rollout and logs it
(TensorBoard ``lagrangian/*`` and ``lagrangian.json``). Training configs switch both on with
a ``lagrangian:`` section (``agents.config.LagrangianConfig``, wired in ``agents.ppo``).

``info["cost"]`` (``slung_env.envs.costs``) is the weighted sum of the violations of the
*true* state and the applied command: tension outside [T_min, T_max] (the soft margin, not
only T < 0), tilt, thrust, UAV clearance and the cable-angle band.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecEnvWrapper

__all__ = ["LagrangianPenalty", "DualAscent", "find_penalty", "dual_update",
           "resumed_multiplier", "HISTORY_FILE"]

#: The multiplier's curve, written into the run directory by ``DualAscent``.
HISTORY_FILE = "lagrangian.json"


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
        cost_limit: allowed mean cost per step (finite, >= 0).
        lr: dual step size (finite, > 0; lambda per unit of cost excess).
        out_dir: if given, ``out_dir/lagrangian.json`` gets the history after every update.

    Attributes:
        history: one ``(timesteps, mean cost per step of the rollout, lambda after the
            update)`` per rollout.
    """

    def __init__(self, cost_limit: float = 0.0, lr: float = 0.05,
                 out_dir: Path | None = None) -> None:
        super().__init__()
        if not (np.isfinite(cost_limit) and cost_limit >= 0):
            raise ValueError(f"cost_limit must be a finite number >= 0; got {cost_limit!r}")
        if not (np.isfinite(lr) and lr > 0):
            raise ValueError(f"lr (lr_lambda) must be a finite number > 0; got {lr!r}")
        self.cost_limit = float(cost_limit)
        self.lr = float(lr)
        self.out_dir = out_dir
        self.history: list[tuple[int, float, float]] = []
        if out_dir is not None and (out_dir / HISTORY_FILE).is_file():  # resumed run
            old = json.loads((out_dir / HISTORY_FILE).read_text())["history"]
            self.history = [(int(t), float(c), float(m)) for t, c, m in old]

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        pen = find_penalty(self.model.get_env())
        mean = pen.pop_mean_cost()
        pen.multiplier = dual_update(pen.multiplier, mean, self.cost_limit, self.lr)
        self.history.append((int(self.num_timesteps), mean, pen.multiplier))
        self.logger.record("lagrangian/lambda", pen.multiplier)
        self.logger.record("lagrangian/mean_cost", mean)
        if self.out_dir is not None:
            self.out_dir.mkdir(parents=True, exist_ok=True)
            (self.out_dir / HISTORY_FILE).write_text(json.dumps(
                {"cost_limit": self.cost_limit, "lr_lambda": self.lr,
                 "columns": ["timesteps", "mean_cost", "multiplier"],
                 "history": self.history}, indent=0))


def dual_update(multiplier: float, mean_cost: float, cost_limit: float, lr: float) -> float:
    """Projected dual ascent step: ``max(0, multiplier + lr (mean_cost - cost_limit))``."""
    return max(0.0, multiplier + lr * (mean_cost - cost_limit))


def resumed_multiplier(out_dir: Path, default: float) -> float:
    """The last lambda in ``out_dir/lagrangian.json`` (a run being resumed), else ``default``."""
    f = Path(out_dir) / HISTORY_FILE
    if not f.is_file():
        return float(default)
    hist = json.loads(f.read_text())["history"]
    return float(hist[-1][2]) if hist else float(default)
