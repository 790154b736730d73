"""The v1 task logic on a ``SlungLoadCore``, shared by ``SlungLoad-v1`` and the v1 PettingZoo env.

``TrackingAdapter(core, ...)`` installs, through the core's task hooks, the action origin of
the mode (``set_base_command``: the reference's formation feed-forward), the command's
thrust-rate feed-forward (``set_command_rate``) and the per-episode reference and domain
(``TrackingTask`` -> ``set_episode``), and extends the core's observation with the lookahead.
The envs call ``reset`` / ``step`` here instead of on the core.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from slung_env.envs.core import SlungLoadCore, StepResult
from slung_env.envs.tracking import (
    CommandRate,
    ExpertLabeler,
    TrackingTask,
    feedforward_thrust_w,
    tracking_observation,
)

__all__ = ["TrackingAdapter", "V1_ACTION_MODES", "COMMAND_RATES", "core_action_mode"]

V1_ACTION_MODES = ("feedforward", "thrust", "residual")
COMMAND_RATES = ("finite_difference", "none")


def core_action_mode(action_mode: str) -> str:
    """The core's mode for a v1 mode (feed-forward is thrust mode with another origin).

    Raises:
        ValueError: unknown mode.
    """
    if action_mode not in V1_ACTION_MODES:
        raise ValueError(f"action_mode must be one of {V1_ACTION_MODES}; got {action_mode!r}")
    return "thrust" if action_mode == "feedforward" else action_mode


class TrackingAdapter:
    """v1 task logic on ``core`` (built with ``core_action_mode(action_mode)``).

    Args:
        core: the env core.
        action_mode: ``"feedforward"``, ``"thrust"`` or ``"residual"``.
        tracking, domain_randomization: see ``TrackingTask``.
        expert: label every observation with AT-DEA's action (``info["expert_action"]``).
        command_rate: ``"finite_difference"`` (``CommandRate``; not in residual mode, where
            the base controller's rate is kept) or ``"none"``.
    """

    def __init__(self, core: SlungLoadCore, action_mode: str = "feedforward",
                 tracking: Any = None, domain_randomization: Any = None, expert: bool = False,
                 command_rate: str = "finite_difference") -> None:
        core_action_mode(action_mode)
        if command_rate not in COMMAND_RATES:
            raise ValueError(f"command_rate must be one of {COMMAND_RATES}; got "
                             f"{command_rate!r}")
        if not isinstance(expert, bool):
            raise ValueError(f"expert must be a bool; got {expert!r}")
        if expert and action_mode == "residual":
            raise ValueError("expert labels need action_mode 'feedforward' or 'thrust' (in "
                             "residual mode the base controller is the expert)")
        self.core = core
        self.action_mode = action_mode
        self.task = TrackingTask(core, tracking, domain_randomization)
        if action_mode == "feedforward":
            core.set_base_command(self._feedforward_command)
        self.rate = CommandRate(core.dt)
        if command_rate == "finite_difference" and action_mode != "residual":
            core.set_command_rate(self.rate)
        self.expert = ExpertLabeler(core.params) if expert else None

    def _feedforward_command(self) -> tuple[np.ndarray, None, None]:
        core = self.core
        return feedforward_thrust_w(core.reference.sample(core.time_s), core.params), None, None

    def base_command_w(self) -> np.ndarray:
        """(2, 3) the command a zero action sends at the current state and time (N)."""
        core = self.core
        if self.action_mode == "feedforward":
            return feedforward_thrust_w(core.reference.sample(core.time_s), core.params)
        if self.action_mode == "thrust":
            return core.hover_thrust_w
        out = core.controller.compute(core.time_s, core.measured, core.reference)
        return np.asarray(out.thrust_w, dtype=float)

    @property
    def action_scale_n(self) -> float:
        """N per unit action of this mode."""
        core = self.core
        return core.residual_scale_n if self.action_mode == "residual" else core.thrust_scale_n

    def _observation(self, obs_v0: np.ndarray) -> np.ndarray:
        core = self.core
        return tracking_observation(core, obs_v0, core.reference, core.time_s,
                                    core.measured.payload_pos_w)

    def _label(self, info: dict[str, Any]) -> None:
        if self.expert is not None:
            info["expert_action"] = self.expert.action(self.core, self.base_command_w(),
                                                       self.action_scale_n)
            info["expert_thrust_w"] = self.expert.thrust_w.copy()

    def reset(self, rng: np.random.Generator, initial_offset_m: Any = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Draw the episode from ``rng`` and reset the core; ``initial_offset_m`` overrides
        the drawn offset. Returns the v1 observation and the info."""
        offset = self.task.reset(rng)
        if initial_offset_m is not None:
            offset = initial_offset_m
        obs, info = self.core.reset(rng, offset)
        self.rate.reset()
        info.update(self.task.info())
        if self.expert is not None:
            self.expert.reset(self.core)
            self._label(info)
        return self._observation(obs), info

    def step(self, action: Any) -> StepResult:
        """One core step with the v1 observation (and the expert's label unless terminated)."""
        r = self.core.step(action)
        if not r.terminated:
            self._label(r.info)
        return r._replace(obs=self._observation(r.obs))
