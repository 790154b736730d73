"""``SlungLoadTrackingVectorEnv``: N ``SlungLoad-v1`` (tracking) simulations on ``mujoco.batch``.

``gymnasium.make_vec("SlungLoad-v1", num_envs=N, vectorization_mode="vector_entry_point")``
builds it. Sub-env k is ``SlungLoad-v1`` seeded ``seed + k`` (tested to 1e-9 against
Gymnasium's ``SyncVectorEnv`` of ``gymnasium.make`` envs, ``tests/vector``): everything of
``SlungLoadVectorEnv`` (batched physics, the task kernel, autoreset modes, info, the shield)
plus, per sub-env, what v1 adds:

- the episode: each sub-env has a ``TrackingAdapter`` on its core (``adapters[k]``), whose
  ``reset`` draws the reference and the domain from that sub-env's generator exactly as
  the single env does (so resets are the single env's code);
- the reference quantities of a step (the feed-forward action origin and its analytic rate,
  the reference derivatives, the lookahead positions) are rows of per-sub-env tables that
  ``ReferenceWindows`` samples a window of steps at a time;
- the thrust-rate feed-forward (``command_rate``) is computed for all N at once
  (``"finite_difference"``: ``CommandRate``'s backward difference; ``"action"``: the rate
  half of the (N, 12) actions around the feed-forward's analytic rate; ``"reference"``: that
  analytic rate alone; ``"none"``) and
  the physics interpolates the command across the substeps as ``Simulator.step`` does;
- the lookahead block of the (N, 62) observations is one kernel call
  (``reference_windows.write_lookahead``);
- expert labels (``expert=True``) and sensor noise stay per sub-env Python (AT-DEA per
  sub-env; each sub-env's generator), as the wind does in v0.

Supported: ``action_mode`` ``"feedforward"`` (default) and ``"thrust"``; ``"residual"`` runs
a Python controller per sub-env and raises ``ValueError`` (use ``vectorization_mode="sync"``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.vector.utils import batch_space

from slung_env.envs.core import OBS_SIZE
from slung_env.envs.tracking import (
    RATE_ACTION_SCALE_N_S,
    TRACKING_OBS_SIZE,
    resolve_randomization,
    resolve_tracking_config,
)
from slung_env.envs.tracking_adapter import COMMAND_RATES, TrackingAdapter, core_action_mode
from slung_env.envs.tracking_env import V1_EPISODE_LENGTH_S
from slung_env.sim.state import SystemState
from slung_env.vector.buffers import state_views
from slung_env.vector.env import SlungLoadVectorEnv
from slung_env.vector.reference_windows import WINDOW_STEPS, ReferenceWindows, write_lookahead

__all__ = ["SlungLoadTrackingVectorEnv"]


class SlungLoadTrackingVectorEnv(SlungLoadVectorEnv):
    """N ``SlungLoad-v1`` simulations stepped together by ``mujoco.batch``.

    Args:
        num_envs: N >= 1.
        action_mode: ``"feedforward"`` (default) or ``"thrust"`` (``SlungLoadTrackingEnv``).
        tracking, domain_randomization, expert, command_rate, rate_scale_n_s: as
            ``SlungLoadTrackingEnv`` (validated by ``TrackingAdapter``).
        episode_length_s: default 20 s (the v1 default).
        **kwargs: those of ``SlungLoadVectorEnv`` (``num_threads``, ``threading``,
            ``autoreset_mode``, ``max_episode_steps``, the v0 env arguments).

    Spaces: ``single_action_space`` ``Box(-1, 1, (6,))`` (``(12,)`` with
    ``command_rate="action"``), ``single_observation_space`` ``Box(-inf, inf, (62,))``.

    Raises:
        ValueError: ``action_mode="residual"`` or any invalid argument (named).
        TypeError: unknown keyword arguments.
    """

    def __init__(self, num_envs: int = 1, *, action_mode: str = "feedforward",
                 tracking: Any = None, domain_randomization: Any = None, expert: bool = False,
                 episode_length_s: float | None = V1_EPISODE_LENGTH_S,
                 command_rate: str = "finite_difference",
                 rate_scale_n_s: float = RATE_ACTION_SCALE_N_S, observation: str = "absolute",
                 error_integral: bool = False, external_force: bool = False,
                 **kwargs: Any) -> None:
        for name, value in (("error_integral", error_integral),
                            ("external_force", external_force)):
            if value is not False:
                raise ValueError(f"{name} must be False for the native vector env; got "
                                 f"{value!r} (its state is kept per env: use "
                                 "vectorization_mode='sync' or vec_env dummy)")
        if observation != "absolute":
            raise ValueError(f"observation must be 'absolute' for the native vector env; got "
                             f"{observation!r} (the formation-relative observation is computed "
                             "per env: use vectorization_mode='sync' or vec_env dummy)")
        if action_mode == "residual":
            raise ValueError("action_mode must be 'feedforward' or 'thrust' for the native "
                             "vector env; got 'residual' (residual mode runs a Python "
                             "controller per env: use vectorization_mode='sync')")
        core_mode = core_action_mode(action_mode)  # validates the name
        if command_rate not in COMMAND_RATES:
            raise ValueError(f"command_rate must be one of {COMMAND_RATES}; got "
                             f"{command_rate!r}")
        if command_rate == "filtered":
            raise ValueError("command_rate 'filtered' is not in the native vector env (the "
                             "filter state is per env: use vectorization_mode='sync' or "
                             "vec_env dummy)")
        super().__init__(num_envs, action_mode=core_mode, episode_length_s=episode_length_s,
                         **kwargs)
        n = self.num_envs
        # resolved once: every adapter shares the configs (each draws from its own generator)
        tracking_cfg = False if tracking is False else resolve_tracking_config(tracking)
        randomization = resolve_randomization(domain_randomization)
        self.adapters = [TrackingAdapter(core, action_mode, tracking_cfg,
                                         False if randomization is None else randomization,
                                         expert, command_rate, rate_scale_n_s)
                         for core in self.cores]
        first = self.adapters[0]
        self.action_mode = action_mode
        self.command_rate = command_rate
        self._rate_scale = first.rate_scale_n_s
        self._expert = first.expert is not None
        self._randomized = randomization is not None
        self.single_action_space = spaces.Box(-1.0, 1.0, (first.action_size,), np.float32)
        self._action_size = first.action_size
        self.single_observation_space = spaces.Box(-np.inf, np.inf, (TRACKING_OBS_SIZE,),
                                                   np.float32)
        self.action_space = batch_space(self.single_action_space, n)
        self.observation_space = batch_space(self.single_observation_space, n)
        self._obs = np.zeros((n, TRACKING_OBS_SIZE), np.float32)
        self._obs_v0 = self._obs[:, :OBS_SIZE]

        feedforward = action_mode == "feedforward"
        self._windows = ReferenceWindows(n, self.dt, self.params,
                                         min(WINDOW_STEPS, self.max_steps), feedforward,
                                         feedforward and command_rate in ("action",
                                                                          "reference"))
        self._u_prev = np.zeros((n, 2, 3))  # CommandRate's previous nominal command
        self._has_prev = np.zeros(n, dtype=np.bool_)
        self._zero_rate = np.zeros((n, 2, 3))
        if self._randomized:  # the domain draw may switch sensor noise on in any episode
            self._noise = True
            self._mbuf = np.zeros_like(self._buf)
            self._mviews = state_views(self._mbuf)
        self._keep_states = self._expert  # AT-DEA reads each sub-env's measured state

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
        if w.feedforward is not None:
            self._u_base[:] = w.gather(w.feedforward, self._rows)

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
        elif self.command_rate in ("action", "reference"):
            w = self._windows
            base = (w.gather(w.feedforward_rate, self._rows) if w.feedforward_rate is not None
                    else self._zero_rate)
            du[:] = base
            if self.command_rate == "action":
                rate_a = np.clip(a_in[:, du[0].size:], -1.0, 1.0)
                du += self._rate_scale * rate_a.reshape(du.shape)
            self._interp[:] = True
        else:  # "none": hold the command (hooks may not add a rate either)
            self._interp[:] = False

    def _finish_step(self, stepped: np.ndarray, terminated: np.ndarray,
                     hook_infos: list[dict[str, Any] | None]) -> None:
        w = self._windows
        write_lookahead(w.lookahead, w.derivs, w.rows(self._steps), self._mviews[0],
                        ~stepped, self._obs)
        if self._expert:
            for k in np.flatnonzero(stepped & ~terminated):
                info_k = hook_infos[k] if hook_infos[k] is not None else {}
                self._label(int(k), info_k)
                hook_infos[k] = info_k

    def _label(self, k: int, info: dict[str, Any]) -> None:
        """The adapter's expert label of sub-env k, with its core at the batch's state."""
        core = self.cores[k]
        core._steps = int(self._steps[k])
        measured: SystemState | None = self._measured[k]
        core.measured = measured
        self.adapters[k]._label(info)

    def _reset_core(self, k: int, offset: Any) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = self.adapters[k].reset(self._rngs[k], offset)
        self._has_prev[k] = False
        self._windows.fill(k, self.cores[k].reference, 0)
        if self._randomized:  # payload mass, cable lengths, rotor efficiency: model edits
            self._models_dirty = True
        return obs, info
