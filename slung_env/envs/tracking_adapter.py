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
from slung_env.envs.info import fresh
from slung_env.envs.policy_interface import CommandInterface, TrackingObserver
from slung_env.envs.reference_windows import ReferenceWindows
from slung_env.envs.task_config import COMMAND_RATES, TRACKING_ACTION_MODES, TrackingTaskConfig
from slung_env.envs.thrust_compensation import ThrustCompensation
from slung_env.envs.tracking import (
    ExpertLabeler,
    TrackingTask,
)

__all__ = ["TrackingAdapter", "V1_ACTION_MODES", "COMMAND_RATES", "core_action_mode"]

V1_ACTION_MODES = TRACKING_ACTION_MODES


def core_action_mode(action_mode: str) -> str:
    """The core's mode for a v1 mode (feed-forward is thrust mode with another origin).

    Raises:
        ValueError: unknown mode.
    """
    if action_mode not in V1_ACTION_MODES:
        raise ValueError(f"action_mode must be one of {V1_ACTION_MODES}; got {action_mode!r}")
    return "thrust" if action_mode == "feedforward" else action_mode


class TrackingAdapter:
    """Tracking-task logic on ``core`` (built with ``config.core_kwargs()``).

    Args:
        core: the env core.
        config: the task's tree (``TrackingTaskConfig``); what each option does:

            - ``action.action_mode``: ``"feedforward"``, ``"thrust"`` or ``"residual"``.
            - ``reference``, ``domain``: see ``TrackingTask`` (None: off).
            - ``expert.enabled``: label every observation with AT-DEA's action
              (``info["expert_action"]``); ``expert.model``: what that expert knows
              (``ExpertLabeler``): ``"nominal"``, ``"true"`` (the episode's true payload
              mass and cable lengths: a privileged teacher), ``"true_rotors"`` (and the
              rotor efficiencies), ``"true_wind"`` (and the last step's wind force, which it
              cancels) or ``"true_rotors_wind"`` (both). Residual mode takes only the
              privileged ones (the nominal expert is the base itself); its labels are
              ``(u_teacher - u_base) / residual_scale_n`` with ``u_base`` from a twin of
              the base controller (``SlungLoadCore.base_twin``).
            - ``action.command_rate``: the thrust-rate feed-forward sent with the command
              (not in residual mode, where the base controller's rate is kept):
              ``"finite_difference"`` (``CommandRate``), ``"none"``, or ``"action"``: the
              action gains six entries (12 in all), ``du = du_base + rate_scale_n_s
              a[6:12]`` with ``du_base`` the feed-forward's analytic rate (feedforward mode)
              or 0 (thrust mode); ``"reference"``: ``du_base`` alone; ``"filtered"``: the
              action passes a first-order low-pass (``CommandFilter``, time constant
              ``command_filter_s``) before the core sees it, and ``du = du_base + scale
              dc/dt`` with ``c`` the filtered action.
            - ``action.thrust_gain_compensation``: each UAV's command and rate divided by
              its own thrust-gain estimate (``ThrustCompensation``, in the core).
            - ``observation.kind``: ``"absolute"``, ``"formation"``: the v0 block made
              relative to the reference's formation, or ``"formation_rates"``: the body
              rates too (``slung_env.envs.formation_observation``).
            - ``observation.error_integral``: append the integral of the payload position
              error (3 entries, ``slung_env.envs.error_integral``: the history AT-DEA's
              integral action uses); ``observation.external_force``: append the low-passed
              estimate of the force the nominal model does not explain on the payload and on
              each UAV (9 entries, N, ``slung_env.envs.external_force``).

        windows, index: the reference tables to read (row ``index`` of an N-env
            ``ReferenceWindows``: the vector env shares its tables with its sub-envs'
            adapters); None: the adapter's own, N = 1.

    Attributes:
        layout: the observation's ``FlatLayout`` (62 entries; 65 with ``error_integral``,
            71 with ``external_force``, 74 with both).
        config: the tree.
    """

    def __init__(self, core: SlungLoadCore, config: TrackingTaskConfig,
                 windows: ReferenceWindows | None = None, index: int = 0) -> None:
        if not isinstance(config, TrackingTaskConfig):
            raise ValueError(f"config must be a TrackingTaskConfig; got {config!r}")
        self.config = config
        act, obs_spec = config.action, config.observation
        action_mode, command_rate = act.action_mode, act.command_rate
        # the observation after the core's v0 block and the action interface: the objects
        # a saved policy's controller runs too (slung_env.envs.policy_interface); the
        # observer reads the reference quantities of a step from tables sampled a window
        # at a time (``ReferenceWindows``: its own with N = 1, or the vector env's)
        feedforward = action_mode == "feedforward"
        self.observer = TrackingObserver(
            core, obs_spec, feedforward,
            feedforward and command_rate in ("action", "reference", "filtered"), windows, index)
        self.history = self.observer.history
        self.layout = self.observer.layout
        self.observation = obs_spec.kind
        self.core = core
        self.action_mode = action_mode
        self.task = TrackingTask(core, False if config.reference is None else config.reference,
                                 False if config.domain is None else config.domain)
        if action_mode == "feedforward":
            core.set_base_command(self._feedforward_command)
        self.command_rate = command_rate
        self.rate_scale_n_s = act.rate_scale_n_s
        self.interface = CommandInterface(core.dt, act, core.thrust_scale_n)
        self.action_size = self.interface.action_size
        self.rate = self.interface.rate
        self.filter = self.interface.filter
        if self.interface.sets_rate:
            core.set_command_rate(self._command_rate)
        if act.thrust_gain_compensation:
            core.set_thrust_compensation(ThrustCompensation(core.params, core.dt))
        expert = config.expert
        self.expert = ExpertLabeler(core.params, model=expert.model) if expert.enabled else None
        # the base's command for a label, computed without advancing the base's own state
        self._base_twin = (core.base_twin() if expert.enabled and action_mode == "residual"
                           else None)

    def _feedforward_now(self) -> np.ndarray:
        """(2, 3) ``feedforward_thrust_w`` at the core's time (N; a row of the reference
        tables, bit-identical to the direct call)."""
        core = self.core
        return self.observer.feedforward_w(core.reference, core._steps)

    def _feedforward_rate_now(self) -> np.ndarray:
        """(2, 3) ``feedforward_rate_w`` at the core's time (N/s)."""
        core = self.core
        return self.observer.feedforward_rate_w(core.reference, core._steps)

    def _feedforward_command(self) -> tuple[np.ndarray, None, None]:
        return self._feedforward_now().copy(), None, None

    def base_command_w(self) -> np.ndarray:
        """(2, 3) the command a zero action sends at the current state and time (N)."""
        core = self.core
        if self.action_mode == "feedforward":
            return self._feedforward_now().copy()
        if self.action_mode == "thrust":
            return core.hover_thrust_w
        if self._base_twin is None:  # computing with the base would advance its state
            raise RuntimeError("base_command_w in residual mode needs the expert's base twin")
        out = self._base_twin.compute(core.time_s, core.measured, core.reference)
        return np.asarray(out.thrust_w, dtype=float)

    def base_rate_w(self) -> np.ndarray:
        """(2, 3) the thrust rate a zero rate action sends (N/s)."""
        if self.action_mode == "feedforward":
            return self._feedforward_rate_now().copy()
        return np.zeros((2, 3))

    def _command_rate(self, u_nominal: np.ndarray, base_rate: Any = None) -> Any:
        interface = self.interface
        origin = self.base_rate_w() if interface.needs_origin_rate else None
        return interface.command_rate_w(u_nominal, base_rate, origin)

    @property
    def action_scale_n(self) -> float:
        """N per unit action of this mode."""
        core = self.core
        return core.residual_scale_n if self.action_mode == "residual" else core.thrust_scale_n

    def _observation(self, obs_v0: np.ndarray, first: bool = False) -> np.ndarray:
        """The tracking observation of the core's state (``first``: an episode's first,
        which restarts the error integral and the force estimate)."""
        core = self.core
        return self.observer.observe(obs_v0, core.reference, core._steps, core.measured, first)

    def _label(self, info: dict[str, Any], terminated: bool = False) -> None:
        """Write the expert's label of the core's state into ``info``: ``expert_action``
        (``action_size``,), ``expert_thrust_w`` and ``expert_thrust_rate_w`` (2, 3); zeros on
        a terminating step (no state to label, the keys stay those of every step)."""
        if self.expert is None:
            return
        if terminated:
            info["expert_action"] = np.zeros(self.action_size, np.float32)
            info["expert_thrust_w"] = np.zeros((2, 3))
            info["expert_thrust_rate_w"] = np.zeros((2, 3))
            return
        a = self.expert.action(self.core, self.base_command_w(), self.action_scale_n)
        if self.command_rate == "action":
            a = np.concatenate([a, self.expert.rate_action(self.base_rate_w(),
                                                           self.rate_scale_n_s)])
        info["expert_action"] = a.astype(np.float32, copy=False)
        info["expert_thrust_w"] = self.expert.thrust_w.copy()
        info["expert_thrust_rate_w"] = self.expert.thrust_rate_w.copy()

    def reset(self, rng: np.random.Generator, initial_offset_m: Any = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Draw the episode from ``rng`` and reset the core; ``initial_offset_m`` overrides
        the drawn offset. Returns the v1 observation and the info."""
        offset = self.task.reset(rng)
        if initial_offset_m is not None:
            offset = initial_offset_m
        obs, info = self.core.reset(rng, offset)
        self.interface.reset()
        self.core.add_episode_info(self.task.info())
        info.update(fresh(self.core.episode_info))
        if self.expert is not None:
            self.expert.reset(self.core)
            if self._base_twin is not None:
                self._base_twin.reset(self.core.measured)
            self._label(info)
        return self._observation(obs, first=True), info

    def step(self, action: Any) -> StepResult:
        """One core step with the v1 observation (and the expert's label unless terminated).

        Raises:
            ValueError: wrong action shape or a non-finite entry (named).
        """
        r = self.core.step(self.interface.core_action(action))
        self._label(r.info, r.terminated)
        return r._replace(obs=self._observation(r.obs))
