"""The training curriculum: raise the tracking task's level as the policy succeeds.

``Curriculum`` is an SB3 callback for ``CurriculumConfig`` (``agents.config``). It sets the
level of every training env (``set_curriculum_level`` of the native vector env, or of each
sub-env through ``env_method``; ``slung_env.envs.curriculum`` says what a level is) and
judges each finished episode that *started* at the current level: a success is an episode
that was not terminated and whose RMS payload position error (``info["position_error_m"]``
over its steps) is at most ``success_error_m``. After ``window`` judged episodes the level
rises by ``step`` if at least ``success_rate`` of them succeeded; either way a new window
starts. ``history`` records every decision (also in TensorBoard: ``curriculum/level``,
``curriculum/success_rate``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from agents.asymmetric import find_attr
from agents.config import CurriculumConfig

__all__ = ["Curriculum", "episode_success", "resumed_curriculum", "set_level"]


def episode_success(terminated: bool, sum_sq_error_m2: float, steps: int,
                    success_error_m: float) -> bool:
    """Whether a finished episode is a success: not terminated, and its RMS position error
    ``sqrt(sum_sq_error_m2 / steps)`` at most ``success_error_m`` (m)."""
    if terminated or steps <= 0:
        return False
    return bool(np.sqrt(sum_sq_error_m2 / steps) <= success_error_m)


def set_level(venv: Any, level: float) -> None:
    """Set the curriculum level of every env of an SB3 vec env: the native vector env's
    ``set_curriculum_level`` if one lies below ``venv``, else each sub-env's (``env_method``)."""
    target = find_attr(venv, "set_curriculum_level")
    if target is not None:
        target.set_curriculum_level(level)
    else:
        venv.env_method("set_curriculum_level", level)


def resumed_curriculum(out_dir: Path) -> tuple[float | None, list[dict[str, Any]]]:
    """The level a run in ``out_dir`` had reached and its decisions so far (its
    ``curriculum.json``), or (None, []) without one."""
    path = out_dir / "curriculum.json"
    if not path.is_file():
        return None, []
    saved = json.loads(path.read_text())
    return float(saved["level"]), list(saved.get("history", []))


class Curriculum(BaseCallback):
    """Set and raise the training envs' curriculum level (module docstring).

    Args:
        cfg: the ``curriculum`` section.
        level: the level to start at (None: ``cfg.start_level``; a resumed run passes the
            level it had reached).
        out_dir: where ``curriculum.json`` (the level and the decisions) is written after
            every decision (None: not written).
        history: the decisions of the run being resumed.
    """

    def __init__(self, cfg: CurriculumConfig, level: float | None = None,
                 out_dir: Path | None = None,
                 history: list[dict[str, Any]] | None = None) -> None:
        super().__init__()
        self.cfg = cfg
        self.out_dir = out_dir
        self.level = float(cfg.start_level if level is None else level)
        self.history: list[dict[str, Any]] = list(history or [])
        self._window: list[bool] = []

    def _apply(self) -> None:
        set_level(self.training_env, self.level)

    def _on_training_start(self) -> None:
        n = self.training_env.num_envs
        self._sum_sq = np.zeros(n)
        self._steps = np.zeros(n, dtype=np.int64)
        # the level each env's current episode was drawn at; the first episodes are not
        # judged (the env may have drawn them before any level was set)
        self._started_at = np.full(n, -1.0)
        self._apply()
        self.logger.record("curriculum/level", self.level)

    def _on_step(self) -> bool:
        infos = self.locals["infos"]
        dones = self.locals["dones"]
        for k, info in enumerate(infos):
            self._sum_sq[k] += float(info.get("position_error_m", 0.0)) ** 2
            self._steps[k] += 1
            if not dones[k]:
                continue
            if self._started_at[k] == self.level:
                terminated = int(info.get("termination_code", 0)) != 0
                self._window.append(episode_success(terminated, self._sum_sq[k],
                                                    int(self._steps[k]),
                                                    self.cfg.success_error_m))
            self._sum_sq[k], self._steps[k] = 0.0, 0
            self._started_at[k] = self.level
            if len(self._window) >= self.cfg.window:
                self._decide()
        return True

    def _decide(self) -> None:
        rate = float(np.mean(self._window))
        self._window = []
        raised = rate >= self.cfg.success_rate and self.level < 1.0
        self.history.append({"timesteps": int(self.num_timesteps), "level": self.level,
                             "success_rate": round(rate, 4), "raised": raised})
        self.logger.record("curriculum/success_rate", rate)
        if raised:
            self.level = min(1.0, round(self.level + self.cfg.step, 6))
            self._apply()
        self.logger.record("curriculum/level", self.level)
        if self.out_dir is not None:
            (self.out_dir / "curriculum.json").write_text(json.dumps(
                {"level": self.level, "history": self.history}, indent=1))
        print(f"[curriculum] {self.history[-1]} -> level {self.level}", flush=True)
