"""``SlungLoad-v1``: the tracking task (design §13) on the ``SlungLoad-v0`` machinery."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces

from slung_env.control.base import Controller
from slung_env.envs.core import warn_unknown_options
from slung_env.envs.privileged import episode_constants, privileged_rows
from slung_env.envs.single_agent import SlungLoadEnv
from slung_env.envs.task_config import TrackingTaskConfig, tracking_v1_config
from slung_env.envs.tracking import TrackingTask
from slung_env.envs.tracking_adapter import (
    COMMAND_RATES,
    V1_ACTION_MODES,
    TrackingAdapter,
)
from slung_env.model.params import SystemParams

__all__ = ["SlungLoadTrackingEnv", "V1_ACTION_MODES", "COMMAND_RATES", "V1_EPISODE_LENGTH_S"]

#: Default episode length (s): the tracking distribution's reference duration.
V1_EPISODE_LENGTH_S: float = TrackingTaskConfig.episode_length_s


class SlungLoadTrackingEnv(SlungLoadEnv):
    """Payload trajectory tracking: a random feasible reference and domain every episode.

    Everything of ``SlungLoad-v0`` (reward terms, cost, termination, shield compatibility)
    holds; what differs:

    ## Task
    Each ``reset`` draws, from the env's ``np_random``, a reference of the tracking
    distribution (``configs/tasks/tracking.yaml``: waypoint sequences, Lissajous / figure-
    eight paths, offset hovers; feasibility-checked, never a scripted scenario's path) and a
    domain (``configs/tasks/randomization.yaml``: payload mass, cable lengths, wind, gusts,
    sensor noise, one UAV's rotor efficiency, initial offset). ``tracking=False`` keeps the
    ``scenario``'s reference; ``domain_randomization=False`` keeps its disturbances.

    ## Action space
    ``Box(-1, 1, (6,))`` as in v0 (``(12,)`` with ``command_rate="action"``: the last six
    set the thrust-rate feed-forward, ``TrackingAdapter``). Modes:

    | action_mode | command (N) |
    |---|---|
    | ``"feedforward"`` (default) | ``u_i = u_i,ff(t) + thrust_scale_n a_i``, ``u_ff`` the |
    |  | reference's quasi-static formation thrusts (``tracking.feedforward_thrust_w``) |
    | ``"thrust"`` | ``u_i = u_i,hover + thrust_scale_n a_i`` (v0) |
    | ``"residual"`` | ``u_i = u_i,base + residual_scale_n a_i`` (v0) |

    ## Observation space
    ``Box(-inf, inf, (62,))``: the 47 entries of v0, then (``tracking.TRACKING_OBS_LAYOUT``)

    | index | quantity | scale |
    |---|---|---|
    | 47-58 | ``P_ref(t + h) - P_L`` for h = 0.1, 0.25, 0.5, 1.0 s | / 1 m |
    | 59-61 | reference velocity ``dP_ref(t)`` | / 2 m/s |

    (the reference acceleration is v0's entries 6-8, / g). ``error_integral=True`` appends
    entries 62-64: the integral of the payload position error over the episode (m s,
    ``slung_env.envs.error_integral``), ``(65,)`` in all. ``external_force=True`` appends 9
    more: the low-passed force the nominal model does not explain on the payload and on each
    UAV (N, ``slung_env.envs.external_force``), ``(71,)`` or ``(74,)`` in all.

    ## Expert
    ``expert=True``: ``info["expert_action"]`` (6,) is AT-DEA's command for the state of the
    returned observation, expressed as an action of this mode (clipped to [-1, 1]), and
    ``info["expert_thrust_w"]`` the command itself (also in the reset info; zeros on a
    terminating step). In residual mode (a privileged ``expert_model``) the action is the
    residual that turns the base's command into the teacher's.

    ## Info
    v0's entries (``SlungLoadEnv``: flat keys, numbers and arrays, the same keys at reset
    and every step) plus, constant over an episode, ``reference_family`` (index in
    ``slung_env.scenarios.tracking_config.FAMILIES``; with ``tracking`` on),
    ``domain_rotor_efficiency`` (per UAV) and ``domain_noise_scale`` (with the domain
    randomisation on), and the expert entries above.

    ## Arguments
    ``config``: the task's tree (``TrackingTaskConfig``; a task name such as
    ``"SlungLoadTracking-v0"``: its defaults; a mapping or YAML path of what differs from
    ``TrackingTaskConfig.default()``; None: ``default_config()``, the ``SlungLoad-v1``
    interface); the options below are
    keyword overrides of its leaves (``TrackingTaskConfig.keywords()``): those of
    ``SlungLoadEnv`` (``scenario`` default ``"hover"`` only supplies the model
    mismatch-free base when ``tracking`` is on), plus ``tracking`` (TrackingConfig, mapping,
    YAML path, None = shipped, False = off), ``domain_randomization`` (same forms, False =
    off), ``expert`` (bool), ``command_rate`` (``"finite_difference"``, ``"none"``,
    ``"action"``, ``"reference"``, ``"filtered"``: the action is low-passed with time constant
    ``command_filter_s`` and the rate is the filtered action's, ``TrackingAdapter``),
    ``rate_scale_n_s``, ``observation`` (``"absolute"``,
    ``"formation"``: the v0 block relative to the reference's formation, or
    ``"formation_rates"``: the body rates too; ``slung_env.envs.formation_observation``),
    ``error_integral`` (bool, default False), ``external_force`` (bool, default False),
    ``expert_model`` (``"nominal"``; ``"true"``: the expert is AT-DEA with the episode's
    true payload mass and cable lengths, a privileged teacher; ``"true_rotors"``: also told
    the rotor efficiencies; ``"true_wind"``: ``"true"`` that also cancels the last step's
    wind force; ``"true_rotors_wind"``: both; residual mode takes only the privileged ones).
    ``episode_length_s`` defaults to 20 s.

    ## Version history
    - v1: tracking task, lookahead observation, feed-forward action mode, expert labels.
    - v0: hover-centred task (``SlungLoadEnv``).
    """

    def __init__(self, config: TrackingTaskConfig | Mapping[str, Any] | str | None = None, *,
                 params: SystemParams | None = None,
                 base_controller: str | Controller | None = None,
                 base_controller_config: Mapping[str, Any] | None = None,
                 render_mode: str | None = None, render_width: int = 640,
                 render_height: int = 480, camera: str = "track", **options: Any) -> None:
        self.config = TrackingTaskConfig.resolve(config, options, type(self).default_config())
        self._build(self.config.core_kwargs(), params, base_controller, base_controller_config,
                    render_mode, render_width, render_height, camera)
        self.v1 = TrackingAdapter(self.core, self.config)
        self.action_space = spaces.Box(-1.0, 1.0, (self.v1.action_size,), np.float32)
        self.action_mode = self.config.action.action_mode
        self.observation_space = spaces.Box(-np.inf, np.inf, (self.v1.layout.size,),
                                            np.float32)

    @classmethod
    def default_config(cls) -> TrackingTaskConfig:
        """The tree used without ``config``: the ``SlungLoad-v1`` interface
        (``tracking_v1_config()``), which the direct callers of this class were built on.
        ``gym.make("SlungLoadTracking-v0")`` passes ``TrackingTaskConfig.default()``."""
        return tracking_v1_config()

    @property
    def task(self) -> TrackingTask:
        """The per-episode reference and domain draws."""
        return self.v1.task

    def set_curriculum_level(self, level: float) -> None:
        """Draw the next episodes at curriculum ``level`` in [0, 1] (1: the task as
        configured; ``slung_env.envs.curriculum``)."""
        self.v1.task.set_level(level)

    def privileged_state(self) -> np.ndarray:
        """(12,) float32 what a critic may see and the policy may not, at the current step
        (``slung_env.envs.privileged``)."""
        core = self.core
        wind = core.sim.wind
        mean = np.zeros((1, 3)) if wind is None else wind.mean.reshape(1, 3)
        gust = np.zeros((1, 3)) if wind is None else wind.gust_m_s.reshape(1, 3)
        constants = episode_constants(self.v1.task.domain, core.params).reshape(1, -1)
        progress = np.array([core.steps / max(core.max_steps, 1)])
        return privileged_rows(constants, mean, gust, progress)[0]

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        super(SlungLoadEnv, self).reset(seed=seed)
        options = options or {}
        warn_unknown_options(options)
        obs, info = self.v1.reset(self.np_random, options.get("initial_offset_m"))
        if self.render_mode == "human":
            self._rendering.render()
        return obs, info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        r = self.v1.step(action)
        if self.render_mode == "human":
            self._rendering.render()
        return r.obs, r.reward, r.terminated, r.truncated, r.info
