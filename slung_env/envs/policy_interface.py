"""The tracking task's policy interface without an env: observation and action mapping.

Two objects hold what happens between a policy and the vehicles on the tracking task, for
one measured state at a time, with no simulator:

- ``TrackingObserver``: the observation after the v0 block (``ObservationBuilder`` /
  the core's task kernel): the formation-relative transform, the lookahead
  (``tracking.tracking_observation``) and the history entries (``HistoryInputs``).
- ``CommandInterface``: the action the core maps to thrust (the command filter, or the
  rate entries split off) and the thrust-rate feed-forward rule sent with the command
  (``command_rate``).

``TrackingAdapter`` runs them on its core every step, and ``agents.policies.PolicyController``
runs the same objects every cycle of the closed-loop runner, so a saved policy flies on the
observation and the command interface the env gave it in training.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from slung_env.envs.actions import ACTION_SIZE
from slung_env.envs.external_force import HistoryInputs
from slung_env.envs.formation_observation import FORMATION_KINDS
from slung_env.envs.task_config import ObservationSpec, TrackingActionInterface
from slung_env.envs.tracking import CommandFilter, CommandRate, tracking_observation
from slung_env.scenarios.references import PayloadReference
from slung_env.sim.state import SystemState

__all__ = ["TrackingObserver", "CommandInterface"]


class TrackingObserver:
    """The tracking observation of a measured state, after its v0 block.

    Args:
        core: the core whose nominal model and control period the observation uses
            (``params``, ``dt``; its simulator is not touched).
        spec: what is observed (``ObservationSpec``: the kind and the history entries).

    Attributes:
        history: the ``HistoryInputs`` (error integral, external-force estimate).
        layout: the observation's ``FlatLayout`` (62, 65, 71 or 74 entries).
        needs_feedforward: the kind uses the reference's feed-forward thrusts.
        needs_feedforward_rate: the kind uses their rate too.
    """

    def __init__(self, core: Any, spec: ObservationSpec) -> None:
        if not isinstance(spec, ObservationSpec):
            raise ValueError(f"spec must be an ObservationSpec; got {spec!r}")
        self.core = core
        self.kind = spec.kind
        self.history = HistoryInputs(core.params, core.dt, spec.error_integral,
                                     spec.external_force)
        self.layout = self.history.layout
        self.needs_feedforward = spec.kind in FORMATION_KINDS
        self.needs_feedforward_rate = spec.kind == "formation_rates"

    def extend(self, obs_v0: np.ndarray, t: float, reference: PayloadReference,
               measured: SystemState, first: bool, feedforward_w: np.ndarray | None = None,
               feedforward_rate_w: np.ndarray | None = None) -> np.ndarray:
        """The (``layout.size``,) float32 observation whose v0 block is ``obs_v0`` (47,).

        Args:
            obs_v0: the v0 block of ``measured`` at ``t`` (``ObservationBuilder``).
            t: time of ``measured`` (s), on ``reference``.
            reference: the episode's payload reference.
            measured: the measured state.
            first: an episode's first observation (restarts the history entries).
            feedforward_w, feedforward_rate_w: (2, 3) ``feedforward_thrust_w`` (N) and
                ``feedforward_rate_w`` (N/s) at ``t`` if the caller has them (computed
                here when the kind needs them and they are None).

        Advances the history entries: call it once per control cycle.
        """
        obs = tracking_observation(self.core, obs_v0, reference, t, measured.payload_pos_w,
                                   self.kind, feedforward_w, feedforward_rate_w)
        return self.history.extend(obs, measured, first)


class CommandInterface:
    """A tracking policy's action as the core's action and the command's thrust rate.

    Args:
        dt: control period (s).
        action: the action interface (``TrackingActionInterface``).
        thrust_scale_n: N per unit of the core's action in thrust / feed-forward mode.

    Attributes:
        action_size: the policy's action size (6; 12 with ``command_rate="action"``).
        sets_rate: this interface sends its own thrust rate (``command_rate_w``); False in
            residual mode (the base controller's rate is kept) and for ``"none"``.
        needs_origin_rate: ``command_rate_w`` adds the rate of the action origin (the
            feed-forward's rate in feed-forward mode, 0 in thrust mode).
        filter: the ``CommandFilter`` (``"filtered"``), else None.
        rate: the ``CommandRate`` backward difference (``"finite_difference"``).
    """

    def __init__(self, dt: float, action: TrackingActionInterface,
                 thrust_scale_n: float) -> None:
        if not isinstance(action, TrackingActionInterface):
            raise ValueError(f"action must be a TrackingActionInterface; got {action!r}")
        self.command_rate = action.command_rate
        self.rate_scale_n_s = action.rate_scale_n_s
        self.thrust_scale_n = float(thrust_scale_n)
        self.action_size = 2 * ACTION_SIZE if action.command_rate == "action" else ACTION_SIZE
        self.rate = CommandRate(dt)
        self.filter = (CommandFilter(dt, action.command_filter_s, ACTION_SIZE)
                       if action.command_rate == "filtered" else None)
        self.sets_rate = action.action_mode != "residual" and action.command_rate != "none"
        self.needs_origin_rate = self.sets_rate and action.command_rate != "finite_difference"
        self._rate_a = np.zeros(ACTION_SIZE)

    def reset(self) -> None:
        """Start an episode (the backward difference and the filter restart)."""
        self.rate.reset()
        if self.filter is not None:
            self.filter.reset()

    def core_action(self, action: Any) -> Any:
        """The (6,) action the core maps to thrust for the policy's ``action``
        (``action_size``,): with ``"filtered"`` the filter advanced towards the clipped
        action, with ``"action"`` the first six entries (the clipped rate entries are kept
        for ``command_rate_w``), else ``action`` itself (the core checks and clips it).

        Raises:
            ValueError: wrong shape or a non-finite entry (named), for ``"action"`` and
                ``"filtered"``.
        """
        if self.command_rate not in ("action", "filtered"):
            return action
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (self.action_size,):
            raise ValueError(f"action must have shape ({self.action_size},); got {a.shape}")
        if not np.isfinite(a).all():
            bad = int(np.flatnonzero(~np.isfinite(a))[0])
            raise ValueError(f"action[{bad}] must be finite; got {a[bad]}")
        if self.filter is not None:  # the core sees (and observes) the filtered action
            return self.filter(np.clip(a, -1.0, 1.0))
        self._rate_a[:] = np.clip(a[ACTION_SIZE:], -1.0, 1.0)
        return a[:ACTION_SIZE]

    def command_rate_w(self, u_nominal: np.ndarray, base_rate: Any = None,
                       origin_rate_w: np.ndarray | None = None) -> np.ndarray | None:
        """(2, 3) thrust rate (N/s) sent with the command ``u_nominal`` (2, 3) N, or None:
        ``"finite_difference"`` ``(u_t - u_{t-1}) / dt`` (None on the first cycle),
        ``"reference"`` ``origin_rate_w``, ``"action"`` ``origin_rate_w + rate_scale_n_s
        a[6:12]``, ``"filtered"`` ``origin_rate_w + thrust_scale_n dc/dt`` (``c`` the
        filtered action). ``origin_rate_w`` is needed when ``needs_origin_rate``; call it
        once per cycle, after ``core_action``. A ``SlungLoadCore.set_command_rate`` rule
        with the origin's rate bound."""
        rule = self.command_rate
        if rule == "finite_difference":
            return self.rate(u_nominal, base_rate)
        if rule == "reference":
            return origin_rate_w
        if rule == "action":
            return origin_rate_w + self.rate_scale_n_s * self._rate_a.reshape(2, 3)
        if rule == "filtered":
            return origin_rate_w + self.thrust_scale_n * self.filter.rate.reshape(2, 3)
        return base_rate
