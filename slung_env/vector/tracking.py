"""``SlungLoadTrackingVectorEnv``: N tracking-task simulations on ``mujoco.batch``.

``gymnasium.make_vec("SlungLoadTracking-v0", num_envs=N,
vectorization_mode="vector_entry_point")`` builds it (``"SlungLoad-v1"``: the same with
that alias's config). Sub-env k is the single env of the same config seeded ``seed + k``
(tested to 1e-9 against Gymnasium's ``SyncVectorEnv`` of ``gymnasium.make`` envs,
``tests/vector``): everything of ``SlungLoadVectorEnv`` (batched physics, the task kernel,
autoreset modes, info, the shield) plus, per sub-env, what the tracking task adds:

- the episode: each sub-env has a ``TrackingAdapter`` on its core (``adapters[k]``), whose
  ``reset`` draws the reference and the domain from that sub-env's generator exactly as
  the single env does (so resets are the single env's code);
- the reference quantities of a step (the feed-forward action origin and its analytic rate,
  the reference derivatives, the lookahead positions, the formation of the
  formation-relative observation) are rows of per-sub-env tables that
  ``ReferenceWindows`` samples a window of steps at a time (shared with the adapters);
- the thrust-rate feed-forward (``command_rate``) is computed for all N at once
  (``"finite_difference"``: ``CommandRate``'s backward difference; ``"action"``: the rate
  half of the (N, 12) actions around the feed-forward's analytic rate; ``"reference"``: that
  analytic rate alone; ``"filtered"``: that rate plus the rate of the (N, 6)
  ``CommandFilter``, which low-passes the actions first; ``"none"``) and the physics
  interpolates the command across the substeps as ``Simulator.step`` does;
- each observation piece is one kernel call over the N sub-envs, the same kernels the
  single env calls with N = 1: ``formation_observation.formation_relative_rows``,
  ``tracking.write_lookahead``, ``error_integral.integrate_errors`` and
  ``external_force.estimate_forces`` (on the batch's accelerometers,
  ``BatchedPhysics.accelerometers``, with each sub-env's accelerometer noise from its own
  stream);
- expert labels (``expert=True``: AT-DEA per sub-env) and the residual base controllers
  (``action_mode="residual"``, ``SlungLoadVectorEnv``) stay per sub-env Python, as the
  wind's draws do.

Every option of the task is supported (tested against single envs for each, shielded and
unshielded).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.vector.utils import batch_space

from slung_env.envs.core import ACTION_SIZE, OBS_SIZE
from slung_env.envs.error_integral import INTEGRAL_SCALE_M_S, INTEGRAL_START, integrate_errors
from slung_env.envs.external_force import (
    EXTERNAL_FORCE_FIELDS,
    EXTERNAL_FORCE_SCALE_N,
    estimate_forces,
    force_constants,
)
from slung_env.envs.formation_observation import (
    FORMATION_KINDS,
    formation_constants,
    formation_relative_rows,
)
from slung_env.envs.policy_interface import interface_rate_rows
from slung_env.envs.privileged import (
    CONSTANT_SIZE,
    PRIVILEGED_SIZE,
    episode_constants,
    privileged_rows,
)
from slung_env.envs.reference_windows import WINDOW_STEPS, ReferenceWindows
from slung_env.envs.task_config import TrackingTaskConfig, tracking_v1_config
from slung_env.envs.thrust_compensation import ThrustCompensation
from slung_env.envs.tracking import WIND_EXPERT_MODELS, CommandFilter, write_lookahead
from slung_env.envs.tracking_adapter import TrackingAdapter
from slung_env.sim.state import SystemState
from slung_env.vector.buffers import state_views
from slung_env.vector.env import SlungLoadVectorEnv

__all__ = ["SlungLoadTrackingVectorEnv"]

EXTERNAL_FORCE_SIZE = sum(size for _, size, _ in EXTERNAL_FORCE_FIELDS)


class SlungLoadTrackingVectorEnv(SlungLoadVectorEnv):
    """N ``SlungLoad-v1`` simulations stepped together by ``mujoco.batch``.

    Args:
        num_envs: N >= 1.
        config: the task's tree (``TrackingTaskConfig``; None: ``default_config()``, the
            ``SlungLoad-v1`` interface).
        **kwargs: keyword overrides of ``config`` (``TrackingTaskConfig.keywords()``, as
            ``SlungLoadTrackingEnv``) and those of ``SlungLoadVectorEnv`` (``num_threads``,
            ``threading``, ``autoreset_mode``, ``max_episode_steps``, ``params``,
            ``base_controller``, ``base_controller_config``).

    Spaces: ``single_action_space`` ``Box(-1, 1, (6,))`` (``(12,)`` with
    ``command_rate="action"``), ``single_observation_space`` ``Box(-inf, inf, (62,))``
    (``(65,)`` with the error integral, 71 / 74 with the external-force estimate).

    Raises:
        ValueError: any invalid argument (named).
        TypeError: unknown keyword arguments.
    """

    def __init__(self, num_envs: int = 1, *, config: Any = None, **kwargs: Any) -> None:
        cfg = self._resolve_config(config, {k: kwargs.pop(k) for k in list(kwargs)
                                            if k in TrackingTaskConfig.keywords()})
        super().__init__(num_envs, config=cfg, **kwargs)
        n = self.num_envs
        action_mode, command_rate = cfg.action.action_mode, cfg.action.command_rate
        feedforward = action_mode == "feedforward"
        kind = cfg.observation.kind
        self._formation = kind in FORMATION_KINDS
        self._with_rates = kind == "formation_rates"
        self._feedforward = feedforward
        self._windows = ReferenceWindows(
            n, self.dt, self.params, min(WINDOW_STEPS, self.max_steps),
            feedforward or self._formation,
            (feedforward and command_rate in ("action", "reference", "filtered"))
            or self._with_rates, self._formation)
        # every adapter shares the tree (each draws from its own generator) and reads its
        # row of the batch's reference tables
        self.adapters = [TrackingAdapter(core, cfg, self._windows, k)
                         for k, core in enumerate(self.cores)]
        randomization = cfg.domain
        first = self.adapters[0]
        self.action_mode = action_mode
        self.command_rate = command_rate
        self._rate_scale = first.rate_scale_n_s
        self._expert = first.expert is not None
        self._randomized = randomization is not None
        self.single_action_space = spaces.Box(-1.0, 1.0, (first.action_size,), np.float32)
        self._action_size = first.action_size
        size = first.layout.size
        self.single_observation_space = spaces.Box(-np.inf, np.inf, (size,), np.float32)
        self.action_space = batch_space(self.single_action_space, n)
        self.observation_space = batch_space(self.single_observation_space, n)
        self._obs = np.zeros((n, size), np.float32)
        self._thrust_scale = float(cfg.action.thrust_scale_n)
        self._obs_v0 = self._obs[:, :OBS_SIZE]
        self._constants = formation_constants(self.params)
        # the error integral of every sub-env: (I, e_prev) x N x 3 (``integrate_errors``)
        self._integral = (np.zeros((2, n, 3)) if cfg.observation.error_integral else None)
        self._no_first = np.zeros(n, dtype=np.bool_)
        # the external-force estimate of every sub-env (``estimate_forces``): the
        # accelerometers of the batch, each sub-env's accelerometer noise from its own stream
        self._force = cfg.observation.external_force
        # each sub-env's thrust-gain estimate (``action.thrust_gain_compensation``)
        self._compensation = (ThrustCompensation(self.params, self.dt, n)
                              if cfg.action.thrust_gain_compensation else None)
        # the accelerometers of the batch, each sub-env's accelerometer noise from its own
        # stream (``Simulator.measured_state``'s draw), read by both of the above
        self._accelerometers = self._force or self._compensation is not None
        if self._accelerometers:
            self.physics.enable_accelerometers()
            self._accel = np.zeros((n, 2, 3))
            self._accel_z = np.zeros((n, 2, 3))
            self._accel_sigma = np.zeros(n)
            self._accel_rngs: list[Any] = [None] * n
            # the motor state is not noisy: the true buffer's rotor block (a view)
            self._rotor_thrust = self._buf[:, 56:64].reshape(n, 2, 4)
        if self._force:
            self._force_value = np.zeros((n, 3, 3))
            self._force_vel = np.zeros((n, 3))
            self._force_constants = force_constants(self.params)
            self._force_gain = first.history.force.gain
        # one filter row per sub-env (``CommandFilter.advance``)
        self._filter = (CommandFilter(self.dt, cfg.action.command_filter_s, ACTION_SIZE, n)
                        if command_rate == "filtered" else None)
        self._u_prev = np.zeros((n, 2, 3))  # CommandRate's previous nominal command
        self._has_prev = np.zeros(n, dtype=np.bool_)
        self._zero_rate = np.zeros((n, 2, 3))
        if self._randomized:  # the domain draw may switch sensor noise on in any episode
            self._noise = True
            self._mbuf = np.zeros_like(self._buf)
            self._mviews = state_views(self._mbuf)
        # an expert told the wind reads it from its core's simulator (sim.wind_force_n)
        self._mirror_wind = self._expert and cfg.expert.model in WIND_EXPERT_MODELS
        # AT-DEA and the residual base read each sub-env's measured state
        self._keep_states = self._expert or self._residual
        # the episode-constant privileged entries of every sub-env (``privileged_state``)
        self._privileged_constants = np.zeros((n, CONSTANT_SIZE))
        self._privileged = np.zeros((n, PRIVILEGED_SIZE), np.float32)

    @classmethod
    def default_config(cls) -> TrackingTaskConfig:
        """The tree used without ``config``: the ``SlungLoad-v1`` interface (as
        ``SlungLoadTrackingEnv.default_config``)."""
        return tracking_v1_config()

    @classmethod
    def _resolve_config(cls, config: Any, options: dict[str, Any]) -> Any:
        if isinstance(config, TrackingTaskConfig) and not options:
            return config
        return TrackingTaskConfig.resolve(config, options, cls.default_config())

    def set_curriculum_level(self, level: float) -> None:
        """Draw every sub-env's next episodes at curriculum ``level`` in [0, 1] (1: the
        task as configured; ``slung_env.envs.curriculum``)."""
        for adapter in self.adapters:
            adapter.task.set_level(level)

    def privileged_state(self) -> np.ndarray:
        """(N, 12) float32 what a critic may see and the policy may not, at each sub-env's
        current step (``slung_env.envs.privileged``; a view, overwritten by the next call)."""
        w = self._winds
        active = w["active"][:, None]
        return privileged_rows(self._privileged_constants, np.where(active, w["mean"], 0.0),
                               np.where(active, w["gust"], 0.0),
                               self._steps / max(self.max_steps, 1), self._privileged)

    # ------------------------------------------------------------------ subclass hooks
    def _reference_table(self) -> np.ndarray:
        return np.zeros((1, 5, 3))  # per-episode references: ``_windows`` instead

    def _reference_rows(self) -> np.ndarray:
        w = self._windows
        return w.gather(w.derivs, w.rows(self._steps + 1))

    def _prepare_step(self, resetting: np.ndarray) -> None:
        w = self._windows
        for k in w.stale(self._steps, resetting):
            w.fill(int(k), self.cores[k].reference, int(self._steps[k]))
        self._rows = w.rows(self._steps)
        if self._feedforward:
            self._u_base[:] = w.gather(w.feedforward, self._rows)

    def _base_rates(self) -> np.ndarray:
        """(N, 2, 3) the rate a zero rate action sends: the feed-forward's analytic rate
        (feed-forward mode), else 0."""
        w = self._windows
        if self._feedforward and w.feedforward_rate is not None:
            return w.gather(w.feedforward_rate, self._rows)
        return self._zero_rate

    def _filter_actions(self, a_in: np.ndarray, resetting: np.ndarray) -> np.ndarray:
        if self._filter is None:
            return a_in
        # every row advances: a resetting sub-env's row is zeroed by its reset below
        return self._filter.advance(np.clip(a_in, -1.0, 1.0)).copy()

    def _command_rates(self, a_in: np.ndarray, resetting: np.ndarray) -> None:
        u, du = self._u, self._du
        if self.command_rate == "finite_difference":
            has = self._has_prev & ~resetting
            np.subtract(u, self._u_prev, out=du)
            du /= self.dt  # (u_t - u_{t-1}) / dt, as CommandRate
            du[~has] = 0.0
            self._interp[:] = has
            stepping = ~resetting
            self._u_prev[stepping] = u[stepping]
            self._has_prev |= stepping
        elif self.command_rate == "reference":
            du[:] = self._base_rates()
            self._interp[:] = True
        elif self.command_rate in ("action", "filtered"):  # the base's rate plus the action's
            rate_a = np.clip(a_in[:, ACTION_SIZE:], -1.0, 1.0)
            filter_rate = self._filter.rate if self._filter is not None else None
            du[:] = interface_rate_rows(self.command_rate, self._base_rates(), self._rate_scale,
                                        rate_a, self._thrust_scale, filter_rate)
            self._interp[:] = True
        else:  # "none": hold the command (hooks may not add a rate either)
            self._interp[:] = False

    def _finish_step(self, stepped: np.ndarray, terminated: np.ndarray,
                     hook_infos: list[dict[str, Any] | None]) -> None:
        """The tracking entries of the stepped sub-envs' observations, each piece one
        kernel call over the N sub-envs (the single env's calls with N = 1)."""
        w = self._windows
        rows = w.rows(self._steps)
        skip = ~stepped
        obs = self._obs
        if self._formation:
            c = self._constants
            formation_relative_rows(obs, rows, skip, w.formation_dir, w.formation_rate,
                                    w.tension_ratio, w.feedforward,
                                    w.feedforward_rate if self._with_rates else w.feedforward,
                                    self._with_rates, c.q_hover, c.u_hover,
                                    c.cable_rate_scale, c.body_rate_scale)
        write_lookahead(w.lookahead, w.derivs, rows, self._mviews[0], skip, obs)
        if self._integral is not None:
            integrate_errors(obs, skip, self._no_first, self.dt, self._integral[0],
                             self._integral[1], INTEGRAL_START, INTEGRAL_SCALE_M_S)
        if self._accelerometers:
            accel = self._measured_accelerometers(skip)
            if self._force:
                self._estimate_forces(skip, obs, accel)
            if self._compensation is not None:
                m = self._mviews
                self._compensation.update(skip, accel, m[5], m[2], m[7], self._rotor_thrust)
        if self._expert:
            for k in np.flatnonzero(stepped):
                info_k = hook_infos[k] if hook_infos[k] is not None else {}
                self._label(int(k), info_k, bool(terminated[k]))
                hook_infos[k] = info_k

    def _correct_commands(self, resetting: np.ndarray) -> None:
        if self._compensation is not None:
            self._compensation.apply(self._u, self._du, resetting)

    def _measured_accelerometers(self, skip: np.ndarray) -> np.ndarray:
        """(N, 2, 3) the stepped sub-envs' accelerometer readings (m/s^2, body) with each
        sub-env's noise (``Simulator.measured_state``'s draw: one per step)."""
        accel = self.physics.accelerometers(self._accel)
        for k in np.flatnonzero(~skip & (self._accel_sigma > 0.0)):
            self._accel_rngs[k].standard_normal(out=self._accel_z[k])
            accel[k] = accel[k] + (0.0 + self._accel_sigma[k] * self._accel_z[k])
        return accel

    def _estimate_forces(self, skip: np.ndarray, obs: np.ndarray, accel: np.ndarray) -> None:
        """The external-force entries of every stepped sub-env from its measured state and
        ``accel`` (``_measured_accelerometers``)."""
        m = self._mviews
        mass, uav_mass, g = self._force_constants
        estimate_forces(skip, self._no_first, m[1], m[2], m[7], m[5], accel,
                        self._rotor_thrust, mass, uav_mass, g, self.dt, self._force_gain,
                        self._force_value, self._force_vel, obs,
                        obs.shape[1] - EXTERNAL_FORCE_SIZE, EXTERNAL_FORCE_SCALE_N)

    def _label(self, k: int, info: dict[str, Any], terminated: bool = False) -> None:
        """The adapter's expert label of sub-env k, with its core at the batch's state
        (zeros on a terminating step, as the single env)."""
        if terminated:
            self.adapters[k]._label(info, terminated=True)
            return
        self._sync_core(k)
        self.adapters[k]._label(info)

    def _sync_core(self, k: int) -> None:
        """Sub-env k's core at the batch's step count and measured state (what its adapter
        reads)."""
        core = self.cores[k]
        core._steps = int(self._steps[k])
        measured: SystemState | None = self._measured[k]
        core.measured = measured

    def _reset_core(self, k: int, offset: Any) -> tuple[np.ndarray, dict[str, Any]]:
        adapter = self.adapters[k]
        obs, info = adapter.reset(self._rngs[k], offset)
        self._has_prev[k] = False  # the adapter's reset filled the reference tables' row k
        if self._filter is not None:
            self._filter.reset(k)
        if self._integral is not None:  # the episode's first observation started it
            self._integral[:, k] = adapter.history.integral.state[:, 0]
        if self._compensation is not None:
            self._compensation.reset(k)
        if self._force:
            force = adapter.history.force
            self._force_value[k] = force.values[0]
            self._force_vel[k] = force.velocities[0]
        if self._accelerometers:
            sim = self.cores[k].sim
            noise = sim.disturbances.noise
            self._accel_sigma[k] = noise.accelerometer_m_s2 if noise.active else 0.0
            self._accel_rngs[k] = sim._accel_rng
        if self._randomized:  # payload mass, cable lengths, rotor efficiency: model edits
            self._models_dirty = True
        episode_constants(adapter.task.domain, self.params, self._privileged_constants[k])
        return obs, info
