"""The tracking task's policy interface without an env: observation and action mapping.

Two objects hold what happens between a policy and the vehicles on the tracking task, for
one measured state at a time, with no simulator:

- ``TrackingObserver``: the observation after the v0 block (``ObservationBuilder`` /
  the core's task kernel) at a step of the episode: the formation-relative transform, the
  lookahead and the history entries (``HistoryInputs``), each one batched kernel over the
  rows of the reference tables (``ReferenceWindows``) with N = 1, as the vector env calls
  them over N; and the step's feed-forward thrusts and their rate.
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
from slung_env.envs.error_integral import INTEGRAL_SCALE_M_S, INTEGRAL_START, integrate_errors
from slung_env.envs.external_force import EXTERNAL_FORCE_SCALE_N, HistoryInputs
from slung_env.envs.formation_observation import (
    FORMATION_KINDS,
    formation_constants,
    formation_relative_rows,
)
from slung_env.envs.reference_windows import WINDOW_STEPS, ReferenceWindows
from slung_env.envs.task_config import ObservationSpec, TrackingActionInterface
from slung_env.envs.tracking import (
    CommandFilter,
    CommandRate,
    feedforward_rate_w,
    feedforward_thrust_w,
    write_lookahead,
)
from slung_env.scenarios.references import PayloadReference
from slung_env.sim.state import SystemState

__all__ = ["TrackingObserver", "CommandInterface", "interface_rate_rows"]


class TrackingObserver:
    """The tracking observation of a measured state, after its v0 block, at step s.

    Args:
        core: the core whose nominal model, control period and episode length the
            observation uses (``params``, ``dt``, ``max_steps``; its simulator is not
            touched).
        spec: what is observed (``ObservationSpec``: the kind and the history entries).
        feedforward, feedforward_rate: keep the feed-forward thrusts (and their rate) at
            every step in the tables too, for the command (the formation kinds keep the
            thrusts, ``formation_rates`` their rate, in any case).
        windows, index: the reference tables to read (row ``index`` of an N-env
            ``ReferenceWindows``: the vector env shares its tables with its sub-envs'
            observers); None: the observer's own, N = 1.

    Every quantity of step s comes from the tables' row of s (time ``s * dt``, the core's
    time), refilled a window at a time and when the reference changes; each value is the
    direct per-sample call's bit for bit (``slung_env.envs.reference_windows``).

    Attributes:
        history: the ``HistoryInputs`` (error integral, external-force estimate).
        layout: the observation's ``FlatLayout`` (62, 65, 71 or 74 entries).
    """

    def __init__(self, core: Any, spec: ObservationSpec, feedforward: bool = False,
                 feedforward_rate: bool = False, windows: ReferenceWindows | None = None,
                 index: int = 0) -> None:
        if not isinstance(spec, ObservationSpec):
            raise ValueError(f"spec must be an ObservationSpec; got {spec!r}")
        self.core = core
        self.kind = spec.kind
        self.history = HistoryInputs(core.params, core.dt, spec.error_integral,
                                     spec.external_force)
        self.layout = self.history.layout
        self._formation = spec.kind in FORMATION_KINDS
        self._with_rates = spec.kind == "formation_rates"
        if windows is None:
            windows, index = ReferenceWindows(
                1, core.dt, core.params, min(WINDOW_STEPS, max(core.max_steps, 1)),
                feedforward or self._formation, feedforward_rate or self._with_rates,
                self._formation), 0
        self.windows = windows
        self._index = index
        self._envs = slice(index, index + 1)  # this env's rows of the tables
        self._window_reference: Any = None
        self._constants = formation_constants(core.params)
        self._rows = np.zeros(1, np.int64)
        self._skip = np.zeros(1, dtype=np.bool_)
        self._first = np.zeros(1, dtype=np.bool_)
        self._payload_pos = np.zeros((1, 3))

    def row(self, reference: PayloadReference, step: int) -> int:
        """The tables' row of ``step`` on ``reference`` (the window refilled when the step
        lies outside it, or when ``reference`` is another one than the last)."""
        w = self.windows
        if reference is not self._window_reference:
            self._window_reference = reference
            w.fill(self._index, reference, step)
        r = w.row(self._index, reference, step)
        self._rows[0] = r
        return r

    def derivatives(self, reference: PayloadReference, step: int) -> np.ndarray:
        """(5, 3) ``reference.sample`` at step ``step`` (a view of the tables' row)."""
        return self.windows.derivs[self._index, self.row(reference, step)]

    def feedforward_w(self, reference: PayloadReference, step: int) -> np.ndarray:
        """(2, 3) ``feedforward_thrust_w`` at step ``step`` (N; a view of the tables' row
        when they keep it)."""
        w = self.windows
        if w.feedforward is None:
            return feedforward_thrust_w(reference.sample(step * w.dt), self.core.params)
        return w.feedforward[self._index, self.row(reference, step)]

    def feedforward_rate_w(self, reference: PayloadReference, step: int) -> np.ndarray:
        """(2, 3) ``feedforward_rate_w`` at step ``step`` (N/s; a view of the tables' row
        when they keep it)."""
        w = self.windows
        if w.feedforward_rate is None:
            return feedforward_rate_w(reference, step * w.dt, self.core.params)
        return w.feedforward_rate[self._index, self.row(reference, step)]

    def observe(self, obs_v0: np.ndarray, reference: PayloadReference, step: int,
                measured: SystemState, first: bool) -> np.ndarray:
        """The (``layout.size``,) float32 observation at step ``step`` whose v0 block is
        ``obs_v0`` (47,) of the measured state ``measured`` (``first``: an episode's first
        observation, which restarts the error integral and the force estimate).

        Advances the history entries: call it once per control cycle.
        """
        w = self.windows
        self.row(reference, step)
        obs = np.empty((1, self.layout.size), dtype=np.float32)
        obs[0, :obs_v0.shape[0]] = obs_v0
        e = self._envs
        if self._formation:
            c = self._constants
            rate = w.feedforward_rate if self._with_rates else w.feedforward
            formation_relative_rows(obs, self._rows, self._skip, w.formation_dir[e],
                                    w.formation_rate[e], w.tension_ratio[e], w.feedforward[e],
                                    rate[e], self._with_rates, c.q_hover, c.u_hover,
                                    c.cable_rate_scale, c.body_rate_scale)
        self._payload_pos[0] = measured.payload_pos_w
        write_lookahead(w.lookahead[e], w.derivs[e], self._rows, self._payload_pos, self._skip,
                        obs)
        history = self.history
        if history.integral is not None:
            self._first[0] = first
            integral = history.integral
            integrate_errors(obs, self._skip, self._first, integral.dt, integral.state[0],
                             integral.state[1], INTEGRAL_START, INTEGRAL_SCALE_M_S)
        if history.force is not None:
            force = history.force
            value = force.reset(measured) if first else force.advance(measured)
            col = self.layout.size - value.size
            obs[0, col:] = value.ravel() / EXTERNAL_FORCE_SCALE_N
        return obs[0]


def interface_rate_rows(rule: str, origin_rate_w: np.ndarray, rate_scale_n_s: float,
                        rate_action: np.ndarray | None, thrust_scale_n: float,
                        filter_rate: np.ndarray | None) -> np.ndarray:
    """(N, 2, 3) thrust rate (N/s) of the rate rules that add to the action origin's rate
    ``origin_rate_w`` (N, 2, 3), for N rows (the single env's N = 1, the vector env's N):

    - ``"action"``: ``origin_rate_w + rate_scale_n_s * rate_action``, the clipped rate
      entries ``rate_action`` (N, 6) of the action;
    - ``"filtered"``: ``origin_rate_w + thrust_scale_n * filter_rate``, the command
      filter's rate ``filter_rate`` (N, 6) (1/s: dc/dt of the filtered action c).

    Raises:
        ValueError: another rule.
    """
    if rule == "action":
        return origin_rate_w + rate_scale_n_s * rate_action.reshape(origin_rate_w.shape)
    if rule == "filtered":
        return origin_rate_w + thrust_scale_n * filter_rate.reshape(origin_rate_w.shape)
    raise ValueError(f"rule must be 'action' or 'filtered'; got {rule!r}")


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
        if rule in ("action", "filtered"):
            filter_rate = self.filter.rate if self.filter is not None else None
            return interface_rate_rows(rule, origin_rate_w[None], self.rate_scale_n_s,
                                       self._rate_a[None], self.thrust_scale_n,
                                       filter_rate)[0]
        return base_rate
