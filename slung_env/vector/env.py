"""``SlungLoadVectorEnv``: N slung-load simulations stepped together on ``mujoco.batch``.

``gymnasium.make_vec("SlungLoad-v0", num_envs=N, vectorization_mode="vector_entry_point")``
builds it. Sub-env k is ``SlungLoad-v0`` seeded with ``seed + k``: same observations,
rewards, terminations and info (tested to 1e-9 against Gymnasium's ``SyncVectorEnv`` of
single envs, ``tests/vector``).

How a step runs (no Python per simulation unless a feature needs it, see below):

1. ``kernels.prepare_actions``: the (N, 6) actions -> (N, 2, 3) thrust commands
   (``u = u_hover + thrust_scale_n a``), after checking all of them.
2. For each of the ``substeps`` physics steps: ``kernels.inner_loop_all`` writes the rotor
   commands into the batch's bound ``ctrl`` from its bound ``qpos``/``qvel``, then
   ``Batch.step()`` advances the simulations (``physics.BatchedPhysics``: by default one
   single-thread batch per thread, each on its own Python thread, GIL released).
3. ``kernels.read_all``: cable tensions and the state of all N; ``kernels.any_warning``
   compares the batch's MuJoCo warning counters with their values at reset.
4. ``kernels.evaluate_all``: observation, reward terms, violations, cost, termination,
   reward and truncation of all N with the single env's ``task.evaluate``.

Per-simulation Python runs only for: resets (``SlungLoadCore.reset`` of that sub-env, so
domain randomisation is the single env's, then its integration state is copied into the
batch row), the draws of wind gusts and sensor noise (each sub-env's from its own
generator; the gust process and the noise are then one kernel call each,
``disturbances.advance_gusts`` and ``slung_env.vector.noise``), the residual
base controllers, command hooks (the safety projection: one QP per sub-env), a sub-env in
contact (its tension is read from its ``efc_force``) and a sub-env whose MuJoCo warning
counters rose.

Each sub-env keeps a ``SlungLoadCore`` (``env.cores[k]``): it owns that sub-env's model (the
batch runs each simulation on its core's model, so per-env payload mass and cable lengths
are the single env's in-place edits), reference and randomisation; its own ``MjData`` is used
for resets only.

Info: the single env's entries (``slung_env.envs.info``: flat keys, numbers and arrays,
the same keys at reset and at every step), batched with Gymnasium's ``_key`` masks
(``slung_env.vector.info``); the MuJoCo warning messages of the last step are
``simulator_warnings`` (``info["simulator_warning"]`` flags them).

Autoreset: ``metadata["autoreset_mode"]`` is ``AutoresetMode.NEXT_STEP`` (Gymnasium's
default) unless ``autoreset_mode="same_step"`` is passed (then ``info["final_obs"]`` /
``info["final_info"]`` carry the end of the episode, as in ``SyncVectorEnv``; the SB3
adapter uses this mode). ``reset(options={"reset_mask": mask})`` resets a subset.

Supported: ``action_mode="thrust"`` (the default) and ``"residual"`` (each sub-env's base
controller runs in Python on its core, from the batch's measured state; a base that sets
a rotor thrust gain raises ``ValueError``).

Subclasses (``slung_env.vector.tracking``, SlungLoad-v1) change a step through the
``_prepare_step`` / ``_filter_actions`` / ``_command_rates`` / ``_finish_step`` / ``_reset_core`` /
``_reference_rows`` methods: the action origin, the thrust-rate feed-forward, the reference
rows, an observation extension beyond the v0 block ``_obs_v0`` and per-env info entries.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from slung_env.envs import MAX_EPISODE_STEPS
from slung_env.envs.core import (
    ACTION_SIZE,
    OBS_SIZE,
    REWARD_TERMS,
    CommandHook,
    SlungLoadCore,
    warn_unknown_options,
)
from slung_env.envs.info import REWARD_INFO_KEYS, VIOLATION_INFO_KEYS, body_tilt_deg, reward_key
from slung_env.envs.task import N_OUT, O_ALIVE, O_COST, O_POS_ERR, O_TERMS, O_VIOL
from slung_env.envs.task_config import HoverTaskConfig
from slung_env.model.params import SystemParams
from slung_env.safety.feedforward import corrected_thrust_rate
from slung_env.sim.disturbances import advance_gusts
from slung_env.sim.simulator import STATE_BUFFER_SIZE
from slung_env.sim.state import SystemState
from slung_env.vector import kernels as K
from slung_env.vector.arguments import AUTORESET_MODES, check_arguments
from slung_env.vector.buffers import state_views
from slung_env.vector.hooks import BatchCommandHook, CommandBatch
from slung_env.vector.info import step_infos
from slung_env.vector.noise import NoiseRows
from slung_env.vector.physics import BatchedPhysics

__all__ = ["SlungLoadVectorEnv", "AUTORESET_MODES"]

_N_TERMS = len(REWARD_TERMS)


class SlungLoadVectorEnv(VectorEnv):
    """N ``SlungLoad-v0`` simulations stepped together by ``mujoco.batch``.

    Args:
        num_envs: N >= 1.
        num_threads: threads T (default: the CPUs this process may use).
        threading: ``"batch"`` (default: one T-thread batch, a barrier per substep) or
            ``"partition"`` (T single-thread batches, one Python thread each, meeting once
            per control step); ``slung_env.vector.physics``.
        autoreset_mode: ``"next_step"`` (default) or ``"same_step"``.
        max_episode_steps: the ``TimeLimit`` that ``gymnasium.make`` adds to the single env
            (``make_vec`` passes the registered 13,000); an episode is truncated at the
            earlier of it and ``episode_length_s``.
        render_mode: only None (rendering a sub-env: ``env.cores[k].sim``).
        config: the task's tree (``HoverTaskConfig``; None: its defaults).
        params: the nominal model (``SystemParams``).
        base_controller, base_controller_config: the residual base (a registered name and
            its config, as ``SlungLoadEnv``; None: the default base), one per sub-env.
        **options: keyword overrides of ``config`` (``HoverTaskConfig.keywords()``: the
            options of ``SlungLoadEnv``), validated by the same code.

    Spaces: ``single_action_space`` ``Box(-1, 1, (6,), float32)``,
    ``single_observation_space`` ``Box(-inf, inf, (47,), float32)``; the batched spaces have
    a leading N axis. Actions are (N, 6); a wrong shape or a non-finite element raises
    ``ValueError`` naming the env index and the element.

    Raises:
        ValueError: bad ``num_envs`` / ``num_threads`` / ``autoreset_mode``, a
            ``render_mode``, or any invalid env argument.
        TypeError: unknown keyword arguments.
    """

    def __init__(self, num_envs: int = 1, *, num_threads: int | None = None,
                 autoreset_mode: str | AutoresetMode = AutoresetMode.NEXT_STEP,
                 max_episode_steps: int | None = MAX_EPISODE_STEPS,
                 threading: str = "batch",
                 render_mode: str | None = None, config: Any = None,
                 params: SystemParams | None = None, base_controller: str | None = None,
                 base_controller_config: dict[str, Any] | None = None,
                 **options: Any) -> None:
        self.config = self._resolve_config(config, options)
        if base_controller is not None and not isinstance(base_controller, str):
            raise ValueError("base_controller must be a registered controller name for the "
                             f"native vector env (one controller per sub-env); got "
                             f"{type(base_controller).__name__}")
        n, num_threads, mode = check_arguments(num_envs, num_threads, autoreset_mode,
                                               max_episode_steps, render_mode)
        self.num_envs = n
        self.autoreset_mode = mode
        self.metadata = {"autoreset_mode": self.autoreset_mode, "render_modes": []}
        self.render_mode = None
        self.cores = [SlungLoadCore(params=params, base_controller=base_controller,
                                    base_controller_config=base_controller_config,
                                    **self.config.core_kwargs())
                      for _ in range(n)]
        core = self.cores[0]
        self.params = core.params
        self.dt = core.dt
        self.max_steps = core.max_steps if max_episode_steps is None else \
            min(core.max_steps, int(max_episode_steps))

        self.single_action_space = spaces.Box(-1.0, 1.0, (ACTION_SIZE,), np.float32)
        self._action_size = ACTION_SIZE
        self.single_observation_space = spaces.Box(-np.inf, np.inf, (OBS_SIZE,), np.float32)
        self.action_space = batch_space(self.single_action_space, n)
        self.observation_space = batch_space(self.single_observation_space, n)

        # ---------------------------------------------------------------- the physics
        self.physics = BatchedPhysics([c.sim for c in self.cores], num_threads, threading)
        self._models = self.physics.models
        self._warn_base = np.zeros((n, len(core.sim.data.warning)), np.int64)

        # ---------------------------------------------------------------- task constants
        self._u_hover = np.ascontiguousarray(core._u_hover, dtype=np.float64)
        self._scale = core._scale
        self._k = core._k
        self._on_contact = core.termination.on_contact
        self._ref_table = self._reference_table()
        # the action origin of every sub-env (subclasses with a per-env origin update it)
        self._u_base = np.ascontiguousarray(np.repeat(self._u_hover[None], n, axis=0))

        # ---------------------------------------------------------------- work arrays
        self._buf = np.zeros((n, STATE_BUFFER_SIZE))
        self._mbuf = self._buf  # measured state: the true one unless noise is on
        self._noise = any(c._noise for c in self.cores)
        if self._noise:
            self._mbuf = np.zeros((n, STATE_BUFFER_SIZE))
        self._noise_rows = NoiseRows(n)
        self._noise_rngs: list[np.random.Generator] = [c.sim._rng for c in self.cores]
        self._state_ok = np.ones(n, dtype=np.bool_)
        self._ten = np.zeros((n, 2))
        self._a = np.zeros((n, ACTION_SIZE))
        self._a_prev = np.zeros((n, ACTION_SIZE))
        self._clip = np.zeros(n)
        self._u = np.zeros((n, 2, 3))
        self._du = np.zeros((n, 2, 3))  # thrust-rate feed-forward (N/s) where _interp is set
        self._interp = np.zeros(n, dtype=np.bool_)
        self._yaw = np.zeros((n, 2))
        self._obs = np.zeros((n, OBS_SIZE), np.float32)
        self._obs_v0 = self._obs  # the v0 block ``evaluate_all`` writes (a view of _obs)
        self._out = np.zeros((n, N_OUT))
        self._codes = np.zeros(n, np.int64)
        self._steps = np.zeros(n, np.int64)
        self._reward = np.zeros(n)
        self._autoreset = np.zeros(n, dtype=np.bool_)
        self._rngs: list[np.random.Generator] = [np.random.default_rng() for _ in range(n)]
        self._seeds: list[int | None] = [None] * n
        self._measured: list[SystemState | None] = [None] * n
        self._hooks: list[list[CommandHook]] = [[] for _ in range(n)]
        self._started = False
        self._has_hooks = False
        self._batch_hooks: list[BatchCommandHook] = []
        # what batch hooks read: each sub-env's measured cable state, and whether its
        # measured SystemState must be rebuilt from the buffers (only kept per sub-env for
        # per-sub-env hooks and experts)
        self._hook_q = np.zeros((n, 2, 3))
        self._hook_w = np.zeros((n, 2, 3))
        self._core_noise = np.zeros(n, dtype=np.bool_)
        self._state_stale = np.zeros(n, dtype=np.bool_)
        # residual mode: each sub-env's base controller reads its measured SystemState
        self._residual = self.config.core_kwargs()["action_mode"] == "residual"
        self._keep_states = self._residual  # keep each sub-env's SystemState without hooks
        self._base_rate = np.zeros((n, 2, 3))
        self._base_has_rate = np.zeros(n, dtype=np.bool_)
        self._base_extra: list[dict[str, Any]] = [{} for _ in range(n)]
        self._no_reset = np.zeros(n, dtype=np.bool_)  # read-only "none" mask
        self._no_extra = np.zeros((n, 0))
        self._wind_envs: list[int] = []  # sub-envs whose episode has a wind process
        self._mirror_wind = False  # also apply each wind draw to its core's own MjData
        # the gust processes of all sub-envs (``advance_gusts`` rows; each sub-env's draws
        # from its own generator)
        self._winds = {"active": np.zeros(n, dtype=np.bool_), "phi": np.zeros(n),
                       "std": np.zeros(n), "z": np.zeros((n, 3)), "mean": np.zeros((n, 3)),
                       "drag": np.zeros((n, 3)), "gust": np.zeros((n, 3)),
                       "force": np.zeros((n, 3, 3))}
        self._wind_rngs: list[np.random.Generator | None] = [None] * n
        self._tviews = state_views(self._buf)
        self._mviews = state_views(self._mbuf)
        # (N, ...) episode-constant info entries (domain_*, the tracking task's), per sub-env
        self._episode_values: dict[str, np.ndarray] = {}
        #: Per sub-env, the MuJoCo warning message of its last step (None if none).
        self.simulator_warnings: list[str | None] = [None] * n

    @classmethod
    def default_config(cls) -> HoverTaskConfig:
        """The task's defaults (``SlungLoadHover-v0``)."""
        return HoverTaskConfig.default()

    @classmethod
    def _resolve_config(cls, config: Any, options: dict[str, Any]) -> Any:
        return HoverTaskConfig.resolve(config, options, cls.default_config())

    # ------------------------------------------------------------------ state views
    def _state_of(self, k: int) -> SystemState:
        """Sub-env k's true state as the single env's ``Simulator.state()`` returns it.

        Without the accelerometer reading (``uav_specific_force_b`` is None): ``mujoco.batch``
        does not export ``sensordata``, and nothing the vector env computes reads it.
        """
        s = self.cores[k].sim.unpack_state(self._buf[k].copy(), None)
        return s._replace(time_s=self.physics.time(k))

    # ------------------------------------------------------------------ subclass hooks
    def _reference_table(self) -> np.ndarray:
        """(S + 1, 5, 3) reference derivatives at every step of the shared scenario."""
        core = self.cores[0]
        return np.ascontiguousarray(
            np.stack([core.reference.sample(s * self.dt) for s in range(core.max_steps + 1)]),
            dtype=np.float64)

    def _reference_rows(self) -> np.ndarray:
        """(N, 5, 3) reference derivatives at each sub-env's next step (its time after this
        step); rows of sub-envs that do not step are not read."""
        return self._ref_table[np.minimum(self._steps + 1, self.max_steps)]

    def _prepare_step(self, resetting: np.ndarray) -> None:
        """Before the action mapping: set ``_u_base`` (N, 2, 3) (v0: the hover thrust)."""

    def _step_winds(self, resetting: np.ndarray) -> None:
        """Advance the gust process of every stepped sub-env with wind (``WindProcess.step``
        over the N rows, the draws from each sub-env's generator) and apply the forces."""
        w = self._winds
        stepping = w["active"] & ~resetting
        for k in self._wind_envs:
            if stepping[k] and w["std"][k] > 0:
                self._wind_rngs[k].standard_normal(out=w["z"][k])
        advance_gusts(stepping, w["phi"], w["std"], w["z"], w["mean"], w["drag"], w["gust"],
                      w["force"])
        self.physics.set_winds(w["force"], stepping)
        if self._mirror_wind:  # what each core's sim.wind_force_n reports
            for k in np.flatnonzero(stepping):
                sim = self.cores[k].sim
                sim.data.xfrc_applied[sim._body_ids, :3] = w["force"][k]

    def _residual_bases(self, resetting: np.ndarray) -> None:
        """Residual mode: each stepped sub-env's base command (its core's controller at the
        batch's measured state and time, ``SlungLoadCore``'s residual rule) into
        ``_u_base``, its rate into ``_base_rate``.

        Raises:
            ValueError: a base controller that also sets a rotor thrust gain (the batched
                physics applies none; use ``vectorization_mode="sync"``).
        """
        for k in np.flatnonzero(~resetting):
            core = self.cores[k]
            core._steps = int(self._steps[k])
            core.measured = self._measured[k]
            u_base, rate, extra = core._residual_command()
            if core._thrust_gain is not None:
                raise ValueError("base_controller must not set a rotor thrust gain for the "
                                 f"native vector env; {core.controller!r} does (use "
                                 "vectorization_mode='sync')")
            self._u_base[k] = u_base
            self._base_has_rate[k] = rate is not None
            self._base_rate[k] = 0.0 if rate is None else rate
            self._base_extra[k] = extra

    def _filter_actions(self, a_in: np.ndarray, resetting: np.ndarray) -> np.ndarray:
        """The (N, A) actions the task maps to commands (a subclass may low-pass them)."""
        return a_in

    def _command_rates(self, a_in: np.ndarray, resetting: np.ndarray) -> None:
        """After the action mapping (``_u`` holds the nominal commands): set ``_du`` and
        ``_interp``, the thrust-rate feed-forward (v0: none)."""

    def _correct_commands(self, resetting: np.ndarray) -> None:
        """After the command rates (``_u``, ``_du`` final): a subclass may correct the
        commands of the stepping sub-envs before the hooks see them (v0: none)."""

    def _finish_step(self, stepped: np.ndarray, terminated: np.ndarray,
                     hook_infos: list[dict[str, Any] | None]) -> None:
        """After the task kernel, for the sub-envs in ``stepped``: extend ``_obs`` beyond the
        v0 block and add per-env info entries to ``hook_infos`` (v0: nothing)."""

    def _reset_core(self, k: int, offset: Any) -> tuple[np.ndarray, dict[str, Any]]:
        """Sub-env k's episode start on its core (v0: ``SlungLoadCore.reset``)."""
        return self.cores[k].reset(self._rngs[k], offset)

    # ------------------------------------------------------------------ hooks
    def add_command_hook(self, k: int, hook: CommandHook) -> None:
        """Install ``hook`` on sub-env k (called after the action mapping, in order).

        Raises:
            ValueError: a batch hook is installed already (per-sub-env hooks run first, so
                this one would not see its commands).
        """
        if not callable(hook):
            raise TypeError(f"hook must be callable; got {type(hook).__name__}")
        if self._batch_hooks:
            raise ValueError("install per-sub-env command hooks before batch hooks (e.g. "
                             "VectorSafetyProjection): they run first; use a batch hook "
                             "(slung_env.vector.hooks) to act after one")
        self._hooks[k].append(hook)
        self._has_hooks = True

    def remove_command_hook(self, k: int, hook: CommandHook) -> None:
        if hook in self._hooks[k]:
            self._hooks[k].remove(hook)
        self._has_hooks = any(self._hooks)

    def add_batch_command_hook(self, hook: BatchCommandHook) -> None:
        """Install ``hook`` on all sub-envs at once (``slung_env.vector.hooks``), called after
        the per-sub-env hooks, in order."""
        if not callable(hook):
            raise TypeError(f"hook must be callable; got {type(hook).__name__}")
        self._batch_hooks.append(hook)

    def remove_batch_command_hook(self, hook: BatchCommandHook) -> None:
        if hook in self._batch_hooks:
            self._batch_hooks.remove(hook)

    def _measured_state(self, k: int) -> SystemState:
        """Sub-env k's measured ``SystemState`` now (what its command hooks read)."""
        if self._state_stale[k]:
            state = self._state_of(k)
            self._measured[k] = (self._measured_of(k, state) if self.cores[k]._noise
                                 else state)
            self._state_stale[k] = False
        measured = self._measured[k]
        assert measured is not None, "reset() sets every sub-env's measured state"
        return measured

    def _run_batch_hooks(self, stepping: np.ndarray, hook_terms: dict[str, np.ndarray]
                         ) -> dict[str, np.ndarray]:
        """The batch hooks on ``_u`` (applied in place, with the feed-forward rule of a
        corrected command); returns their info entries, adds their reward terms."""
        u = self._u
        values: dict[str, np.ndarray] = {}
        for hook in self._batch_hooks:
            res = hook(CommandBatch(u, self._hook_q, self._hook_w, stepping,
                                    self._measured_state))
            u_new = np.asarray(res.thrust_w, dtype=np.float64).reshape(u.shape)
            for k in np.flatnonzero(stepping & (u_new != u).any(axis=(1, 2))):
                rate = corrected_thrust_rate(self._du[k] if self._interp[k] else None, u[k],
                                             u_new[k])
                u[k] = u_new[k]
                self._interp[k] = rate is not None
                self._du[k] = 0.0 if rate is None else rate
            values.update(res.info)
            for name, value in (res.reward_terms or {}).items():
                hook_terms[name] = np.where(stepping, value, 0.0)
        return values

    # ------------------------------------------------------------------ reset
    def reset(self, *, seed: int | Sequence[int | None] | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset all sub-envs (or those in ``options["reset_mask"]``).

        Args:
            seed: int s seeds sub-env k with s + k; a sequence gives one seed (or None) per
                sub-env; None keeps each sub-env's generator (fresh ones at the first reset).
            options: ``initial_offset_m`` ((3,) for all reset sub-envs, as the single env),
                ``reset_mask`` ((N,) bool).

        Returns:
            (observations (N, 47) float32, vector info of the reset sub-envs).
        """
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if mask is None:
            mask = np.ones(self.num_envs, dtype=np.bool_)
        else:
            mask = np.asarray(mask)
            if mask.shape != (self.num_envs,) or mask.dtype != np.bool_ or not mask.any():
                raise ValueError(f"options['reset_mask'] must be a ({self.num_envs},) bool "
                                 f"array with a True entry; got {mask!r}")
        if seed is None:
            seeds: list[int | None] = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            seeds = [int(seed) + k for k in range(self.num_envs)]
            super().reset(seed=int(seed))  # the vector env's own np_random (unused here)
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed must be an int, None or {self.num_envs} seeds; got "
                                 f"{len(seeds)}")
        warn_unknown_options(options)
        infos: dict[str, Any] = {}
        ids = np.flatnonzero(mask)
        for k in ids:
            if seeds[k] is not None or not self._started:
                self._rngs[k], self._seeds[k] = seeding.np_random(seeds[k])
            obs_k, info_k = self._reset_one(int(k), options.get("initial_offset_m"))
            self._obs[k] = obs_k
            infos = self._add_info(infos, info_k, int(k))
        self._started = True
        self._finish_resets()
        self._autoreset[ids] = False
        return self._obs.copy(), infos

    def _measured_of(self, k: int, state: SystemState) -> SystemState:
        """Sub-env k's measured state: ``state`` with the noisy entries of its row of the
        measured buffer (``Simulator.measured_state``'s result; its slack flags and rotor
        state stay the true ones, as there)."""
        m = self._mbuf[k].copy()
        return state._replace(
            payload_pos_w=m[0:3], payload_vel_w=m[3:6], cable_dir=m[6:12].reshape(2, 3),
            cable_omega_w=m[12:18].reshape(2, 3), uav_pos_w=m[18:24].reshape(2, 3),
            uav_vel_w=m[24:30].reshape(2, 3), uav_omega_b=m[48:54].reshape(2, 3),
            tension_n=m[54:56])

    def _reset_one(self, k: int, offset: Any = None) -> tuple[np.ndarray, dict[str, Any]]:
        core = self.cores[k]
        obs, info = self._reset_core(k, offset)
        # this episode's noise and the generator its draws come from (the simulator's)
        self._noise_rows.set_episode(k, core.sim.disturbances.noise)
        self._noise_rngs[k] = core.sim._rng
        for hook in [*self._hooks[k], *self._batch_hooks]:  # not on the core
            entries = getattr(hook, "reset_info", None)
            if entries is not None:
                info.update(entries())
            for name in getattr(hook, "reward_term_names", ()):
                info[reward_key(name)] = np.float64(0.0)
        for key, value in core.episode_info.items():
            buf = self._episode_values.get(key)
            if buf is None:
                value = np.asarray(value)
                buf = np.zeros((self.num_envs, *value.shape), dtype=value.dtype)
                self._episode_values[key] = buf
            buf[k] = value
        self.simulator_warnings[k] = None
        self.physics.load(k, core.sim.model, core.sim.data)
        self._warn_base[k] = self.physics.warning_counts(k)
        self._a[k] = 0.0
        self._a_prev[k] = 0.0
        self._steps[k] = 0
        self._measured[k] = measured = core.measured
        self._state_stale[k] = False
        self._core_noise[k] = core._noise
        self._hook_q[k] = measured.cable_dir
        self._hook_w[k] = measured.cable_omega_w
        if core.randomization.physical:
            self._models_dirty = True
        wind = core.sim._wind
        has_wind = wind is not None
        if has_wind != (k in self._wind_envs):
            self._wind_envs = sorted(set(self._wind_envs) ^ {k})
        w = self._winds
        w["active"][k] = has_wind
        if has_wind:  # the episode's gust process, continued in the batch's rows
            w["gust"][k] = wind.gust_m_s
            w["phi"][k], w["std"][k] = wind.phi, wind.noise_std
            w["mean"][k], w["drag"][k] = wind.mean, wind.drag
            self._wind_rngs[k] = wind.rng
        return obs, info

    def _finish_resets(self) -> None:
        if getattr(self, "_models_dirty", False):
            self.physics.set_models()  # edited in place: the batches re-read them
            self._models_dirty = False

    # ------------------------------------------------------------------ step
    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                          dict[str, Any]]:
        """Advance every sub-env one control period (see the module docstring).

        Args:
            actions: (N, 6) world-frame actions in [-1, 1] (outside: clipped and reported).

        Returns:
            (obs (N, 47) float32, rewards (N,), terminated (N,), truncated (N,), info).

        Raises:
            ValueError: wrong shape, or a non-finite element (names env index and element).
            RuntimeError: ``step`` before ``reset``.
        """
        if not self._started:
            raise RuntimeError("call reset() before step()")
        a_in = np.asarray(actions, dtype=np.float64)
        size = self._action_size
        if a_in.shape != (self.num_envs, size):
            raise ValueError(f"actions must have shape ({self.num_envs}, {size}) (env, "
                             f"element); got {a_in.shape}")
        if not np.isfinite(a_in).all():  # checked before anything is written
            bad_env, bad_elem = (int(x) for x in np.argwhere(~np.isfinite(a_in))[0])
            raise ValueError(f"actions[{bad_env}, {bad_elem}] (env {bad_env}, element "
                             f"{bad_elem}) must be finite; got {a_in[bad_env, bad_elem]}")
        resetting = self._autoreset if self.autoreset_mode == AutoresetMode.NEXT_STEP else \
            self._no_reset
        any_resetting = bool(resetting.any())
        self._prepare_step(resetting)
        if self._residual:
            self._residual_bases(resetting)
        u = self._u
        a_in = self._filter_actions(a_in, resetting)
        K.prepare_actions(a_in, self._a, self._a_prev, self._clip, self._u_base, self._scale, u)
        self._command_rates(a_in, resetting)
        if self._residual:  # the base controller's rate is sent (the single env's rule)
            self._du[:] = self._base_rate
            self._interp[:] = self._base_has_rate
        self._correct_commands(resetting)

        # command hooks (the safety projection), per sub-env
        hook_infos: list[dict[str, Any] | None] = [None] * self.num_envs
        hook_terms: dict[str, np.ndarray] = {}
        if self._has_hooks:
            for k in range(self.num_envs):
                if resetting[k] or not self._hooks[k]:
                    continue
                info_k: dict[str, Any] = {}
                rate = self._du[k] if self._interp[k] else None
                for hook in self._hooks[k]:
                    res = hook(self._measured[k], u[k])
                    u_new = np.asarray(res.thrust_w, dtype=np.float64).reshape(2, 3)
                    rate = corrected_thrust_rate(rate, u[k], u_new)
                    u[k] = u_new
                    if res.info:
                        info_k.update(res.info)
                    for name, value in (res.reward_terms or {}).items():
                        hook_terms.setdefault(name, np.zeros(self.num_envs))[k] = float(value)
                hook_infos[k] = info_k
                self._interp[k] = rate is not None
                self._du[k] = 0.0 if rate is None else rate
        batch_values = self._run_batch_hooks(~resetting, hook_terms) if self._batch_hooks \
            else {}
        if self._has_hooks or self._batch_hooks:
            if not np.isfinite(u).all():
                k, i, j = (int(x) for x in np.argwhere(~np.isfinite(u))[0])
                raise ValueError(f"thrust_w[{i}, {j}] of env {k} (from a command hook) must be "
                                 f"finite; got {u[k, i, j]}")

        if self._residual:  # the base's entries of each stepped sub-env's info
            for k in np.flatnonzero(~resetting):
                info_k = hook_infos[k] if hook_infos[k] is not None else {}
                info_k.update(self._base_extra[k])
                hook_infos[k] = info_k

        # wind: each sub-env's gust process, from its own generator
        if self._wind_envs:
            self._step_winds(resetting)

        # physics: substeps x (inner loop, batch step) of all N, then the state read-out
        self.physics.step(u, self._du, self._yaw, resetting if any_resetting else None,
                          self._ten, self._buf, self._state_ok, self._interp)
        ncon = self.physics.ncon
        warnings_k = self._simulator_warnings(resetting)
        warned = self._no_reset
        if warnings_k:
            warned = np.zeros(self.num_envs, dtype=np.bool_)
            warned[list(warnings_k)] = True
        stepped = ~resetting

        # measured state (sensor noise from each sub-env's generator, one kernel call)
        if self._noise:
            self._mbuf[:] = self._buf
            self._noise_rows.apply(self._mbuf, self._noise_rngs, stepped)
        if self._has_hooks or self._keep_states:  # the hooks and experts read SystemStates
            for k in range(self.num_envs):
                if resetting[k]:
                    continue
                state = self._state_of(k)
                self._measured[k] = (self._measured_of(k, state) if self.cores[k]._noise
                                     else state)
        else:  # rebuilt on demand (``_measured_state``)
            self._state_stale |= stepped
        if self._batch_hooks:  # the measured cable state the next step's batch hooks read
            for src, rows in ((self._buf, stepped & ~self._core_noise),
                              (self._mbuf, stepped & self._core_noise)):
                self._hook_q[rows] = src[rows, 6:12].reshape(-1, 2, 3)
                self._hook_w[rows] = src[rows, 12:18].reshape(-1, 2, 3)

        # task: observation, reward terms, violations, cost, termination
        m = self._mviews
        t = self._tviews
        out = self._out
        codes = self._codes
        extra = np.stack(list(hook_terms.values()), axis=1) if hook_terms else self._no_extra
        terminated = np.zeros(self.num_envs, dtype=np.bool_)
        truncated = np.zeros(self.num_envs, dtype=np.bool_)
        K.evaluate_all(m[0], m[1], m[2], m[3], m[5], m[6], m[7],
                       t[0], t[1], t[2], t[4], t[5], t[7],
                       self._reference_rows(), self._steps, u, self._a, self._a_prev, self._k,
                       self._obs_v0, out, codes, resetting, warned, ncon, self._on_contact,
                       O_ALIVE, O_TERMS, _N_TERMS, extra, self.max_steps, self._reward,
                       terminated, truncated)
        self._finish_step(stepped, terminated, hook_infos)

        cols = out.T.copy()  # one fresh array; each info entry is a row of it
        step_values: dict[str, Any] = {key: cols[O_TERMS + j]
                                       for j, key in enumerate(REWARD_INFO_KEYS)}
        step_values.update({reward_key(name): v for name, v in hook_terms.items()})
        step_values["cost"] = cols[O_COST]
        step_values.update({key: cols[O_VIOL + j] for j, key in enumerate(VIOLATION_INFO_KEYS)})
        step_values.update({
            "tension_n": t[7].copy(),
            "uav_tilt_deg": body_tilt_deg(t[5]),
            "termination_code": codes.copy(),
            "action_clipped": self._clip > 0.0,
            "action_clip_amount": self._clip.copy(),
            "thrust_w": u.copy(),
            "time_s": self._steps * self.dt,
            "position_error_m": cols[O_POS_ERR],
            "simulator_warning": warned.copy(),
        })
        step_values.update({key: v.copy() for key, v in self._episode_values.items()})
        step_values.update(batch_values)
        for k in np.flatnonzero(stepped):
            self.simulator_warnings[k] = warnings_k.get(int(k))

        obs = self._obs
        rewards = self._reward.copy()
        done = terminated | truncated
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            infos = step_infos(self, step_values, stepped, hook_infos)
            for k in np.flatnonzero(resetting):
                obs_k, info_k = self._reset_one(int(k))
                obs[k] = obs_k
                rewards[k] = 0.0
                terminated[k] = False
                truncated[k] = False
                infos = self._add_info(infos, info_k, int(k))
            self._finish_resets()
            self._autoreset = terminated | truncated
        else:  # SAME_STEP
            keep = ~done
            infos = step_infos(self, step_values, keep, hook_infos)
            if done.any():
                final_info = step_infos(self, step_values, done, hook_infos)
                final_obs = np.full(self.num_envs, None, dtype=object)
                for k in np.flatnonzero(done):
                    final_obs[k] = obs[k].copy()
                infos["final_obs"] = final_obs
                infos["_final_obs"] = done.copy()
                infos["final_info"] = final_info
                infos["_final_info"] = done.copy()
                for k in np.flatnonzero(done):
                    obs_k, info_k = self._reset_one(int(k))
                    obs[k] = obs_k
                    infos = self._add_info(infos, info_k, int(k))
                self._finish_resets()
        return obs.copy(), rewards, terminated, truncated, infos

    def _simulator_warnings(self, resetting: np.ndarray) -> dict[int, str]:
        """Sub-envs whose MuJoCo warning counters rose (or whose state is non-finite), with
        the single env's message; their baselines are updated."""
        out: dict[int, str] = {}
        if not self.physics.any_warning(self._warn_base, self._state_ok, resetting):
            return out
        counts = self.physics.warning_counts_all()
        changed = (counts != self._warn_base).any(axis=1) & ~resetting
        bad = ~self._state_ok & ~resetting
        if changed.any():
            for k in np.flatnonzero(changed):
                names = [mujoco.mjtWarning(j).name
                         for j in np.flatnonzero(counts[k] != self._warn_base[k])]
                self._warn_base[k] = counts[k]
                out[int(k)] = (f"MuJoCo warning: {', '.join(names)} at "
                               f"t={self.physics.time(int(k)):.3f} s")
        if bad.any():
            for k in np.flatnonzero(bad):
                out.setdefault(int(k), "non-finite simulator state")
        return out

    # ------------------------------------------------------------------ misc
    @property
    def np_random_seeds(self) -> tuple[int | None, ...]:
        """The seed each sub-env's generator was last seeded with."""
        return tuple(self._seeds)

    def close_extras(self, **kwargs: Any) -> None:
        physics = getattr(self, "physics", None)  # None: __init__ refused its arguments first
        if physics is not None:
            physics.close()
        self.cores = []
        self._models = []

